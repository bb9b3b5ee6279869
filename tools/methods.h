/* The method variants the tool knows (a method and one of its presets) and
 * the options that shape a registration's config, shared by `register` and
 * `bench`. */
#ifndef EVOREG_TOOL_METHODS_H
#define EVOREG_TOOL_METHODS_H

#include <stddef.h>
#include <stdint.h>

#include "../include/evoreg.h"

typedef struct variant {
    const char *label;  /* "method" or "method/preset" */
    evoreg_method method;
    void (*tweak)(evoreg_config *cfg);
} variant;

extern const variant variants[];
extern const size_t variant_count;
/* `--methods all`: every variant but exhaustive, in table order. */
#define VARIANT_ALL_COUNT (variant_count - 1)

/* The variant labelled by text[0..n); NULL if none. */
const variant *variant_find(const char *text, size_t n);

/* Values given on the command line; a zero has_* keeps the default. */
typedef struct config_options {
    int has_bounds, has_s_min, has_s_max, has_penalty, has_scale_step, has_t_start;
    int32_t bounds[4];  /* x0, y0, x1, y1 */
    double s_min, s_max, penalty, scale_step, t_start;
    long budget, grid_stride, population, swarm_size, starts;  /* 0: default */
} config_options;

/* If argv[*k] is one of the config options, parse its value (advancing *k)
 * and return 1; 0 if it is not one; -1 after a message if its value is bad. */
int config_option(const char *command, int argc, char **argv, int *k, config_options *o);

/* Which defaults a config starts from: the library's (register) or the
 * benchmark's of DESIGN.md (x, y in [0, W-1] x [0, H-1], s in [0.2, 1.5]). */
typedef enum { DEFAULTS_LIBRARY, DEFAULTS_BENCH } config_defaults;

/* The config of variant v with the options applied, validated by the
 * library; the workspace it needs goes to *need. 0, or EXIT_USAGE after a
 * message naming the option or the template (tmpl_name) at fault. */
int config_make(const char *command, const variant *v, const config_options *o,
                config_defaults defaults, const evoreg_image *scene, const evoreg_image *tmpl,
                const char *tmpl_name, evoreg_config *cfg, size_t *need);

#endif
