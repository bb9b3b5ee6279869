/* The exhaustive method: on a registration it returns the objective's exact
 * global minimum over every footprint size and position (checked against a
 * plain scan through evoreg_evaluate()), the first in walk order (scale
 * ascending, then y, then x) among equal errors; its lower bound prunes
 * most positions; it respects the budgets and the callback, and is
 * deterministic. With the paper's objective, SSD, set on every config: its
 * lower bounds are of the SSD (ZNCC's exhaustive: test_zero_mean.cpp). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "../include/evoreg.h"
#include "support.h"

/* ---- The reference: a plain scan through evoreg_evaluate() ------------- */

typedef struct scan_result {
    evoreg_error error;
    int32_t x, y, fw, fh;
    uint64_t pairs; /* (footprint, position) pairs scanned */
    uint32_t sizes;
} scan_result;

/* A scale in [s_min, s_max] whose footprint is a x b, found from the exact
 * intervals of round(W s) = a and round(H s) = b; 0 if there is none. */
static int scale_for(int32_t tw, int32_t th, int32_t a, int32_t b, const evoreg_config *cfg,
                     evoreg_real *out) {
    const double s_min = EVOREG_REAL_TO_DOUBLE(cfg->s_min);
    const double s_max = EVOREG_REAL_TO_DOUBLE(cfg->s_max);
    double lo = a <= 1 ? 0.0 : (a - 0.5) / tw, hi = (a + 0.5) / tw;
    const double lo_h = b <= 1 ? 0.0 : (b - 0.5) / th, hi_h = (b + 0.5) / th;
    if (lo_h > lo) lo = lo_h;
    if (hi_h < hi) hi = hi_h;
    if (s_min > lo) lo = s_min;
    if (lo >= hi || lo > s_max) return 0;
    if (hi > s_max) hi = s_max; /* s_max itself may give a x b */
    /* The middle first, then a sweep: the interval's ends are ties. */
    for (int k = 0; k <= 64; ++k) {
        const double t = k == 0 ? 0.5 : k / 64.0;
        const double d = lo + (hi - lo) * t;
#ifdef EVOREG_FIXED_POINT
        const evoreg_real s = (evoreg_real)(d * 65536.0 + 0.5);
#else
        const evoreg_real s = (evoreg_real)d;
#endif
        int32_t fw, fh;
        if (s < cfg->s_min || s > cfg->s_max) continue;
        assert_ok(evoreg_footprint(tw, th, s, &fw, &fh));
        if (fw == a && fh == b) {
            *out = s;
            return 1;
        }
    }
    fail_msg("no representable scale gives %dx%d", a, b);
    return 0;
}

/* Every footprint size in the library's walk order (both sides grow with s,
 * so ascending (a, b) is ascending scale), every grid_stride-th position of
 * the bounds from their lower ends. */
static scan_result plain_scan(const evoreg_image *scene, const evoreg_image *tmpl,
                              const evoreg_config *cfg) {
    size_t n;
    assert_ok(evoreg_workspace_size(cfg, scene->width, scene->height, tmpl->width, tmpl->height,
                                    &n));
    void *ws = malloc(n);
    assert_non_null(ws);
    int32_t a0, b0, a1, b1;
    assert_ok(evoreg_footprint(tmpl->width, tmpl->height, cfg->s_min, &a0, &b0));
    assert_ok(evoreg_footprint(tmpl->width, tmpl->height, cfg->s_max, &a1, &b1));
    scan_result best = {0, 0, 0, 0, 0, 0, 0};
    int have = 0;
    for (int32_t a = a0; a <= a1; ++a)
        for (int32_t b = b0; b <= b1; ++b) {
            evoreg_real s;
            if (!scale_for(tmpl->width, tmpl->height, a, b, cfg, &s)) continue;
            ++best.sizes;
            for (int32_t y = cfg->y_min; y <= cfg->y_max; y += cfg->grid_stride)
                for (int32_t x = cfg->x_min; x <= cfg->x_max; x += cfg->grid_stride) {
                    const evoreg_pose pose = {x, y, s};
                    evoreg_evaluation e;
                    assert_ok(evoreg_evaluate(scene, tmpl, cfg, pose, ws, n, &e));
                    ++best.pairs;
                    if (!have || e.error < best.error) {
                        have = 1;
                        best.error = e.error;
                        best.x = x, best.y = y, best.fw = a, best.fh = b;
                    }
                }
        }
    free(ws);
    return best;
}

