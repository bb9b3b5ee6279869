/* The API's contract: names and versions, defaults, workspace sizing, a
 * specific status for every bad input the header lists, with nothing
 * written, and the progress a callback is shown (its best pose's angle). */
/* The header's static-linking section: the workspace sizing macros, the
 * limits table, the config's smallest size and the methods' traits. */
#define EVOREG_STATIC_LINKING_ONLY
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "../include/evoreg.h"
#include "support.h"

#define SENTINEL 0xA5

static int untouched(const void *p, size_t n) {
    const uint8_t *b = p;
    for (size_t k = 0; k < n; ++k)
        if (b[k] != SENTINEL) return 0;
    return 1;
}

/* A small valid case that every negative test breaks in one place. */
typedef struct fixture {
    test_image scene, tmpl;
    evoreg_config cfg;
    size_t ws_size;
    void *ws;
} fixture;

static int setup(void **state) {
    fixture *f = calloc(1, sizeof *f);
    f->scene = image_random(48, 40, 50, 1);
    f->tmpl = image_random(16, 12, 16, 2);
    assert_ok(evoreg_config_init(&f->cfg, 48, 40, 16, 12));
    assert_ok(evoreg_workspace_size(&f->cfg, 48, 40, 16, 12, &f->ws_size));
    f->ws = malloc(f->ws_size);
    *state = f;
    return 0;
}

static int teardown(void **state) {
    fixture *f = *state;
    image_free(&f->scene);
    image_free(&f->tmpl);
    free(f->ws);
    free(f);
    return 0;
}

/* Both calls that take images, with one broken input each. */
static void expect_status(fixture *f, const evoreg_image *scene, const evoreg_image *tmpl,
                          const evoreg_config *cfg, void *ws, size_t ws_size,
                          evoreg_status expected) {
    evoreg_result r;
    memset(&r, SENTINEL, sizeof r);
    assert_int_equal(evoreg_register(scene, tmpl, cfg, ws, ws_size, &r), expected);
    assert_true(untouched(&r, sizeof r));
    evoreg_evaluation e;
    memset(&e, SENTINEL, sizeof e);
    evoreg_pose p = {1, 1, f->cfg.s_min};
    assert_int_equal(evoreg_evaluate(scene, tmpl, cfg, p, ws, ws_size, &e), expected);
    assert_true(untouched(&e, sizeof e));
}

static void names_and_version(void **state) {
    (void)state;
    assert_int_equal(evoreg_version(), EVOREG_VERSION_NUMBER);
    assert_string_equal(evoreg_status_string(EVOREG_OK), "ok");
    assert_string_equal(evoreg_status_string(EVOREG_ERR_WORKSPACE), "the workspace is too small");
    assert_string_equal(evoreg_status_string((evoreg_status)999), "unknown status");
    assert_string_equal(evoreg_method_name(EVOREG_METHOD_EXHAUSTIVE), "exhaustive");
    assert_string_equal(evoreg_method_name(EVOREG_METHOD_SIMPLEX), "simplex");
    assert_string_equal(evoreg_method_name(EVOREG_METHOD_ANNEALING), "annealing");
    assert_string_equal(evoreg_method_name(EVOREG_METHOD_GENETIC), "genetic");
    assert_string_equal(evoreg_method_name(EVOREG_METHOD_SWARM), "swarm");
    assert_string_equal(evoreg_stop_string(EVOREG_STOP_CALLBACK), "the progress callback asked to stop");
    assert_null(evoreg_method_name((evoreg_method)999));
    assert_string_equal(evoreg_stop_string((evoreg_stop)999), "unknown stop reason");
    /* Every listed status has its own text. */
    for (int a = 0; a < EVOREG_STATUS_COUNT_; ++a)
        for (int b = a + 1; b < EVOREG_STATUS_COUNT_; ++b)
            assert_string_not_equal(evoreg_status_string((evoreg_status)a),
                                    evoreg_status_string((evoreg_status)b));
    assert_string_equal(evoreg_method_name(EVOREG_METHOD_AUTO), "auto");
    /* Every listed stop reason, and every method, has its own text. */
    for (int a = 0; a < EVOREG_STOP_COUNT_; ++a) {
        assert_string_not_equal(evoreg_stop_string((evoreg_stop)a), "unknown stop reason");
        for (int b = a + 1; b < EVOREG_STOP_COUNT_; ++b)
            assert_string_not_equal(evoreg_stop_string((evoreg_stop)a), evoreg_stop_string((evoreg_stop)b));
    }
    for (int a = 0; a < EVOREG_METHOD_COUNT_; ++a) {
        assert_non_null(evoreg_method_name((evoreg_method)a));
        for (int b = a + 1; b < EVOREG_METHOD_COUNT_; ++b)
            assert_string_not_equal(evoreg_method_name((evoreg_method)a), evoreg_method_name((evoreg_method)b));
    }
}

static void config_defaults(void **state) {
    (void)state;
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, 170, 138));
    assert_int_equal(c.method, EVOREG_METHOD_AUTO);
    assert_int_equal(c.preprocess, EVOREG_PREPROCESS_PYRAMID);
    assert_int_equal(c.pyramid.min_side, 6);
    assert_int_equal(c.pyramid.candidates, 4);
    assert_int_equal(c.pixel_budget, 4096u * 256u * 256u);
    assert_int_equal(c.simplex.preprocess_factor, 4); /* 138 / 16, at most 4 */
    assert_int_equal(c.simplex.starts, 4);
    assert_int_equal(c.annealing.restart, EVOREG_RESTART_FRESH);
    assert_int_equal(c.genetic.population, 0);
    assert_int_equal(c.genetic.crossovers, 10);
    assert_int_equal(c.genetic.mutations, 20);
    assert_real_near(c.genetic.q, 0.6, 1e-7);
    assert_int_equal(c.genetic.shape, 3);
    assert_int_equal(c.swarm.neighbours, 3);
    assert_real_near(c.swarm.inertia, 0.99, 1e-7);  /* the paper's preset */
    assert_real_near(c.swarm.c_personal, 0.01, 1e-7);
    assert_real_near(c.swarm.c_neighbour, 0.01, 1e-7);
    assert_int_equal(c.swarm.random_factors, 0);
    assert_null(c.progress);
    assert_ok(evoreg_swarm_set_preset(&c.swarm, EVOREG_SWARM_CONSTRICTION));
    assert_real_near(c.swarm.inertia, 0.7298, 1e-7);
    assert_real_near(c.swarm.c_personal, 1.49618, 1e-6);
    assert_int_equal(c.swarm.random_factors, 1);
    assert_int_equal(evoreg_swarm_set_preset(&c.swarm, (evoreg_swarm_preset)9), EVOREG_ERR_CONFIG);
    assert_int_equal(evoreg_swarm_set_preset(NULL, EVOREG_SWARM_PAPER), EVOREG_ERR_NULL);
    assert_int_equal(c.budget, 0); /* the library's: 1000 without an angle range */
    assert_real_near(c.penalty, 1000.0, 0.0);
    assert_real_near(c.s_min, 8.0 / 138.0, 1e-7);      /* short side 8 px */
    assert_real_near(c.s_max, 256.0 / 170.0, 1e-6);    /* fits the scene */
    assert_int_equal(c.x_min, 0);
    assert_int_equal(c.x_max, 256 - 10);          /* 170 * 8/138 = 9.86 -> 10 */
    assert_int_equal(c.y_max, 256 - 8);
    assert_int_equal(c.cache_slots, 4);
    assert_int_equal(c.grid_stride, 1);
    /* Tiny templates keep scale 1. */
    assert_ok(evoreg_config_init(&c, 20, 20, 4, 6));
    assert_real_near(c.s_min, 1.0, 0.0);
    assert_real_near(c.s_max, 20.0 / 6.0, 1e-6);
    /* A template that never fits. */
    memset(&c, SENTINEL, sizeof c);
    assert_int_equal(evoreg_config_init(&c, 20, 20, 100, 300), EVOREG_ERR_NO_FIT);
    assert_int_equal(evoreg_config_init(&c, 0, 20, 4, 4), EVOREG_ERR_IMAGE_SIZE);
    assert_int_equal(evoreg_config_init(&c, 20, 20, 4, EVOREG_MAX_DIMENSION + 1), EVOREG_ERR_TOO_LARGE);
    assert_int_equal(evoreg_config_init(NULL, 20, 20, 4, 4), EVOREG_ERR_NULL);
    assert_true(untouched(&c, sizeof c));
}

