// The objective's speed at the paper case's truth pose (s = 0.5, 85x69
// footprint), as medians of repeated timed batches: a benchmark, not a test.
//   bench_objective SCENE             the objective, cached and cold
//   bench_objective SCENE --count N   N cached evaluations in
//                                     evaluate_many(), for callgrind's
//                                     --toggle-collect (instructions)
//   bench_objective SCENE --exhaustive   the exact exhaustive method over
//                                     the benchmark bounds (x, y in [0, 255],
//                                     s in [0.2, 1.5]): time, evaluations,
//                                     pixel comparisons
//   bench_objective SCENE --plain     the same footprints and positions, each
//                                     one evaluated (no bound); ~25 s
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <stb_image.h>

#include "../include/evoreg.h"
#include "../lib/methods/exhaustive.h"
#include "../lib/common/footprint_sizes.h"
#include "../lib/objective/objective.h"
#include "../lib/registration/registration.h"
#include "../lib/kernels/resample.h"

namespace {

double now() {
    timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

int compare(const void *a, const void *b) {
    const double x = *static_cast<const double *>(a), y = *static_cast<const double *>(b);
    return (x > y) - (x < y);
}

// Median over `rounds` batches of `n` calls of f, in ns per call.
template <typename F>
double median_ns(int rounds, int n, F f) {
    double t[64];
    for (int r = 0; r < rounds; ++r) {
        const double t0 = now();
        for (int k = 0; k < n; ++k) f();
        t[r] = (now() - t0) * 1e9 / n;
    }
    qsort(t, size_t(rounds), sizeof t[0], compare);
    return t[rounds / 2];
}

volatile int64_t sink;

int64_t bits(evoreg::value v) {
#ifdef EVOREG_FIXED_POINT
    return v.raw;
#else
    return static_cast<int64_t>(v);
#endif
}

}  // namespace

// Not inlined, so that callgrind can count its instructions alone.
__attribute__((noinline)) void evaluate_many(evoreg::Registration &reg, int n) {
    for (int k = 0; k < n; ++k) sink = bits(reg.evaluate(109, 117, evoreg::real(0.5)).error);
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: bench_objective SCENE [--exhaustive]\n");
        return 2;
    }
    int w, h, c;
    unsigned char *px = stbi_load(argv[1], &w, &h, &c, 1);
    if (px == nullptr || w != 256 || h != 256) {
        fprintf(stderr, "bench_objective: %s: not a readable 256x256 image\n", argv[1]);
        return 2;
    }
    const evoreg_image scene = {px, w, h, size_t(w)};
    const evoreg_image region = {px + 117 * w + 109, 85, 69, size_t(w)};
    static uint8_t tpx[170 * 138];
    evoreg_resample(&region, tpx, 170, 138, 170);
    const evoreg_image tmpl = {tpx, 170, 138, 170};

    evoreg_config cfg;
    evoreg_config_init(&cfg, 256, 256, 170, 138);
    cfg.x_min = 0, cfg.x_max = 255, cfg.y_min = 0, cfg.y_max = 255;
    cfg.s_min = EVOREG_REAL(0.2), cfg.s_max = EVOREG_REAL(1.5);
    size_t need;
    evoreg_workspace_size(&cfg, 256, 256, 170, 138, &need);
    void *ws = malloc(need);

    // (footprint, position) pairs of the benchmark bounds.
    uint64_t sizes = 0;
    {
        evoreg::FootprintSizes fs(170, 138, evoreg::real_from_api(cfg.s_min),
                                  evoreg::real_from_api(cfg.s_max));
        evoreg::Footprint f;
        evoreg::real s;
        while (fs.next(&f, &s)) ++sizes;
    }
    const uint64_t pairs = sizes * 256 * 256;

