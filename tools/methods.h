/* The method variants the tool knows (a method and one of its presets), the
 * pre-processings, and the options that shape a registration's config,
 * shared by `register` and `bench`. */
#ifndef EVOREG_TOOL_METHODS_H
#define EVOREG_TOOL_METHODS_H

#include <stddef.h>
#include <stdint.h>

#include "../include/evoreg.h"

typedef struct variant {
    const char *label;  /* "method" or "method/preset" */
    evoreg_method method;
    void (*tweak)(evoreg_config *cfg);
    /* Another name of a variant: the label of the one it equals (the
     * method's default preset named), NULL if it is one of its own. */
    const char *same_as;
} variant;

extern const variant variants[];
extern const size_t variant_count;

/* The variant labelled by text[0..n); NULL if none. */
const variant *variant_find(const char *text, size_t n);

/* The variant v is another name of, or v itself. */
const variant *variant_canonical(const variant *v);

/* `--methods all`: every variant but exhaustive and the other names, in
 * table order (auto first). */
int variant_in_all(const variant *v);

/* Whether v's method reads cfg.preprocess: auto always runs the pyramid
 * search and exhaustive has none, whatever it says (evoreg.h). */
int variant_reads_preprocess(const variant *v);

/* Whether v's method draws random numbers, so that cfg.seed changes its
 * run: annealing, genetic and swarm do; auto, simplex (Nelder-Mead at
 * temperature 0 from deterministic starts) and exhaustive do not, whatever
 * the seed (test_tool_cli checks it on the library). */
int variant_reads_seed(const variant *v);

/* The pre-processing v's method runs with cfg.preprocess = p. */
evoreg_preprocess variant_preprocess(const variant *v, evoreg_preprocess p);

/* The paper's pre-processing of a method: its coarse grid for the simplex,
 * none for the others (bench's default). */
evoreg_preprocess paper_preprocess(evoreg_method method);

/* "none", "grid", "pyramid"; "?" for anything else. */
const char *preprocess_name(evoreg_preprocess p);

/* What the library lets cfg's run spend on work outside evaluations on a
 * scene_w x scene_h scene, in units of a pixel comparison (128 more for
 * each coarse evaluation): 2^24 + 2 x budget x scene pixels with a pixel
 * budget (evoreg.h, budget); 0, no bound, without one. */
uint64_t coarse_allowance(const evoreg_config *cfg, int32_t scene_w, int32_t scene_h);

/* The config options, one bit each in config_options.given. */
typedef enum config_option_id {
    OPT_BUDGET,
    OPT_PIXEL_BUDGET,
    OPT_WORKSPACE_LIMIT,
    OPT_SCALE_MIN,
    OPT_SCALE_MAX,
    OPT_BOUNDS,
    OPT_PENALTY,
    OPT_PREPROCESS,
    OPT_MIN_SIDE,
    OPT_CANDIDATES,
    OPT_SCALE_STEP,
    OPT_GRID_STRIDE,
    OPT_STARTS,
    OPT_T_START,
    OPT_POPULATION,
    OPT_SWARM_SIZE,
    OPT_COUNT
} config_option_id;

#define PREPROCESS_KINDS 3  /* none, grid, pyramid */

/* Values given on the command line; an option whose bit is clear in
 * `given` keeps the default. */
typedef struct config_options {
    unsigned given;            /* 1u << OPT_* */
    double value[OPT_COUNT];   /* the counts and reals, by OPT_* */
    uint64_t pixel_budget;     /* --pixel-budget; 0: no limit */
    uint64_t workspace_limit;  /* --workspace-limit; 0: no limit */
    int32_t bounds[4];         /* --bounds x0, y0, x1, y1 */
    /* --preprocess LIST: in the order given, no name twice. */
    int preprocess_count;
    evoreg_preprocess preprocess[PREPROCESS_KINDS];
    int certify;               /* --certify */
} config_options;

/* If argv[*k] is one of the config options, parse its value (advancing *k)
 * and return 1; 0 if it is not one; -1 after a message if its value is bad. */
int config_option(const char *command, int argc, char **argv, int *k, config_options *o);

/* "--budget", ... */
const char *config_option_name(config_option_id id);

/* Which defaults a config starts from: the library's (register), or the
 * paper's protocol (bench): x, y in [0, W-1] x [0, H-1], s in
 * [0.2, 1.5], 1000 evaluations, no pixel budget, each method with the
 * paper's pre-processing (paper_preprocess()). */
typedef enum { DEFAULTS_LIBRARY, DEFAULTS_BENCH } config_defaults;

/* config_make()'s `preprocess` when none is chosen: the defaults' own. */
#define PREPROCESS_DEFAULT (-1)

/* The pre-processing variant v runs with `preprocess` (an evoreg_preprocess
 * or PREPROCESS_DEFAULT) from those defaults. */
evoreg_preprocess config_runs(const variant *v, int preprocess, config_defaults defaults);

/* Whether option id changes what variant v does when it runs pre-processing
 * `runs` (config_runs()): the pyramid's options need the pyramid, each
 * method's its method; the others apply to all. */
int config_option_applies(config_option_id id, const variant *v, evoreg_preprocess runs);

/* What option id applies to, for "--X applies to WHAT only": "the pyramid
 * search", or the one method that reads it; NULL if every method does. */
const char *config_option_scope(config_option_id id);

/* 0 if every option given changes what v runs with `preprocess`; else
 * EXIT_USAGE after "--X applies to --method M only" (or to the pyramid
 * search), so that an option is never silently ignored. */
int config_options_apply(const char *command, const variant *v, int preprocess,
                         const config_options *o, config_defaults defaults);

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

/* --timeout SECONDS: a run's time limit, kept by the library's progress
 * callback (polled during every phase, so that a run stops within one
 * evaluation or 65536 pixel comparisons of its deadline). The same callback
 * draws a run's progress on stderr when asked (run_timer_show). Zero it
 * before use. */
typedef struct run_timer {
    double seconds;   /* the limit; 0: none */
    double deadline;  /* cli_seconds() at which the run stops */
    /* Progress: shown when `show` is set, from a quarter of a second into
     * the run, redrawn at most ten times a second. */
    int show, drawn;
    char label[160];  /* what runs, first on the line */
    uint32_t budget;  /* the run's evaluations; UINT32_MAX: no bar */
    double start, next_draw;
} run_timer;

/* If argv[*k] is --timeout, parse its value (a positive finite number,
 * advancing *k) and return 1; 0 if it is not; -1 after a message. */
int timeout_option(const char *command, int argc, char **argv, int *k, run_timer *t);

/* Draw the progress of the runs started after this on stderr (the caller
 * decides: register and batch do when stderr is a terminal), each line
 * starting with label. */
void run_timer_show(run_timer *t, const char *label);

/* With a limit, make cfg stop its run t->seconds from now; with progress
 * shown, have cfg's callback draw it; else leave cfg alone. */
void run_timer_start(run_timer *t, evoreg_config *cfg);

/* After a run: clear the progress line, if one was drawn. */
void run_timer_end(run_timer *t);

/* Restart the clock, for the next run of a config already started. */
void run_timer_restart(run_timer *t);

/* Whether the run that gave r was stopped by its time limit (the tool sets
 * no other callback). */
int run_timer_stopped(const run_timer *t, const evoreg_result *r);

/* The stop reason as printed: the library's, or the time limit's. */
const char *stop_string(const run_timer *t, const evoreg_result *r);

#endif
