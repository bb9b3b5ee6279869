#define EVOREG_STATIC_LINKING_ONLY /* the table of ranges */
#include "options.h"

#include <stdio.h>
#include <string.h>

#include "cli.h"

typedef enum {
    KIND_COUNT,
    KIND_REAL,
    KIND_UINT64,
    KIND_BOUNDS,
    KIND_ANGLES,
    KIND_PREPROCESS,
    KIND_OBJECTIVE
} option_kind;

/* An option that sets a config field of the library's table of ranges
 * (evoreg.h, EVOREG_CONFIG_LIMITS) takes its range and the method that reads
 * it from there, so that a bad value gets the tool's message naming the
 * library's range rather than its generic status; the others give theirs. */
typedef struct option_spec {
    const char *name;
    option_kind kind;
    const char *field;  /* the table's row, or NULL */
    double lo, hi;      /* without a row */
} option_spec;

static const option_spec specs[OPT_COUNT] = {
    [OPT_BUDGET] = {"--budget", KIND_COUNT, "budget", 0, 0},
    [OPT_PIXEL_BUDGET] = {"--pixel-budget", KIND_UINT64, NULL, 0, 0},
    [OPT_WORKSPACE_LIMIT] = {"--workspace-limit", KIND_UINT64, NULL, 0, 0},
    [OPT_SCALE_MIN] = {"--scale-min", KIND_REAL, NULL, 1e-6, EVOREG_MAX_DIMENSION},
    [OPT_SCALE_MAX] = {"--scale-max", KIND_REAL, NULL, 1e-6, EVOREG_MAX_DIMENSION},
    [OPT_BOUNDS] = {"--bounds", KIND_BOUNDS, NULL, 0, 0},
    /* Two rows, angle_min's for MIN and angle_max's for MAX (parse_angles). */
    [OPT_ANGLES] = {"--angles", KIND_ANGLES, "angle_min", 0, 0},
    [OPT_PENALTY] = {"--penalty", KIND_REAL, "penalty", 0, 0},
    [OPT_OBJECTIVE] = {"--objective", KIND_OBJECTIVE, NULL, 0, 0},
    [OPT_PREPROCESS] = {"--preprocess", KIND_PREPROCESS, NULL, 0, 0},
    [OPT_MIN_SIDE] = {"--min-side", KIND_COUNT, "pyramid.min_side", 0, 0},
    [OPT_CANDIDATES] = {"--candidates", KIND_COUNT, "pyramid.candidates", 0, 0},
    [OPT_SCALE_STEP] = {"--scale-step", KIND_REAL, "scale_step", 0, 0},
    [OPT_GRID_STRIDE] = {"--grid-stride", KIND_COUNT, "grid_stride", 0, 0},
    [OPT_STARTS] = {"--starts", KIND_COUNT, "simplex.starts", 0, 0},
    [OPT_T_START] = {"--t-start", KIND_REAL, "annealing.t_start", 0, 0},
    [OPT_POPULATION] = {"--population", KIND_COUNT, "genetic.population", 0, 0},
    [OPT_SWARM_SIZE] = {"--swarm-size", KIND_COUNT, "swarm.size", 0, 0},
};

typedef struct limit_row {
    const char *field;
    evoreg_method method;
    double lo, hi;
    int flags;
} limit_row;

#define LIMIT_ROW_(field, method, kind, lo, hi, flags) {#field, method, lo, hi, flags},
static const limit_row limit_rows[] = {EVOREG_CONFIG_LIMITS(LIMIT_ROW_)};
#undef LIMIT_ROW_

/* The table's row of a field; NULL if it has none. */
static const limit_row *field_row(const char *field) {
    for (size_t k = 0; field != NULL && k < sizeof limit_rows / sizeof limit_rows[0]; ++k)
        if (strcmp(limit_rows[k].field, field) == 0) return &limit_rows[k];
    return NULL;
}

/* The table's row of an option; NULL if it has none. */
static const limit_row *option_row(config_option_id id) { return field_row(specs[id].field); }

void config_angle_limits(double *lo, double *hi) {
    const limit_row *min = field_row("angle_min"), *max = field_row("angle_max");
    *lo = min != NULL ? min->lo : 0;
    *hi = max != NULL ? max->hi : 0;
}

int config_option_given(const config_options *o, config_option_id id) {
    return (o->given >> id) & 1u;
}

const char *config_option_name(config_option_id id) { return specs[id].name; }

/* The method that reads a method option (its row's method, unless every
 * method or the pyramid reads it); the pyramid's are read by whatever runs
 * the pyramid. */
