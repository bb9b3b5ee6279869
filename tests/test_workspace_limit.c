/* A registration within a workspace limit (evoreg_config's workspace_limit):
 * the workspace it asks for is at most the limit, and its results are the
 * default's bit for bit, on the paper's case, on resized crops with every
 * method and pre-processing, at limits from the smallest that fits to the
 * default's size; a limit below what cannot be streamed is refused. Both
 * builds run it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#define EVOREG_STATIC_LINKING_ONLY /* EVOREG_STATE_BYTES */
#include "../include/evoreg.h"
#include "support.h"

static size_t workspace_for(const evoreg_config *c, const evoreg_image *scene,
                            const evoreg_image *tmpl) {
    size_t n = 0;
    assert_ok(evoreg_workspace_size(c, scene->width, scene->height, tmpl->width, tmpl->height, &n));
    return n;
}

/* Every field of the result, the verdict's included. */
static void assert_identical(const evoreg_result *a, const evoreg_result *b) {
    assert_same_result(a, b);
    assert_int_equal(a->fw, b->fw);
    assert_int_equal(a->fh, b->fh);
    assert_int_equal(a->preprocess_pixel_comparisons, b->preprocess_pixel_comparisons);
    assert_memory_equal(&a->score, &b->score, sizeof a->score);
    assert_memory_equal(&a->rival_score, &b->rival_score, sizeof a->rival_score);
    assert_int_equal(a->settled, b->settled);
    assert_int_equal(a->reliable, b->reliable);
    assert_int_equal(a->saturated, b->saturated);
}

/* The smallest limit that fits, found by bisection over the status. */
static uint64_t smallest_limit(evoreg_config c, const evoreg_image *scene,
                               const evoreg_image *tmpl) {
    uint64_t lo = 1, hi = workspace_for(&c, scene, tmpl);
    c.workspace_limit = lo;
    size_t n;
    if (evoreg_workspace_size(&c, scene->width, scene->height, tmpl->width, tmpl->height, &n) ==
        EVOREG_OK)
        return lo;
    while (hi - lo > 1) {
        const uint64_t mid = lo + (hi - lo) / 2;
        c.workspace_limit = mid;
        const evoreg_status st =
            evoreg_workspace_size(&c, scene->width, scene->height, tmpl->width, tmpl->height, &n);
        assert_true(st == EVOREG_OK || st == EVOREG_ERR_WORKSPACE);
        if (st == EVOREG_OK)
            hi = mid;
        else
            lo = mid;
    }
    return hi;
}

/* Registers under limits from the smallest to the default's size (and a
 * few between), each with a workspace of exactly the size reported, and
 * checks each result against the default's. */
static void check_limits(const evoreg_config *base, const evoreg_image *scene,
                         const evoreg_image *tmpl, int steps) {
    evoreg_config unlimited = *base;
    unlimited.workspace_limit = 0;
    const evoreg_result want = register_ok(scene, tmpl, &unlimited);
    const size_t full = workspace_for(&unlimited, scene, tmpl);
    const uint64_t least = smallest_limit(*base, scene, tmpl);
    /* A limit that holds everything plans what the default does. */
    evoreg_config roomy = *base;
    roomy.workspace_limit = UINT64_MAX;
    assert_true(workspace_for(&roomy, scene, tmpl) <= full);
    for (int k = 0; k <= steps; ++k) {
        evoreg_config c = *base;
        c.workspace_limit = least + (full - least) * (uint64_t)k * (uint64_t)k /
                                        ((uint64_t)steps * (uint64_t)steps);
        const size_t n = workspace_for(&c, scene, tmpl);
        assert_true(n <= c.workspace_limit);
        const evoreg_result got = register_ok(scene, tmpl, &c);
        assert_identical(&got, &want);
    }
}

static void paper_case_fits_16_kb(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = paper_template(&scene.view);
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, tmpl.view.width, tmpl.view.height));
    c.x_min = c.y_min = 0;
    c.x_max = c.y_max = 255;
    c.s_min = EVOREG_REAL(0.2);
    c.s_max = EVOREG_REAL(1.5);
    c.objective = EVOREG_OBJECTIVE_SSD; /* the paper's (ZNCC adds its rows) */
    const evoreg_result want = register_ok(&scene.view, &tmpl.view, &c);
    c.workspace_limit = 16384 + EVOREG_STATE_BYTES; /* 16 KB for the search */
    assert_true(workspace_for(&c, &scene.view, &tmpl.view) <= 16384 + EVOREG_STATE_BYTES);
    const evoreg_result got = register_ok(&scene.view, &tmpl.view, &c);
    assert_identical(&got, &want);
    evoreg_config unlimited = c;
    unlimited.workspace_limit = 0;
    print_message("paper case: default workspace %zu bytes, smallest limit %llu\n",
                  workspace_for(&unlimited, &scene.view, &tmpl.view),
                  (unsigned long long)smallest_limit(c, &scene.view, &tmpl.view));
    check_limits(&c, &scene.view, &tmpl.view, 4);
    image_free(&tmpl);
    image_free(&scene);
}

