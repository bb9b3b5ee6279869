#define EVOREG_STATIC_LINKING_ONLY /* the table of ranges */
#include "methods.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static void fresh(evoreg_config *c) { c->annealing.restart = EVOREG_RESTART_FRESH; }
static void keep_best(evoreg_config *c) { c->annealing.restart = EVOREG_RESTART_KEEP_BEST; }
static void zero_temperature(evoreg_config *c) { c->annealing.t_start = 0; }
static void swarm_paper(evoreg_config *c) { evoreg_swarm_set_preset(&c->swarm, EVOREG_SWARM_PAPER); }
static void swarm_constriction(evoreg_config *c) {
    evoreg_swarm_set_preset(&c->swarm, EVOREG_SWARM_CONSTRICTION);
}

/* Auto first and exhaustive last: `all` is every one between that has no
 * other name. The other names set their preset all the same, so that they
 * stay what they say if a library default changes (test_tool_synth checks
 * that they still equal the plain method). */
const variant variants[] = {
    {"auto", EVOREG_METHOD_AUTO, NULL, NULL},
    {"simplex", EVOREG_METHOD_SIMPLEX, NULL, NULL},
    {"annealing", EVOREG_METHOD_ANNEALING, NULL, NULL},
    {"annealing/fresh", EVOREG_METHOD_ANNEALING, fresh, "annealing"},
    {"annealing/keep-best", EVOREG_METHOD_ANNEALING, keep_best, NULL},
    {"annealing/t0", EVOREG_METHOD_ANNEALING, zero_temperature, NULL},
    {"genetic", EVOREG_METHOD_GENETIC, NULL, NULL},
    {"swarm", EVOREG_METHOD_SWARM, NULL, NULL},
    {"swarm/paper", EVOREG_METHOD_SWARM, swarm_paper, "swarm"},
    {"swarm/constriction", EVOREG_METHOD_SWARM, swarm_constriction, NULL},
    {"exhaustive", EVOREG_METHOD_EXHAUSTIVE, NULL, NULL},
};
const size_t variant_count = sizeof variants / sizeof variants[0];

const variant *variant_find(const char *text, size_t n) {
    for (size_t k = 0; k < variant_count; ++k)
        if (strlen(variants[k].label) == n && strncmp(variants[k].label, text, n) == 0)
            return &variants[k];
    return NULL;
}

const variant *variant_canonical(const variant *v) {
    const variant *same = v->same_as ? variant_find(v->same_as, strlen(v->same_as)) : NULL;
    return same ? same : v;
}

int variant_in_all(const variant *v) {
    return v->same_as == NULL && v->method != EVOREG_METHOD_EXHAUSTIVE;
}

int variant_reads_preprocess(const variant *v) {
    return v->method != EVOREG_METHOD_AUTO && v->method != EVOREG_METHOD_EXHAUSTIVE;
}

int variant_reads_seed(const variant *v) {
    return v->method == EVOREG_METHOD_ANNEALING || v->method == EVOREG_METHOD_GENETIC ||
           v->method == EVOREG_METHOD_SWARM;
}

evoreg_preprocess variant_preprocess(const variant *v, evoreg_preprocess p) {
    if (v->method == EVOREG_METHOD_AUTO) return EVOREG_PREPROCESS_PYRAMID;
    if (v->method == EVOREG_METHOD_EXHAUSTIVE) return EVOREG_PREPROCESS_NONE;
    return p;
}

evoreg_preprocess paper_preprocess(evoreg_method method) {
    return method == EVOREG_METHOD_SIMPLEX ? EVOREG_PREPROCESS_GRID : EVOREG_PREPROCESS_NONE;
}

static const char *const preprocess_names[PREPROCESS_KINDS] = {"none", "grid", "pyramid"};

const char *preprocess_name(evoreg_preprocess p) {
    return (int)p >= 0 && (int)p < PREPROCESS_KINDS ? preprocess_names[p] : "?";
}

