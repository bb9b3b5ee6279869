/* A registration's config from a variant, a pre-processing and the options
 * given, validated by the library; a config it refuses is explained in one
 * line that names the option at fault, in plain words where evoreg.h
 * documents the limit. */
#ifndef EVOREG_TOOL_CONFIG_BUILD_H
#define EVOREG_TOOL_CONFIG_BUILD_H

#include <stddef.h>
#include <stdint.h>

#include "../include/evoreg.h"
#include "options.h"
#include "variants.h"

/* What the library lets cfg's run spend on work outside evaluations on a
 * scene_w x scene_h scene, in units of a pixel comparison (128 more for
 * each coarse evaluation): 2^24 + 2 x budget x scene pixels with a pixel
 * budget (evoreg.h, budget); 0, no bound, without one. */
uint64_t coarse_allowance(const evoreg_config *cfg, int32_t scene_w, int32_t scene_h);

/* The config of variant v with pre-processing `preprocess` (an
 * evoreg_preprocess or PREPROCESS_DEFAULT) and the options applied,
 * validated by the library; the workspace it needs goes to *need (within
 * --workspace-limit if given). 0, or EXIT_USAGE with a one-line message in
 * msg (no command, no newline) naming the option at fault, or the template
 * and the scene (tmpl_name, scene_name; NULL: "the scene") when the
 * template fits the scene at no allowed scale, with a hint when they look
 * swapped; a --workspace-limit too small for the run is named with the
 * smallest limit that fits (workspace_least()). */
int config_check(const variant *v, int preprocess, const config_options *o,
                 config_defaults defaults, const evoreg_image *scene, const evoreg_image *tmpl,
                 const char *scene_name, const char *tmpl_name, evoreg_config *cfg, size_t *need,
                 char *msg, size_t msg_size);

/* config_check() with its message on stderr. */
int config_make(const char *command, const variant *v, int preprocess, const config_options *o,
                config_defaults defaults, const evoreg_image *scene, const evoreg_image *tmpl,
                const char *tmpl_name, evoreg_config *cfg, size_t *need);

/* The one line (no command, no newline) for a config the library refused
 * with status st: the option given that, left at its default, would be
 * taken, or those given that st may point at, else the method, its
 * defaults and the image sizes; never an option the user did not give;
 * the reason in plain words where evoreg.h documents the limit. */
void config_refusal(char *buf, size_t size, const variant *v, int preprocess,
                    const config_options *o, config_defaults defaults, const evoreg_image *scene,
                    const evoreg_image *tmpl, const evoreg_config *cfg, evoreg_status st);

/* The smallest workspace limit with which the library takes cfg (the
 * least its planner can fit the run in), found by bisection over
 * evoreg_workspace_size()'s status (monotone in the limit) between 1 and
 * the workspace cfg takes with no limit, which goes to *unlimited; 0 if
 * cfg is refused even with no limit. */
uint64_t workspace_least(const evoreg_config *cfg, const evoreg_image *scene,
                         const evoreg_image *tmpl, size_t *unlimited);

/* Whether the library takes that config, silently; the workspace limit
 * aside (a config refused only for it is taken here, so that config_check()
 * reports the limit rather than a row being skipped or another option
 * blamed). */
int config_accepted(const variant *v, int preprocess, const config_options *o,
                    config_defaults defaults, const evoreg_image *scene, const evoreg_image *tmpl);

#endif