static void assert_same_minimum(const evoreg_result *r, const scan_result *ref) {
    if (memcmp(&r->error, &ref->error, sizeof r->error) != 0 || r->pose.x != ref->x ||
        r->pose.y != ref->y || r->fw != ref->fw || r->fh != ref->fh)
        print_message("found (%d, %d) %dx%d error %f; the plain scan's (%d, %d) %dx%d error %f\n",
                      r->pose.x, r->pose.y, r->fw, r->fh, EVOREG_ERROR_TO_DOUBLE(r->error), ref->x,
                      ref->y, ref->fw, ref->fh, EVOREG_ERROR_TO_DOUBLE(ref->error));
    assert_memory_equal(&r->error, &ref->error, sizeof r->error);
    assert_int_equal(r->pose.x, ref->x);
    assert_int_equal(r->pose.y, ref->y);
    assert_int_equal(r->fw, ref->fw);
    assert_int_equal(r->fh, ref->fh);
    assert_int_equal(r->stop, EVOREG_STOP_COMPLETE);
    assert_true(r->evaluations <= ref->pairs);
}

/* A w x h test image: a crop of tests/data/NAME at (x0, y0). */
static test_image image_crop(const char *name, int32_t x0, int32_t y0, int32_t w, int32_t h) {
    test_image src = image_load(name);
    test_image out = image_random(w, h, (size_t)w, 1);
    for (int32_t j = 0; j < h; ++j)
        memcpy(out.pixels + (size_t)j * (size_t)w,
               src.pixels + (size_t)(y0 + j) * src.view.stride + (size_t)x0, (size_t)w);
    image_free(&src);
    return out;
}

/* tw x th: the scene's region (rx, ry, rw, rh) resampled with the
 * objective's rule, so that the minimum is 0 near (rx, ry). */
static test_image template_from(const test_image *scene, int32_t rx, int32_t ry, int32_t rw,
                                int32_t rh, int32_t tw, int32_t th) {
    const evoreg_image region = {scene->pixels + (size_t)ry * scene->view.stride + (size_t)rx, rw,
                                 rh, scene->view.stride};
    test_image t = image_random(tw, th, (size_t)tw, 2);
    assert_ok(evoreg_resample(&region, t.pixels, tw, th, (size_t)tw));
    return t;
}

typedef struct scan_case {
    const char *image; /* NULL: random pixels */
    int32_t scene_w, scene_h;
    int32_t rx, ry, rw, rh; /* the template's region; rw = 0: random template */
    int32_t tw, th;
    double s_min, s_max;
    int32_t x_min, x_max, y_min, y_max; /* relative to the default bounds' ends */
    double penalty;
} scan_case;

static const scan_case kScanCases[] = {
    /* A photograph's crop, the template a resized region; default-like bounds. */
    {"astronaut.png", 48, 48, 10, 12, 14, 12, 20, 17, 0.6, 0.9, 0, 0, 0, 0, 1000.0},
    /* Partial overlap on every side, default penalty. */
    {"camera.png", 40, 44, 20, 8, 16, 18, 12, 14, 0.9, 1.6, -6, 6, -5, 7, 1000.0},
    /* Partial overlap with a small penalty: the clipped bound must hold. */
    {"camera.png", 44, 40, 3, 22, 12, 12, 9, 9, 1.0, 1.5, -8, 5, -4, 8, 2.0},
    /* No penalty: a one-pixel overlap may win; ties go to the first. */
    {"astronaut.png", 40, 40, 5, 5, 10, 10, 8, 8, 0.9, 1.3, -7, 3, -7, 3, 0.0},
    /* Random pixels, random template: no structure for the bound. */
    {NULL, 44, 42, 0, 0, 0, 0, 10, 8, 0.8, 1.4, -3, 3, -2, 2, 1000.0},
    /* A large footprint relative to the scene (few positions inside). */
    {"astronaut.png", 40, 40, 0, 0, 40, 40, 20, 20, 1.6, 2.0, -4, 0, 0, 4, 30.0},
};

static void matches_plain_scan(void **state) {
    (void)state;
    for (size_t k = 0; k < sizeof kScanCases / sizeof kScanCases[0]; ++k) {
        const scan_case *c = &kScanCases[k];
        test_image scene = c->image != NULL
                               ? image_crop(c->image, 100, 90, c->scene_w, c->scene_h)
                               : image_random(c->scene_w, c->scene_h, (size_t)c->scene_w, 77);
        test_image tmpl = c->rw > 0
                              ? template_from(&scene, c->rx, c->ry, c->rw, c->rh, c->tw, c->th)
                              : image_random(c->tw, c->th, (size_t)c->tw, 78);
        evoreg_config cfg;
        assert_ok(evoreg_config_init(&cfg, c->scene_w, c->scene_h, c->tw, c->th));
        cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
        cfg.method = EVOREG_METHOD_EXHAUSTIVE;
        cfg.budget = UINT32_MAX;
        cfg.pixel_budget = 0;
        cfg.s_min = EVOREG_REAL(c->s_min), cfg.s_max = EVOREG_REAL(c->s_max);
        int32_t fw, fh;
        assert_ok(evoreg_footprint(c->tw, c->th, cfg.s_min, &fw, &fh));
        cfg.x_min = c->x_min, cfg.x_max = c->scene_w - fw + c->x_max;
        cfg.y_min = c->y_min, cfg.y_max = c->scene_h - fh + c->y_max;
        cfg.penalty = EVOREG_REAL(c->penalty);
        const scan_result ref = plain_scan(&scene.view, &tmpl.view, &cfg);
        /* register_ok() uses exactly the workspace the size query reports,
         * which counts the method's scratch (integral image, block sums). */
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
        assert_same_minimum(&r, &ref);
        image_free(&tmpl);
        image_free(&scene);
    }
}