typedef enum { KIND_COUNT, KIND_REAL, KIND_UINT64, KIND_BOUNDS, KIND_PREPROCESS } option_kind;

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
    [OPT_PENALTY] = {"--penalty", KIND_REAL, "penalty", 0, 0},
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

/* The table's row of an option; NULL if it has none. */
static const limit_row *option_row(config_option_id id) {
    if (specs[id].field == NULL) return NULL;
    for (size_t k = 0; k < sizeof limit_rows / sizeof limit_rows[0]; ++k)
        if (strcmp(limit_rows[k].field, specs[id].field) == 0) return &limit_rows[k];
    return NULL;
}

static int given(const config_options *o, config_option_id id) { return (o->given >> id) & 1u; }

const char *config_option_name(config_option_id id) { return specs[id].name; }

evoreg_preprocess config_runs(const variant *v, int preprocess, config_defaults defaults) {
    evoreg_preprocess p = (evoreg_preprocess)preprocess;
    if (preprocess == PREPROCESS_DEFAULT)
        p = defaults == DEFAULTS_BENCH ? paper_preprocess(v->method) : EVOREG_PREPROCESS_PYRAMID;
    return variant_preprocess(v, p);
}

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

int config_option_applies(config_option_id id, const variant *v, evoreg_preprocess runs) {
    evoreg_method m;
    if (pyramid_option(id)) return runs == EVOREG_PREPROCESS_PYRAMID;
    /* annealing/t0 is its temperature: a --t-start would undo the preset. */
    if (id == OPT_T_START && v->tweak == zero_temperature) return 0;
    return !option_method(id, &m) || m == v->method;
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
        if (!given(o, id) || config_option_applies(id, v, runs)) continue;
        if (id == OPT_T_START && v->method == EVOREG_METHOD_ANNEALING)
            return cli_error(command, "--t-start does not apply to --preset t0 (its start "
                             "temperature is 0)");
        if (!pyramid_option(id))
            return cli_error(command, "%s applies to --method %s only", specs[id].name,
                             config_option_scope(id));
        if (v->method == EVOREG_METHOD_EXHAUSTIVE)
            return cli_error(command, "%s applies to the pyramid search only, which exhaustive "
                             "does not run", specs[id].name);
        return cli_error(command, "%s applies to the pyramid search only, which --preprocess %s "
                         "leaves out", specs[id].name, preprocess_name(runs));
    }
    return 0;
}

/* --preprocess LIST: names from the table, none twice. */
static int parse_preprocess(const char *command, const char *val, config_options *o) {
    o->preprocess_count = 0;
    for (const char *p = val;;) {
        const size_t len = strcspn(p, ",");
        int found = -1;
        for (int i = 0; i < PREPROCESS_KINDS; ++i)
            if (strlen(preprocess_names[i]) == len && strncmp(preprocess_names[i], p, len) == 0)
                found = i;
        if (found < 0)
            return cli_error(command, "--preprocess: '%.*s' is not none, grid or pyramid", (int)len, p);
        for (int i = 0; i < o->preprocess_count; ++i)
            if ((int)o->preprocess[i] == found)
                return cli_error(command, "--preprocess: '%s' names %s twice", val,
                                 preprocess_names[found]);
        o->preprocess[o->preprocess_count++] = (evoreg_preprocess)found;
        if (p[len] == '\0') return 0;
        p += len + 1;
    }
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
    case KIND_PREPROCESS: rc = parse_preprocess(command, val, o); break;
    }
    if (rc != 0) return -1;
    o->given |= 1u << id;
    return 1;
}

uint64_t coarse_allowance(const evoreg_config *cfg, int32_t scene_w, int32_t scene_h) {
    if (cfg->pixel_budget == 0) return 0;
    return (1ull << 24) + 2ull * cfg->budget * (uint64_t)scene_w * (uint64_t)scene_h;
}

