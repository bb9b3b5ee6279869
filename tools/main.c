/* evoreg - the host tool. Talks to the library only through evoreg.h.
 * Exit status: 0 ok, 1 registration failed, 2 bad usage or bad input. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../include/evoreg.h"
#include "image_io.h"
#include "paper_case.h"

enum { EXIT_OK = 0, EXIT_FAILED = 1, EXIT_USAGE = 2 };

static const char usage[] =
    "usage: evoreg demo [SCENE]    register the paper case (DESIGN.md) synthesised\n"
    "                              from SCENE (default tests/data/astronaut.png)\n"
    "       evoreg --version\n"
    "       evoreg --help\n";

static double seconds_now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Exhaustive search of the paper case within `radius` px of the truth in
 * x and y over the benchmark's scales [0.2, 1.5]: a few seconds. */
static int demo(const char *scene_path) {
    char err[512];
    gray_image scene, tmpl;
    evoreg_pose truth;
    if (gray_image_load(scene_path, &scene, err, sizeof err) != 0) {
        fprintf(stderr, "evoreg: %s\n", err);
        return EXIT_USAGE;
    }
    if (synth_template(&scene, &paper_crop, &tmpl, &truth, err, sizeof err) != 0) {
        fprintf(stderr, "evoreg: %s: %s\n", scene_path, err);
        gray_image_free(&scene);
        return EXIT_USAGE;
    }
    const evoreg_image sv = gray_image_view(&scene), tv = gray_image_view(&tmpl);
    evoreg_config cfg;
    evoreg_status st = evoreg_config_init(&cfg, sv.width, sv.height, tv.width, tv.height);
    const int32_t radius = 16;
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.x_min = truth.x - radius, cfg.x_max = truth.x + radius;
    cfg.y_min = truth.y - radius, cfg.y_max = truth.y + radius;
    cfg.s_min = 0.2f, cfg.s_max = 1.5f;
    cfg.budget = UINT32_MAX;
    size_t need = 0;
    if (st == EVOREG_OK) st = evoreg_workspace_size(&cfg, sv.width, sv.height, tv.width, tv.height, &need);
    void *ws = st == EVOREG_OK ? malloc(need) : NULL;
    evoreg_result r;
    const double t0 = seconds_now();
    if (st == EVOREG_OK) st = evoreg_register(&sv, &tv, &cfg, ws, need, &r);
    const double elapsed = seconds_now() - t0;
    int code = EXIT_OK;
    if (st != EVOREG_OK) {
        fprintf(stderr, "evoreg: %s: %s\n", scene_path, evoreg_status_string(st));
        code = EXIT_FAILED;
    } else {
        float d = 0;
        evoreg_distance(tv.width, tv.height, r.pose, truth, &d);
        printf("scene     %s (%dx%d), template %dx%d = region 85x69 at (109, 117) upscaled 2.0\n",
               scene_path, sv.width, sv.height, tv.width, tv.height);
        printf("method    %s over x, y in truth +- %d, s in [0.2, 1.5] step %.2f\n",
               evoreg_method_name(cfg.method), radius, (double)cfg.scale_step);
        printf("found     x=%d y=%d s=%.4f (footprint %dx%d), error %.3f\n", r.pose.x, r.pose.y,
               (double)r.pose.s, r.fw, r.fh, (double)r.error);
        printf("truth     x=%d y=%d s=%.4f, distance %.3f (%s)\n", truth.x, truth.y, (double)truth.s,
               (double)d, d < 1 ? "success" : "miss");
        printf("cost      %u evaluations, %llu pixel comparisons, %.3f s (%s)\n", r.evaluations,
               (unsigned long long)r.pixel_comparisons, elapsed, evoreg_stop_string(r.stop));
        if (!(d < 1)) code = EXIT_FAILED;
    }
    free(ws);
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
    fputs(usage, stderr);
    return EXIT_USAGE;
}