/* Many small random cases: crops of the photographs at random places, the
 * template a random region (partly off the scene at times) resized and
 * brightened, random scale limits, bounds and penalties, grid strides 1..3. */
/* Adds shift to every pixel of a template, clamped to 255. */
static void brighten(test_image *t, int32_t shift) {
    const size_t n = (size_t)t->view.width * (size_t)t->view.height;
    for (size_t i = 0; i < n; ++i)
        t->pixels[i] = (uint8_t)(t->pixels[i] + shift > 255 ? 255 : t->pixels[i] + shift);
}

static void matches_plain_scan_random(void **state) {
    (void)state;
    static const char *const images[] = {"astronaut.png", "camera.png", "coins.png", "text.png"};
    static const double penalties[] = {0.0, 0.5, 4.0, 1000.0};
    uint64_t rng = 2024;
    test_image photos[4];
    for (int k = 0; k < 4; ++k) photos[k] = image_load(images[k]);
    for (int k = 0; k < 24; ++k) {
        const test_image *src = &photos[test_rand_range(&rng, 0, 3)];
        const int32_t sw = test_rand_range(&rng, 20, 32), sh = test_rand_range(&rng, 20, 32);
        const int32_t x0 = test_rand_range(&rng, 4, src->view.width - sw - 4);
        const int32_t y0 = test_rand_range(&rng, 4, src->view.height - sh - 4);
        test_image scene = image_random(sw, sh, (size_t)sw, 1);
        for (int32_t j = 0; j < sh; ++j)
            memcpy(scene.pixels + (size_t)j * (size_t)sw,
                   src->pixels + (size_t)(y0 + j) * src->view.stride + (size_t)x0, (size_t)sw);
        /* The template: a region of the photograph around the crop (so that
         * it may reach off the scene), resized, brightened, clipped. */
        const int32_t rw = test_rand_range(&rng, 5, 10), rh = test_rand_range(&rng, 5, 10);
        const int32_t rx = x0 + test_rand_range(&rng, -3, sw - rw + 3);
        const int32_t ry = y0 + test_rand_range(&rng, -3, sh - rh + 3);
        const int32_t tw = test_rand_range(&rng, 4, 12), th = test_rand_range(&rng, 4, 12);
        const evoreg_image region = {src->pixels + (size_t)ry * src->view.stride + (size_t)rx, rw,
                                     rh, src->view.stride};
        test_image tmpl = image_random(tw, th, (size_t)tw, 2);
        assert_ok(evoreg_resample(&region, tmpl.pixels, tw, th, (size_t)tw));
        brighten(&tmpl, test_rand_range(&rng, 0, 30));

        evoreg_config cfg;
        assert_ok(evoreg_config_init(&cfg, sw, sh, tw, th));
        cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
        cfg.method = EVOREG_METHOD_EXHAUSTIVE;
        cfg.budget = UINT32_MAX;
        cfg.pixel_budget = 0;
        const double scale = (double)rw / tw;
        cfg.s_min = EVOREG_REAL(scale * 0.8), cfg.s_max = EVOREG_REAL(scale * 1.25);
        int32_t fw, fh;
        if (evoreg_footprint(tw, th, cfg.s_min, &fw, &fh) != EVOREG_OK || fw > sw || fh > sh)
            fail_msg("case %d: no fit", k);
        cfg.x_min = -test_rand_range(&rng, 0, 4), cfg.x_max = sw - fw + test_rand_range(&rng, 0, 4);
        cfg.y_min = -test_rand_range(&rng, 0, 4), cfg.y_max = sh - fh + test_rand_range(&rng, 0, 4);
        cfg.penalty = EVOREG_REAL(penalties[test_rand_range(&rng, 0, 3)]);
        /* Every third case on a coarser grid: exact over its positions. */
        cfg.grid_stride = 1 + k % 3;
        const scan_result ref = plain_scan(&scene.view, &tmpl.view, &cfg);
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
        assert_same_minimum(&r, &ref);
        image_free(&tmpl);
        image_free(&scene);
    }
    for (int k = 0; k < 4; ++k) image_free(&photos[k]);
}

/* A synthetic w x h scene of one kind: 0 noise (a texture), 1 flat
 * rectangles of three grey levels (stretches where every bound is blind,
 * and ties), 2 stripes or a checkerboard (many poses alike), 3 a ramp with
 * a little noise. */