/* The macros are integer constant expressions, equal to the function. */
static uint8_t static_workspace[EVOREG_WORKSPACE_SIZE(
    EVOREG_CACHE_BYTES(255, 207, 4),
    EVOREG_PYRAMID_BYTES(256, 256, 170, 138, 255, 207, 4) + EVOREG_ZNCC_BYTES(256))];

static void workspace_macro_matches_function(void **state) {
    (void)state;
    static const int32_t cases[][5] = {
        /* scene w, h, template w, h, cache slots */
        {256, 256, 170, 138, 4}, {256, 256, 170, 138, 1}, {48, 40, 16, 12, 7},
        {31, 7, 3, 5, 2},        {100, 100, 1, 1, 1},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k)
        for (int m = 0; m < 2 * EVOREG_METHOD_COUNT_; ++m) {
            const int32_t sw = cases[k][0], sh = cases[k][1], tw = cases[k][2], th = cases[k][3];
            evoreg_config c;
            assert_ok(evoreg_config_init(&c, sw, sh, tw, th));
            /* Each method with each objective (the default, ZNCC, first). */
            if (m >= EVOREG_METHOD_COUNT_) c.objective = EVOREG_OBJECTIVE_SSD;
            c.method = (evoreg_method)(m % EVOREG_METHOD_COUNT_);
            c.cache_slots = (uint32_t)cases[k][4];
            c.genetic.population = k == 2 ? 33 : 0; /* 0: derived from the budget, 100 */
            c.swarm.size = 17;
            int32_t fw, fh;
            assert_ok(evoreg_footprint(tw, th, c.s_max, &fw, &fh));
            /* Every method but exhaustive runs the pyramid by default; the
             * simplex's grid is tried on every other case. */
            size_t scratch = 0;
            const uint32_t f = c.simplex.preprocess_factor;
            if (c.method == EVOREG_METHOD_SIMPLEX && k % 2 == 1) c.preprocess = EVOREG_PREPROCESS_GRID;
            if (c.method != EVOREG_METHOD_EXHAUSTIVE)
                scratch = c.preprocess == EVOREG_PREPROCESS_GRID
                              ? EVOREG_PREPROCESS_BYTES(sw, sh, tw, th, f)
                              : EVOREG_PYRAMID_BYTES(sw, sh, tw, th, fw, fh, c.pyramid.candidates) +
                                    (c.objective == EVOREG_OBJECTIVE_ZNCC ? EVOREG_ZNCC_BYTES(sw) : 0);
            if (c.method == EVOREG_METHOD_GENETIC)
                scratch += EVOREG_POPULATION_BYTES(k == 2 ? 33 : 80); /* budget 1000 / 10, at most 80 */
            if (c.method == EVOREG_METHOD_SWARM) scratch += EVOREG_POPULATION_BYTES(17);
            if (c.method == EVOREG_METHOD_EXHAUSTIVE)
                scratch = c.objective == EVOREG_OBJECTIVE_ZNCC
                              ? EVOREG_EXHAUSTIVE_ZNCC_BYTES(EVOREG_EXHAUSTIVE_COVER(sw, c.x_min, c.x_max, fw),
                                                             EVOREG_EXHAUSTIVE_COVER(sh, c.y_min, c.y_max, fh))
                              : EVOREG_EXHAUSTIVE_BYTES(EVOREG_EXHAUSTIVE_COVER(sw, c.x_min, c.x_max, fw),
                                                        EVOREG_EXHAUSTIVE_COVER(sh, c.y_min, c.y_max, fh));
            size_t n;
            assert_ok(evoreg_workspace_size(&c, sw, sh, tw, th, &n));
            assert_int_equal(n, EVOREG_WORKSPACE_SIZE(EVOREG_CACHE_BYTES(fw, fh, c.cache_slots), scratch));
        }
    /* The paper case at the benchmark's s_max = 1.5 fits the static buffer. */
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, 170, 138));
    c.s_min = EVOREG_REAL(0.2);
    c.s_max = EVOREG_REAL(1.5);
    size_t n;
    assert_ok(evoreg_workspace_size(&c, 256, 256, 170, 138, &n));
    assert_int_equal(n, sizeof static_workspace);
}

/* The reported size counts the worst alignment: it is enough at every
 * address, and one byte less fails at an address 1 past a 16-byte boundary
 * (15 bytes of slack); 16 bytes less fails everywhere. */
static void workspace_exact_and_one_short(void **state) {
    fixture *f = *state;
    uint8_t *big = malloc(f->ws_size + 32);
    evoreg_result r;
    for (size_t offset = 0; offset < 16; ++offset) {
        assert_ok(evoreg_register(&f->scene.view, &f->tmpl.view, &f->cfg, big + offset,
                                  f->ws_size, &r));
        expect_status(f, &f->scene.view, &f->tmpl.view, &f->cfg, big + offset,
                      f->ws_size - 16, EVOREG_ERR_WORKSPACE);
    }
    uint8_t *worst = big;
    while ((uintptr_t)worst % 16 != 1) ++worst;
    expect_status(f, &f->scene.view, &f->tmpl.view, &f->cfg, worst, f->ws_size - 1,
                  EVOREG_ERR_WORKSPACE);
    expect_status(f, &f->scene.view, &f->tmpl.view, &f->cfg, f->ws, 0, EVOREG_ERR_WORKSPACE);
    expect_status(f, &f->scene.view, &f->tmpl.view, &f->cfg, NULL, f->ws_size, EVOREG_ERR_NULL);
    free(big);
}

static void bad_images(void **state) {
    fixture *f = *state;
    const evoreg_image good = f->scene.view;
    evoreg_image bad;
    expect_status(f, NULL, &f->tmpl.view, &f->cfg, f->ws, f->ws_size, EVOREG_ERR_NULL);
    expect_status(f, &good, NULL, &f->cfg, f->ws, f->ws_size, EVOREG_ERR_NULL);
    bad = good, bad.pixels = NULL;
    expect_status(f, &bad, &f->tmpl.view, &f->cfg, f->ws, f->ws_size, EVOREG_ERR_NULL);
    bad = good, bad.width = 0;
    expect_status(f, &bad, &f->tmpl.view, &f->cfg, f->ws, f->ws_size, EVOREG_ERR_IMAGE_SIZE);
    bad = good, bad.height = -3;
    expect_status(f, &bad, &f->tmpl.view, &f->cfg, f->ws, f->ws_size, EVOREG_ERR_IMAGE_SIZE);
    bad = f->tmpl.view, bad.width = -1;
    expect_status(f, &good, &bad, &f->cfg, f->ws, f->ws_size, EVOREG_ERR_IMAGE_SIZE);
    bad = good, bad.stride = (size_t)good.width - 1;
    expect_status(f, &bad, &f->tmpl.view, &f->cfg, f->ws, f->ws_size, EVOREG_ERR_STRIDE);
    bad = good, bad.width = EVOREG_MAX_DIMENSION + 1, bad.stride = (size_t)bad.width;
    expect_status(f, &bad, &f->tmpl.view, &f->cfg, f->ws, f->ws_size, EVOREG_ERR_TOO_LARGE);
    /* stride * height overflows size_t */
    bad = good, bad.stride = SIZE_MAX / 4;
    expect_status(f, &bad, &f->tmpl.view, &f->cfg, f->ws, f->ws_size, EVOREG_ERR_TOO_LARGE);
}

