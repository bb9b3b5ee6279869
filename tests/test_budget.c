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

#include "../include/evoreg.h"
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
                    }
                    if (p == EVOREG_PREPROCESS_GRID && m != EVOREG_METHOD_SIMPLEX) continue;
                    if (m == EVOREG_METHOD_AUTO && p != EVOREG_PREPROCESS_PYRAMID) continue;
                    c.pixel_budget = budgets[b];
                    uint64_t pixels;
                    const evoreg_result r = counted(&scene.view, tmpl, &c, &pixels);
                    assert_true(pixels <= r.pixel_comparisons);
                    if (c.pixel_budget != 0) assert_true(r.pixel_comparisons <= c.pixel_budget);
                    assert_true(r.evaluations <= c.budget);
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

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pixel_budget_bounds_every_method),
        cmocka_unit_test(evaluation_budget_bounds_full_resolution_work),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
