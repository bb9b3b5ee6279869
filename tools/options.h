/* The options that shape a registration's config, shared by `register`
 * and `bench`: parsing each against its range (the library's table of
 * ranges where it has a row), and which variant each applies to, so that
 * an option that would change nothing is refused, never ignored. */
#ifndef EVOREG_TOOL_OPTIONS_H
#define EVOREG_TOOL_OPTIONS_H

#include <stdint.h>

#include "variants.h"

/* The config options, one bit each in config_options.given. */
typedef enum config_option_id {
    OPT_BUDGET,
    OPT_PIXEL_BUDGET,
    OPT_WORKSPACE_LIMIT,
    OPT_SCALE_MIN,
    OPT_SCALE_MAX,
    OPT_BOUNDS,
    OPT_ANGLES,
    OPT_PENALTY,
    OPT_OBJECTIVE,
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

/* Values given on the command line; an option whose bit is clear in
 * `given` keeps the default. */
typedef struct config_options {
    unsigned given;            /* 1u << OPT_* */
    double value[OPT_COUNT];   /* the counts and reals, by OPT_* */
    uint64_t pixel_budget;     /* --pixel-budget; 0: no limit */
    uint64_t workspace_limit;  /* --workspace-limit; 0: no limit */
    int32_t bounds[4];         /* --bounds x0, y0, x1, y1 */
    double angles[2];          /* --angles MIN,MAX: cfg.angle_min, angle_max, degrees */
    /* --preprocess LIST: in the order given, no name twice. */
    int preprocess_count;
    evoreg_preprocess preprocess[PREPROCESS_KINDS];
    evoreg_objective objective;  /* --objective */
    int certify;               /* --certify */
    /* The template's mask (register's --mask or the template's alpha, set
     * per template); pixels NULL: none. */
    evoreg_image mask;
} config_options;

/* If argv[*k] is one of the config options, parse its value (advancing *k)
 * and return 1; 0 if it is not one; -1 after a message if its value is bad. */
int config_option(const char *command, int argc, char **argv, int *k, config_options *o);

/* The angles the library searches, in degrees: angle_min's lowest and
 * angle_max's highest in its table of ranges (-180, 180). */
void config_angle_limits(double *lo, double *hi);

/* Whether option id was given. */
int config_option_given(const config_options *o, config_option_id id);

/* "--budget", ... */
const char *config_option_name(config_option_id id);

/* Whether method m reads the field option id sets: the method column of
 * its row in the table of ranges; every method for an option without a
 * row, or whose row every method or the pyramid reads. */
int config_option_read_by(config_option_id id, evoreg_method m);

/* Whether option id changes what variant v does when it runs pre-processing
 * `runs` (config_runs()): the pyramid's options need the pyramid, each
 * method's its method, and none the field v's preset fixes; the others
 * apply to all. */
int config_option_applies(config_option_id id, const variant *v, evoreg_preprocess runs);

/* What option id applies to, for "--X applies to WHAT only": "the pyramid
 * search", or the one method that reads it; NULL if every method does. */
const char *config_option_scope(config_option_id id);

/* 0 if every option given changes what v runs with `preprocess`; else
 * EXIT_USAGE after "--X applies to --method M only" (or to the pyramid
 * search, or not to v's preset), so that an option is never silently
 * ignored. */
int config_options_apply(const char *command, const variant *v, int preprocess,
                         const config_options *o, config_defaults defaults);

#endif
