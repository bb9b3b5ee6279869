#include "methods.h"

#include <stdio.h>
#include <string.h>

#include "cli.h"

static void keep_best(evoreg_config *c) { c->annealing.restart = EVOREG_RESTART_KEEP_BEST; }
static void zero_temperature(evoreg_config *c) { c->annealing.t_start = 0; }
static void swarm_paper(evoreg_config *c) { evoreg_swarm_set_preset(&c->swarm, EVOREG_SWARM_PAPER); }
static void swarm_constriction(evoreg_config *c) {
    evoreg_swarm_set_preset(&c->swarm, EVOREG_SWARM_CONSTRICTION);
}

/* Exhaustive last: `all` is the rest. */
const variant variants[] = {
    {"simplex", EVOREG_METHOD_SIMPLEX, NULL},
    {"annealing", EVOREG_METHOD_ANNEALING, NULL},
    {"annealing/keep-best", EVOREG_METHOD_ANNEALING, keep_best},
    {"annealing/t0", EVOREG_METHOD_ANNEALING, zero_temperature},
    {"genetic", EVOREG_METHOD_GENETIC, NULL},
    {"swarm", EVOREG_METHOD_SWARM, NULL},
    {"swarm/paper", EVOREG_METHOD_SWARM, swarm_paper},
    {"swarm/constriction", EVOREG_METHOD_SWARM, swarm_constriction},
    {"exhaustive", EVOREG_METHOD_EXHAUSTIVE, NULL},
};
const size_t variant_count = sizeof variants / sizeof variants[0];

const variant *variant_find(const char *text, size_t n) {
    for (size_t k = 0; k < variant_count; ++k)
        if (strlen(variants[k].label) == n && strncmp(variants[k].label, text, n) == 0)
            return &variants[k];
    return NULL;
}

int config_option(const char *command, int argc, char **argv, int *k, config_options *o) {
    const char *opt = argv[*k];
    long *count = NULL, count_max = 0;
    double *real = NULL, real_lo = 0, real_hi = 0;
    int *flag = NULL;
    if (strcmp(opt, "--budget") == 0) count = &o->budget, count_max = 4294967295L;
    else if (strcmp(opt, "--grid-stride") == 0) count = &o->grid_stride, count_max = EVOREG_MAX_DIMENSION;
    else if (strcmp(opt, "--population") == 0) count = &o->population, count_max = 100000;
    else if (strcmp(opt, "--swarm-size") == 0) count = &o->swarm_size, count_max = 100000;
    else if (strcmp(opt, "--starts") == 0) count = &o->starts, count_max = EVOREG_MAX_STARTS;
    else if (strcmp(opt, "--scale-min") == 0) real = &o->s_min, flag = &o->has_s_min, real_lo = 1e-6, real_hi = EVOREG_MAX_DIMENSION;
    else if (strcmp(opt, "--scale-max") == 0) real = &o->s_max, flag = &o->has_s_max, real_lo = 1e-6, real_hi = EVOREG_MAX_DIMENSION;
    else if (strcmp(opt, "--penalty") == 0) real = &o->penalty, flag = &o->has_penalty, real_lo = 0, real_hi = 1e30;
    else if (strcmp(opt, "--scale-step") == 0) real = &o->scale_step, flag = &o->has_scale_step, real_lo = 1e-6, real_hi = 1e6;
    else if (strcmp(opt, "--t-start") == 0) real = &o->t_start, flag = &o->has_t_start, real_lo = 0, real_hi = 1e6;
    else if (strcmp(opt, "--bounds") != 0) return 0;

    const char *val = cli_value(command, argc, argv, k);
    if (val == NULL) return -1;
    if (count != NULL) return cli_long(command, opt, val, 1, count_max, count) == 0 ? 1 : -1;
    if (real != NULL) {
        *flag = 1;
        return cli_double(command, opt, val, real_lo, real_hi, real) == 0 ? 1 : -1;
    }
    double b[4];
    int n;
    if (cli_doubles(command, opt, val, 4, 4, b, &n) != 0) return -1;
    for (int i = 0; i < 4; ++i) {
        if (b[i] != (double)(int32_t)b[i] || b[i] < -EVOREG_MAX_DIMENSION || b[i] > EVOREG_MAX_DIMENSION) {
            cli_error(command, "%s: '%s' is not four whole numbers in [-%d, %d]", opt, val,
                      EVOREG_MAX_DIMENSION, EVOREG_MAX_DIMENSION);
            return -1;
        }
        o->bounds[i] = (int32_t)b[i];
    }
    if (o->bounds[0] > o->bounds[2] || o->bounds[1] > o->bounds[3]) {
        cli_error(command, "%s: '%s' is inverted (x0 > x1 or y0 > y1)", opt, val);
        return -1;
    }
    o->has_bounds = 1;
    return 1;
}

