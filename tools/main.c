/* evoreg - the host tool. Talks to the library only through evoreg.h.
 * Exit status: 0 ok, 1 registration failed, 2 bad usage or bad input. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../include/evoreg.h"
#include "bench.h"
#include "image_io.h"
#include "paper_case.h"

enum { EXIT_OK = 0, EXIT_FAILED = 1, EXIT_USAGE = 2 };

static const char usage[] =
    "usage: evoreg demo [SCENE]         the paper case (DESIGN.md) synthesised from SCENE\n"
    "                                   (default tests/data/astronaut.png), registered\n"
    "                                   once by each method\n"
    "       evoreg bench --paper-case SCENE [--runs N] [--budget N] [--methods LIST]\n"
    "                                   the paper's experiment: seeds 1..N (default 50)\n"
    "                                   per method variant; LIST is comma-separated\n"
    "                                   variants (default: all but exhaustive)\n"
    "       evoreg --version\n"
    "       evoreg --help\n";

/* The method variants the tool knows: a method and its preset. */
typedef struct variant {
    const char *label;
    evoreg_method method;
    void (*tweak)(evoreg_config *cfg);
} variant;

static void keep_best(evoreg_config *c) { c->annealing.restart = EVOREG_RESTART_KEEP_BEST; }
static void zero_temperature(evoreg_config *c) { c->annealing.t_start = 0; }
static void swarm_paper(evoreg_config *c) { evoreg_swarm_set_preset(&c->swarm, EVOREG_SWARM_PAPER); }
static void swarm_constriction(evoreg_config *c) {
    evoreg_swarm_set_preset(&c->swarm, EVOREG_SWARM_CONSTRICTION);
}