static test_image structured_scene(int kind, int32_t w, int32_t h, uint64_t *rng) {
    test_image im = image_random(w, h, (size_t)w, test_rand(rng));
    uint8_t *p = im.pixels;
    if (kind == 1) {
        static const uint8_t levels[3] = {40, 120, 200};
        memset(p, 120, (size_t)w * (size_t)h);
        const int32_t n = test_rand_range(rng, 2, 5);
        for (int32_t r = 0; r < n; ++r) {
            const int32_t x0 = test_rand_range(rng, 0, w - 2), y0 = test_rand_range(rng, 0, h - 2);
            const int32_t x1 = test_rand_range(rng, x0 + 1, w), y1 = test_rand_range(rng, y0 + 1, h);
            const uint8_t v = levels[test_rand_range(rng, 0, 2)];
            for (int32_t y = y0; y < y1; ++y) memset(p + (size_t)y * (size_t)w + x0, v, (size_t)(x1 - x0));
        }
    } else if (kind == 2) {
        const int32_t px = test_rand_range(rng, 2, 6), py = test_rand_range(rng, 2, 6);
        const int checker = test_rand_range(rng, 0, 1);
        for (int32_t y = 0; y < h; ++y)
            for (int32_t x = 0; x < w; ++x) {
                const int on = checker ? ((x / px) + (y / py)) & 1 : (x % px) < px / 2 + 1;
                p[(size_t)y * (size_t)w + x] = (uint8_t)(on ? 210 : 45);
            }
    } else if (kind == 3) {
        const int32_t gx = test_rand_range(rng, -6, 6), gy = test_rand_range(rng, -6, 6);
        for (int32_t y = 0; y < h; ++y)
            for (int32_t x = 0; x < w; ++x) {
                int32_t v = 128 + gx * (x - w / 2) + gy * (y - h / 2) + test_rand_range(rng, -3, 3);
                p[(size_t)y * (size_t)w + x] = (uint8_t)(v < 0 ? 0 : (v > 255 ? 255 : v));
            }
    }
    return im;
}

/* Small synthetic scenes of every kind, the template a region resampled
 * (at times brightened) or noise, random scale limits, bounds partly off
 * the scene, penalties and strides: the plain scan's minimum, bit for bit. */
static void matches_plain_scan_structured(void **state) {
    (void)state;
    static const double penalties[] = {0.0, 0.5, 4.0, 1000.0};
    uint64_t rng = 4242;
    int cases = 0;
    for (int kind = 0; kind < 4; ++kind)
        for (int k = 0; k < 8; ++k) {
            const int32_t sw = test_rand_range(&rng, 18, 32), sh = test_rand_range(&rng, 18, 32);
            test_image scene = structured_scene(kind, sw, sh, &rng);
            const int32_t tw = test_rand_range(&rng, 3, 10), th = test_rand_range(&rng, 3, 10);
            const int32_t rw = test_rand_range(&rng, 4, sw / 2), rh = test_rand_range(&rng, 4, sh / 2);
            test_image tmpl = image_random(tw, th, (size_t)tw, test_rand(&rng));
            if (k % 4 != 3) {
                const int32_t rx = test_rand_range(&rng, 0, sw - rw), ry = test_rand_range(&rng, 0, sh - rh);
                const evoreg_image region = {scene.pixels + (size_t)ry * (size_t)sw + (size_t)rx, rw,
                                             rh, (size_t)sw};
                assert_ok(evoreg_resample(&region, tmpl.pixels, tw, th, (size_t)tw));
                brighten(&tmpl, k % 4 == 2 ? test_rand_range(&rng, 1, 20) : 0);
            }
            evoreg_config cfg;
            assert_ok(evoreg_config_init(&cfg, sw, sh, tw, th));
            cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
            cfg.method = EVOREG_METHOD_EXHAUSTIVE;
            cfg.budget = UINT32_MAX;
            cfg.pixel_budget = 0;
            const double ratio = (double)rw / tw;
            cfg.s_min = EVOREG_REAL(ratio * 0.75), cfg.s_max = EVOREG_REAL(ratio * 1.3);
            int32_t fw, fh;
            if (evoreg_footprint(tw, th, cfg.s_min, &fw, &fh) != EVOREG_OK || fw > sw || fh > sh) {
                image_free(&tmpl);
                image_free(&scene);
                continue;
            }
            cfg.x_min = -test_rand_range(&rng, 0, 3), cfg.x_max = sw - fw + test_rand_range(&rng, 0, 3);
            cfg.y_min = -test_rand_range(&rng, 0, 3), cfg.y_max = sh - fh + test_rand_range(&rng, 0, 3);
            cfg.penalty = EVOREG_REAL(penalties[test_rand_range(&rng, 0, 3)]);
            cfg.grid_stride = k % 5 == 4 ? 2 : 1;
            const scan_result ref = plain_scan(&scene.view, &tmpl.view, &cfg);
            const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
            assert_same_minimum(&r, &ref);
            ++cases;
            image_free(&tmpl);
            image_free(&scene);
        }
    assert_true(cases >= 24);
}

/* The minimum partly outside the scene: a template whose right 9 columns
 * are the scene's left edge, 20 grey levels brighter (an error the block
 * sums see whole), its other 3 columns off the scene; a small penalty. */
