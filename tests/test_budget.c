/* The budgets bound all the work. The library under test is built with a
 * hook in its SSD kernels that reports every pixel they compare, counted
 * here apart from the run's own accounting: for every method, pre-processing
 * and pixel budget, the pixels compared never exceed what the result reports,
 * and that never exceeds the pixel budget; evaluations never exceed the
 * evaluation budget. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#define EVOREG_STATIC_LINKING_ONLY /* EVOREG_STATE_BYTES */
#include "../include/evoreg.h"
#include "method_runs.h"
#include "support.h"

static uint64_t compared;

void evoreg_pixel_hook(uint64_t pixels);
void evoreg_pixel_hook(uint64_t pixels) { compared += pixels; }

static evoreg_result counted(const evoreg_image *scene, const evoreg_image *tmpl,
                             const evoreg_config *cfg, uint64_t *pixels) {
    compared = 0;
    const evoreg_result r = register_ok(scene, tmpl, cfg);
    *pixels = compared;
    return r;
}

/* A template cut from the scene and resized, like a user's. */
static test_image resized_crop(const evoreg_image *scene, int32_t x, int32_t y, int32_t w,
                               int32_t h, int32_t tw, int32_t th) {
    const evoreg_image crop = {scene->pixels + (size_t)y * scene->stride + (size_t)x, w, h,
                               scene->stride};
    test_image t;
    t.pixels = malloc((size_t)tw * (size_t)th);
    assert_ok(evoreg_resample(&crop, t.pixels, tw, th, (size_t)tw));
    t.view = (evoreg_image){t.pixels, tw, th, (size_t)tw};
    return t;
}

static void pixel_budget_bounds_every_method(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image templates[2] = {paper_template(&scene.view),
                               resized_crop(&scene.view, 60, 100, 40, 52, 70, 91)};
    static const uint64_t budgets[] = {1, 5000, 200000, 2000000, 10000000, 0};
    int stopped_by_pixels = 0;
    for (int t = 0; t < 2; ++t)
        for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m)
            for (int p = 0; p < 3; ++p)
                for (size_t b = 0; b < sizeof budgets / sizeof budgets[0]; ++b) {
                    const evoreg_image *tmpl = &templates[t].view;
                    evoreg_config c;
                    assert_ok(evoreg_config_init(&c, 256, 256, tmpl->width, tmpl->height));
                    c.method = (evoreg_method)m;
                    c.preprocess = (evoreg_preprocess)p;
                    if (m == EVOREG_METHOD_EXHAUSTIVE) {
                        if (p > 0) continue;  /* it has no pre-processing */
                        c.budget = 20000;     /* bounded by the pixels, or this */
                        c.objective = EVOREG_OBJECTIVE_SSD; /* whose bounds prune */
                    }
                    if (p == EVOREG_PREPROCESS_GRID && m != EVOREG_METHOD_SIMPLEX) continue;
                    if (m == EVOREG_METHOD_AUTO && p != EVOREG_PREPROCESS_PYRAMID) continue;
                    c.pixel_budget = budgets[b];
                    uint64_t pixels;
                    const evoreg_result r = counted(&scene.view, tmpl, &c, &pixels);
                    assert_true(pixels <= r.pixel_comparisons);
                    if (c.pixel_budget != 0) assert_true(r.pixel_comparisons <= c.pixel_budget);
                    assert_true(r.evaluations <= evoreg_budget(&c));
                    assert_true(r.preprocess_pixel_comparisons <= r.pixel_comparisons);
                    if (r.stop == EVOREG_STOP_PIXEL_BUDGET) {
                        ++stopped_by_pixels;
                        assert_int_not_equal(c.pixel_budget, 0);
                    }
                    if (r.evaluations == 0) {
                        assert_int_equal(r.reliable, 0);
                        assert_int_equal(r.pose.x, c.x_min);
                        assert_int_equal(r.pose.y, c.y_min);
                    }
                }
    assert_true(stopped_by_pixels > 20); /* the small budgets did stop runs */
    image_free(&templates[0]);
    image_free(&templates[1]);
    image_free(&scene);
}

/* A small evaluation budget ends every method quickly: the auto search
 * still runs its coarse levels (pixel budget) but at most `budget`
 * full-resolution evaluations, besides the verdict's bounded check. */
static void evaluation_budget_bounds_full_resolution_work(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    test_image tmpl = paper_template(&scene.view);
    for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
        evoreg_config c;
        assert_ok(evoreg_config_init(&c, 256, 256, 170, 138));
        c.method = (evoreg_method)m;
        c.budget = 10;
        if (c.method == EVOREG_METHOD_EXHAUSTIVE) c.objective = EVOREG_OBJECTIVE_SSD; /* its bounds */
        uint64_t pixels;
        const evoreg_result r = counted(&scene.view, &tmpl.view, &c, &pixels);
        assert_true(r.evaluations <= 10);
        assert_true(pixels <= r.pixel_comparisons);
        /* Full-resolution work: at most 10 footprints of the largest size,
         * and the verdict's descent, 8 steps of at most 69 footprints. */
        int32_t fw, fh;
        assert_ok(evoreg_footprint(170, 138, c.s_max, &fw, &fh));
        assert_true(r.pixel_comparisons - r.preprocess_pixel_comparisons <=
                    (10u + 8u * 69u) * (uint64_t)fw * (uint64_t)fh);
    }
    image_free(&tmpl);
    image_free(&scene);
}