static const variant variants[] = {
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
#define VARIANT_COUNT (sizeof variants / sizeof variants[0])

static const variant *find_variant(const char *label, size_t n) {
    for (size_t k = 0; k < VARIANT_COUNT; ++k)
        if (strlen(variants[k].label) == n && strncmp(variants[k].label, label, n) == 0)
            return &variants[k];
    return NULL;
}

static double seconds_now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The paper case of SCENE: 0, or EXIT_USAGE after a message. */
static int load_paper_case(const char *scene_path, gray_image *scene, gray_image *tmpl,
                           evoreg_pose *truth) {
    char err[512];
    if (gray_image_load(scene_path, scene, err, sizeof err) != 0) {
        fprintf(stderr, "evoreg: %s\n", err);
        return EXIT_USAGE;
    }
    if (synth_template(scene, &paper_crop, tmpl, truth, err, sizeof err) != 0) {
        fprintf(stderr, "evoreg: %s: %s\n", scene_path, err);
        gray_image_free(scene);
        return EXIT_USAGE;
    }
    return 0;
}

/* The config of a variant over the benchmark's bounds. */
static evoreg_status variant_config(const variant *v, const evoreg_image *scene,
                                    const evoreg_image *tmpl, uint32_t budget, evoreg_config *cfg) {
    evoreg_status st = evoreg_config_init(cfg, scene->width, scene->height, tmpl->width, tmpl->height);
    if (st != EVOREG_OK) return st;
    bench_bounds(cfg, scene);
    cfg->method = v->method;
    cfg->budget = budget;
    if (v->method == EVOREG_METHOD_EXHAUSTIVE) cfg->budget = UINT32_MAX;
    if (v->tweak != NULL) v->tweak(cfg);
    return EVOREG_OK;
}

/* Each method once on the paper case: a line each. */
static int demo(const char *scene_path) {
    gray_image scene, tmpl;
    evoreg_pose truth;
    int code = load_paper_case(scene_path, &scene, &tmpl, &truth);
    if (code != 0) return code;
    const evoreg_image sv = gray_image_view(&scene), tv = gray_image_view(&tmpl);
    printf("paper case on %s: template %dx%d = region 85x69 at (109, 117) upscaled 2.0;\n"
           "truth x=%d y=%d s=%.3f; bounds x, y in [0, %d], s in [0.2, 1.5]; budget 1000, seed 1\n",
           scene_path, tv.width, tv.height, truth.x, truth.y, (double)truth.s, sv.width - 1);
    const char *labels[] = {"simplex", "annealing", "genetic", "swarm"};
    for (size_t k = 0; k < sizeof labels / sizeof labels[0]; ++k) {
        const variant *v = find_variant(labels[k], strlen(labels[k]));
        evoreg_config cfg;
        size_t need = 0;
        evoreg_status st = variant_config(v, &sv, &tv, 1000, &cfg);
        if (st == EVOREG_OK) st = evoreg_workspace_size(&cfg, sv.width, sv.height, tv.width, tv.height, &need);
        void *ws = st == EVOREG_OK ? malloc(need) : NULL;
        evoreg_result r;
        const double t0 = seconds_now();
        if (st == EVOREG_OK) st = evoreg_register(&sv, &tv, &cfg, ws, need, &r);
        const double elapsed = seconds_now() - t0;
        free(ws);
        float d = 0;
        if (st == EVOREG_OK) st = evoreg_distance(tv.width, tv.height, r.pose, truth, &d);
        if (st != EVOREG_OK) {
            fprintf(stderr, "evoreg: %s: %s\n", labels[k], evoreg_status_string(st));
            code = EXIT_FAILED;
            continue;
        }
        printf("%-10s x=%3d y=%3d s=%.3f  error %9.2f  d=%6.2f %-7s %4u evals %10llu pixels %7.2f ms  %s\n",
               labels[k], r.pose.x, r.pose.y, (double)r.pose.s, (double)r.error, (double)d,
               d < 1 ? "success" : "miss", r.evaluations, (unsigned long long)r.pixel_comparisons,
               1e3 * elapsed, evoreg_stop_string(r.stop));
    }
    gray_image_free(&tmpl);
    gray_image_free(&scene);
    return code;
}

/* A whole number in [lo, hi], or -1. */
static long parse_count(const char *text, long lo, long hi) {
    char *end;
    const long v = strtol(text, &end, 10);
    return (*text != '\0' && *end == '\0' && v >= lo && v <= hi) ? v : -1;
}

static int bench(int argc, char **argv) {
    const char *scene_path = NULL, *methods = NULL;
    long runs = 50, budget = 1000;
    for (int k = 0; k < argc; ++k) {
        const char *opt = argv[k], *val = k + 1 < argc ? argv[k + 1] : NULL;
        if (strcmp(opt, "--paper-case") == 0 && val) scene_path = val, ++k;
        else if (strcmp(opt, "--runs") == 0 && val) runs = parse_count(val, 1, 100000), ++k;
        else if (strcmp(opt, "--budget") == 0 && val) budget = parse_count(val, 1, 4000000000L), ++k;
        else if (strcmp(opt, "--methods") == 0 && val) methods = val, ++k;
        else {
            fprintf(stderr, "evoreg bench: bad option '%s'\n%s", opt, usage);
            return EXIT_USAGE;
        }
        if (runs < 0 || budget < 0) {
            fprintf(stderr, "evoreg bench: %s: '%s' is not a count in range\n", opt, val);
            return EXIT_USAGE;
        }
    }
    if (scene_path == NULL) {
        fprintf(stderr, "evoreg bench: --paper-case SCENE is required\n%s", usage);
        return EXIT_USAGE;
    }
    const variant *chosen[VARIANT_COUNT];
    size_t n = 0;
    if (methods == NULL) {
        for (size_t k = 0; k + 1 < VARIANT_COUNT; ++k) chosen[n++] = &variants[k];
    } else {
        for (const char *p = methods; *p;) {
            const size_t len = strcspn(p, ",");
            const variant *v = find_variant(p, len);
            if (v == NULL || n == VARIANT_COUNT) {
                fprintf(stderr, "evoreg bench: --methods: unknown method '%.*s'\n", (int)len, p);
                return EXIT_USAGE;
            }
            chosen[n++] = v;
            p += len + (p[len] == ',');
        }
    }
    gray_image scene, tmpl;
    evoreg_pose truth;
    int code = load_paper_case(scene_path, &scene, &tmpl, &truth);
    if (code != 0) return code;
    const evoreg_image sv = gray_image_view(&scene), tv = gray_image_view(&tmpl);
    printf("paper case on %s, %ld runs (seeds 1..%ld), budget %ld\n", scene_path, runs, runs, budget);
    bench_print_header(stdout);
    for (size_t k = 0; k < n && code == 0; ++k) {
        evoreg_config cfg;
        bench_summary s;
        if (variant_config(chosen[k], &sv, &tv, (uint32_t)budget, &cfg) != EVOREG_OK ||
            bench_method(&sv, &tv, truth, &cfg, (int)runs, &s) != 0) {
            code = EXIT_FAILED;
            break;
        }
        bench_print_row(stdout, chosen[k]->label, &s);
        fflush(stdout);
    }
    gray_image_free(&tmpl);
    gray_image_free(&scene);
    return code;
}

int main(int argc, char **argv) {
    if (argc >= 2 && strcmp(argv[1], "--version") == 0) {
        printf("evoreg %d.%d.%d (library %d)\n", EVOREG_VERSION_MAJOR, EVOREG_VERSION_MINOR,
               EVOREG_VERSION_PATCH, evoreg_version());
        return EXIT_OK;
    }
    if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        fputs(usage, stdout);
        return EXIT_OK;
    }
    if (argc >= 2 && argc <= 3 && strcmp(argv[1], "demo") == 0)
        return demo(argc == 3 ? argv[2] : "tests/data/astronaut.png");
    if (argc >= 2 && strcmp(argv[1], "bench") == 0) return bench(argc - 2, argv + 2);
    fputs(usage, stderr);
    return EXIT_USAGE;
}
