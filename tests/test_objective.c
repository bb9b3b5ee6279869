/* evoreg_evaluate() and evoreg_resample() against a plain reference of
 * the objective's formula (evoreg.h, lib/kernels/resample.h), written here pixel by pixel without the library's
 * tap tables, tiles, rectangle clipping or cache. The paper's objective,
 * SSD, set on every config (the default is ZNCC: test_zero_mean.cpp). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "../include/evoreg.h"
#include "support.h"

/* ---- The reference ------------------------------------------------------ */

/* Source position of destination index i, in 1/256 pixel, clamped. */
static int64_t ref_position(int64_t i, int64_t src_len, int64_t dst_len) {
    /* round((i + 0.5) * m / n * 256) - 128, halves up */
    int64_t num = (2 * i + 1) * src_len * 256, den = 2 * dst_len;
    int64_t q = (num + den / 2) / den - 128;
    if (q < 0) q = 0;
    if (q > (src_len - 1) * 256) q = (src_len - 1) * 256;
    return q;
}

static uint8_t ref_sample(const evoreg_image *t, int32_t i, int32_t j, int32_t fw, int32_t fh) {
    int64_t u = ref_position(i, t->width, fw), v = ref_position(j, t->height, fh);
    int64_t x0 = u / 256, y0 = v / 256, fx = u % 256, fy = v % 256;
    int64_t x1 = x0 + 1 < t->width ? x0 + 1 : x0, y1 = y0 + 1 < t->height ? y0 + 1 : y0;
#define P(x, y) ((int64_t)t->pixels[(size_t)(y) * t->stride + (size_t)(x)])
    int64_t sum = P(x0, y0) * (256 - fx) * (256 - fy) + P(x1, y0) * fx * (256 - fy) +
                  P(x0, y1) * (256 - fx) * fy + P(x1, y1) * fx * fy;
#undef P
    return (uint8_t)((sum + 32768) / 65536);
}

static int32_t ref_len(int32_t len, evoreg_real s) {
#ifdef EVOREG_FIXED_POINT
    int64_t n = ((int64_t)len * s + 32768) / 65536; /* the exact Q16.16 product */
#else
    double v = (double)((float)len * s); /* the product in the build's type */
    int64_t n = (int64_t)(v + 0.5);
#endif
    return n < 1 ? 1 : (int32_t)n;
}

typedef struct ref_eval {
    double error;
    int32_t fw, fh;
    uint64_t n_in, n_out;
} ref_eval;

static ref_eval ref_evaluate(const evoreg_image *scene, const evoreg_image *t, double c,
                             evoreg_pose p) {
    ref_eval r = {0, ref_len(t->width, p.s), ref_len(t->height, p.s), 0, 0};
    uint64_t sum = 0;
    for (int32_t j = 0; j < r.fh; ++j)
        for (int32_t i = 0; i < r.fw; ++i) {
            int64_t sx = (int64_t)p.x + i, sy = (int64_t)p.y + j;
            if (sx < 0 || sy < 0 || sx >= scene->width || sy >= scene->height) {
                ++r.n_out;
                continue;
            }
            ++r.n_in;
            int64_t d = (int64_t)scene->pixels[(size_t)sy * scene->stride + (size_t)sx] -
                        ref_sample(t, i, j, r.fw, r.fh);
            sum += (uint64_t)(d * d);
        }
    r.error = c * (double)r.n_out + (r.n_in ? (double)sum / (double)r.n_in : 0.0);
    return r;
}

/* ---- Helpers ------------------------------------------------------------ */

static size_t workspace_for(const evoreg_config *cfg, const evoreg_image *scene,
                            const evoreg_image *tmpl) {
    size_t n = 0;
    assert_ok(evoreg_workspace_size(cfg, scene->width, scene->height, tmpl->width, tmpl->height, &n));
    return n;
}

/* evoreg_evaluate at p equals the reference: counts exactly, error within
 * float rounding of the double reference. */
static void check_pose(const evoreg_image *scene, const evoreg_image *tmpl,
                       const evoreg_config *cfg, evoreg_pose p) {
    size_t n = workspace_for(cfg, scene, tmpl);
    void *ws = malloc(n);
    assert_non_null(ws);
    evoreg_evaluation e;
    assert_ok(evoreg_evaluate(scene, tmpl, cfg, p, ws, n, &e));
    free(ws);
    ref_eval r = ref_evaluate(scene, tmpl, EVOREG_REAL_TO_DOUBLE(cfg->penalty), p);
    assert_int_equal(e.fw, r.fw);
    assert_int_equal(e.fh, r.fh);
    assert_int_equal(e.n_in, r.n_in);
    assert_int_equal(e.n_out, r.n_out);
    assert_error_near(e.error, r.error, 1e-6 * r.error + 1e-4);
}