/* What the simplex's grid with reduction factor f takes of the budget's
 * allowance for coarse work (evoreg.h: budget, evoreg_simplex_config):
 * each coarse evaluation, at every f-th position of the bounds and each of
 * preprocess_scales scales evenly over [s_min, s_max], its footprint's
 * pixels (the template reduced f times, at that scale) and 128 units; more
 * than limit once past it. An estimate in double of the library's float
 * grid: the target below leaves it room. */
static uint64_t grid_units(const evoreg_config *c, const evoreg_image *tmpl, int32_t f,
                           uint64_t limit) {
    const uint64_t nx = (uint64_t)(((int64_t)c->x_max - c->x_min) / f + 1);
    const uint64_t ny = (uint64_t)(((int64_t)c->y_max - c->y_min) / f + 1);
    const uint64_t positions = nx * ny;
    const uint32_t n = c->simplex.preprocess_scales;
    const double lo = (double)c->s_min, hi = (double)c->s_max;
    uint64_t units = 0;
    for (uint32_t k = 0; k < n; ++k) {
        const double s = n == 1 ? (lo + hi) / 2 : lo + (hi - lo) * k / (n - 1);
        int32_t fw, fh;
        if (evoreg_footprint(tmpl->width / f, tmpl->height / f, (evoreg_real)s, &fw, &fh) !=
            EVOREG_OK)
            return limit + 1;
        const uint64_t each = (uint64_t)fw * (uint64_t)fh + 128;
        if (each > (limit - units) / positions) return limit + 1;
        units += each * positions;
    }
    return units;
}

/* The simplex's grid, which the tool offers no option to size, made to
 * leave --budget its meaning: with a pixel budget, the library bounds the
 * coarse work by 2^24 + 2 x budget x scene pixels (evoreg.h), and its
 * default reduction (the template's short side / 16, at most 4) ignores
 * the scene and the scale range, so that a 120x96 template's grid over a
 * 600x400 scene spent all of it and evaluated nothing. The factor is raised
 * from the library's default (up to 16 and the images' short sides, the
 * library's bounds) until the grid takes at most half of that allowance
 * and half the pixel budget; with no pixel budget (the paper's protocol)
 * nothing bounds the grid and the default stays. */
static void fit_grid(evoreg_config *c, const evoreg_image *scene, const evoreg_image *tmpl) {
    if (c->method != EVOREG_METHOD_SIMPLEX || c->preprocess != EVOREG_PREPROCESS_GRID ||
        c->pixel_budget == 0 || c->x_min > c->x_max || c->y_min > c->y_max ||
        !(c->s_min <= c->s_max) || c->simplex.preprocess_scales == 0)
        return;
    const int32_t tside = tmpl->width < tmpl->height ? tmpl->width : tmpl->height;
    const int32_t sside = scene->width < scene->height ? scene->width : scene->height;
    int32_t most = tside < sside ? tside : sside;
    if (most > 16) most = 16;
    const uint64_t allowance = coarse_allowance(c, scene->width, scene->height);
    const uint64_t limit = (c->pixel_budget < allowance ? c->pixel_budget : allowance) / 2;
    int32_t f = (int32_t)c->simplex.preprocess_factor;
    if (f < 1) return;
    while (f < most && grid_units(c, tmpl, f, limit) > limit) ++f;
    c->simplex.preprocess_factor = (uint32_t)f;
}

/* The config, not yet validated: EVOREG_OK, or evoreg_config_init()'s
 * status for these image sizes. */
