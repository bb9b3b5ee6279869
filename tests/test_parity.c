/* The fixed-point build against the float build on the same cases: the
 * paper case of astronaut and camera with seeds 1..50, and 20 random
 * synthesised cases (crops of 40..110 px upscaled 1.2..3.0). For each
 * method the two success rates (distance < 1 from the truth) are within 10
 * points, and the fixed result is within distance 1 of the float result in
 * at least 90% of runs -- except annealing's: its thermal noise decides
 * between vertices of equal or nearly equal value, so the builds' last-bit
 * differences in the objective send its trajectories apart (59% of its
 * runs agree). For annealing that share is guarded at 40%; its success rate
 * still must match. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "../include/evoreg.h"
#include "parity.h"
#include "support.h"

/* Seeds per image on the paper case: 50 rather than the 20, because
 * annealing's two builds follow different trajectories, so its two success
 * rates are independent samples; 2 x 50 + 20 runs keep their difference
 * within the 10 points by more than sampling luck. */
#define PAPER_SEEDS 50

/* The benchmark's distance on footprint centres and scale (evoreg_distance()). */
static double distance(int32_t x, int32_t y, int32_t fw, int32_t fh, double s, double tx,
                       double ty, int32_t tfw, int32_t tfh, double ts) {
    const double dx = (x + fw / 2.0) - (tx + tfw / 2.0), dy = (y + fh / 2.0) - (ty + tfh / 2.0);
    return sqrt(dx * dx + dy * dy + (s - ts) * (s - ts));
}

typedef struct tally {
    int runs, agree, float_ok, fixed_ok;
} tally;

static void compare(const test_image *scene, const test_image *tmpl, int32_t tx, int32_t ty,
                    double ts, int method, uint64_t seed, tally *t) {
    const parity_result a = parity_run_float(scene->pixels, scene->view.width, scene->view.height,
                                             tmpl->pixels, tmpl->view.width, tmpl->view.height,
                                             method, seed);
    const parity_result b = parity_run_fixed(scene->pixels, scene->view.width, scene->view.height,
                                             tmpl->pixels, tmpl->view.width, tmpl->view.height,
                                             method, seed);
    assert_int_equal(a.status, EVOREG_OK);
    assert_int_equal(b.status, EVOREG_OK);
    assert_int_equal(b.saturated, 0);
    assert_true(b.evaluations <= 1000);
    const int32_t tfw = (int32_t)(tmpl->view.width * ts + 0.5), tfh = (int32_t)(tmpl->view.height * ts + 0.5);
    ++t->runs;
    t->agree += distance(a.x, a.y, a.fw, a.fh, a.s, b.x, b.y, b.fw, b.fh, b.s) < 1.0;
    t->float_ok += distance(a.x, a.y, a.fw, a.fh, a.s, tx, ty, tfw, tfh, ts) < 1.0;
    t->fixed_ok += distance(b.x, b.y, b.fw, b.fh, b.s, tx, ty, tfw, tfh, ts) < 1.0;
}

static void fixed_matches_float(void **state) {
    (void)state;
    /* The paper's pre-processing first, then the pyramid (auto included). */
    const int methods[] = {PARITY_PAPER | EVOREG_METHOD_SIMPLEX, PARITY_PAPER | EVOREG_METHOD_ANNEALING,
                           PARITY_PAPER | EVOREG_METHOD_GENETIC, PARITY_PAPER | EVOREG_METHOD_SWARM,
                           EVOREG_METHOD_AUTO,    EVOREG_METHOD_SIMPLEX,  EVOREG_METHOD_ANNEALING,
                           EVOREG_METHOD_GENETIC, EVOREG_METHOD_SWARM};
    const char *images[] = {"astronaut.png", "camera.png"};
    test_image scenes[2];
    for (int i = 0; i < 2; ++i) scenes[i] = image_load(images[i]);
    int failures = 0;
    for (size_t m = 0; m < sizeof methods / sizeof methods[0]; ++m) {
        tally t = {0, 0, 0, 0};
        for (int i = 0; i < 2; ++i) {
            test_image tmpl = paper_template(&scenes[i].view);
            for (uint64_t seed = 1; seed <= PAPER_SEEDS; ++seed)
                compare(&scenes[i], &tmpl, PAPER_X, PAPER_Y, 0.5, methods[m], seed, &t);
            image_free(&tmpl);
        }
        uint64_t rng = 2024;
        for (int k = 0; k < 20; ++k) {
            const test_image *scene = &scenes[k % 2];
            const int32_t cw = test_rand_range(&rng, 40, 110), ch = test_rand_range(&rng, 40, 110);
            const double up = 1.2 + 1.8 * (double)test_rand_range(&rng, 0, 1000) / 1000.0;
            const int32_t x = test_rand_range(&rng, 0, 256 - cw), y = test_rand_range(&rng, 0, 256 - ch);
            int32_t tw = (int32_t)(cw * up + 0.5), th = (int32_t)(ch * up + 0.5);
            const evoreg_image region = {scene->pixels + (size_t)y * 256 + (size_t)x, cw, ch, 256};
            uint8_t *px = malloc((size_t)tw * (size_t)th);
            assert_ok(evoreg_resample(&region, px, tw, th, (size_t)tw));
            test_image tmpl = {px, {px, tw, th, (size_t)tw}};
            compare(scene, &tmpl, x, y, 1.0 / up, methods[m], (uint64_t)k + 1, &t);
            image_free(&tmpl);
        }
        const double agree = 100.0 * t.agree / t.runs;
        const double fl = 100.0 * t.float_ok / t.runs, fx = 100.0 * t.fixed_ok / t.runs;
        const int method = methods[m] & ~PARITY_PAPER;
        print_message("%-10s %-7s fixed within 1 of float in %5.1f%% of %d runs; success float %5.1f%%, fixed %5.1f%%\n",
                      evoreg_method_name((evoreg_method)method), methods[m] & PARITY_PAPER ? "paper" : "pyramid",
                      agree, t.runs, fl, fx);
        /* Annealing's noise amplifies the builds' last-bit differences
         * (README); from the pyramid's polished starts it agrees too. */
        const double required = methods[m] == (PARITY_PAPER | EVOREG_METHOD_ANNEALING) ? 40.0 : 90.0;
        failures += agree < required || fabs(fl - fx) > 10.0;
    }
    for (int i = 0; i < 2; ++i) image_free(&scenes[i]);
    assert_int_equal(failures, 0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fixed_matches_float),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