static void minimum_partly_outside(void **state) {
    (void)state;
    test_image scene = image_crop("camera.png", 60, 40, 40, 36);
    test_image tmpl = image_random(12, 10, 12, 9);
    for (int j = 0; j < 10; ++j)
        for (int i = 3; i < 12; ++i) {
            /* Halved first, so that the brighter copy stays below 256. */
            uint8_t *a = scene.pixels + (size_t)(14 + j) * 40 + (size_t)(i - 3);
            *a /= 2;
            tmpl.pixels[j * 12 + i] = (uint8_t)(*a + 20);
        }
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 40, 36, 12, 10));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    cfg.s_min = EVOREG_REAL(0.9), cfg.s_max = EVOREG_REAL(1.2);
    cfg.x_min = -6, cfg.y_min = -3;
    cfg.penalty = EVOREG_REAL(0.5);
    const scan_result ref = plain_scan(&scene.view, &tmpl.view, &cfg);
    assert_int_equal(ref.x, -3);
    assert_int_equal(ref.y, 14);
    const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_same_minimum(&r, &ref);
    image_free(&tmpl);
    image_free(&scene);
}

/* ---- Whole-scene templates: the largest footprint is searched ---------- */

/* Scene and template the same image (`register rocket rocket`): (0, 0) at
 * the template's own size, error 0. */
static void template_is_the_scene(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 256, 256, 256, 256));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    const evoreg_result r = register_ok(&scene.view, &scene.view, &cfg);
    assert_int_equal(r.pose.x, 0);
    assert_int_equal(r.pose.y, 0);
    assert_int_equal(r.fw, 256);
    assert_int_equal(r.fh, 256);
    assert_error_near(r.error, 0.0, 0.0);
    assert_int_equal(r.stop, EVOREG_STOP_COMPLETE);
    image_free(&scene);
}

/* A 254x254 crop at (1, 2): found at its own size (s = 1, which a 0.01
 * scale grid from the default s_min misses), error 0. */
static void crop_254(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = image_crop("astronaut.png", 1, 2, 254, 254);
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 256, 256, 254, 254));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_int_equal(r.pose.x, 1);
    assert_int_equal(r.pose.y, 2);
    assert_int_equal(r.fw, 254);
    assert_int_equal(r.fh, 254);
    assert_error_near(r.error, 0.0, 0.0);
    image_free(&tmpl);
    image_free(&scene);
}

/* A footprint that no scale of a 0.01 grid gives: 170x138 at s = 0.5 is
 * 85x69 and at 0.51 87x70, so 86x70 lies between. Pasted into the scene
 * with the objective's rule, it is found exactly. */
static void size_between_grid_scales(void **state) {
    (void)state;
    test_image scene = image_crop("camera.png", 40, 60, 128, 128);
    test_image src = image_load("astronaut.png");
    test_image tmpl = template_from(&src, 109, 117, 85, 69, 170, 138);
    uint8_t patch[86 * 70];
    assert_ok(evoreg_resample(&tmpl.view, patch, 86, 70, 86));
    for (int j = 0; j < 70; ++j)
        memcpy(scene.pixels + (size_t)(30 + j) * 128 + 20, patch + j * 86, 86);
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 128, 128, 170, 138));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    cfg.s_min = EVOREG_REAL(0.45), cfg.s_max = EVOREG_REAL(0.55);
    cfg.x_min = 0, cfg.x_max = 127, cfg.y_min = 0, cfg.y_max = 127;
    const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_int_equal(r.pose.x, 20);
    assert_int_equal(r.pose.y, 30);
    assert_int_equal(r.fw, 86);
    assert_int_equal(r.fh, 70);
    assert_error_near(r.error, 0.0, 0.0);
    image_free(&tmpl);
    image_free(&src);
    image_free(&scene);
}

/* ---- Ties: the first in walk order (scale, then y, then x) ------------ */

/* Two exact copies of a template: the one first in walk order wins (13, 9)
 * over (32, 12), although the second lies on the seeding pass's grid. */
static void tie_first_copy(void **state) {
    (void)state;
    test_image scene = image_crop("camera.png", 30, 30, 48, 40);
    test_image tmpl = image_crop("astronaut.png", 100, 100, 16, 12);
    for (int j = 0; j < 12; ++j) {
        memcpy(scene.pixels + (size_t)(9 + j) * 48 + 13, tmpl.pixels + j * 16, 16);
        memcpy(scene.pixels + (size_t)(12 + j) * 48 + 8 + 24, tmpl.pixels + j * 16, 16);
    }
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 48, 40, 16, 12));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    cfg.s_min = EVOREG_REAL(0.9), cfg.s_max = EVOREG_REAL(1.1);
    const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_int_equal(r.pose.x, 13);
    assert_int_equal(r.pose.y, 9);
    assert_int_equal(r.fw, 16);
    assert_error_near(r.error, 0.0, 0.0);
    /* Only the other copy: found there. */
    for (int j = 0; j < 12; ++j) memset(scene.pixels + (size_t)(9 + j) * 48 + 13, 0, 16);
    const evoreg_result b = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_int_equal(b.pose.x, 32);
    assert_int_equal(b.pose.y, 12);
    image_free(&tmpl);
    image_free(&scene);
}

