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

/* The pre-processing v's method runs with cfg.preprocess = p. */
evoreg_preprocess variant_preprocess(const variant *v, evoreg_preprocess p);

/* The paper's pre-processing of a method: its coarse grid for the simplex,
 * none for the others (bench's default). */
evoreg_preprocess paper_preprocess(evoreg_method method);

/* "none", "grid", "pyramid"; "?" for anything else. */
const char *preprocess_name(evoreg_preprocess p);

/* The config options, one bit each in config_options.given. */
typedef enum config_option_id {
    OPT_BUDGET,
    OPT_PIXEL_BUDGET,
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
    int32_t bounds[4];         /* --bounds x0, y0, x1, y1 */
    /* --preprocess LIST: in the order given, no name twice. */
    int preprocess_count;
    evoreg_preprocess preprocess[PREPROCESS_KINDS];
} config_options;

/* If argv[*k] is one of the config options, parse its value (advancing *k)
 * and return 1; 0 if it is not one; -1 after a message if its value is bad. */
int config_option(const char *command, int argc, char **argv, int *k, config_options *o);

/* Which defaults a config starts from: the library's (register), or the
 * paper's protocol (bench): x, y in [0, W-1] x [0, H-1], s in
 * [0.2, 1.5], 1000 evaluations, no pixel budget, each method with the
 * paper's pre-processing (paper_preprocess()). */
typedef enum { DEFAULTS_LIBRARY, DEFAULTS_BENCH } config_defaults;

/* config_make()'s `preprocess` when none is chosen: the defaults' own. */
#define PREPROCESS_DEFAULT (-1)

/* The config of variant v with pre-processing `preprocess` (an
 * evoreg_preprocess or PREPROCESS_DEFAULT) and the options applied,
 * validated by the library; the workspace it needs goes to *need. 0, or
 * EXIT_USAGE after a message naming the option or the template (tmpl_name)
 * at fault. */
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

/* Whether the library takes that config, silently. */
int config_accepted(const variant *v, int preprocess, const config_options *o,
                    config_defaults defaults, const evoreg_image *scene, const evoreg_image *tmpl);

/* --timeout SECONDS: a run's time limit, kept by the library's progress
 * callback (polled during every phase, so that a run stops within one
 * evaluation or 65536 pixel comparisons of its deadline). */
typedef struct run_timer {
    double seconds;   /* the limit; 0: none */
    double deadline;  /* cli_seconds() at which the run stops */
} run_timer;

/* If argv[*k] is --timeout, parse its value (a positive finite number,
 * advancing *k) and return 1; 0 if it is not; -1 after a message. */
int timeout_option(const char *command, int argc, char **argv, int *k, run_timer *t);

/* With a limit, make cfg stop its run t->seconds from now; without one,
 * leave cfg alone. */
void run_timer_start(run_timer *t, evoreg_config *cfg);

/* Restart the clock, for the next run of a config already started. */
void run_timer_restart(run_timer *t);

/* Whether the run that gave r was stopped by its time limit (the tool sets
 * no other callback). */
int run_timer_stopped(const run_timer *t, const evoreg_result *r);

/* The stop reason as printed: the library's, or the time limit's. */
const char *stop_string(const run_timer *t, const evoreg_result *r);

#endif