static int option_method(config_option_id id, evoreg_method *method) {
    const limit_row *row = option_row(id);
    if (row == NULL || (row->flags & (EVOREG_LIMIT_EVERY | EVOREG_LIMIT_PYRAMID)) != 0) return 0;
    *method = row->method;
    return 1;
}

static int pyramid_option(config_option_id id) {
    const limit_row *row = option_row(id);
    return row != NULL && (row->flags & EVOREG_LIMIT_PYRAMID) != 0;
}

int config_option_read_by(config_option_id id, evoreg_method m) {
    evoreg_method reader;
    return !option_method(id, &reader) || reader == m;
}

/* Whether v's preset sets the field option id would set: the option would
 * undo the preset (annealing/t0 is its temperature). */
static int fixed_by_preset(config_option_id id, const variant *v) {
    return v->fixes != NULL && specs[id].field != NULL && strcmp(v->fixes, specs[id].field) == 0;
}

int config_option_applies(config_option_id id, const variant *v, evoreg_preprocess runs) {
    if (pyramid_option(id)) return runs == EVOREG_PREPROCESS_PYRAMID;
    return !fixed_by_preset(id, v) && config_option_read_by(id, v->method);
}

const char *config_option_scope(config_option_id id) {
    evoreg_method m;
    if (pyramid_option(id)) return "the pyramid search";
    return option_method(id, &m) ? evoreg_method_name(m) : NULL;
}

int config_options_apply(const char *command, const variant *v, int preprocess,
                         const config_options *o, config_defaults defaults) {
    const evoreg_preprocess runs = config_runs(v, preprocess, defaults);
    for (int i = 0; i < OPT_COUNT; ++i) {
        const config_option_id id = (config_option_id)i;
        if (!config_option_given(o, id) || config_option_applies(id, v, runs)) continue;
        if (fixed_by_preset(id, v))
            return cli_error(command, "%s does not apply to --preset %s (%s)", specs[id].name,
                             strchr(v->label, '/') + 1, v->fixes_why);
        if (!pyramid_option(id))
            return cli_error(command, "%s applies to --method %s only", specs[id].name,
                             config_option_scope(id));
        if (!variant_reads_preprocess(v))
            return cli_error(command, "%s applies to the pyramid search only, which %s does "
                             "not run", specs[id].name, evoreg_method_name(v->method));
        return cli_error(command, "%s applies to the pyramid search only, which --preprocess %s "
                         "leaves out", specs[id].name, preprocess_name(runs));
    }
    return 0;
}

/* --preprocess LIST: the pre-processings' names, none twice. */
static int parse_preprocess(const char *command, const char *val, config_options *o) {
    o->preprocess_count = 0;
    for (const char *p = val;;) {
        const size_t len = strcspn(p, ",");
        int found = -1;
        for (int i = 0; i < PREPROCESS_KINDS; ++i) {
            const char *name = preprocess_name((evoreg_preprocess)i);
            if (strlen(name) == len && strncmp(name, p, len) == 0) found = i;
        }
        if (found < 0)
            return cli_error(command, "--preprocess: '%.*s' is not none, grid or pyramid", (int)len, p);
        for (int i = 0; i < o->preprocess_count; ++i)
            if ((int)o->preprocess[i] == found)
                return cli_error(command, "--preprocess: '%s' names %s twice", val,
                                 preprocess_name((evoreg_preprocess)found));
        o->preprocess[o->preprocess_count++] = (evoreg_preprocess)found;
        if (p[len] == '\0') return 0;
        p += len + 1;
    }
}

/* The library's objectives, by its list: names from evoreg_objective_name(),
 * so that one the library adds needs no copy here. */
#define OBJECTIVE_ROW_(name, number, text) name,
static const evoreg_objective objectives[] = {EVOREG_OBJECTIVE_LIST(OBJECTIVE_ROW_)};
#undef OBJECTIVE_ROW_
#define OBJECTIVE_COUNT (sizeof objectives / sizeof objectives[0])

/* --objective NAME: one of the list's names; a bad one is told them all. */
static int parse_objective(const char *command, const char *val, config_options *o) {
    char names[256] = "";
    size_t at = 0;
    for (size_t k = 0; k < OBJECTIVE_COUNT; ++k) {
        const char *name = evoreg_objective_name(objectives[k]);
        if (name != NULL && strcmp(name, val) == 0) {
            o->objective = objectives[k];
            return 0;
        }
        if (name != NULL && at < sizeof names)
            at += (size_t)snprintf(names + at, sizeof names - at, "%s%s",
                                   at == 0 ? "" : k + 1 == OBJECTIVE_COUNT ? " or " : ", ", name);
    }
    return cli_error(command, "--objective: '%s' is not %s", val, names);
}