static evoreg_status build(const variant *v, int preprocess, const config_options *o,
                           config_defaults defaults, const evoreg_image *scene,
                           const evoreg_image *tmpl, evoreg_config *cfg) {
    evoreg_status st = evoreg_config_init(cfg, scene->width, scene->height, tmpl->width, tmpl->height);
    if (st == EVOREG_ERR_NO_FIT) {
        /* The library's default smallest footprint is larger than the scene,
         * and then it fills nothing: take the other defaults from a scene of
         * the template's size; the scales given (or the check below) decide. */
        st = evoreg_config_init(cfg, tmpl->width, tmpl->height, tmpl->width, tmpl->height);
        const double sx = (double)scene->width / tmpl->width, sy = (double)scene->height / tmpl->height;
        cfg->s_max = (evoreg_real)(sx < sy ? sx : sy);
        cfg->x_max = cfg->y_max = 0;
        /* The default pixel budget is per scene pixel: rescale it to the real scene. */
        cfg->pixel_budget = cfg->pixel_budget / ((uint64_t)tmpl->width * (uint64_t)tmpl->height) *
                            ((uint64_t)scene->width * (uint64_t)scene->height);
    }
    if (st != EVOREG_OK) return st;
    cfg->method = v->method;
    if (defaults == DEFAULTS_BENCH) {
        /* The paper's protocol: its box, its budget and its pre-processing,
         * and no pixel budget, which the paper's coarse grid would pass. */
        cfg->x_min = 0, cfg->x_max = scene->width - 1;
        cfg->y_min = 0, cfg->y_max = scene->height - 1;
        cfg->s_min = 0.2f, cfg->s_max = 1.5f;
        cfg->budget = 1000;
        cfg->pixel_budget = 0;
        cfg->preprocess = paper_preprocess(v->method);
    }
    if (given(o, OPT_SCALE_MIN)) cfg->s_min = (evoreg_real)o->value[OPT_SCALE_MIN];
    if (given(o, OPT_SCALE_MAX)) cfg->s_max = (evoreg_real)o->value[OPT_SCALE_MAX];
    if (given(o, OPT_BOUNDS)) {
        cfg->x_min = o->bounds[0], cfg->y_min = o->bounds[1];
        cfg->x_max = o->bounds[2], cfg->y_max = o->bounds[3];
    } else if (defaults == DEFAULTS_LIBRARY) {
        /* The library's default range, for the smallest footprint actually allowed. */
        int32_t fw, fh;
        if (evoreg_footprint(tmpl->width, tmpl->height, cfg->s_min, &fw, &fh) == EVOREG_OK) {
            cfg->x_max = scene->width - fw > 0 ? scene->width - fw : 0;
            cfg->y_max = scene->height - fh > 0 ? scene->height - fh : 0;
        }
    }
    /* The exhaustive method is the reference: unless told, it covers its
     * grid, whatever that costs. */
    if (v->method == EVOREG_METHOD_EXHAUSTIVE) cfg->budget = UINT32_MAX, cfg->pixel_budget = 0;
    if (preprocess != PREPROCESS_DEFAULT) cfg->preprocess = (evoreg_preprocess)preprocess;
    if (given(o, OPT_BUDGET)) cfg->budget = (uint32_t)o->value[OPT_BUDGET];
    if (given(o, OPT_PIXEL_BUDGET)) cfg->pixel_budget = o->pixel_budget;
    if (given(o, OPT_WORKSPACE_LIMIT)) cfg->workspace_limit = o->workspace_limit;
    if (given(o, OPT_PENALTY)) cfg->penalty = (evoreg_real)o->value[OPT_PENALTY];
    if (given(o, OPT_MIN_SIDE)) cfg->pyramid.min_side = (uint32_t)o->value[OPT_MIN_SIDE];
    if (given(o, OPT_CANDIDATES)) cfg->pyramid.candidates = (uint32_t)o->value[OPT_CANDIDATES];
    if (given(o, OPT_SCALE_STEP)) cfg->scale_step = (evoreg_real)o->value[OPT_SCALE_STEP];
    if (given(o, OPT_GRID_STRIDE)) cfg->grid_stride = (int32_t)o->value[OPT_GRID_STRIDE];
    if (o->certify) cfg->certify = 1;
    if (v->tweak != NULL) v->tweak(cfg);
    if (given(o, OPT_T_START)) cfg->annealing.t_start = (evoreg_real)o->value[OPT_T_START];
    if (given(o, OPT_POPULATION)) cfg->genetic.population = (uint32_t)o->value[OPT_POPULATION];
    if (given(o, OPT_SWARM_SIZE)) cfg->swarm.size = (uint32_t)o->value[OPT_SWARM_SIZE];
    if (given(o, OPT_STARTS)) cfg->simplex.starts = (uint32_t)o->value[OPT_STARTS];
    fit_grid(cfg, scene, tmpl);
    return EVOREG_OK;
}