static void bad_configs(void **state) {
    fixture *f = *state;
    const evoreg_image *s = &f->scene.view, *t = &f->tmpl.view;
    evoreg_config c;
    expect_status(f, s, t, NULL, f->ws, f->ws_size, EVOREG_ERR_NULL);
#define EXPECT(field_change, status)                          \
    do {                                                      \
        c = f->cfg;                                           \
        field_change;                                         \
        expect_status(f, s, t, &c, f->ws, f->ws_size, status); \
        size_t n = 12345;                                     \
        assert_int_equal(evoreg_workspace_size(&c, 48, 40, 16, 12, &n), status); \
        assert_int_equal(n, 12345);                           \
    } while (0)
    EXPECT(c.method = (evoreg_method)77, EVOREG_ERR_METHOD);
    EXPECT(c.x_min = c.x_max + 1, EVOREG_ERR_BOUNDS);
    EXPECT(c.y_max = c.y_min - 1, EVOREG_ERR_BOUNDS);
    EXPECT(c.x_min = -EVOREG_MAX_DIMENSION - 1, EVOREG_ERR_BOUNDS);
    EXPECT(c.y_max = INT32_MAX, EVOREG_ERR_BOUNDS);
    /* Each end in range, the span past EVOREG_MAX_DIMENSION. */
    EXPECT(c.x_min = -EVOREG_MAX_DIMENSION; c.x_max = 1, EVOREG_ERR_BOUNDS);
    EXPECT(c.y_min = -EVOREG_MAX_DIMENSION; c.y_max = 1, EVOREG_ERR_BOUNDS);
    EXPECT(c.s_min = EVOREG_REAL(0.0), EVOREG_ERR_SCALE);
    EXPECT(c.s_min = EVOREG_REAL(-0.5), EVOREG_ERR_SCALE);
    EXPECT(c.s_min = c.s_max + EVOREG_REAL(0.5), EVOREG_ERR_SCALE); /* inverted */
#ifndef EVOREG_FIXED_POINT /* no NaN or infinity in Q16.16 */
    EXPECT(c.s_max = NAN, EVOREG_ERR_SCALE);
#endif
#ifndef EVOREG_FIXED_POINT /* no NaN or infinity in Q16.16 */
    EXPECT(c.s_min = NAN, EVOREG_ERR_SCALE);
#endif
#ifndef EVOREG_FIXED_POINT /* no NaN or infinity in Q16.16 */
    EXPECT(c.s_max = INFINITY, EVOREG_ERR_SCALE);
#endif
#ifndef EVOREG_FIXED_POINT /* no NaN or infinity in Q16.16 */
    EXPECT(c.penalty = NAN, EVOREG_ERR_CONFIG);
#endif
    EXPECT(c.penalty = EVOREG_REAL(-1.0), EVOREG_ERR_CONFIG);
#ifndef EVOREG_FIXED_POINT /* no NaN or infinity in Q16.16 */
    EXPECT(c.penalty = INFINITY, EVOREG_ERR_CONFIG);
#endif
    /* (budget 0 is the library's choice: zero_budget_is_the_librarys_choice) */
    EXPECT(c.cache_slots = 0, EVOREG_ERR_CONFIG);
    EXPECT(c.cache_slots = 100000, EVOREG_ERR_CONFIG);
    /* The exhaustive's own settings, checked for it only. */
    EXPECT(c.method = EVOREG_METHOD_EXHAUSTIVE; c.grid_stride = 0, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_EXHAUSTIVE; c.scale_step = EVOREG_REAL(0.0), EVOREG_ERR_CONFIG);
    /* A scale grid of 2^24 points or more (checked before the footprint's fit). */
    EXPECT(c.method = EVOREG_METHOD_EXHAUSTIVE; c.s_max = EVOREG_REAL(300.0);
           c.scale_step = EVOREG_REAL(0.00001), EVOREG_ERR_CONFIG);
    /* A single scale is one point, whatever the step: even one below the
     * scale's float spacing, which adds nothing to it. */
    {
        evoreg_config one = f->cfg;
        one.method = EVOREG_METHOD_EXHAUSTIVE;
        one.s_min = one.s_max = EVOREG_REAL(1.0);
        one.scale_step = real_up(EVOREG_REAL(0.0));
        size_t n = 0;
        assert_ok(evoreg_workspace_size(&one, 48, 40, 16, 12, &n));
        one.scale_step = EVOREG_REAL(0.0);
        assert_int_equal(evoreg_workspace_size(&one, 48, 40, 16, 12, &n), EVOREG_ERR_CONFIG);
    }
#ifndef EVOREG_FIXED_POINT /* no NaN or infinity in Q16.16 */
    EXPECT(c.method = EVOREG_METHOD_EXHAUSTIVE; c.scale_step = NAN, EVOREG_ERR_CONFIG);
#endif
    EXPECT(c.method = EVOREG_METHOD_ANNEALING; c.annealing.restart = (evoreg_restart)-1, EVOREG_ERR_CONFIG);
    EXPECT(c.s_max = EVOREG_REAL(5000.0), EVOREG_ERR_TOO_LARGE);  /* footprint side > max */
    EXPECT(c.s_min = EVOREG_REAL(3.5); c.s_max = EVOREG_REAL(4.0), EVOREG_ERR_NO_FIT); /* 56 px > 48 */
    /* Too tall or too high only: the template's height against the limit
     * and against the scene's, its width within both. */
    {
        size_t n = 12345;
        c = f->cfg;
        c.s_min = EVOREG_REAL(1.0);
        c.s_max = EVOREG_REAL(40.0); /* 2 x 1000 at 40: 80 x 40000 */
        assert_int_equal(evoreg_workspace_size(&c, 100, 100, 2, 1000, &n), EVOREG_ERR_TOO_LARGE);
        c = f->cfg; /* 16 x 12 at s_min 2/3: 11 x 8, in a scene 7 px high */
        assert_int_equal(evoreg_workspace_size(&c, 48, 7, 16, 12, &n), EVOREG_ERR_NO_FIT);
        assert_int_equal(n, 12345);
    }
    /* Each method's own parameters. */
#define GRID_SIMPLEX c.method = EVOREG_METHOD_SIMPLEX; c.preprocess = EVOREG_PREPROCESS_GRID
    EXPECT(GRID_SIMPLEX; c.simplex.preprocess_factor = 0, EVOREG_ERR_CONFIG);
    EXPECT(GRID_SIMPLEX; c.simplex.preprocess_factor = 17, EVOREG_ERR_CONFIG);
    EXPECT(GRID_SIMPLEX; c.simplex.preprocess_factor = 13, EVOREG_ERR_CONFIG); /* template 12 px high */
    /* The factor against the scene's sides too, and the template's width. */
    c = f->cfg;
    c.method = EVOREG_METHOD_SIMPLEX;
    c.preprocess = EVOREG_PREPROCESS_GRID;
    c.simplex.preprocess_factor = 11;
    c.s_min = EVOREG_REAL(0.25);
    c.s_max = EVOREG_REAL(0.5);
    c.x_min = c.y_min = 0;
    c.x_max = c.y_max = 1;
    {
        size_t n = 0;
        assert_int_equal(evoreg_workspace_size(&c, 10, 40, 16, 12, &n), EVOREG_ERR_CONFIG);
        assert_int_equal(evoreg_workspace_size(&c, 40, 10, 16, 12, &n), EVOREG_ERR_CONFIG);
        assert_int_equal(evoreg_workspace_size(&c, 40, 40, 10, 12, &n), EVOREG_ERR_CONFIG);
        assert_ok(evoreg_workspace_size(&c, 40, 40, 16, 12, &n));
    }
    EXPECT(GRID_SIMPLEX; c.simplex.preprocess_scales = 0, EVOREG_ERR_CONFIG);
    EXPECT(GRID_SIMPLEX; c.simplex.starts = 0, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_SIMPLEX; c.simplex.starts = 0, EVOREG_ERR_CONFIG);
    EXPECT(GRID_SIMPLEX; c.simplex.starts = EVOREG_MAX_STARTS + 1, EVOREG_ERR_CONFIG);
#ifndef EVOREG_FIXED_POINT /* no NaN or infinity in Q16.16 */
    EXPECT(GRID_SIMPLEX; c.simplex.tolerance_s = NAN, EVOREG_ERR_CONFIG);
#endif
    /* The pre-processing: its enum read as an int, the grid for the
     * simplex only, the pyramid's own limits. */
    EXPECT(c.method = EVOREG_METHOD_SWARM; c.preprocess = (evoreg_preprocess)3, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_SWARM; c.preprocess = (evoreg_preprocess)-1, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_SWARM; c.preprocess = EVOREG_PREPROCESS_GRID, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_GENETIC; c.preprocess = EVOREG_PREPROCESS_GRID, EVOREG_ERR_CONFIG);
    EXPECT(c.pyramid.min_side = 3, EVOREG_ERR_CONFIG);
    EXPECT(c.pyramid.min_side = 65, EVOREG_ERR_CONFIG);
    EXPECT(c.pyramid.candidates = 0, EVOREG_ERR_CONFIG);
    EXPECT(c.pyramid.candidates = EVOREG_MAX_CANDIDATES + 1, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_ANNEALING; c.pyramid.candidates = 0, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_ANNEALING; c.annealing.t_start = EVOREG_REAL(-1.0), EVOREG_ERR_CONFIG);
#ifndef EVOREG_FIXED_POINT /* no NaN or infinity in Q16.16 */
    EXPECT(c.method = EVOREG_METHOD_ANNEALING; c.annealing.t_start = NAN, EVOREG_ERR_CONFIG);
#endif
    EXPECT(c.method = EVOREG_METHOD_ANNEALING; c.annealing.t_end = EVOREG_REAL(0.0), EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_ANNEALING; c.annealing.t_end = EVOREG_REAL(1.5), EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_ANNEALING; c.annealing.stall_iterations = 0, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_ANNEALING; c.annealing.restart = (evoreg_restart)5, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_ANNEALING; c.annealing.initial_step = EVOREG_REAL(0.0), EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_ANNEALING; c.simplex.tolerance_s = EVOREG_REAL(0.0), EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_GENETIC; c.genetic.population = 1, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_GENETIC; c.genetic.population = 70000, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_GENETIC; c.genetic.q = EVOREG_REAL(0.0), EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_GENETIC; c.genetic.q = EVOREG_REAL(1.0), EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_GENETIC; c.genetic.shape = 0, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_SWARM; c.swarm.size = 0, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_SWARM; c.swarm.neighbours = 0, EVOREG_ERR_CONFIG);
#ifndef EVOREG_FIXED_POINT /* no NaN or infinity in Q16.16 */
    EXPECT(c.method = EVOREG_METHOD_SWARM; c.swarm.inertia = INFINITY, EVOREG_ERR_CONFIG);
#endif
    EXPECT(c.method = EVOREG_METHOD_SWARM; c.swarm.random_factors = 2, EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_SWARM; c.swarm.initial_velocity = EVOREG_REAL(-0.1), EVOREG_ERR_CONFIG);
    EXPECT(c.method = EVOREG_METHOD_SWARM; c.swarm.tolerance_s = EVOREG_REAL(0.0), EVOREG_ERR_CONFIG);
#undef EXPECT
}