/* A pose asked for again is charged again but compared once: auto's polish
 * and verdict ask for many poses twice, which the library answers from
 * memory. Within 16 KB the memo has no room: the same result,
 * field for field, and the same charge, for many more pixels compared. */
static void repeated_poses_are_not_compared_again(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = paper_template(&scene.view);
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, 170, 138));
    c.objective = EVOREG_OBJECTIVE_SSD; /* 16 KB holds SSD's search (ZNCC adds its rows) */
    uint64_t pixels, pixels_16k;
    const evoreg_result r = counted(&scene.view, &tmpl.view, &c, &pixels);
    c.workspace_limit = 16384 + EVOREG_STATE_BYTES; /* 16 KB for the search */
    const evoreg_result r16 = counted(&scene.view, &tmpl.view, &c, &pixels_16k);
    assert_same_result(&r, &r16);
    const uint64_t full = r.pixel_comparisons - r.preprocess_pixel_comparisons;
    print_message("full-resolution pixels charged %llu; compared in all %llu, within 16 KB %llu, "
                  "of %llu charged\n",
                  (unsigned long long)full, (unsigned long long)pixels,
                  (unsigned long long)pixels_16k, (unsigned long long)r.pixel_comparisons);
    assert_true(pixels + full / 3 <= pixels_16k);
    assert_true(pixels_16k <= r.pixel_comparisons);
    image_free(&tmpl);
    image_free(&scene);
}

/* The defaults for the sizes, with run k's method and pre-processing. */
static evoreg_config run_config(size_t k, int32_t sw, int32_t sh, int32_t tw, int32_t th) {
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, sw, sh, tw, th));
    c.method = (evoreg_method)kRuns[k][0];
    c.preprocess = (evoreg_preprocess)kRuns[k][1];
    if (c.method == EVOREG_METHOD_EXHAUSTIVE) c.objective = EVOREG_OBJECTIVE_SSD; /* its bounds */
    return c;
}

/* A large case for its size: a 512^2 scene and a 256^2 template, so that
 * unbounded pre-processing would take seconds. */
static void large_case(test_image *scene, test_image *tmpl) {
    *scene = image_random(512, 512, 512, 11);
    *tmpl = resized_crop(&scene->view, 40, 60, 200, 200, 256, 256);
}

static int stop_at_once(void *user, const evoreg_progress *p) {
    (void)p;
    ++*(int *)user;
    return 1;
}

/* A callback that stops at its first call stops the run before any pixel
 * is compared: it is called before any work. */
static void first_callback_stops_before_any_work(void **state) {
    (void)state;
    test_image scene, tmpl;
    large_case(&scene, &tmpl);
    for (size_t k = 0; k < RUN_COUNT; ++k) {
        evoreg_config c = run_config(k, 512, 512, 256, 256);
        int calls = 0;
        c.progress = stop_at_once;
        c.progress_user = &calls;
        uint64_t pixels;
        const evoreg_result r = counted(&scene.view, &tmpl.view, &c, &pixels);
        assert_int_equal(calls, 1);
        assert_int_equal(r.stop, EVOREG_STOP_CALLBACK);
        assert_int_equal(pixels, 0);
        assert_int_equal(r.pixel_comparisons, 0);
        assert_int_equal(r.evaluations, 0);
        assert_int_equal(r.reliable, 0);
    }
    image_free(&tmpl);
    image_free(&scene);
}

/* Budget 1 bounds all the work (evoreg.h, budget): at most 2^24 + 2 scene
 * passes outside evaluations, one evaluation, and a verdict of at most
 * twice that. */
static void budget_one_bounds_all_work(void **state) {
    (void)state;
    test_image scene, tmpl;
    large_case(&scene, &tmpl);
    for (size_t k = 0; k < RUN_COUNT; ++k) {
        evoreg_config c = run_config(k, 512, 512, 256, 256);
        c.budget = 1;
        uint64_t pixels;
        const evoreg_result r = counted(&scene.view, &tmpl.view, &c, &pixels);
        int32_t fw, fh;
        assert_ok(evoreg_footprint(256, 256, c.s_max, &fw, &fh));
        const uint64_t search = ((uint64_t)1 << 24) + 2u * 512u * 512u + (uint64_t)fw * (uint64_t)fh;
        assert_true(r.evaluations <= 1);
        assert_true(r.preprocess_pixel_comparisons <= ((uint64_t)1 << 24) + 2u * 512u * 512u);
        assert_true(pixels <= r.pixel_comparisons);
        assert_true(r.pixel_comparisons <= 3 * search);
        assert_int_equal(r.stop, EVOREG_STOP_BUDGET);
    }
    image_free(&tmpl);
    image_free(&scene);
}