int config_accepted(const variant *v, int preprocess, const config_options *o,
                    config_defaults defaults, const evoreg_image *scene, const evoreg_image *tmpl) {
    evoreg_config cfg;
    size_t need;
    if (build(v, preprocess, o, defaults, scene, tmpl, &cfg) != EVOREG_OK) return 0;
    cfg.workspace_limit = 0;
    return evoreg_workspace_size(&cfg, scene->width, scene->height, tmpl->width, tmpl->height,
                                 &need) == EVOREG_OK;
}

/* Whether the library takes c with this workspace limit. */
static int limit_fits(evoreg_config *c, const evoreg_image *scene, const evoreg_image *tmpl,
                      uint64_t limit) {
    size_t need;
    c->workspace_limit = limit;
    return evoreg_workspace_size(c, scene->width, scene->height, tmpl->width, tmpl->height,
                                 &need) == EVOREG_OK;
}

uint64_t workspace_least(const evoreg_config *cfg, const evoreg_image *scene,
                         const evoreg_image *tmpl, size_t *unlimited) {
    evoreg_config c = *cfg;
    size_t need;
    c.workspace_limit = 0;
    if (evoreg_workspace_size(&c, scene->width, scene->height, tmpl->width, tmpl->height,
                              &need) != EVOREG_OK)
        return 0;
    *unlimited = need;
    /* The planner fits the run in any limit from its least up, and the
     * default's size is one (doubled until one passes, should a plan that
     * streams ever take more): the least limit that passes. */
    uint64_t lo = 1, hi = need > 0 ? need : 1;
    while (!limit_fits(&c, scene, tmpl, hi)) {
        if (hi > UINT64_MAX / 2) return 0;
        lo = hi + 1;
        hi *= 2;
    }
    while (lo < hi) {
        const uint64_t mid = lo + (hi - lo) / 2;
        if (limit_fits(&c, scene, tmpl, mid)) hi = mid;
        else lo = mid + 1;
    }
    return lo;
}

/* The one choice that, left at its default, makes the library take the
 * config: a refused combination (say --preprocess grid with swarm) is then
 * named, whatever the library's reason. OPT_COUNT if there is none. */
static int blame(const variant *v, int preprocess, const config_options *o,
                 config_defaults defaults, const evoreg_image *scene, const evoreg_image *tmpl) {
    if (preprocess != PREPROCESS_DEFAULT &&
        config_accepted(v, PREPROCESS_DEFAULT, o, defaults, scene, tmpl))
        return OPT_PREPROCESS;
    for (int id = 0; id < OPT_COUNT; ++id) {
        if (id == OPT_PREPROCESS || !given(o, (config_option_id)id)) continue;
        config_options without = *o;
        without.given &= ~(1u << id);
        if (config_accepted(v, preprocess, &without, defaults, scene, tmpl)) return id;
    }
    return OPT_COUNT;
}

/* A refusal in plain words, from a limit evoreg.h documents, into buf; 0
 * if none of them explains it (the library's status then has to do). Only
 * limits that name their field: a guess at a general one would mislead. */