/* A template nearly as large as the scene: its largest sizes are scanned
 * again several levels below their home (pyramid_search.cpp,
 * placed_level_of()), where the cache under a limit must have room for
 * them too. */
static void scene_sized_template_matches_the_default(void **state) {
    (void)state;
    test_image scene = image_load("kinds/256/grass.png");
    const evoreg_image tmpl = {scene.view.pixels + 5 * scene.view.stride + 8, 240, 245,
                               scene.view.stride};
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, 240, 245));
    check_limits(&c, &scene.view, &tmpl, 3);
    image_free(&scene);
}

/* Crops of a photo at scales 0.6..3, bounds that reach past the scene on
 * every side, every method with each of its pre-processings. */
static void every_method_matches_the_default(void **state) {
    (void)state;
    test_image scene = image_load("coins.png");
    uint64_t rng = 11;
    static const struct {
        evoreg_method method;
        evoreg_preprocess preprocess;
    } runs[] = {
        {EVOREG_METHOD_AUTO, EVOREG_PREPROCESS_PYRAMID},
        {EVOREG_METHOD_SIMPLEX, EVOREG_PREPROCESS_PYRAMID},
        {EVOREG_METHOD_SIMPLEX, EVOREG_PREPROCESS_GRID},
        {EVOREG_METHOD_SIMPLEX, EVOREG_PREPROCESS_NONE},
        {EVOREG_METHOD_ANNEALING, EVOREG_PREPROCESS_PYRAMID},
        {EVOREG_METHOD_GENETIC, EVOREG_PREPROCESS_NONE},
        {EVOREG_METHOD_SWARM, EVOREG_PREPROCESS_PYRAMID},
    };
    for (size_t k = 0; k < sizeof runs / sizeof runs[0]; ++k) {
        const int32_t w = test_rand_range(&rng, 20, 90), h = test_rand_range(&rng, 20, 90);
        const int32_t x = test_rand_range(&rng, 0, 256 - w), y = test_rand_range(&rng, 0, 256 - h);
        const int32_t f100 = test_rand_range(&rng, 60, 300);
        const int32_t tw = (w * f100 + 50) / 100, th = (h * f100 + 50) / 100;
        test_image tmpl = {malloc((size_t)tw * (size_t)th), {0}};
        tmpl.view = (evoreg_image){tmpl.pixels, tw, th, (size_t)tw};
        const evoreg_image crop = {scene.view.pixels + (size_t)y * scene.view.stride + (size_t)x, w,
                                   h, scene.view.stride};
        assert_ok(evoreg_resample(&crop, tmpl.pixels, tw, th, (size_t)tw));
        evoreg_config c;
        assert_ok(evoreg_config_init(&c, 256, 256, tw, th));
        c.method = runs[k].method;
        c.preprocess = runs[k].preprocess;
        c.budget = 300;
        c.x_min = c.y_min = -12;
        c.x_max = c.y_max = 250;
        check_limits(&c, &scene.view, &tmpl.view, 3);
        image_free(&tmpl);
    }
    image_free(&scene);
}

/* A single evaluation of a footprint larger than the limited cache. */
static void evaluate_streams_large_footprints(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    test_image tmpl = paper_template(&scene.view);
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, tmpl.view.width, tmpl.view.height));
    c.s_max = EVOREG_REAL(1.5);
    const evoreg_pose poses[] = {{109, 117, EVOREG_REAL(0.5)}, {-40, 100, EVOREG_REAL(1.5)},
                                 {200, 190, EVOREG_REAL(1.2)}, {3, 4, EVOREG_REAL(0.9)}};
    for (size_t k = 0; k < sizeof poses / sizeof poses[0]; ++k) {
        evoreg_evaluation want, got;
        size_t n = workspace_for(&c, &scene.view, &tmpl.view);
        void *ws = malloc(n);
        assert_ok(evoreg_evaluate(&scene.view, &tmpl.view, &c, poses[k], ws, n, &want));
        free(ws);
        evoreg_config l = c; /* the same workspace as its registration: no pyramid */
        l.method = EVOREG_METHOD_SIMPLEX;
        l.preprocess = EVOREG_PREPROCESS_NONE;
        l.workspace_limit = 8192 + EVOREG_STATE_BYTES;
        n = workspace_for(&l, &scene.view, &tmpl.view);
        assert_true(n <= 8192 + EVOREG_STATE_BYTES);
        ws = malloc(n);
        assert_ok(evoreg_evaluate(&scene.view, &tmpl.view, &l, poses[k], ws, n, &got));
        free(ws);
        assert_memory_equal(&got.error, &want.error, sizeof want.error);
        assert_int_equal(got.n_in, want.n_in);
        assert_int_equal(got.n_out, want.n_out);
    }
    image_free(&tmpl);
    image_free(&scene);
}