static void bad_poses(void **state) {
    fixture *f = *state;
    const evoreg_pose poses[] = {
        {0, 0, EVOREG_REAL(0.0)}, {0, 0, EVOREG_REAL(100.0)},
#ifndef EVOREG_FIXED_POINT
        {0, 0, NAN}, {0, 0, INFINITY},
#endif
        {EVOREG_MAX_DIMENSION + 1, 0, EVOREG_REAL(1.0)}, {0, INT32_MIN, EVOREG_REAL(1.0)},
    };
    for (size_t k = 0; k < sizeof poses / sizeof poses[0]; ++k) {
        evoreg_evaluation e;
        memset(&e, SENTINEL, sizeof e);
        evoreg_pose p = poses[k];
        if (p.s == EVOREG_REAL(1.0)) p.s = f->cfg.s_min;
        assert_int_equal(evoreg_evaluate(&f->scene.view, &f->tmpl.view, &f->cfg, p, f->ws,
                                         f->ws_size, &e),
                         EVOREG_ERR_POSE);
        assert_true(untouched(&e, sizeof e));
    }
    evoreg_pose p = {0, 0, f->cfg.s_min};
    assert_int_equal(evoreg_evaluate(&f->scene.view, &f->tmpl.view, &f->cfg, p, f->ws, f->ws_size, NULL),
                     EVOREG_ERR_NULL);
    assert_int_equal(evoreg_register(&f->scene.view, &f->tmpl.view, &f->cfg, f->ws, f->ws_size, NULL),
                     EVOREG_ERR_NULL);
}

static void bad_helpers(void **state) {
    (void)state;
    int32_t fw = 7, fh = 7;
    assert_int_equal(evoreg_footprint(0, 5, EVOREG_REAL(1.0), &fw, &fh), EVOREG_ERR_IMAGE_SIZE);
#ifndef EVOREG_FIXED_POINT /* no NaN or infinity in Q16.16 */
    assert_int_equal(evoreg_footprint(5, 5, NAN, &fw, &fh), EVOREG_ERR_POSE);
#endif
    assert_int_equal(evoreg_footprint(5, 5, EVOREG_REAL(-1.0), &fw, &fh), EVOREG_ERR_POSE);
    assert_int_equal(evoreg_footprint(5, 5, EVOREG_REAL(1e9), &fw, &fh), EVOREG_ERR_TOO_LARGE);
    /* Too tall only: 1 x 1000 at 40 is 40 x 40000. */
    assert_int_equal(evoreg_footprint(1, 1000, EVOREG_REAL(40.0), &fw, &fh), EVOREG_ERR_TOO_LARGE);
    assert_int_equal(evoreg_footprint(5, 5, EVOREG_REAL(1.0), NULL, &fh), EVOREG_ERR_NULL);
    assert_int_equal(fw, 7);
    assert_int_equal(fh, 7);
    evoreg_real d = EVOREG_REAL(3.0);
    evoreg_pose a = {0, 0, EVOREG_REAL(1.0)}, bad = {0, 0, EVOREG_REAL(-1.0)};
    assert_int_equal(evoreg_distance(5, 5, a, bad, &d), EVOREG_ERR_POSE);
    /* A valid first pose, the second's corner out of range. */
    const evoreg_pose far = {EVOREG_MAX_DIMENSION + 1, 0, EVOREG_REAL(1.0)};
    assert_int_equal(evoreg_distance(5, 5, a, far, &d), EVOREG_ERR_POSE);
    assert_int_equal(evoreg_distance(5, 5, far, a, &d), EVOREG_ERR_POSE);
    assert_int_equal(evoreg_distance(5, 5, a, a, NULL), EVOREG_ERR_NULL);
    assert_real_near(d, 3.0, 0.0);
    uint8_t src_px[4] = {1, 2, 3, 4}, dst[16];
    memset(dst, SENTINEL, sizeof dst);
    evoreg_image src = {src_px, 2, 2, 2};
    assert_int_equal(evoreg_resample(&src, NULL, 4, 4, 4), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_resample(&src, dst, 0, 4, 4), EVOREG_ERR_IMAGE_SIZE);
    assert_int_equal(evoreg_resample(&src, dst, 4, 4, 3), EVOREG_ERR_STRIDE);
    src.stride = 1;
    assert_int_equal(evoreg_resample(&src, dst, 4, 4, 4), EVOREG_ERR_STRIDE);
    assert_true(untouched(dst, sizeof dst));
    size_t n = 5;
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 48, 40, 16, 12));
    assert_int_equal(evoreg_workspace_size(&c, 48, 0, 16, 12, &n), EVOREG_ERR_IMAGE_SIZE);
    assert_int_equal(evoreg_workspace_size(&c, 48, 40, 16, 12, NULL), EVOREG_ERR_NULL);
    assert_int_equal(n, 5);
}

/* Whatever evoreg_config_init() fills, evoreg_workspace_size() accepts for
 * every method, over scene and template sizes from 1 to the limit in odd
 * and extreme aspect ratios; and evoreg_register() runs it, for the sizes
 * whose workspace is small enough to allocate here. */