static int explain(const evoreg_config *c, const evoreg_image *scene, const evoreg_image *tmpl,
                   char *buf, size_t size) {
    const uint32_t f = c->simplex.preprocess_factor;
    const int32_t side = scene->width < scene->height ? scene->width : scene->height;
    const int32_t tside = tmpl->width < tmpl->height ? tmpl->width : tmpl->height;
    if (c->method == EVOREG_METHOD_SIMPLEX && c->preprocess == EVOREG_PREPROCESS_GRID &&
        f >= 1 && f <= 16 && (int64_t)f > (side < tside ? side : tside)) {
        snprintf(buf, size, "the simplex's coarse grid reduces the images %u times, more than "
                 "the scene's or the template's short side", f);
        return 1;
    }
    if (c->method == EVOREG_METHOD_EXHAUSTIVE && c->scale_step > 0) {
        const double steps = ((double)c->s_max - (double)c->s_min) / (double)c->scale_step;
        if (steps >= 16777216.0 - 1) {
            snprintf(buf, size, "a step of %g makes %.0f scale steps over [%g, %g]; the library "
                     "takes fewer than 16777216", (double)c->scale_step, steps, (double)c->s_min,
                     (double)c->s_max);
            return 1;
        }
    }
    return 0;
}

/* The options a library status may point at, for when no single one is to
 * blame: a set of OPT_* bits. */
static unsigned suspects(evoreg_status st) {
    switch (st) {
    case EVOREG_ERR_BOUNDS: return 1u << OPT_BOUNDS;
    case EVOREG_ERR_SCALE: return 1u << OPT_SCALE_MIN | 1u << OPT_SCALE_MAX;
    case EVOREG_ERR_BUDGET: return 1u << OPT_BUDGET;
    case EVOREG_ERR_TOO_LARGE: return 1u << OPT_SCALE_MAX;
    default:
        return ~(1u << OPT_BOUNDS | 1u << OPT_SCALE_MIN | 1u << OPT_SCALE_MAX | 1u << OPT_BUDGET |
                 1u << OPT_PIXEL_BUDGET | 1u << OPT_WORKSPACE_LIMIT) & ((1u << OPT_COUNT) - 1);
    }
}

void config_refusal(char *buf, size_t size, const variant *v, int preprocess,
                    const config_options *o, config_defaults defaults, const evoreg_image *scene,
                    const evoreg_image *tmpl, const evoreg_config *cfg, evoreg_status st) {
    char why[320];
    /* The limits explain() knows are all EVOREG_ERR_CONFIG's. */
    const int explained = st == EVOREG_ERR_CONFIG && explain(cfg, scene, tmpl, why, sizeof why);
    const char *reason = explained ? why : evoreg_status_string(st);
    const int id = blame(v, preprocess, o, defaults, scene, tmpl);
    if (id == OPT_PREPROCESS) {
        const evoreg_preprocess p = (evoreg_preprocess)preprocess;
        if (p == EVOREG_PREPROCESS_GRID && v->method != EVOREG_METHOD_SIMPLEX)
            snprintf(buf, size, "--preprocess grid: the library refuses it for %s (the grid is "
                     "the simplex's pre-processing; give none or pyramid)", v->label);
        else if (explained)
            snprintf(buf, size, "--preprocess %s: %s", preprocess_name(p), why);
        else
            snprintf(buf, size, "--preprocess %s: the library refuses it for %s: %s",
                     preprocess_name(p), v->label, reason);
        return;
    }
    if (id < OPT_COUNT) {
        snprintf(buf, size, "%s: %s", specs[id].name, reason);
        return;
    }
    /* No single option: name those given that the status may point at; none
     * the user did not give, and none at all if the words say what. */
    char names[256] = "";
    size_t at = 0;
    for (int i = 0; i < OPT_COUNT && !explained; ++i)
        if (given(o, (config_option_id)i) && (suspects(st) >> i & 1u) && at < sizeof names)
            at += (size_t)snprintf(names + at, sizeof names - at, "%s%s", at ? "/" : "",
                                   specs[i].name);
    if (at > 0) {
        snprintf(buf, size, "%s: %s", names, reason);
        return;
    }
    snprintf(buf, size, "%s with %s on a %dx%d scene and a %dx%d template: %s", v->label,
             defaults == DEFAULTS_BENCH ? "the paper's protocol" : "the library's defaults",
             scene->width, scene->height, tmpl->width, tmpl->height, reason);
}