static evoreg_config wide_config(const evoreg_image *scene, const evoreg_image *tmpl,
                                 evoreg_real s_min, evoreg_real s_max) {
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, scene->width, scene->height, 1, 1));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    (void)tmpl;
    cfg.s_min = s_min;
    cfg.s_max = s_max;
    return cfg;
}

/* ---- Tests -------------------------------------------------------------- */

static void resample_matches_reference(void **state) {
    (void)state;
    static const int32_t sizes[][4] = {
        {1, 1, 1, 1},   {1, 1, 5, 3},   {7, 5, 1, 1},     {85, 69, 170, 138},
        {170, 138, 85, 69}, {13, 17, 29, 8}, {64, 3, 200, 7}, {129, 65, 64, 130},
        /* Long axes, where an incremental tap would drift if it were off. */
        {4093, 2, 7919, 3}, {3, 4099, 2, 6007}, {32767, 1, 1, 1}, {1, 2, 32767, 1},
        {2047, 1, 29989, 1}, {3, 3, 256, 768},
    };
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; ++k) {
        int32_t sw = sizes[k][0], sh = sizes[k][1], dw = sizes[k][2], dh = sizes[k][3];
        test_image src = image_random(sw, sh, (size_t)sw + 3, 100 + k);
        size_t dstride = (size_t)dw + 5;
        uint8_t *dst = malloc(dstride * (size_t)dh);
        assert_non_null(dst);
        memset(dst, 0xEE, dstride * (size_t)dh);
        assert_ok(evoreg_resample(&src.view, dst, dw, dh, dstride));
        for (int32_t j = 0; j < dh; ++j) {
            for (int32_t i = 0; i < dw; ++i)
                assert_int_equal(dst[(size_t)j * dstride + (size_t)i], ref_sample(&src.view, i, j, dw, dh));
            for (size_t pad = (size_t)dw; pad < dstride; ++pad)
                assert_int_equal(dst[(size_t)j * dstride + pad], 0xEE); /* stride gap untouched */
        }
        free(dst);
        image_free(&src);
    }
}

/* The integer rule is a faithful bilinear interpolation: within one grey
 * level of the same sample computed in double precision. */
static void resample_is_bilinear(void **state) {
    (void)state;
    test_image src = image_random(23, 19, 23, 7);
    const int32_t dw = 57, dh = 31;
    uint8_t dst[57 * 31];
    assert_ok(evoreg_resample(&src.view, dst, dw, dh, dw));
    for (int32_t j = 0; j < dh; ++j)
        for (int32_t i = 0; i < dw; ++i) {
            double u = (i + 0.5) * 23.0 / dw - 0.5, v = (j + 0.5) * 19.0 / dh - 0.5;
            u = u < 0 ? 0 : (u > 22 ? 22 : u);
            v = v < 0 ? 0 : (v > 18 ? 18 : v);
            int x0 = (int)u, y0 = (int)v;
            int x1 = x0 < 22 ? x0 + 1 : x0, y1 = y0 < 18 ? y0 + 1 : y0;
            double fx = u - x0, fy = v - y0;
            const uint8_t *p = src.pixels;
            double value = p[y0 * 23 + x0] * (1 - fx) * (1 - fy) + p[y0 * 23 + x1] * fx * (1 - fy) +
                           p[y1 * 23 + x0] * (1 - fx) * fy + p[y1 * 23 + x1] * fx * fy;
            assert_near(dst[j * dw + i], value, 1.0);
        }
    image_free(&src);
}

/* Pixel centres map to pixel centres: resampling to the same size is the
 * identity, and a constant image stays constant at any size. */
static void resample_identity_and_constant(void **state) {
    (void)state;
    test_image src = image_random(16, 12, 19, 9);
    uint8_t same[16 * 12], flat[7 * 40], big[33 * 5];
    assert_ok(evoreg_resample(&src.view, same, 16, 12, 16));
    for (int j = 0; j < 12; ++j)
        for (int i = 0; i < 16; ++i) assert_int_equal(same[j * 16 + i], src.pixels[j * 19 + i]);
    memset(src.pixels, 77, 19 * 12);
    assert_ok(evoreg_resample(&src.view, flat, 7, 40, 7));
    assert_ok(evoreg_resample(&src.view, big, 33, 5, 33));
    for (int k = 0; k < 7 * 40; ++k) assert_int_equal(flat[k], 77);
    for (int k = 0; k < 33 * 5; ++k) assert_int_equal(big[k], 77);
    image_free(&src);
}