static void defaults_always_accepted(void **state) {
    (void)state;
    static const int32_t sides[] = {1, 2, 3, 7, 8, 9, 16, 17, 31, 64, 255, 600, 800, 1023,
                                    4096, 8191, 32767};
    const size_t n = sizeof sides / sizeof sides[0];
    uint64_t seed = 5;
    size_t registered = 0, sized = 0;
    for (size_t a = 0; a < n; ++a)
        for (size_t b = 0; b < n; ++b)
            for (size_t c = 0; c < n; ++c)
                for (size_t d = 0; d < n; ++d) {
                    const int32_t sw = sides[a], sh = sides[b], tw = sides[c], th = sides[d];
                    evoreg_config cfg;
                    const evoreg_status init = evoreg_config_init(&cfg, sw, sh, tw, th);
                    if (init == EVOREG_ERR_NO_FIT) continue;
                    assert_ok(init);
                    for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
                        cfg.method = (evoreg_method)m;
                        size_t need = 0;
                        assert_ok(evoreg_workspace_size(&cfg, sw, sh, tw, th, &need));
                        ++sized;
                        /* Small cases run, each method with a small budget. */
                        if ((uint64_t)sw * (uint64_t)sh > 70000 ||
                            (uint64_t)tw * (uint64_t)th > 70000 || need > ((size_t)1 << 22) ||
                            test_rand(&seed) % 16 != 0)
                            continue;
                        test_image scene = image_random(sw, sh, (size_t)sw, (uint64_t)(a * n + b));
                        test_image tmpl = image_random(tw, th, (size_t)tw, (uint64_t)(c * n + d));
                        evoreg_config small = cfg;
                        small.budget = 30;
                        small.pixel_budget = (uint64_t)1 << 20;
                        (void)register_ok(&scene.view, &tmpl.view, &small);
                        ++registered;
                        image_free(&scene);
                        image_free(&tmpl);
                    }
                }
    assert_true(sized > 100000);
    assert_true(registered > 100);
}

/* The config's size field (evoreg.h, the ABI rule): set by
 * evoreg_config_init(), read before anything else, and no more of the
 * config read than it says (a buffer of exactly that size: ASan in make
 * sanitize would see a read past it); sizes no library takes are refused
 * by every entry point. */
static void config_size_rule(void **state) {
    fixture *f = *state;
    assert_int_equal(f->cfg.size, sizeof(evoreg_config));
    assert_true(EVOREG_CONFIG_SIZE_MIN <= sizeof(evoreg_config));
    const size_t exact = EVOREG_CONFIG_SIZE_MIN;
    /* An older caller's config: the fields this library appended since
     * (workspace_limit) are not there and take their defaults, but the
     * objective the paper's, SSD, as that caller's library computed. */
    evoreg_config as_ssd = f->cfg;
    as_ssd.objective = EVOREG_OBJECTIVE_SSD;
    size_t ssd_need = 0;
    assert_ok(evoreg_workspace_size(&as_ssd, 48, 40, 16, 12, &ssd_need));
    assert_true(ssd_need < f->ws_size); /* without ZNCC's rows */
    unsigned char *bytes = malloc(exact);
    assert_non_null(bytes);
    memcpy(bytes, &f->cfg, exact);
    const uint32_t exact_size = (uint32_t)exact;
    memcpy(bytes + offsetof(evoreg_config, size), &exact_size, sizeof exact_size);
    const evoreg_config *small = (const evoreg_config *)(void *)bytes;
    size_t need = 0;
    assert_ok(evoreg_workspace_size(small, 48, 40, 16, 12, &need));
    assert_int_equal(need, ssd_need);
    evoreg_result r;
    assert_ok(evoreg_register(&f->scene.view, &f->tmpl.view, small, f->ws, f->ws_size, &r));
    free(bytes);
    /* Nor is anything past its size read: a whole struct whose bytes past
     * the size ask for what the library would refuse or plan otherwise (a
     * 1-byte workspace limit, certify 7) registers as the defaults do, and
     * its result is written up to `reliable` only. */
    evoreg_config older = f->cfg;
    older.size = exact_size;
    older.workspace_limit = 1;
    older.certify = 7;
    need = 0;
    assert_ok(evoreg_workspace_size(&older, 48, 40, 16, 12, &need));
    assert_int_equal(need, ssd_need);
    evoreg_result full, old;
    memset(&old, 0x5a, sizeof old);
    assert_ok(evoreg_register(&f->scene.view, &f->tmpl.view, &as_ssd, f->ws, f->ws_size, &full));
    assert_ok(evoreg_register(&f->scene.view, &f->tmpl.view, &older, f->ws, f->ws_size, &old));
    assert_same_result(&old, &full);
    assert_int_equal(old.reliable, full.reliable);
    assert_int_equal(old.certified, 0x5a5a5a5a);
    const uint32_t bad[] = {0, (uint32_t)EVOREG_CONFIG_SIZE_MIN - 1, (uint32_t)sizeof(evoreg_config) + 1,
                            UINT32_MAX};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        evoreg_config c = f->cfg;
        c.size = bad[k];
        size_t n = 5;
        assert_int_equal(evoreg_workspace_size(&c, 48, 40, 16, 12, &n), EVOREG_ERR_CONFIG_SIZE);
        assert_int_equal(n, 5);
        expect_status(f, &f->scene.view, &f->tmpl.view, &c, f->ws, f->ws_size, EVOREG_ERR_CONFIG_SIZE);
    }
}

/* ---- The documented limits (EVOREG_CONFIG_LIMITS) ---------------------- */

/* The status of evoreg_workspace_size() with one field set, for the row's
 * method (the simplex with its grid). */
static evoreg_status with_value(const limit_row *row, uint32_t bits) {
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 64, 64, 32, 32));
    c.method = (evoreg_method)row->method;
    if (row->method == EVOREG_METHOD_SIMPLEX) c.preprocess = EVOREG_PREPROCESS_GRID;
    limit_only(&c, row);
    limit_set(&c, row, bits);
    size_t need;
    return evoreg_workspace_size(&c, 64, 64, 32, 32, &need);
}

/* Every row of the header's table holds: its ends (or just inside an open
 * one) accepted, just beyond them refused (test_hostile.c tries the same
 * values through every entry point and method). */
static void documented_limits_hold(void **state) {
    (void)state;
    char what[96];
    for (size_t k = 0; k < limit_row_count; ++k) {
        const limit_row *row = &limit_rows[k];
        limit_value values[LIMIT_VALUES_MAX];
        const size_t n = limit_values(row, values);
        for (size_t v = 0; v < n; ++v) {
            const evoreg_status st = with_value(row, values[v].bits);
            limit_describe(row, values[v].bits, what, sizeof what);
            if (values[v].inside && st != EVOREG_OK)
                fail_msg("%s, inside the documented range, is refused (%d)", what, (int)st);
            if (!values[v].inside && st != limit_refusal(row))
                fail_msg("%s, outside the documented range, returns %d", what, (int)st);
        }
    }
}

/* evoreg_method_info() against what the library does with each method:
 * the pre-processings validation accepts (any, ignored, when it reads
 * none), the pyramid in the workspace, a seed that changes the run, a run
 * that proves its answer without cfg.certify; then its size rule (the
 * config's: from EVOREG_METHOD_TRAITS_SIZE_MIN to its own, no byte written
 * past it) and its errors, with nothing written. */
static int same_run(const evoreg_result *a, const evoreg_result *b) {
    return a->pose.x == b->pose.x && a->pose.y == b->pose.y && a->pose.s == b->pose.s &&
           a->error == b->error && a->evaluations == b->evaluations &&
           a->pixel_comparisons == b->pixel_comparisons;
}