/* The exhaustive has no candidates: its verdict scans the bounds for the
 * best match well separated from the result. Two exact copies of a 40x30
 * patch far apart in a photo: the other copy is the rival, a tie, and the
 * result is not reliable; with one copy left, it is. */
static void rival_is_the_other_copy(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    test_image tmpl = image_crop("astronaut.png", 100, 100, 40, 30);
    const int32_t at[2][2] = {{30, 40}, {170, 150}};
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 30; ++j)
            memcpy(scene.pixels + (size_t)(at[k][1] + j) * 256 + at[k][0], tmpl.pixels + j * 40, 40);
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 256, 256, 40, 30));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_error_near(r.error, 0.0, 0.0);
    assert_int_equal(r.pose.x, 30);
    assert_int_equal(r.pose.y, 40);
    assert_true(r.rival_score > EVOREG_REAL(0.99));
    assert_int_equal(r.reliable, 0);
    for (int j = 0; j < 30; ++j) memset(scene.pixels + (size_t)(40 + j) * 256 + 30, 0, 40);
    const evoreg_result b = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_int_equal(b.pose.x, 170);
    assert_int_equal(b.pose.y, 150);
    assert_true(b.rival_score < EVOREG_REAL(0.9));
    assert_int_equal(b.reliable, 1);
    image_free(&tmpl);
    image_free(&scene);
}

/* A flat scene and a flat template: every footprint wholly inside has the
 * same error, so the first position of the first (smallest) size wins. */
static void tie_flat(void **state) {
    (void)state;
    test_image scene = image_random(30, 26, 30, 5);
    test_image tmpl = image_random(9, 7, 9, 6);
    memset(scene.pixels, 100, 30 * 26);
    memset(tmpl.pixels, 90, 9 * 7);
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 30, 26, 9, 7));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    cfg.s_min = EVOREG_REAL(1.0), cfg.s_max = EVOREG_REAL(1.5);
    cfg.x_min = 2, cfg.y_min = 3;
    const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_int_equal(r.pose.x, 2);
    assert_int_equal(r.pose.y, 3);
    assert_int_equal(r.fw, 9);
    assert_int_equal(r.fh, 7);
    assert_error_near(r.error, 100.0, 0.0);
    /* The incumbent's search, then one pose: the first, which ties it. */
    assert_true(r.evaluations <= 40);
    image_free(&tmpl);
    image_free(&scene);
}

/* ---- The paper case: the bound prunes -------------------------------- */

/* The paper case, bounds narrowed around the truth to keep the test fast:
 * x, y within 12 px and s in [0.3, 0.75]. */
static evoreg_config paper_config(void) {
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 256, 256, 170, 138));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.x_min = PAPER_X - 12, cfg.x_max = PAPER_X + 12;
    cfg.y_min = PAPER_Y - 12, cfg.y_max = PAPER_Y + 12;
    cfg.s_min = EVOREG_REAL(0.3), cfg.s_max = EVOREG_REAL(0.75);
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    return cfg;
}

/* Distinct footprints of a 170x138 template between the scale limits, as
 * the reference scan finds them. */
static uint32_t paper_sizes(const evoreg_config *cfg) {
    uint32_t n = 0;
    int32_t a0, b0, a1, b1;
    assert_ok(evoreg_footprint(170, 138, cfg->s_min, &a0, &b0));
    assert_ok(evoreg_footprint(170, 138, cfg->s_max, &a1, &b1));
    for (int32_t a = a0; a <= a1; ++a)
        for (int32_t b = b0; b <= b1; ++b) {
            evoreg_real s;
            if (scale_for(170, 138, a, b, cfg, &s)) ++n;
        }
    return n;
}

/* The truth, with budgeted evaluations (the incumbent's search and polish,
 * and each pose the proof finds better) at most max_evaluations, and pixel
 * comparisons (the incumbent's search, the bounds and the SSDs they leave)
 * fewer than one in `factor` of a plain scan's (every pair at the true
 * footprint's area). */
static void finds_paper_truth(const char *image, const evoreg_config *cfg,
                              uint32_t max_evaluations, uint64_t factor) {
    test_image scene = image_load(image);
    test_image tmpl = paper_template(&scene.view);
    evoreg_result r = register_ok(&scene.view, &tmpl.view, cfg);
    assert_int_equal(r.pose.x, PAPER_X);
    assert_int_equal(r.pose.y, PAPER_Y);
    assert_int_equal(r.fw, 85);
    assert_int_equal(r.fh, 69);
    assert_int_equal(r.stop, EVOREG_STOP_COMPLETE);
    const uint64_t pairs = (uint64_t)paper_sizes(cfg) * (uint64_t)(cfg->x_max - cfg->x_min + 1) *
                           (uint64_t)(cfg->y_max - cfg->y_min + 1);
    print_message("%s: %u budgeted evaluations, %llu (footprint, position) pairs, "
                  "%llu pixel comparisons\n",
                  image, r.evaluations, (unsigned long long)pairs,
                  (unsigned long long)r.pixel_comparisons);
    assert_true(r.evaluations <= max_evaluations);
    assert_true(r.pixel_comparisons * factor < pairs * 85u * 69u);
    image_free(&tmpl);
    image_free(&scene);
}

