#include "config_build.h"

#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

static int given(const config_options *o, config_option_id id) { return config_option_given(o, id); }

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
    if (c->preprocess != EVOREG_PREPROCESS_GRID || !method_accepts(c->method, c->preprocess) ||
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
        cfg->objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective */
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
    /* The method that proves its answer (the exhaustive) is the reference:
     * unless told, it covers its grid, whatever that costs. */
    if (variant_proves(v)) cfg->budget = UINT32_MAX, cfg->pixel_budget = 0;
    if (preprocess != PREPROCESS_DEFAULT) cfg->preprocess = (evoreg_preprocess)preprocess;
    if (given(o, OPT_BUDGET)) cfg->budget = (uint32_t)o->value[OPT_BUDGET];
    if (given(o, OPT_PIXEL_BUDGET)) cfg->pixel_budget = o->pixel_budget;
    if (given(o, OPT_WORKSPACE_LIMIT)) cfg->workspace_limit = o->workspace_limit;
    if (given(o, OPT_ANGLES)) {
        cfg->angle_min = (evoreg_real)o->angles[0];
        cfg->angle_max = (evoreg_real)o->angles[1];
    }
    if (given(o, OPT_PENALTY)) cfg->penalty = (evoreg_real)o->value[OPT_PENALTY];
    if (given(o, OPT_OBJECTIVE)) cfg->objective = o->objective;
    if (given(o, OPT_MIN_SIDE)) cfg->pyramid.min_side = (uint32_t)o->value[OPT_MIN_SIDE];
    if (given(o, OPT_CANDIDATES)) cfg->pyramid.candidates = (uint32_t)o->value[OPT_CANDIDATES];
    if (given(o, OPT_SCALE_STEP)) cfg->scale_step = (evoreg_real)o->value[OPT_SCALE_STEP];
    if (given(o, OPT_GRID_STRIDE)) cfg->grid_stride = (int32_t)o->value[OPT_GRID_STRIDE];
    if (o->certify) cfg->certify = 1;
    cfg->mask = o->mask;
    if (v->tweak != NULL) v->tweak(cfg);
    if (given(o, OPT_T_START)) cfg->annealing.t_start = (evoreg_real)o->value[OPT_T_START];
    if (given(o, OPT_POPULATION)) cfg->genetic.population = (uint32_t)o->value[OPT_POPULATION];
    if (given(o, OPT_SWARM_SIZE)) cfg->swarm.size = (uint32_t)o->value[OPT_SWARM_SIZE];
    if (given(o, OPT_STARTS)) cfg->simplex.starts = (uint32_t)o->value[OPT_STARTS];
    /* Without --budget the library's choice (evoreg_budget(): 1000, 4000
     * with --angles), made explicit: what the tool prints and what the grid
     * is fitted to are the budget the run uses. */
    cfg->budget = evoreg_budget(cfg);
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
static int explain(const evoreg_config *c, const evoreg_image *scene,
                   const evoreg_image *tmpl, char *buf, size_t size) {
    const uint32_t f = c->simplex.preprocess_factor;
    const int32_t side = scene->width < scene->height ? scene->width : scene->height;
    const int32_t tside = tmpl->width < tmpl->height ? tmpl->width : tmpl->height;
    if (c->preprocess == EVOREG_PREPROCESS_GRID && method_accepts(c->method, c->preprocess) &&
        f >= 1 && f <= 16 && (int64_t)f > (side < tside ? side : tside)) {
        snprintf(buf, size, "the simplex's coarse grid reduces the images %u times, more than "
                 "the scene's or the template's short side", f);
        return 1;
    }
    /* What the library does not turn (evoreg.h, angle_min), and the way out. */
    const char *unturned = NULL, *instead = NULL;
    if (c->preprocess == EVOREG_PREPROCESS_GRID && method_accepts(c->method, c->preprocess)) {
        unturned = "the simplex's coarse grid";
        instead = "--preprocess pyramid or none";
    }
    if ((c->angle_min != 0 || c->angle_max != 0) && unturned != NULL) {
        snprintf(buf, size, "the library does not turn the footprint with %s; give %s, or no "
                 "--angles", unturned, instead);
        return 1;
    }
    if (config_option_read_by(OPT_SCALE_STEP, c->method) && c->scale_step > 0) {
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
        if (p == EVOREG_PREPROCESS_GRID && !method_accepts(v->method, p))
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
        snprintf(buf, size, "%s: %s", config_option_name((config_option_id)id), reason);
        return;
    }
    /* No single option: name those given that the status may point at; none
     * the user did not give, and none at all if the words say what. */
    char names[256] = "";
    size_t at = 0;
    for (int i = 0; i < OPT_COUNT && !explained; ++i)
        if (given(o, (config_option_id)i) && (suspects(st) >> i & 1u) && at < sizeof names)
            at += (size_t)snprintf(names + at, sizeof names - at, "%s%s", at ? "/" : "",
                                   config_option_name((config_option_id)i));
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
                 "%s (%s) on these images is %llu bytes (with no limit it takes %zu%s)",
                 (unsigned long long)cfg->workspace_limit, v->label,
                 preprocess_name(variant_preprocess(v, cfg->preprocess)),
                 (unsigned long long)least, unlimited,
                 cfg->mask.pixels != NULL ? "; a run with a mask streams nothing" : "");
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