int config_check(const variant *v, int preprocess, const config_options *o,
                 config_defaults defaults, const evoreg_image *scene, const evoreg_image *tmpl,
                 const char *scene_name, const char *tmpl_name, evoreg_config *cfg, size_t *need,
                 char *msg, size_t msg_size) {
    evoreg_status st = build(v, preprocess, o, defaults, scene, tmpl, cfg);
    if (st != EVOREG_OK) {
        snprintf(msg, msg_size, "%s: %s", tmpl_name, evoreg_status_string(st));
        return EXIT_USAGE;
    }
    if (cfg->s_min > cfg->s_max && given(o, OPT_SCALE_MAX)) {
        if (given(o, OPT_SCALE_MIN))
            snprintf(msg, msg_size, "--scale-min %g is greater than --scale-max %g",
                     (double)cfg->s_min, (double)cfg->s_max);
        else
            snprintf(msg, msg_size, "--scale-max %g is below the smallest scale %g (the "
                     "default of --scale-min)", (double)cfg->s_max, (double)cfg->s_min);
        return EXIT_USAGE;
    }
    st = evoreg_workspace_size(cfg, scene->width, scene->height, tmpl->width, tmpl->height, need);
    if (st == EVOREG_ERR_NO_FIT || (st == EVOREG_ERR_SCALE && cfg->s_min > cfg->s_max)) {
        /* Larger both ways than the scene is the sign of arguments given
         * the wrong way round. */
        const int swapped = tmpl->width > scene->width && tmpl->height > scene->height;
        snprintf(msg, msg_size, "%s (%dx%d) does not fit %s (%dx%d) at any scale from %g%s%s",
                 tmpl_name, tmpl->width, tmpl->height, scene_name ? scene_name : "the scene",
                 scene->width, scene->height, (double)cfg->s_min,
                 given(o, OPT_SCALE_MIN) ? "" : " (the smallest allowed; see --scale-min)",
                 swapped ? "; are SCENE and TEMPLATE swapped?" : "");
        return EXIT_USAGE;
    }
    if (st == EVOREG_OK) return 0;
    size_t unlimited = 0;
    const uint64_t least = st == EVOREG_ERR_WORKSPACE && cfg->workspace_limit != 0
                               ? workspace_least(cfg, scene, tmpl, &unlimited)
                               : 0;
    if (least != 0) {
        snprintf(msg, msg_size, "--workspace-limit %llu: too small; the smallest limit that fits "
                 "%s (%s) on these images is %llu bytes (with no limit it takes %zu)",
                 (unsigned long long)cfg->workspace_limit, v->label,
                 preprocess_name(variant_preprocess(v, cfg->preprocess)),
                 (unsigned long long)least, unlimited);
        return EXIT_USAGE;
    }
    config_refusal(msg, msg_size, v, preprocess, o, defaults, scene, tmpl, cfg, st);
    return EXIT_USAGE;
}

int config_make(const char *command, const variant *v, int preprocess, const config_options *o,
                config_defaults defaults, const evoreg_image *scene, const evoreg_image *tmpl,
                const char *tmpl_name, evoreg_config *cfg, size_t *need) {
    char line[512];
    if (config_check(v, preprocess, o, defaults, scene, tmpl, NULL, tmpl_name, cfg, need, line,
                     sizeof line) == 0)
        return 0;
    return cli_error(command, "%s", line);
}

int timeout_option(const char *command, int argc, char **argv, int *k, run_timer *t) {
    if (strcmp(argv[*k], "--timeout") != 0) return 0;
    const char *val = cli_value(command, argc, argv, k);
    if (val == NULL) return -1;
    char *end;
    errno = 0;
    const double v = strtod(val, &end);
    /* ERANGE also refuses an underflow to 0 or a denormal: no usable limit. */
    if (end == val || *end != '\0' || errno == ERANGE || !isfinite(v) || !(v > 0)) {
        cli_error(command, "--timeout: '%s' is not a positive number of seconds", val);
        return -1;
    }
    t->seconds = v;
    return 1;
}