static void evaluate_random_poses(void **state) {
    (void)state;
    uint64_t rng = 42;
    for (int trial = 0; trial < 60; ++trial) {
        int32_t sw = test_rand_range(&rng, 1, 70), sh = test_rand_range(&rng, 1, 70);
        int32_t tw = test_rand_range(&rng, 1, 40), th = test_rand_range(&rng, 1, 40);
        test_image scene = image_random(sw, sh, (size_t)sw + (size_t)test_rand_range(&rng, 0, 7),
                                        1000 + (uint64_t)trial);
        test_image tmpl = image_random(tw, th, (size_t)tw + (size_t)test_rand_range(&rng, 0, 3),
                                       2000 + (uint64_t)trial);
        evoreg_config cfg = wide_config(&scene.view, &tmpl.view, EVOREG_REAL(0.01), EVOREG_REAL(2.5));
        cfg.penalty = EVOREG_REAL((double)test_rand_range(&rng, 0, 2000));
        for (int k = 0; k < 8; ++k) {
            evoreg_pose p;
            p.s = EVOREG_REAL(0.01 + 2.49 * (double)(test_rand(&rng) >> 40) / (double)(1 << 24));
            p.x = test_rand_range(&rng, -2 * tw, sw + 2);
            p.y = test_rand_range(&rng, -2 * th, sh + 2);
            check_pose(&scene.view, &tmpl.view, &cfg, p);
        }
        image_free(&scene);
        image_free(&tmpl);
    }
}

static void evaluate_edge_cases(void **state) {
    (void)state;
    test_image scene = image_random(41, 37, 45, 5);
    test_image tmpl = image_random(20, 16, 21, 6);
    evoreg_config cfg = wide_config(&scene.view, &tmpl.view, EVOREG_REAL(0.02), EVOREG_REAL(1.75));
    const evoreg_pose poses[] = {
        {0, 0, EVOREG_REAL(1.0)},      /* inside */
        {30, 25, EVOREG_REAL(1.0)},    /* partial overlap, bottom right */
        {-8, -5, EVOREG_REAL(1.0)},    /* partial overlap, top left */
        {-40, 3, EVOREG_REAL(1.0)},    /* fully outside, left */
        {41, 37, EVOREG_REAL(1.0)},    /* fully outside, just past the corner */
        {3, 4, EVOREG_REAL(0.02)},     /* s at s_min: a 1x1 footprint (20*0.02 = 0.4) */
        {40, 36, EVOREG_REAL(0.02)},   /* 1 pixel footprint at the last scene pixel */
        {5, 5, EVOREG_REAL(1.75)},     /* s at s_max */
        {-2, -2, EVOREG_REAL(1.75)},
        /* Footprints 1..9 and 13..19 wide at every alignment of the scene's
         * rows (its stride, 45, is odd), inside and clipped left and right (the
         * cached footprint's rows then start part way in): the SSD kernels'
         * single pixels before and after their words and blocks. */
        {1, 2, EVOREG_REAL(0.05)},  {2, 3, EVOREG_REAL(0.1)},   {3, 4, EVOREG_REAL(0.15)},
        {4, 5, EVOREG_REAL(0.2)},   {5, 6, EVOREG_REAL(0.25)},  {6, 7, EVOREG_REAL(0.3)},
        {7, 8, EVOREG_REAL(0.35)},  {8, 9, EVOREG_REAL(0.4)},   {9, 1, EVOREG_REAL(0.45)},
        {-1, 2, EVOREG_REAL(0.45)}, {-3, 3, EVOREG_REAL(0.65)}, {-2, 0, EVOREG_REAL(0.7)},
        {10, 11, EVOREG_REAL(0.75)}, {11, 12, EVOREG_REAL(0.8)}, {12, 13, EVOREG_REAL(0.85)},
        {13, 14, EVOREG_REAL(0.9)}, {14, 15, EVOREG_REAL(0.95)}, {30, 3, EVOREG_REAL(0.55)},
    };
    for (size_t k = 0; k < sizeof poses / sizeof poses[0]; ++k)
        check_pose(&scene.view, &tmpl.view, &cfg, poses[k]);
    image_free(&scene);
    image_free(&tmpl);
}

/* The paper case at its truth: the whole 85x69 footprint inside, and the
 * truth scores better than its neighbours. (Not 0: upscaling by 2 and
 * resampling down by 2 smooths by [1 6 1] / 8.) */
