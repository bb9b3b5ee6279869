/* The exhaustive reference method: it finds the truth, counts its cost
 * honestly, respects the budget and is deterministic. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "../include/evoreg.h"
#include "support.h"

/* The paper case, bounds narrowed around the truth to keep the test fast:
 * x, y within 12 px and s in [0.3, 0.75], every grid point visited. */
static evoreg_config paper_config(void) {
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 256, 256, 170, 138));
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.x_min = PAPER_X - 12, cfg.x_max = PAPER_X + 12;
    cfg.y_min = PAPER_Y - 12, cfg.y_max = PAPER_Y + 12;
    cfg.s_min = EVOREG_REAL(0.3), cfg.s_max = EVOREG_REAL(0.75);
    cfg.budget = UINT32_MAX;
    return cfg;
}

static void finds_paper_truth(const char *image) {
    test_image scene = image_load(image);
    test_image tmpl = paper_template(&scene.view);
    evoreg_config cfg = paper_config();
    evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
    const evoreg_pose truth = {PAPER_X, PAPER_Y, PAPER_S};
    evoreg_real d;
    assert_ok(evoreg_distance(170, 138, r.pose, truth, &d));
    assert_true(EVOREG_REAL_TO_DOUBLE(d) < 1.0);
    assert_int_equal(r.stop, EVOREG_STOP_COMPLETE);
    assert_int_equal(r.fw, 85);
    assert_int_equal(r.fh, 69);
    /* 25 x 25 positions times the distinct footprints of 46 grid scales. */
    assert_int_equal(r.evaluations % (25 * 25), 0);
    assert_true(r.evaluations <= 25 * 25 * 46);
    assert_true(r.evaluations >= 25 * 25 * 40);
    image_free(&tmpl);
    image_free(&scene);
}

static void paper_case_astronaut(void **state) {
    (void)state;
    finds_paper_truth("astronaut.png");
}

static void paper_case_camera(void **state) {
    (void)state;
    finds_paper_truth("camera.png");
}

/* A crop of a random scene at scale 1 is found exactly, with error 0, and
 * the cost is every grid point times its footprint area. */
static void exact_crop_and_cost(void **state) {
    (void)state;
    test_image scene = image_random(40, 30, 43, 11);
    uint8_t crop[9 * 7];
    for (int j = 0; j < 7; ++j) memcpy(crop + j * 9, scene.pixels + (size_t)(13 + j) * 43 + 21, 9);
    const evoreg_image tmpl = {crop, 9, 7, 9};
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 40, 30, 9, 7));
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.s_min = EVOREG_REAL(1.0), cfg.s_max = EVOREG_REAL(1.0);
    cfg.budget = UINT32_MAX;
    evoreg_result r = register_ok(&scene.view, &tmpl, &cfg);
    assert_int_equal(r.pose.x, 21);
    assert_int_equal(r.pose.y, 13);
    assert_error_near(r.error, 0.0, 0.0);
    assert_int_equal(r.evaluations, (40 - 9 + 1) * (30 - 7 + 1));
    assert_int_equal(r.pixel_comparisons, (uint64_t)r.evaluations * 9 * 7);

    /* A stride of 4 visits every 4th position from x_min, y_min. */
    cfg.grid_stride = 4;
    cfg.x_min = 1, cfg.y_min = 1;
    r = register_ok(&scene.view, &tmpl, &cfg);
    assert_int_equal(r.evaluations, 8 * 6); /* x: 1, 5, ..., 29; y: 1, 5, ..., 21 */
    assert_int_equal(r.pose.x, 21);         /* on the grid: 21 = 1 + 5 * 4 */
    assert_int_equal(r.pose.y, 13);
    image_free(&scene);
}

/* Scales whose footprint repeats are skipped: on a 3x3 template the grid
 * 1.0, 1.01, ..., 1.3 has only the footprints 3x3 and 4x4. */
static void repeated_footprints_skipped(void **state) {
    (void)state;
    test_image scene = image_random(12, 12, 12, 3);
    test_image tmpl = image_random(3, 3, 3, 4);
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 12, 12, 3, 3));
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.s_min = EVOREG_REAL(1.0), cfg.s_max = EVOREG_REAL(1.3);
    cfg.x_min = 0, cfg.x_max = 4, cfg.y_min = 0, cfg.y_max = 4;
    cfg.budget = UINT32_MAX;
    evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_int_equal(r.evaluations, 2 * 25);
    assert_int_equal(r.pixel_comparisons, 25 * 9 + 25 * 16);
    image_free(&scene);
    image_free(&tmpl);
}

static void budget_is_respected(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = paper_template(&scene.view);
    evoreg_config cfg = paper_config();
    const uint32_t budgets[] = {1, 2, 3, 10, 999, 1000, 1001};
    for (size_t k = 0; k < sizeof budgets / sizeof budgets[0]; ++k) {
        cfg.budget = budgets[k];
        evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
        assert_int_equal(r.evaluations, budgets[k]);
        assert_int_equal(r.stop, EVOREG_STOP_BUDGET);
        /* 625 positions at s = 0.3 (51x41), then s = 0.31 (53x43). */
        uint64_t first = budgets[k] < 625 ? budgets[k] : 625;
        assert_int_equal(r.pixel_comparisons, first * 51 * 41 + (budgets[k] - first) * 53 * 43);
    }
    image_free(&tmpl);
    image_free(&scene);
}

static void deterministic(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    test_image tmpl = paper_template(&scene.view);
    evoreg_config cfg = paper_config();
    cfg.grid_stride = 3;
    evoreg_result a = register_ok(&scene.view, &tmpl.view, &cfg);
    cfg.cache_slots = 1; /* the cache changes the cost, never the answer */
    evoreg_result b = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_same_result(&a, &b);
    image_free(&tmpl);
    image_free(&scene);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_case_astronaut),
        cmocka_unit_test(paper_case_camera),
        cmocka_unit_test(exact_crop_and_cost),
        cmocka_unit_test(repeated_footprints_skipped),
        cmocka_unit_test(budget_is_respected),
        cmocka_unit_test(deterministic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