static void method_info_is_what_the_library_does(void **state) {
    (void)state;
    test_image scene = image_random(48, 40, 48, 11), tmpl = image_random(16, 12, 16, 12);
    int provers = 0;
    for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
        evoreg_method_traits t;
        memset(&t, SENTINEL, sizeof t);
        t.size = sizeof t;
        assert_ok(evoreg_method_info((evoreg_method)m, &t));
        assert_int_equal(t.size, sizeof t);
        assert_true(t.pyramid <= EVOREG_PYRAMID_ALWAYS && t.random <= 1 && t.proves <= 1);
        assert_int_equal(t.preprocessings >> 3, 0);
        evoreg_config c;
        assert_ok(evoreg_config_init(&c, 48, 40, 16, 12));
        c.method = (evoreg_method)m;
        c.budget = 60;
        size_t need[4];
        for (int p = 0; p < 4; ++p) {
            c.preprocess = (evoreg_preprocess)p;
            const int takes = t.preprocessings == 0 || (t.preprocessings >> p & 1u);
            assert_int_equal(evoreg_workspace_size(&c, 48, 40, 16, 12, &need[p]),
                             takes ? EVOREG_OK : EVOREG_ERR_CONFIG);
        }
        /* The pyramid's bytes: with cfg.preprocess pyramid only when asked. */
        int32_t fw, fh;
        assert_ok(evoreg_footprint(16, 12, c.s_max, &fw, &fh));
        const size_t pyramid = EVOREG_PYRAMID_BYTES(48, 40, 16, 12, fw, fh, c.pyramid.candidates);
        if (t.pyramid == EVOREG_PYRAMID_WHEN_ASKED)
            assert_true(need[EVOREG_PREPROCESS_PYRAMID] >= need[EVOREG_PREPROCESS_NONE] + pyramid);
        else
            assert_int_equal(need[EVOREG_PREPROCESS_PYRAMID], need[EVOREG_PREPROCESS_NONE]);
        if (t.pyramid == EVOREG_PYRAMID_ALWAYS) assert_true(need[EVOREG_PREPROCESS_NONE] >= pyramid);
        /* Two seeds: different runs exactly for a method that draws random
         * numbers (over the whole box: no pre-processing to narrow it). */
        c.preprocess = EVOREG_PREPROCESS_NONE;
        if (t.proves) c.budget = UINT32_MAX, c.pixel_budget = 0;
        const evoreg_result a = register_ok(&scene.view, &tmpl.view, &c);
        c.seed = 0x9e3779b97f4a7c15ull;
        const evoreg_result b = register_ok(&scene.view, &tmpl.view, &c);
        if ((!same_run(&a, &b)) != (int)t.random)
            fail_msg("%s: two seeds give %s runs", evoreg_method_name((evoreg_method)m),
                     t.random ? "the same" : "different");
        /* Without cfg.certify, only a prover's own complete run is certified. */
        assert_int_equal(a.certified, t.proves);
        provers += (int)t.proves;
    }
    assert_int_equal(provers, 1);
    image_free(&scene);
    image_free(&tmpl);

    /* The size rule and the errors: nothing written. */
    unsigned char buf[sizeof(evoreg_method_traits) + 8];
    evoreg_method_traits *t = (evoreg_method_traits *)(void *)buf;
    const uint32_t bad_sizes[] = {0, (uint32_t)EVOREG_METHOD_TRAITS_SIZE_MIN - 1,
                                  (uint32_t)sizeof(evoreg_method_traits) + 1};
    for (size_t k = 0; k < sizeof bad_sizes / sizeof bad_sizes[0]; ++k) {
        memset(buf, SENTINEL, sizeof buf);
        memcpy(buf, &bad_sizes[k], sizeof bad_sizes[k]);
        assert_int_equal(evoreg_method_info(EVOREG_METHOD_AUTO, t), EVOREG_ERR_CONFIG_SIZE);
        assert_true(untouched(buf + sizeof(uint32_t), sizeof buf - sizeof(uint32_t)));
    }
    const int bad_methods[] = {-1, EVOREG_METHOD_COUNT_, 77, INT32_MIN};
    for (size_t k = 0; k < sizeof bad_methods / sizeof bad_methods[0]; ++k) {
        memset(buf, SENTINEL, sizeof buf);
        t->size = sizeof *t;
        assert_int_equal(evoreg_method_info((evoreg_method)bad_methods[k], t), EVOREG_ERR_METHOD);
        assert_true(untouched(buf + sizeof(uint32_t), sizeof buf - sizeof(uint32_t)));
    }
    assert_int_equal(evoreg_method_info(EVOREG_METHOD_AUTO, NULL), EVOREG_ERR_NULL);
    /* The smallest size taken, in a larger buffer: nothing past it written. */
    memset(buf, SENTINEL, sizeof buf);
    t->size = (uint32_t)EVOREG_METHOD_TRAITS_SIZE_MIN;
    assert_ok(evoreg_method_info(EVOREG_METHOD_AUTO, t));
    assert_true(untouched(buf + EVOREG_METHOD_TRAITS_SIZE_MIN,
                          sizeof buf - EVOREG_METHOD_TRAITS_SIZE_MIN));
}

/* evoreg_layout() reports the layout this test was compiled with: for a
 * binding in another language, which cannot see the header. */