static void evaluate_paper_truth(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = paper_template(&scene.view);
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 256, 256, 170, 138));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    size_t n = workspace_for(&cfg, &scene.view, &tmpl.view);
    void *ws = malloc(n);
    evoreg_evaluation at_truth, e;
    evoreg_pose truth = {PAPER_X, PAPER_Y, PAPER_S};
    assert_ok(evoreg_evaluate(&scene.view, &tmpl.view, &cfg, truth, ws, n, &at_truth));
    assert_int_equal(at_truth.fw, 85);
    assert_int_equal(at_truth.fh, 69);
    assert_int_equal(at_truth.n_in, 85 * 69);
    assert_int_equal(at_truth.n_out, 0);
    check_pose(&scene.view, &tmpl.view, &cfg, truth);
    const evoreg_pose near[] = {{PAPER_X + 1, PAPER_Y, PAPER_S}, {PAPER_X, PAPER_Y - 1, PAPER_S},
                                {PAPER_X, PAPER_Y, EVOREG_REAL(0.52)}, {PAPER_X, PAPER_Y, EVOREG_REAL(0.48)}};
    for (size_t k = 0; k < sizeof near / sizeof near[0]; ++k) {
        assert_ok(evoreg_evaluate(&scene.view, &tmpl.view, &cfg, near[k], ws, n, &e));
        assert_true(e.error > at_truth.error);
    }
    free(ws);
    image_free(&tmpl);
    image_free(&scene);
}

/* Footprints follow round-half-up of W*s, at least 1. */
static void footprint_rounding(void **state) {
    (void)state;
    int32_t fw, fh;
    assert_ok(evoreg_footprint(170, 138, EVOREG_REAL(0.5), &fw, &fh));
    assert_int_equal(fw, 85);
    assert_int_equal(fh, 69);
    assert_ok(evoreg_footprint(3, 5, EVOREG_REAL(0.5), &fw, &fh)); /* 1.5 -> 2, 2.5 -> 3 */
    assert_int_equal(fw, 2);
    assert_int_equal(fh, 3);
    assert_ok(evoreg_footprint(10, 10, EVOREG_REAL(0.001), &fw, &fh));
    assert_int_equal(fw, 1);
    assert_int_equal(fh, 1);
}

static void distance_on_centres(void **state) {
    (void)state;
    evoreg_real d;
    evoreg_pose truth = {109, 117, EVOREG_REAL(0.5)};
    assert_ok(evoreg_distance(170, 138, truth, truth, &d));
    assert_real_near(d, 0.0, 0.0);
    evoreg_pose p = {112, 121, EVOREG_REAL(0.5)}; /* centre moved by (3, 4) */
    assert_ok(evoreg_distance(170, 138, p, truth, &d));
    assert_real_near(d, 5.0, 1e-6);
    /* s 0.5 -> 0.6: footprint 85x69 -> 102x83, centre +8.5, +7 and ds 0.1 */
    evoreg_pose q = {109, 117, EVOREG_REAL(0.6)};
    assert_ok(evoreg_distance(170, 138, q, truth, &d));
    assert_real_near(d, 11.0114, 1e-3);
    /* Offsets beyond half the coordinate range stay exact (no early clamp). */
    evoreg_pose far = {20109, 117, EVOREG_REAL(0.5)};
    assert_ok(evoreg_distance(170, 138, far, truth, &d));
    assert_real_near(d, 20000.0, 1e-3);
}

/* A template far along a long scene, where the fixed build's Q16.16 is near
 * its range: the simplex converges on it as anywhere else. The scene is
 * noise, which has no coarse structure for the pyramid to find, so the
 * simplex starts from its grid. */
static void registers_far_along_the_scene(void **state) {
    (void)state;
    test_image scene = image_random(12000, 40, 12000, 77);
    uint8_t *px = malloc(20 * 20);
    for (int j = 0; j < 20; ++j) memcpy(px + j * 20, scene.pixels + (size_t)(10 + j) * 12000 + 10000, 20);
    const evoreg_image tmpl = {px, 20, 20, 20};
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 12000, 40, 20, 20));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    cfg.method = EVOREG_METHOD_SIMPLEX;
    cfg.preprocess = EVOREG_PREPROCESS_GRID;
    cfg.x_min = 9000, cfg.x_max = 11000, cfg.y_min = 0, cfg.y_max = 20;
    cfg.s_min = EVOREG_REAL(0.9), cfg.s_max = EVOREG_REAL(1.1);
    const evoreg_result r = register_ok(&scene.view, &tmpl, &cfg);
    assert_int_equal(r.pose.x, 10000);
    assert_int_equal(r.pose.y, 10);
    assert_int_equal(r.fw, 20);
    assert_true(r.evaluations < evoreg_budget(&cfg));
    assert_int_equal(r.saturated, 0);
    free(px);
    image_free(&scene);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(resample_matches_reference),
        cmocka_unit_test(resample_is_bilinear),
        cmocka_unit_test(resample_identity_and_constant),
        cmocka_unit_test(evaluate_random_poses),
        cmocka_unit_test(evaluate_edge_cases),
        cmocka_unit_test(evaluate_paper_truth),
        cmocka_unit_test(footprint_rounding),
        cmocka_unit_test(distance_on_centres),
        cmocka_unit_test(registers_far_along_the_scene),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