/* Below the irreducible part: EVOREG_ERR_WORKSPACE, from the size query and
 * from a registration given that little; the exhaustive method streams
 * nothing, so its own default size is its least. */
static void too_small_a_limit_is_refused(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = paper_template(&scene.view);
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, tmpl.view.width, tmpl.view.height));
    const uint64_t least = smallest_limit(c, &scene.view, &tmpl.view);
    assert_true(least > 1);
    c.workspace_limit = least - 1;
    size_t n = 12345;
    assert_int_equal(evoreg_workspace_size(&c, 256, 256, tmpl.view.width, tmpl.view.height, &n),
                     EVOREG_ERR_WORKSPACE);
    assert_int_equal(n, 12345);
    void *ws = malloc(least);
    evoreg_result r;
    assert_int_equal(evoreg_register(&scene.view, &tmpl.view, &c, ws, least - 1, &r),
                     EVOREG_ERR_WORKSPACE);
    /* The size it reports is what it needs: one byte less is refused. */
    c.workspace_limit = least;
    n = workspace_for(&c, &scene.view, &tmpl.view);
    assert_int_equal(evoreg_register(&scene.view, &tmpl.view, &c, ws, n - 1, &r),
                     EVOREG_ERR_WORKSPACE);
    free(ws);
    c.method = EVOREG_METHOD_EXHAUSTIVE;
    c.workspace_limit = 0;
    const size_t full = workspace_for(&c, &scene.view, &tmpl.view);
    c.workspace_limit = full;
    assert_int_equal(workspace_for(&c, &scene.view, &tmpl.view), full);
    c.workspace_limit = full - 1;
    assert_int_equal(evoreg_workspace_size(&c, 256, 256, tmpl.view.width, tmpl.view.height, &n),
                     EVOREG_ERR_WORKSPACE);
    image_free(&tmpl);
    image_free(&scene);
}

/* Every limit from the smallest to past the default's size, in fine steps:
 * each is planned within itself (evoreg_workspace_size() only, no run), a
 * limit that fits stays fitting above; a few of them are registered and
 * match the default. Cases whose plans keep the cache's whole pool and
 * still stream a level of one image (a scene much larger than the
 * footprints; a template level larger than the pool, one cache slot), a
 * template of one pixel, whose scans compare single pixels, and one of
 * 4 x 4 px scaled up to 16 times, which has fewer levels than the scene. */
static void every_limit_between_is_planned_within_it(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    static const struct {
        int32_t x, y, w, h;
        int32_t s_max_tenths; /* 0: the default */
        uint32_t cache_slots;
    } cases[] = {
        {100, 80, 40, 40, 0, 4},
        {60, 30, 64, 64, 5, 1},
        {20, 90, 48, 36, 10, 1},
        {120, 130, 1, 1, 10, 4},
        {100, 100, 4, 4, 160, 4}, /* up to 64 x 64: more scene levels than template levels */
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        const evoreg_image tmpl = {scene.view.pixels + (size_t)cases[k].y * scene.view.stride +
                                       (size_t)cases[k].x,
                                   cases[k].w, cases[k].h, scene.view.stride};
        evoreg_config c;
        assert_ok(evoreg_config_init(&c, 256, 256, tmpl.width, tmpl.height));
        if (cases[k].s_max_tenths != 0) {
            c.s_max = EVOREG_REAL(0.1) * cases[k].s_max_tenths;
            if (c.s_min > c.s_max) c.s_min = c.s_max;
        }
        c.cache_slots = cases[k].cache_slots;
        c.budget = 200;
        const size_t full = workspace_for(&c, &scene.view, &tmpl);
        const uint64_t least = smallest_limit(c, &scene.view, &tmpl);
        assert_true(least <= full);
        const uint64_t step = (full - least) / 1500 > 16 ? (full - least) / 1500 : 16;
        for (uint64_t limit = least; limit <= full + 64; limit += step) {
            c.workspace_limit = limit;
            size_t n = 0;
            assert_ok(evoreg_workspace_size(&c, 256, 256, tmpl.width, tmpl.height, &n));
            assert_true(n <= limit);
        }
        c.workspace_limit = 0;
        check_limits(&c, &scene.view, &tmpl, 2);
    }
    image_free(&scene);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_case_fits_16_kb),
        cmocka_unit_test(every_method_matches_the_default),
        cmocka_unit_test(scene_sized_template_matches_the_default),
        cmocka_unit_test(evaluate_streams_large_footprints),
        cmocka_unit_test(too_small_a_limit_is_refused),
        cmocka_unit_test(every_limit_between_is_planned_within_it),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