static void layout_matches_the_header(void **state) {
    (void)state;
    size_t offset = 7, size = 7;
#define EXPECT_FIELD(T, f)                                              \
    assert_ok(evoreg_layout(#T, #f, &offset, &size));                   \
    assert_int_equal(offset, offsetof(T, f));                           \
    assert_int_equal(size, sizeof(((T *)0)->f));
    EXPECT_FIELD(evoreg_image, stride)
    EXPECT_FIELD(evoreg_pose, s)
    EXPECT_FIELD(evoreg_progress, best_pose)
    EXPECT_FIELD(evoreg_progress, best_angle)
    EXPECT_FIELD(evoreg_evaluation, n_out)
    EXPECT_FIELD(evoreg_config, size)
    EXPECT_FIELD(evoreg_config, progress_user)
    EXPECT_FIELD(evoreg_config, annealing.restart)
    EXPECT_FIELD(evoreg_result, reliable)
    EXPECT_FIELD(evoreg_result, preprocess_pixel_comparisons)
#undef EXPECT_FIELD
    /* Every field of the table of ranges, where the header puts it. */
    for (size_t k = 0; k < limit_row_count; ++k) {
        assert_ok(evoreg_layout("evoreg_config", limit_rows[k].name, &offset, &size));
        assert_int_equal(offset, limit_rows[k].offset);
    }
    assert_ok(evoreg_layout("evoreg_result", NULL, &offset, &size));
    assert_int_equal(offset, 0);
    assert_int_equal(size, sizeof(evoreg_result));
    assert_ok(evoreg_layout("evoreg_config", NULL, &offset, &size));
    assert_int_equal(size, sizeof(evoreg_config));
    offset = 7, size = 7;
    assert_int_equal(evoreg_layout("evoreg_config", "no_such_field", &offset, &size),
                     EVOREG_ERR_UNKNOWN_NAME);
    assert_int_equal(evoreg_layout("evoreg_nothing", NULL, &offset, &size), EVOREG_ERR_UNKNOWN_NAME);
    assert_int_equal(evoreg_layout("evoreg_config", "swarm", &offset, &size), EVOREG_ERR_UNKNOWN_NAME);
    assert_int_equal(evoreg_layout(NULL, NULL, &offset, &size), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_layout("evoreg_pose", "x", NULL, &size), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_layout("evoreg_pose", "x", &offset, NULL), EVOREG_ERR_NULL);
    assert_int_equal(offset, 7);
    assert_int_equal(size, 7);
}

/* A workspace that overlaps an input image is refused before it is
 * written: the run would change the pixels it reads. Images inside the
 * workspace, at its ends and straddling them; one byte apart is fine. */
static void overlapping_workspace_is_refused(void **state) {
    fixture *f = *state;
    const size_t scene_span = f->scene.view.stride * 39 + 48;
    uint8_t *block = malloc(f->ws_size + 2 * scene_span);
    assert_non_null(block);
    /* The image's first byte, from the workspace's: straddling its start,
     * at it, inside, at its last byte. */
    for (int k = 0; k < 4; ++k) {
        uint8_t *ws = block + scene_span;  /* the image may start before it */
        const size_t tmpl_span = 16 * 12;  /* 16 x 12, rows packed */
        const ptrdiff_t first[] = {1 - (ptrdiff_t)scene_span, 0, (ptrdiff_t)f->ws_size / 2,
                                   (ptrdiff_t)f->ws_size - 1};
        evoreg_image scene = f->scene.view;
        scene.pixels = ws + first[k];
        memcpy((uint8_t *)scene.pixels, f->scene.pixels, scene_span);
        expect_status(f, &scene, &f->tmpl.view, &f->cfg, ws, f->ws_size, EVOREG_ERR_OVERLAP);
        assert_memory_equal(scene.pixels, f->scene.pixels, scene_span);
        evoreg_image tmpl = f->tmpl.view;
        tmpl.pixels = ws + (k == 0 ? 1 - (ptrdiff_t)tmpl_span : first[k]);
        memcpy((uint8_t *)tmpl.pixels, f->tmpl.pixels, tmpl_span);
        expect_status(f, &f->scene.view, &tmpl, &f->cfg, ws, f->ws_size, EVOREG_ERR_OVERLAP);
        assert_memory_equal(tmpl.pixels, f->tmpl.pixels, tmpl_span);
    }
    /* Adjacent on either side: accepted. */
    uint8_t *ws = block + scene_span;
    evoreg_image before = f->scene.view, after = f->scene.view;
    before.pixels = ws - scene_span;
    after.pixels = ws + f->ws_size;
    memcpy((uint8_t *)before.pixels, f->scene.pixels, scene_span);
    evoreg_result r;
    assert_ok(evoreg_register(&before, &f->tmpl.view, &f->cfg, ws, f->ws_size, &r));
    memcpy((uint8_t *)after.pixels, f->scene.pixels, scene_span);
    assert_ok(evoreg_register(&after, &f->tmpl.view, &f->cfg, ws, f->ws_size, &r));
    /* evoreg_resample(): a destination over its source. */
    uint8_t px[64];
    for (int i = 0; i < 64; ++i) px[i] = (uint8_t)(i * 7);
    const evoreg_image src = {px, 4, 4, 4};
    assert_int_equal(evoreg_resample(&src, px + 8, 4, 4, 4), EVOREG_ERR_OVERLAP);
    assert_int_equal(px[8], 56);
    assert_ok(evoreg_resample(&src, px + 16, 4, 4, 4));
    free(block);
}

/* ---- The progress's pose and angle (evoreg_progress.best_angle) ---------- */

/* What a callback saw: each best it was shown after an evaluation (in
 * order, a change of the best at a time), the last call, and the calls
 * whose angle was not 0. */
#define SEEN_MAX 512
typedef struct seen_progress {
    evoreg_progress best[SEEN_MAX];
    size_t count;
    int overflow;
    uint32_t calls, turned_calls;
    evoreg_progress last;
} seen_progress;

static int same_best(const evoreg_progress *a, const evoreg_progress *b) {
    return a->best_pose.x == b->best_pose.x && a->best_pose.y == b->best_pose.y &&
           memcmp(&a->best_pose.s, &b->best_pose.s, sizeof a->best_pose.s) == 0 &&
           memcmp(&a->best_angle, &b->best_angle, sizeof a->best_angle) == 0 &&
           memcmp(&a->best_error, &b->best_error, sizeof a->best_error) == 0;
}

static int see_progress(void *user, const evoreg_progress *p) {
    seen_progress *s = user;
    if (p->evaluations > 0 && (s->count == 0 || !same_best(&s->best[s->count - 1], p))) {
        if (s->count < SEEN_MAX)
            s->best[s->count++] = *p;
        else
            s->overflow = 1;
    }
    ++s->calls;
    if (p->best_angle != EVOREG_REAL(0)) ++s->turned_calls;
    s->last = *p;
    return 0;
}

/* cfg's run on the images with see_progress watching: every best it was
 * shown is evoreg_evaluate_turned()'s error at its pose and angle, bit for
 * bit, and the last is the result's pose, angle and error. */
static evoreg_result register_seen(const evoreg_image *scene, const evoreg_image *tmpl,
                                   evoreg_config cfg, seen_progress *s) {
    memset(s, 0, sizeof *s);
    cfg.progress = see_progress;
    cfg.progress_user = s;
    const evoreg_result r = register_ok(scene, tmpl, &cfg);
    assert_true(s->count > 0);
    assert_false(s->overflow);
    size_t need;
    assert_ok(
        evoreg_workspace_size(&cfg, scene->width, scene->height, tmpl->width, tmpl->height, &need));
    void *ws = malloc(need);
    assert_non_null(ws);
    for (size_t k = 0; k < s->count; ++k) {
        const evoreg_progress *p = &s->best[k];
        const evoreg_turned_pose at = {p->best_pose.x, p->best_pose.y, p->best_pose.s,
                                       p->best_angle};
        evoreg_evaluation e;
        assert_ok(evoreg_evaluate_turned(scene, tmpl, &cfg, at, ws, need, &e));
        assert_memory_equal(&e.error, &p->best_error, sizeof e.error);
    }
    free(ws);
    assert_int_equal(s->last.best_pose.x, r.pose.x);
    assert_int_equal(s->last.best_pose.y, r.pose.y);
    /* (A turned run's result names the footprint by the size table's
     * scale for it, evoreg_register(): the same footprint.) */
    int32_t fw, fh;
    assert_ok(evoreg_footprint(tmpl->width, tmpl->height, s->last.best_pose.s, &fw, &fh));
    assert_int_equal(fw, r.fw);
    assert_int_equal(fh, r.fh);
    assert_memory_equal(&s->last.best_angle, &r.angle, sizeof r.angle);
    assert_memory_equal(&s->last.best_error, &r.error, sizeof r.error);
    return r;
}

/* The template turned a quarter counter-clockwise as printed (numpy's
 * rot90): the footprint turned by +90 degrees (clockwise on screen) finds
 * it on its region. */
static test_image quarter_turned(const test_image *t) {
    const int32_t w = t->view.width, h = t->view.height;
    uint8_t *px = malloc((size_t)w * (size_t)h);
    assert_non_null(px);
    for (int32_t y = 0; y < w; ++y)
        for (int32_t x = 0; x < h; ++x)
            px[(size_t)y * (size_t)h + (size_t)x] =
                t->view.pixels[(size_t)x * t->view.stride + (size_t)(w - 1 - y)];
    test_image out = {px, {px, h, w, (size_t)h}};
    return out;
}

/* Budget 0, evoreg_config_init()'s: the library's choice (evoreg_budget()),
 * EVOREG_BUDGET for the three-parameter search and EVOREG_TURNED_BUDGET
 * with an angle range, each run bit for bit the run with that budget
 * given; the turned run uses more than the paper's budget, so that the
 * choice is not the paper's for it. */
static void zero_budget_is_the_librarys_choice(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image upright = paper_template(&scene.view);
    test_image turned = quarter_turned(&upright);
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, upright.view.width, upright.view.height));
    assert_int_equal(c.budget, 0);
    assert_int_equal(evoreg_budget(&c), EVOREG_BUDGET);
    evoreg_config given = c;
    given.budget = EVOREG_BUDGET;
    evoreg_result chosen = register_ok(&scene.view, &upright.view, &c);
    evoreg_result explicit_ = register_ok(&scene.view, &upright.view, &given);
    assert_same_result(&chosen, &explicit_);

    assert_ok(evoreg_config_init(&c, 256, 256, turned.view.width, turned.view.height));
    c.angle_min = EVOREG_REAL(-180.0), c.angle_max = EVOREG_REAL(180.0);
    assert_int_equal(evoreg_budget(&c), EVOREG_TURNED_BUDGET);
    given = c;
    given.budget = EVOREG_TURNED_BUDGET;
    chosen = register_ok(&scene.view, &turned.view, &c);
    explicit_ = register_ok(&scene.view, &turned.view, &given);
    assert_same_result(&chosen, &explicit_);
    assert_true(chosen.evaluations > EVOREG_BUDGET);
    given.budget = EVOREG_BUDGET;
    const evoreg_result paper = register_ok(&scene.view, &turned.view, &given);
    assert_true(paper.evaluations <= EVOREG_BUDGET);

    /* A budget given is the budget; no config, or one of a size this
     * library does not take, has none. */
    c.budget = 7;
    assert_int_equal(evoreg_budget(&c), 7);
    assert_int_equal(evoreg_budget(NULL), 0);
    c.size = 3;
    assert_int_equal(evoreg_budget(&c), 0);
    image_free(&turned);
    image_free(&upright);
    image_free(&scene);
}