/* Measured: 234 (astronaut) and 465 (camera) budgeted evaluations (the
 * incumbent's polish walks wide descent steps), 6.7 M and 7.8 M pixel
 * comparisons against a plain scan's 513 M. */
static void paper_case_astronaut(void **state) {
    (void)state;
    const evoreg_config cfg = paper_config();
    finds_paper_truth("astronaut.png", &cfg, 600, 40);
}

static void paper_case_camera(void **state) {
    (void)state;
    const evoreg_config cfg = paper_config();
    finds_paper_truth("camera.png", &cfg, 600, 40);
}

/* The benchmark's own bounds, x, y in [0, 255] and s in [0.2, 1.5]: 398
 * sizes, 26 million pairs; 140 budgeted evaluations and 32 M pixel
 * comparisons measured (a plain scan's 153 G). */
static void paper_case_full_bounds(void **state) {
    (void)state;
    evoreg_config cfg = paper_config();
    cfg.x_min = 0, cfg.x_max = 255, cfg.y_min = 0, cfg.y_max = 255;
    cfg.s_min = EVOREG_REAL(0.2), cfg.s_max = EVOREG_REAL(1.5);
    finds_paper_truth("astronaut.png", &cfg, 400, 1000);
}

/* ---- Cost, budgets, callback, determinism ------------------------------ */

/* A crop of a random scene at scale 1 is found exactly, with error 0; the
 * cost is the full evaluations' footprints plus the bound's block reads. */
static void exact_crop_and_cost(void **state) {
    (void)state;
    test_image scene = image_random(40, 30, 43, 11);
    uint8_t crop[9 * 7];
    for (int j = 0; j < 7; ++j) memcpy(crop + j * 9, scene.pixels + (size_t)(13 + j) * 43 + 21, 9);
    const evoreg_image tmpl = {crop, 9, 7, 9};
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 40, 30, 9, 7));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.s_min = EVOREG_REAL(1.0), cfg.s_max = EVOREG_REAL(1.0);
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    evoreg_result r = register_ok(&scene.view, &tmpl, &cfg);
    assert_int_equal(r.pose.x, 21);
    assert_int_equal(r.pose.y, 13);
    assert_error_near(r.error, 0.0, 0.0);
    assert_true(r.evaluations >= 1);
    assert_true(r.evaluations <= (40 - 9 + 1) * (30 - 7 + 1));
    assert_true(r.pixel_comparisons >= (uint64_t)r.evaluations * 9 * 7);

    /* A stride of 4 visits every 4th position from x_min, y_min. */
    cfg.grid_stride = 4;
    cfg.x_min = 1, cfg.y_min = 1;
    r = register_ok(&scene.view, &tmpl, &cfg);
    assert_true(r.evaluations <= 8 * 6); /* x: 1, 5, ..., 29; y: 1, 5, ..., 21 */
    assert_int_equal(r.pose.x, 21);      /* on the grid: 21 = 1 + 5 * 4 */
    assert_int_equal(r.pose.y, 13);
    image_free(&scene);
}

/* Each footprint size once: a 3x3 template for s in [1.0, 1.3] has the
 * footprints 3x3 and 4x4 only, so at most 2 x 25 evaluations. */
static void each_size_once(void **state) {
    (void)state;
    test_image scene = image_random(12, 12, 12, 3);
    test_image tmpl = image_random(3, 3, 3, 4);
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 12, 12, 3, 3));
    cfg.objective = EVOREG_OBJECTIVE_SSD;  /* the paper's objective (file comment) */
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.s_min = EVOREG_REAL(1.0), cfg.s_max = EVOREG_REAL(1.3);
    cfg.x_min = 0, cfg.x_max = 4, cfg.y_min = 0, cfg.y_max = 4;
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    const scan_result ref = plain_scan(&scene.view, &tmpl.view, &cfg);
    assert_int_equal(ref.sizes, 2);
    const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_same_minimum(&r, &ref);
    assert_true(r.evaluations <= 2 * 25);
    image_free(&scene);
    image_free(&tmpl);
}