/* The progress line: the time, then the fraction of the evaluation budget
 * used, as a bar, a percentage and the count, when there is a budget, and
 * the best error so far; cut to 79 columns, since a line that wraps cannot
 * be redrawn in place. The exhaustive's whole grid has no budget, and the
 * library's progress (evoreg_progress: evaluations, the best error and
 * pose) tells nothing of how far its walk has gone, so that line says the
 * fraction is unknown rather than guess it. */
static void draw_progress(run_timer *t, const evoreg_progress *p, double now) {
    enum { WIDTH = 16 };
    char work[128], limit[48] = "", line[320];
    const int budgeted = t->budget != UINT32_MAX;
    const int fill = budgeted ? (int)((uint64_t)p->evaluations * WIDTH / t->budget) : 0;
    const unsigned percent = budgeted ? (unsigned)((uint64_t)p->evaluations * 100 / t->budget) : 0;
    if (p->evaluations == 0 && !budgeted)
        snprintf(work, sizeof work, "no evaluation yet, fraction done unknown");
    else if (p->evaluations == 0)
        snprintf(work, sizeof work, "coarse search, no evaluation yet");
    else if (budgeted)
        snprintf(work, sizeof work, "[%.*s%*s] %u%% %u/%u evaluations, best error %.6g", fill,
                 "################", WIDTH - fill, "", percent, p->evaluations, t->budget,
                 (double)p->best_error);
    else
        snprintf(work, sizeof work, "%u evaluation%s, fraction done unknown, best error %.6g",
                 p->evaluations, p->evaluations == 1 ? "" : "s", (double)p->best_error);
    if (t->seconds > 0) snprintf(limit, sizeof limit, " of %g", t->seconds);
    /* Cut to 79 columns below anyway: the time first, so that a cut takes
     * the best error's last digits. */
    if (snprintf(line, sizeof line, "%s, %.1f%s s: %s", t->label, now - t->start, limit, work) < 0)
        line[0] = '\0';
    fprintf(stderr, "\r%.79s\033[K", line);
    fflush(stderr);
    t->drawn = 1;
    t->next_draw = now + 0.1;
}

/* Sticky: once the deadline has passed every later poll says stop too. */
static int on_progress(void *user, const evoreg_progress *progress) {
    run_timer *t = user;
    const double now = cli_seconds();
    if (t->show && now >= t->next_draw) draw_progress(t, progress, now);
    return t->seconds > 0 && now >= t->deadline;
}

void run_timer_restart(run_timer *t) { t->deadline = cli_seconds() + t->seconds; }

void run_timer_show(run_timer *t, const char *label) {
    t->show = 1;
    snprintf(t->label, sizeof t->label, "%s", label);
}

void run_timer_start(run_timer *t, evoreg_config *cfg) {
    if (t->seconds <= 0 && !t->show) return;
    run_timer_restart(t);
    t->start = cli_seconds();
    /* Quick runs draw nothing, so that they do not flicker. */
    t->next_draw = t->start + 0.25;
    t->budget = cfg->budget;
    cfg->progress = on_progress;
    cfg->progress_user = t;
}

void run_timer_end(run_timer *t) {
    if (t->drawn) fputs("\r\033[K", stderr);
    t->drawn = 0;
}

int run_timer_stopped(const run_timer *t, const evoreg_result *r) {
    return t->seconds > 0 && r->stop == EVOREG_STOP_CALLBACK;
}

const char *stop_string(const run_timer *t, const evoreg_result *r) {
    return run_timer_stopped(t, r) ? "time limit used up" : evoreg_stop_string(r->stop);
}