/* The progress says the best pose's angle: in a turned run the best so far
 * at the angle evoreg_evaluate_turned() gives its error at, ending on the
 * result's turn (+90 degrees); every method that turns, and a fixed angle
 * ([90, 90]); 0 in every call of an unturned run. */
static void progress_carries_the_best_angle(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image upright = paper_template(&scene.view);
    test_image turned = quarter_turned(&upright);
    const int32_t sw = scene.view.width, sh = scene.view.height;
    const int32_t tw = turned.view.width, th = turned.view.height;
    seen_progress *s = malloc(sizeof *s);
    assert_non_null(s);
    evoreg_config c;
    /* Unturned: every call's angle is 0. */
    assert_ok(evoreg_config_init(&c, sw, sh, upright.view.width, upright.view.height));
    evoreg_result r = register_seen(&scene.view, &upright.view, c, s);
    assert_int_equal(s->turned_calls, 0);
    assert_int_equal(r.pose.x, PAPER_X);
    assert_int_equal(r.pose.y, PAPER_Y);
    /* Any turn, by auto: the best ends at +90 degrees, the result's turn. */
    assert_ok(evoreg_config_init(&c, sw, sh, tw, th));
    c.angle_min = EVOREG_REAL(-180.0);
    c.angle_max = EVOREG_REAL(180.0);
    r = register_seen(&scene.view, &turned.view, c, s);
    assert_real_near(r.angle, 90.0, 1.0);
    assert_real_near(s->last.best_angle, 90.0, 1.0);
    assert_real_near(r.centre_x, PAPER_X + 85 / 2.0, 1.0);
    assert_real_near(r.centre_y, PAPER_Y + 69 / 2.0, 1.0);
    /* A fixed angle: every call's is it. */
    c.angle_min = c.angle_max = EVOREG_REAL(90.0);
    r = register_seen(&scene.view, &turned.view, c, s);
    assert_int_equal(s->turned_calls, s->calls);
    for (size_t k = 0; k < s->count; ++k) assert_true(s->best[k].best_angle == EVOREG_REAL(90.0));
    assert_real_near(r.centre_x, PAPER_X + 85 / 2.0, 1.0);
    assert_real_near(r.centre_y, PAPER_Y + 69 / 2.0, 1.0);
    /* Every method that turns, at its default budget, over a range that
     * holds the turn. */
    for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
        evoreg_method_traits t;
        t.size = sizeof t;
        assert_ok(evoreg_method_info((evoreg_method)m, &t));
        if (!t.turns) continue;
        assert_ok(evoreg_config_init(&c, sw, sh, tw, th));
        c.method = (evoreg_method)m;
        /* Without pre-processing where it takes none, so that the method's
         * own moves (the angle a continuous coordinate) make the bests. */
        if (t.preprocessings >> EVOREG_PREPROCESS_NONE & 1u) c.preprocess = EVOREG_PREPROCESS_NONE;
        c.angle_min = EVOREG_REAL(60.0);
        c.angle_max = EVOREG_REAL(120.0);
        r = register_seen(&scene.view, &turned.view, c, s);
        assert_int_equal(s->turned_calls, s->calls);
        assert_true(r.evaluations > 0);
    }
    free(s);
    image_free(&turned);
    image_free(&upright);
    image_free(&scene);
}

/* The verdict's score threshold in the build's own numbers: a result's
 * score compares with EVOREG_RELIABLE_SCORE_REAL in either build, as the
 * library compares it (EVOREG_RELIABLE_SCORE is a double: against the
 * fixed build's Q16.16 score it would compare the raw integer), and the
 * ratio and the rise, pure numbers, compare as they are; a result's
 * numbers print alike in both builds through the header's conversions. */
static void verdict_thresholds_in_the_builds_numbers(void **state) {
    (void)state;
    const evoreg_real threshold = EVOREG_RELIABLE_SCORE_REAL;
    /* Within half the format's step of the double (float: 2^-24 relative). */
    assert_near(EVOREG_REAL_TO_DOUBLE(threshold), EVOREG_RELIABLE_SCORE, 1.0 / 131072);
#ifdef EVOREG_FIXED_POINT
    assert_int_equal(threshold, 52429); /* 0.8 * 2^16 = 52428.8, rounded */
#else
    assert_true(threshold == 0.8f);
#endif
    enum { W = 96, H = 80, TW = 24, TH = 20, X = 37, Y = 29 };
    test_image scene = image_random(W, H, W, 3), noise = image_random(TW, TH, TW, 4);
    static uint8_t crop[TW * TH];
    for (int y = 0; y < TH; ++y)
        for (int x = 0; x < TW; ++x) crop[y * TW + x] = scene.pixels[(y + Y) * W + x + X];
    const evoreg_image tmpl = {crop, TW, TH, TW};
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, W, H, TW, TH));
    /* The crop itself: found exactly, reliable, and every clause of the
     * verdict holds as the header writes it. */
    const evoreg_result found = register_ok(&scene.view, &tmpl, &cfg);
    assert_int_equal(found.reliable, 1);
    assert_true(found.score >= EVOREG_RELIABLE_SCORE_REAL);
    assert_true(EVOREG_REAL(1) - found.rival_score >=
                EVOREG_RELIABLE_RIVAL_RATIO * (EVOREG_REAL(1) - found.score));
    char text[64];
    snprintf(text, sizeof text, "error=%.2f score %.3f", EVOREG_ERROR_TO_DOUBLE(found.error),
             EVOREG_REAL_TO_DOUBLE(found.score));
    assert_string_equal(text, "error=0.00 score 1.000");
    /* Noise that is nowhere in the scene: its best score is below the
     * threshold, and the verdict is not reliable. */
    const evoreg_result lost = register_ok(&scene.view, &noise.view, &cfg);
    assert_true(lost.score < EVOREG_RELIABLE_SCORE_REAL);
    assert_true(EVOREG_REAL_TO_DOUBLE(lost.score) < EVOREG_RELIABLE_SCORE);
    assert_int_equal(lost.reliable, 0);
    /* An error of a known value prints as it is in both builds: SSD of a
     * flat 13 against a flat 10, 9 a pixel. */
    static uint8_t tens[W * H], thirteens[TW * TH];
    memset(tens, 10, sizeof tens);
    memset(thirteens, 13, sizeof thirteens);
    const evoreg_image flat_scene = {tens, W, H, W}, flat_tmpl = {thirteens, TW, TH, TW};
    cfg.objective = EVOREG_OBJECTIVE_SSD;
    size_t need = 0;
    assert_ok(evoreg_workspace_size(&cfg, W, H, TW, TH, &need));
    void *ws = malloc(need);
    assert_non_null(ws);
    evoreg_evaluation e;
    const evoreg_pose at = {X, Y, EVOREG_REAL(1)};
    assert_ok(evoreg_evaluate(&flat_scene, &flat_tmpl, &cfg, at, ws, need, &e));
    free(ws);
    snprintf(text, sizeof text, "error=%.2f", EVOREG_ERROR_TO_DOUBLE(e.error));
    assert_string_equal(text, "error=9.00");
    image_free(&scene);
    image_free(&noise);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(names_and_version),
        cmocka_unit_test(config_defaults),
        cmocka_unit_test(workspace_macro_matches_function),
        cmocka_unit_test_setup_teardown(workspace_exact_and_one_short, setup, teardown),
        cmocka_unit_test_setup_teardown(bad_images, setup, teardown),
        cmocka_unit_test_setup_teardown(bad_configs, setup, teardown),
        cmocka_unit_test_setup_teardown(bad_poses, setup, teardown),
        cmocka_unit_test(bad_helpers),
        cmocka_unit_test(defaults_always_accepted),
        cmocka_unit_test(documented_limits_hold),
        cmocka_unit_test_setup_teardown(config_size_rule, setup, teardown),
        cmocka_unit_test(layout_matches_the_header),
        cmocka_unit_test(method_info_is_what_the_library_does),
        cmocka_unit_test_setup_teardown(overlapping_workspace_is_refused, setup, teardown),
        cmocka_unit_test(verdict_thresholds_in_the_builds_numbers),
        cmocka_unit_test(progress_carries_the_best_angle),
        cmocka_unit_test(zero_budget_is_the_librarys_choice),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