/* The option a library status points at, for the message. */
static const char *culprit(evoreg_status st) {
    switch (st) {
    case EVOREG_ERR_BOUNDS: return "--bounds";
    case EVOREG_ERR_SCALE: return "--scale-min/--scale-max";
    case EVOREG_ERR_BUDGET: return "--budget";
    case EVOREG_ERR_TOO_LARGE: return "--scale-max";
    default: return "method options";
    }
}

int config_make(const char *command, const variant *v, const config_options *o,
                config_defaults defaults, const evoreg_image *scene, const evoreg_image *tmpl,
                const char *tmpl_name, evoreg_config *cfg, size_t *need) {
    evoreg_status st = evoreg_config_init(cfg, scene->width, scene->height, tmpl->width, tmpl->height);
    if (st == EVOREG_ERR_NO_FIT) {
        /* The library's default smallest footprint is larger than the scene,
         * and then it fills nothing: take the other defaults from a scene of
         * the template's size; the scales given (or the check below) decide. */
        st = evoreg_config_init(cfg, tmpl->width, tmpl->height, tmpl->width, tmpl->height);
        const double sx = (double)scene->width / tmpl->width, sy = (double)scene->height / tmpl->height;
        cfg->s_max = (evoreg_real)(sx < sy ? sx : sy);
        cfg->x_max = cfg->y_max = 0;
    }
    if (st != EVOREG_OK) return cli_error(command, "%s: %s", tmpl_name, evoreg_status_string(st));
    if (defaults == DEFAULTS_BENCH) {
        cfg->x_min = 0, cfg->x_max = scene->width - 1;
        cfg->y_min = 0, cfg->y_max = scene->height - 1;
        cfg->s_min = 0.2f, cfg->s_max = 1.5f;
    }
    if (o->has_s_min) cfg->s_min = (evoreg_real)o->s_min;
    if (o->has_s_max) cfg->s_max = (evoreg_real)o->s_max;
    if (cfg->s_min > cfg->s_max && o->has_s_max)
        return cli_error(command, "--scale-min %g is greater than --scale-max %g",
                         (double)cfg->s_min, (double)cfg->s_max);
    if (o->has_bounds) {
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
    cfg->method = v->method;
    /* The exhaustive method is the reference: unless told, it covers its grid. */
    if (v->method == EVOREG_METHOD_EXHAUSTIVE) cfg->budget = UINT32_MAX;
    if (o->budget > 0) cfg->budget = (uint32_t)o->budget;
    if (o->has_penalty) cfg->penalty = (evoreg_real)o->penalty;
    if (o->has_scale_step) cfg->scale_step = (evoreg_real)o->scale_step;
    if (o->grid_stride > 0) cfg->grid_stride = (int32_t)o->grid_stride;
    if (v->tweak != NULL) v->tweak(cfg);
    if (o->has_t_start) cfg->annealing.t_start = (evoreg_real)o->t_start;
    if (o->population > 0) cfg->genetic.population = (uint32_t)o->population;
    if (o->swarm_size > 0) cfg->swarm.size = (uint32_t)o->swarm_size;
    if (o->starts > 0) cfg->simplex.starts = (uint32_t)o->starts;
    st = evoreg_workspace_size(cfg, scene->width, scene->height, tmpl->width, tmpl->height, need);
    if (st == EVOREG_ERR_NO_FIT || (st == EVOREG_ERR_SCALE && cfg->s_min > cfg->s_max))
        return cli_error(command, "%s: the %dx%d template does not fit in the %dx%d scene at the "
                         "smallest scale %g", tmpl_name, tmpl->width, tmpl->height, scene->width,
                         scene->height, (double)cfg->s_min);
    if (st != EVOREG_OK) return cli_error(command, "%s: %s", culprit(st), evoreg_status_string(st));
    return 0;
}