    if (argc > 2 && strcmp(argv[2], "--exhaustive") == 0) {
        cfg.method = EVOREG_METHOD_EXHAUSTIVE;
        cfg.budget = UINT32_MAX;
        cfg.pixel_budget = 0;
        evoreg_workspace_size(&cfg, 256, 256, 170, 138, &need);
        free(ws);
        ws = malloc(need);
        evoreg_result r;
        const double t0 = now();
        evoreg_register(&scene, &tmpl, &cfg, ws, need, &r);
        const double elapsed = now() - t0;
        printf("exhaustive paper case: pose (%d, %d, %.3f) %dx%d error %.3f, %s; %llu sizes, "
               "%llu pairs: %u budgeted evaluations (the incumbent's search and polish, the poses "
               "the proof finds better); %llu pixel comparisons, %llu of them pre-processing (the "
               "pyramid search, the bounds and the SSDs they leave: %llu evaluations), %.3f s\n",
               r.pose.x, r.pose.y, EVOREG_REAL_TO_DOUBLE(r.pose.s), r.fw, r.fh,
               EVOREG_ERROR_TO_DOUBLE(r.error), evoreg_stop_string(r.stop),
               (unsigned long long)sizes, (unsigned long long)pairs, r.evaluations,
               (unsigned long long)r.pixel_comparisons,
               (unsigned long long)r.preprocess_pixel_comparisons,
               (unsigned long long)r.preprocess_evaluations, elapsed);
        return 0;
    }

    if (argc > 2 && strcmp(argv[2], "--plain") == 0) {
        // Every footprint size and position, in the exhaustive's walk order,
        // with the objective's own formula and no bound.
        static uint8_t t[255 * 207];
        const evoreg::ImageView sv{px, 256, 256, 256}, tv{tpx, 170, 138, 170};
        const double t0 = now();
        evoreg::FootprintSizes fs(170, 138, evoreg::real_from_api(cfg.s_min),
                                  evoreg::real_from_api(cfg.s_max));
        evoreg::Footprint f, best_f = {0, 0};
        evoreg::real s;
        evoreg::value best = evoreg::value_worst();
        int32_t bx = 0, by = 0;
        uint64_t pixels = 0;
        while (fs.next(&f, &s)) {
            evoreg::resample(tv, t, f.w, f.h, size_t(f.w));
            for (int32_t y = 0; y <= 255; ++y)
                for (int32_t x = 0; x <= 255; ++x) {
                    const evoreg::value e =
                        evoreg::footprint_error(sv, t, f.w, f.h, x, y, evoreg::ssd_terms(evoreg::real(1000))).error;
                    pixels += uint64_t(f.w) * uint64_t(f.h);
                    if (e < best) best = e, bx = x, by = y, best_f = f;
                }
        }
        printf("plain scan, paper case: (%d, %d) %dx%d error %.3f; %llu sizes, %llu evaluations, "
               "%llu pixel comparisons, %.3f s\n",
               bx, by, best_f.w, best_f.h, EVOREG_ERROR_TO_DOUBLE(evoreg::value_to_api(best)),
               (unsigned long long)sizes, (unsigned long long)pairs, (unsigned long long)pixels,
               now() - t0);
        return 0;
    }

    evoreg::Geometry g;
    evoreg::check_config(&cfg, 256, 256, 170, 138, &g);
    evoreg::Registration *placed = nullptr;
    if (evoreg::Registration::place(scene, tmpl, cfg, g, ws, need, false, &placed) != EVOREG_OK)
        return 1;
    evoreg::Registration &reg = *placed;
    if (argc > 3 && strcmp(argv[2], "--count") == 0) {
        evaluate_many(reg, atoi(argv[3]));
        return 0;
    }
    const double pixels = 85.0 * 69.0;
    const double hit = median_ns(21, 20000, [&] { evaluate_many(reg, 1); });
    printf("evaluation, cached footprint: %8.1f ns  %6.3f ns/pixel\n", hit, hit / pixels);

    static uint8_t out[85 * 69];
    const evoreg::ImageView tview{tpx, 170, 138, 170};
    const double rs = median_ns(21, 2000, [&] { evoreg::resample(tview, out, 85, 69, 85); sink = out[7]; });
    printf("resample 170x138 -> 85x69:    %8.1f ns  %6.3f ns/pixel\n", rs, rs / pixels);

    const evoreg_pose truth = {109, 117, EVOREG_REAL(0.5)};
    evoreg_evaluation e;
    const double cold = median_ns(21, 2000, [&] {
        evoreg_evaluate(&scene, &tmpl, &cfg, truth, ws, need, &e);
        sink = static_cast<int64_t>(e.error);
    });
    printf("evoreg_evaluate() (cold):     %8.1f ns  %6.3f ns/pixel\n", cold, cold / pixels);
    free(ws);
    stbi_image_free(px);
    return 0;
}