static void budget_is_respected(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = paper_template(&scene.view);
    evoreg_config cfg = paper_config();
    /* With a pixel budget (one that never binds here), the budget bounds
     * the bounds' work too. */
    cfg.pixel_budget = UINT64_MAX;
    const evoreg_result full = register_ok(&scene.view, &tmpl.view, &cfg);
    /* The budget bounds the evaluations and, at 2^24 and two scene-sized
     * passes per evaluation, the bounds' work: the least budget that lets the full
     * search finish is the larger of the two needs. */
    const uint64_t pass = 2u * (uint64_t)scene.view.width * (uint64_t)scene.view.height;
    const uint64_t floor = (uint64_t)1 << 24;
    const uint64_t coarse = full.preprocess_pixel_comparisons;
    const uint64_t for_bounds = coarse > floor ? (coarse - floor + pass - 1) / pass : 0;
    const uint32_t least =
        full.evaluations > for_bounds ? full.evaluations : (uint32_t)for_bounds;
    assert_true(least < evoreg_budget(&cfg));
    const uint32_t budgets[] = {1, 2, 3, 10, least - 1, least, least + 1};
    for (size_t k = 0; k < sizeof budgets / sizeof budgets[0]; ++k) {
        cfg.budget = budgets[k];
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
        assert_true(r.evaluations <= budgets[k]);
        assert_true(r.preprocess_pixel_comparisons <= floor + (uint64_t)budgets[k] * pass);
        if (budgets[k] < least) {
            assert_int_equal(r.stop, EVOREG_STOP_BUDGET);
            assert_true(r.pixel_comparisons < full.pixel_comparisons);
        } else if (budgets[k] == full.evaluations) {
            /* Every evaluation made; the run stops at the next bound's work
             * (a spent budget refuses that too), with the same answer. */
            assert_int_equal(r.evaluations, full.evaluations);
            assert_memory_equal(&r.error, &full.error, sizeof r.error);
            assert_int_equal(r.pose.x, full.pose.x);
            assert_int_equal(r.pose.y, full.pose.y);
        } else {
            assert_same_result(&r, &full);
        }
    }
    /* The pixel budget stops the bound's work too, never passed (the total
     * also holds the verdict's work after the method, hence the half). */
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    const uint64_t pixel_budgets[] = {1000, 65536, 300000, full.pixel_comparisons / 2};
    for (size_t k = 0; k < sizeof pixel_budgets / sizeof pixel_budgets[0]; ++k) {
        cfg.pixel_budget = pixel_budgets[k];
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
        assert_int_equal(r.stop, EVOREG_STOP_PIXEL_BUDGET);
        assert_true(r.pixel_comparisons <= pixel_budgets[k]);
    }
    /* Exactly the full run's pixels: the same run. */
    cfg.pixel_budget = full.pixel_comparisons;
    const evoreg_result same = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_same_result(&same, &full);
    image_free(&tmpl);
    image_free(&scene);
}

typedef struct watcher {
    uint32_t calls, stop_at;
} watcher;

static int watch(void *user, const evoreg_progress *p) {
    watcher *w = user;
    (void)p;
    return ++w->calls >= w->stop_at;
}

/* The callback stops the run, also while only bounds are being computed
 * (it is polled as their work is charged). */
static void callback_stops(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = paper_template(&scene.view);
    evoreg_config cfg = paper_config();
    const uint32_t stops[] = {1, 5, 40};
    for (size_t k = 0; k < sizeof stops / sizeof stops[0]; ++k) {
        watcher w = {0, stops[k]};
        cfg.progress = watch;
        cfg.progress_user = &w;
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
        assert_int_equal(r.stop, EVOREG_STOP_CALLBACK);
        assert_int_equal(w.calls, stops[k]);
    }
    image_free(&tmpl);
    image_free(&scene);
}

static void deterministic(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    test_image tmpl = paper_template(&scene.view);
    evoreg_config cfg = paper_config();
    evoreg_result a = register_ok(&scene.view, &tmpl.view, &cfg);
    cfg.cache_slots = 1; /* the cache changes the cost, never the answer */
    evoreg_result b = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_same_result(&a, &b);
    cfg.grid_stride = 3;
    a = register_ok(&scene.view, &tmpl.view, &cfg);
    b = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_same_result(&a, &b);
    image_free(&tmpl);
    image_free(&scene);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(matches_plain_scan),
        cmocka_unit_test(matches_plain_scan_random),
        cmocka_unit_test(matches_plain_scan_structured),
        cmocka_unit_test(minimum_partly_outside),
        cmocka_unit_test(template_is_the_scene),
        cmocka_unit_test(crop_254),
        cmocka_unit_test(size_between_grid_scales),
        cmocka_unit_test(tie_first_copy),
        cmocka_unit_test(tie_flat),
        cmocka_unit_test(rival_is_the_other_copy),
        cmocka_unit_test(paper_case_astronaut),
        cmocka_unit_test(paper_case_camera),
        cmocka_unit_test(paper_case_full_bounds),
        cmocka_unit_test(exact_crop_and_cost),
        cmocka_unit_test(each_size_once),
        cmocka_unit_test(budget_is_respected),
        cmocka_unit_test(callback_stops),
        cmocka_unit_test(deterministic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