static int stop_at_call(void *user, const evoreg_progress *p) {
    (void)p;
    int *calls = user; /* calls[0]: made so far, calls[1]: the one that stops */
    return ++calls[0] >= calls[1];
}

/* Stops that land at every step of a run asked for a proof (cfg.certify):
 * the pixel budget from one pixel short of the first evaluation (the
 * pyramid's search done, its first candidate unaffordable) up to the
 * whole run's, and the callback
 * at its 2nd call onwards (after the first evaluation). Each stops the
 * run there: within the budget, uncertified unless it ran to the end, and
 * a callback's stop is the callback's. */
static void stops_at_each_step_of_a_proof(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = resized_crop(&scene.view, 60, 100, 40, 52, 70, 91);
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, 70, 91));
    c.certify = 1;
    c.objective = EVOREG_OBJECTIVE_SSD; /* the proof's bounds are of the SSD */
    uint64_t pixels;
    const evoreg_result whole = counted(&scene.view, &tmpl.view, &c, &pixels);
    assert_true(whole.evaluations > 10);
    /* The least pixel budget that affords an evaluation, by bisection: one
     * pixel less, the search runs and its first candidate does not. */
    uint64_t lo = 1, hi = whole.pixel_comparisons;
    while (hi - lo > 1) {
        evoreg_config b = c;
        b.pixel_budget = lo + (hi - lo) / 2;
        if (counted(&scene.view, &tmpl.view, &b, &pixels).evaluations > 0)
            hi = b.pixel_budget;
        else
            lo = b.pixel_budget;
    }
    int pixel_stops = 0, early = 0;
    for (int k = -1; k <= 40; ++k) {
        evoreg_config b = c;
        b.pixel_budget = k < 0 ? lo : hi + (whole.pixel_comparisons - hi) * (uint64_t)k / 40;
        const evoreg_result r = counted(&scene.view, &tmpl.view, &b, &pixels);
        assert_true(pixels <= r.pixel_comparisons);
        assert_true(r.pixel_comparisons <= b.pixel_budget);
        if (k < 0) {
            assert_int_equal(r.evaluations, 0);
            assert_int_equal(r.stop, EVOREG_STOP_PIXEL_BUDGET);
        }
        if (k == 0) assert_true(r.evaluations > 0);
        if (r.stop == EVOREG_STOP_PIXEL_BUDGET) {
            ++pixel_stops;
            assert_true(r.evaluations <= whole.evaluations);
        }
        if (r.evaluations == 0) {
            ++early;
            assert_int_equal(r.certified, 0);
            assert_int_equal(r.reliable, 0);
        }
    }
    assert_true(pixel_stops >= 30);
    assert_true(early >= 1);
    int callback_stops = 0;
    for (int n = 2; n < 100000; n = n * 3 / 2 + 1) {
        int calls[2] = {0, n};
        evoreg_config b = c;
        b.progress = stop_at_call;
        b.progress_user = calls;
        const evoreg_result r = counted(&scene.view, &tmpl.view, &b, &pixels);
        assert_true(pixels <= r.pixel_comparisons);
        if (r.stop != EVOREG_STOP_CALLBACK) {
            assert_true(calls[0] < n); /* it ran to the end */
            assert_int_equal(r.certified, whole.certified);
            break;
        }
        ++callback_stops;
        assert_int_equal(calls[0], n);
        assert_int_equal(r.certified, 0);
        assert_true(r.evaluations <= whole.evaluations);
    }
    assert_true(callback_stops >= 5);
    image_free(&tmpl);
    image_free(&scene);
}

/* The library reads the config once: a callback that wipes the caller's
 * config (the callback pointer included) changes nothing of the run. */
static evoreg_config *wiped;
static int wipe_config(void *user, const evoreg_progress *p) {
    (void)p;
    (void)user;
    memset(wiped, 0xA5, sizeof *wiped);
    wiped->progress = NULL;
    return 0;
}

static void config_is_read_once(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = resized_crop(&scene.view, 60, 100, 40, 52, 70, 91);
    for (size_t k = 0; k < RUN_COUNT; ++k) {
        evoreg_config c = run_config(k, 256, 256, 70, 91);
        c.budget = 200;
        const evoreg_result plain = register_ok(&scene.view, &tmpl.view, &c);
        evoreg_config changing = c;
        changing.progress = wipe_config;
        wiped = &changing;
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &changing);
        assert_same_result(&r, &plain);
    }
    image_free(&tmpl);
    image_free(&scene);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pixel_budget_bounds_every_method),
        cmocka_unit_test(evaluation_budget_bounds_full_resolution_work),
        cmocka_unit_test(repeated_poses_are_not_compared_again),
        cmocka_unit_test(first_callback_stops_before_any_work),
        cmocka_unit_test(budget_one_bounds_all_work),
        cmocka_unit_test(stops_at_each_step_of_a_proof),
        cmocka_unit_test(config_is_read_once),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