static int parse_bounds(const char *command, const char *opt, const char *val, config_options *o) {
    double b[4];
    int n;
    if (cli_doubles(command, opt, val, 4, 4, b, &n) != 0) return EXIT_USAGE;
    for (int i = 0; i < 4; ++i) {
        if (b[i] != (double)(int32_t)b[i] || b[i] < -EVOREG_MAX_DIMENSION || b[i] > EVOREG_MAX_DIMENSION)
            return cli_error(command, "%s: '%s' is not four whole numbers in [-%d, %d]", opt, val,
                             EVOREG_MAX_DIMENSION, EVOREG_MAX_DIMENSION);
        o->bounds[i] = (int32_t)b[i];
    }
    if (o->bounds[0] > o->bounds[2] || o->bounds[1] > o->bounds[3])
        return cli_error(command, "%s: '%s' is inverted (x0 > x1 or y0 > y1)", opt, val);
    return 0;
}

/* --angles MIN,MAX: MIN in angle_min's row's range, MAX in angle_max's (the
 * header has both), and MIN <= MAX (the library's rule beside the table). */
static int parse_angles(const char *command, const char *opt, const char *val, config_options *o) {
    const limit_row *rows[2] = {field_row("angle_min"), field_row("angle_max")};
    if (rows[0] == NULL || rows[1] == NULL) return cli_error(command, "%s: internal: no range", opt);
    char rule[128];
    snprintf(rule, sizeof rule, "MIN,MAX in degrees, %g <= MIN <= MAX <= %g; %g,%g for any turn",
             rows[0]->lo, rows[1]->hi, rows[0]->lo, rows[1]->hi);
    int n;
    if (cli_scan_doubles(val, 2, 2, o->angles, &n) != 0)
        return cli_error(command, "%s: '%s' is not two finite numbers (%s)", opt, val, rule);
    for (int i = 0; i < 2; ++i)
        if (o->angles[i] < rows[i]->lo || o->angles[i] > rows[i]->hi)
            return cli_error(command, "%s: '%s': %s %g is outside [%g, %g] (%s)", opt, val,
                             i == 0 ? "MIN" : "MAX", o->angles[i], rows[i]->lo, rows[i]->hi, rule);
    if (o->angles[0] > o->angles[1])
        return cli_error(command, "%s: '%s' is inverted, MIN %g above MAX %g (%s)", opt, val,
                         o->angles[0], o->angles[1], rule);
    return 0;
}

int config_option(const char *command, int argc, char **argv, int *k, config_options *o) {
    const char *opt = argv[*k];
    int id = -1;
    for (int i = 0; i < OPT_COUNT && id < 0; ++i)
        if (strcmp(opt, specs[i].name) == 0) id = i;
    if (id < 0) return 0;
    const option_spec *s = &specs[id];
    const char *val = cli_value(command, argc, argv, k);
    if (val == NULL) return -1;
    const limit_row *row = option_row((config_option_id)id);
    const double lo = row != NULL ? row->lo : s->lo, hi = row != NULL ? row->hi : s->hi;
    int rc = 0;
    long count;
    switch (s->kind) {
    case KIND_COUNT:
        rc = cli_long(command, opt, val, (long)lo, (long)hi, &count);
        o->value[id] = (double)count;
        break;
    case KIND_REAL:
        rc = cli_double_in(command, opt, val, lo, hi,
                           row != NULL && (row->flags & EVOREG_LIMIT_OPEN_LO) != 0,
                           row != NULL && (row->flags & EVOREG_LIMIT_OPEN_HI) != 0, &o->value[id]);
        break;
    case KIND_UINT64:
        rc = cli_uint64(command, opt, val,
                        id == OPT_WORKSPACE_LIMIT ? &o->workspace_limit : &o->pixel_budget);
        break;
    case KIND_BOUNDS: rc = parse_bounds(command, opt, val, o); break;
    case KIND_ANGLES: rc = parse_angles(command, opt, val, o); break;
    case KIND_PREPROCESS: rc = parse_preprocess(command, val, o); break;
    case KIND_OBJECTIVE: rc = parse_objective(command, val, o); break;
    }
    if (rc != 0) return -1;
    o->given |= 1u << id;
    return 1;
}
