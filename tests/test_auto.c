/* The default registration on a user's case, through the public API: crops
 * of the bundled photos resized by another program's resampler (stb's), found
 * with no hints about scale; the verdict on right and wrong poses. The full
 * measurement is `make bench-user`; this is its floor. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <stb_image_resize.h>

#include "../include/evoreg.h"
#include "support.h"

static int abs_diff(int32_t a, int32_t b) { return a > b ? a - b : b - a; }

static test_image foreign_resize(const evoreg_image *scene, int32_t x, int32_t y, int32_t w,
                                 int32_t h, int32_t tw, int32_t th) {
    test_image t;
    t.pixels = malloc((size_t)tw * (size_t)th);
    assert_true(stbir_resize_uint8(scene->pixels + (size_t)y * scene->stride + (size_t)x, w, h,
                                   (int)scene->stride, t.pixels, tw, th, tw, 1) == 1);
    t.view = (evoreg_image){t.pixels, tw, th, (size_t)tw};
    return t;
}

/* 32 seeded cases on two images: found = position and footprint within
 * 1 px. Measured 32 of 32 (bench-user: 98.8% of 240); the floor is 30. */
static void finds_resized_crops(void **state) {
    (void)state;
    const char *names[2] = {"astronaut.png", "coins.png"};
    uint64_t rng = 2026;
    int found = 0, reliable_found = 0, cases = 0;
    for (int im = 0; im < 2; ++im) {
        test_image scene = image_load(names[im]);
        for (int k = 0; k < 16; ++k, ++cases) {
            const int32_t w = test_rand_range(&rng, 24, 120), h = test_rand_range(&rng, 24, 120);
            const int32_t x = test_rand_range(&rng, 0, 256 - w), y = test_rand_range(&rng, 0, 256 - h);
            const int32_t f100 = test_rand_range(&rng, 60, 300); /* factor in hundredths */
            const int32_t tw = (w * f100 + 50) / 100, th = (h * f100 + 50) / 100;
            test_image tmpl = foreign_resize(&scene.view, x, y, w, h, tw, th);
            evoreg_config c;
            assert_ok(evoreg_config_init(&c, 256, 256, tw, th));
            const evoreg_result r = register_ok(&scene.view, &tmpl.view, &c);
            const int ok = abs_diff(r.pose.x, x) <= 1 && abs_diff(r.pose.y, y) <= 1 &&
                           abs_diff(r.fw, w) <= 1 && abs_diff(r.fh, h) <= 1;
            found += ok;
            reliable_found += ok && r.reliable;
            assert_true(r.evaluations <= evoreg_budget(&c));
            assert_true(r.pixel_comparisons <= c.pixel_budget);
            image_free(&tmpl);
        }
        image_free(&scene);
    }
    print_message("auto found %d of %d resized crops, %d of them reliable\n", found, cases,
                  reliable_found);
    assert_true(found >= 30);
    assert_true(reliable_found >= found - 2);
}

/* How many of n crops (x, y, w, h, resized to tw x th) of an image auto
 * finds. */
static int found_crops(const char *name, const int32_t (*cases)[6], int n) {
    test_image scene = image_load(name);
    int found = 0;
    for (int k = 0; k < n; ++k) {
        const int32_t *c = cases[k];
        test_image tmpl = foreign_resize(&scene.view, c[0], c[1], c[2], c[3], c[4], c[5]);
        evoreg_config cfg;
        assert_ok(evoreg_config_init(&cfg, scene.view.width, scene.view.height, c[4], c[5]));
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
        found += abs_diff(r.pose.x, c[0]) <= 1 && abs_diff(r.pose.y, c[1]) <= 1 &&
                 abs_diff(r.fw, c[2]) <= 1 && abs_diff(r.fh, c[3]) <= 1;
        image_free(&tmpl);
    }
    image_free(&scene);
    print_message("auto found %d of %d crops of %s\n", found, n, name);
    return found;
}

/* A binary document: at coarse levels its text lines look alike, and a
 * crop's truth, up to half a coarse pixel off, scores worse than other lines
 * do; the pyramid keeps every candidate within the margin that
 * misalignment can add (pyramid_search.cpp). Eight crops that bench-user's
 * user group on this image missed before the margin: all eight found with
 * it. */
static void finds_text_crops(void **state) {
    (void)state;
    static const int32_t cases[8][6] = {
        {57, 13, 98, 34, 167, 58},   {87, 127, 33, 74, 82, 185}, {151, 95, 63, 106, 86, 145},
        {91, 37, 36, 98, 44, 119},   {62, 36, 117, 82, 213, 149}, {132, 79, 35, 85, 48, 118},
        {13, 34, 94, 51, 194, 105},  {124, 54, 82, 50, 246, 150},
    };
    assert_true(found_crops("kinds/256/bw_text.png", cases, 8) >= 7);
}

/* A random texture: averaged over 2x2 blocks a few times it is flat, and a
 * crop's coarse template is closer to noise than to a smooth image
 * (neighbours correlate less than 1/2), so its sizes are scanned a level
 * finer; where the list still fills with candidates the level cannot tell
 * apart and the best does not score as reliable, those bands are searched
 * again a level finer (pyramid_search.h). Four crops missed without both,
 * found with them. */
static void finds_texture_crops(void **state) {
    (void)state;
    static const int32_t cases[4][6] = {
        {57, 13, 98, 34, 167, 58}, {142, 93, 86, 113, 89, 118}, {21, 66, 37, 56, 70, 106},
        {132, 79, 35, 85, 48, 118},
    };
    assert_true(found_crops("kinds/256/grass.png", cases, 4) >= 3);
}

/* The document again: seven crops whose bands filled with near-equal
 * candidates, found once those bands are searched a level finer. */
static void finds_crowded_text_crops(void **state) {
    (void)state;
    static const int32_t cases[7][6] = {
        {82, 133, 120, 24, 251, 50}, {26, 54, 109, 32, 323, 95}, {94, 181, 51, 32, 54, 34},
        {17, 107, 60, 55, 58, 53},   {38, 0, 83, 109, 152, 199}, {15, 152, 77, 92, 125, 150},
        {115, 71, 85, 50, 92, 54},
    };
    assert_true(found_crops("kinds/256/bw_text.png", cases, 7) >= 6);
}

/* A template nearly as large as the scene, an exact copy of it: found at
 * its footprint with error 0 on textures and a document, where the coarse
 * levels leave it fewer than four positions and show it as flat (its sizes
 * are scanned again at the level where they have positions enough). */
static void finds_whole_scene_templates(void **state) {
    (void)state;
    const char *names[3] = {"kinds/256/grass.png", "kinds/256/bw_text.png", "kinds/256/phantom.png"};
    static const int32_t crops[3][4] = {{19, 11, 237, 242}, {0, 3, 250, 240}, {6, 0, 245, 256}};
    int found = 0;
    for (int im = 0; im < 3; ++im) {
        test_image scene = image_load(names[im]);
        for (int k = 0; k < 3; ++k) {
            const int32_t *c = crops[k];
            /* The crop itself, in the scene's pixels. */
            const evoreg_image tmpl = {scene.view.pixels + (size_t)c[1] * scene.view.stride + (size_t)c[0],
                                       c[2], c[3], scene.view.stride};
            evoreg_config cfg;
            assert_ok(evoreg_config_init(&cfg, 256, 256, c[2], c[3]));
            const evoreg_result r = register_ok(&scene.view, &tmpl, &cfg);
            found += r.pose.x == c[0] && r.pose.y == c[1] && r.fw == c[2] && r.fh == c[3] &&
                     r.error == 0;
        }
        image_free(&scene);
    }
    print_message("auto found %d of 9 whole-scene templates exactly\n", found);
    assert_int_equal(found, 9);
}

/* A silhouette with flat interiors and sharp edges: the right footprint
 * size scores well only at the right corner, +-1 px, so the descent tries
 * every corner +-1 px at every size of its window (descent.h). Five crops
 * missed with +-1 px at the nearest three sizes only, found with all. */
static void finds_silhouette_crops(void **state) {
    (void)state;
    static const int32_t cases[5][6] = {
        {23, 97, 69, 71, 53, 55},     {39, 26, 71, 103, 142, 206}, {46, 171, 110, 56, 125, 64},
        {167, 173, 73, 46, 84, 53},   {111, 30, 118, 74, 276, 173},
    };
    assert_true(found_crops("kinds/256/phantom.png", cases, 5) >= 4);
}

/* A repeated pattern: every copy matches as well as the true one, so no
 * pose of it is reliable (the rival is the best polished start elsewhere,
 * as well aligned as the result). */
static void repeated_pattern_is_not_reliable(void **state) {
    (void)state;
    test_image scene = image_random(256, 256, 256, 5);
    for (int32_t y = 0; y < 256; ++y)
        for (int32_t x = 0; x < 256; ++x)
            scene.pixels[(size_t)y * 256 + (size_t)x] = ((x / 32 + y / 32) % 2) ? 200 : 40;
    int reliable = 0;
    static const int32_t crops[4][4] = {{40, 40, 90, 70}, {100, 20, 60, 100}, {10, 130, 110, 80},
                                        {150, 150, 70, 70}};
    for (int k = 0; k < 4; ++k) {
        const int32_t *c = crops[k];
        test_image tmpl = foreign_resize(&scene.view, c[0], c[1], c[2], c[3], c[2] * 3 / 2, c[3] * 3 / 2);
        evoreg_config cfg;
        assert_ok(evoreg_config_init(&cfg, 256, 256, tmpl.view.width, tmpl.view.height));
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
        reliable += r.reliable != 0;
        image_free(&tmpl);
    }
    image_free(&scene);
    assert_int_equal(reliable, 0);
}

/* cfg.certify: auto finishes with the exhaustive's proof. On resized crops
 * of two kinds of image a certified result is the exhaustive method's
 * (every footprint at every position: the objective's exact minimum, first
 * in walk order), pose and error bit for bit; without certify nothing is
 * certified; a complete exhaustive walk is. Measured: 5 of 6 certified
 * within the default budget (the sixth, a crop of camera's grass that auto
 * misses, needs a proof of 3.9e8 comparisons, more than the budget's
 * allowance of 1.5e8). */
static void certify_proves_the_minimum(void **state) {
    (void)state;
    const char *names[2] = {"camera.png", "kinds/256/phantom.png"};
    uint64_t rng = 99;
    int certified = 0, cases = 0;
    for (int im = 0; im < 2; ++im) {
        test_image scene = image_load(names[im]);
        for (int k = 0; k < 3; ++k, ++cases) {
            const int32_t w = test_rand_range(&rng, 24, 80), h = test_rand_range(&rng, 24, 80);
            const int32_t x = test_rand_range(&rng, 0, 256 - w), y = test_rand_range(&rng, 0, 256 - h);
            const int32_t tw = w * 3 / 2, th = h * 3 / 2;
            test_image tmpl = foreign_resize(&scene.view, x, y, w, h, tw, th);
            evoreg_config cfg;
            assert_ok(evoreg_config_init(&cfg, 256, 256, tw, th));
            cfg.objective = EVOREG_OBJECTIVE_SSD; /* the proof's bounds are of the SSD */
            assert_int_equal(cfg.certify, 0);
            const evoreg_result plain = register_ok(&scene.view, &tmpl.view, &cfg);
            assert_int_equal(plain.certified, 0);
            cfg.certify = 1;
            const evoreg_result proved = register_ok(&scene.view, &tmpl.view, &cfg);
            cfg.certify = 0;
            cfg.method = EVOREG_METHOD_EXHAUSTIVE;
            cfg.budget = UINT32_MAX, cfg.pixel_budget = 0;
            const evoreg_result exact = register_ok(&scene.view, &tmpl.view, &cfg);
            assert_int_equal(exact.certified, 1);
            assert_true(proved.evaluations <= 1000);
            if (proved.certified) {
                ++certified;
                assert_int_equal(proved.pose.x, exact.pose.x);
                assert_int_equal(proved.pose.y, exact.pose.y);
                assert_int_equal(proved.fw, exact.fw);
                assert_int_equal(proved.fh, exact.fh);
                assert_memory_equal(&proved.error, &exact.error, sizeof exact.error);
            }
            image_free(&tmpl);
        }
        image_free(&scene);
    }
    print_message("auto with certify: %d of %d certified\n", certified, cases);
    assert_true(certified >= cases - 1);
}

/* A caller built against a header before `certify`: its config ends before
 * the field, and so does its result, which the library must not write
 * past. */
static void older_callers_result_is_not_overrun(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    const evoreg_image tmpl = {scene.view.pixels + 60 * 256 + 70, 50, 40, 256};
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 256, 256, 50, 40));
    cfg.size = (uint32_t)offsetof(evoreg_config, certify);
    size_t n;
    assert_ok(evoreg_workspace_size(&cfg, 256, 256, 50, 40, &n));
    void *ws = malloc(n);
    assert_non_null(ws);
    evoreg_result r;
    memset(&r, 0x5a, sizeof r);
    assert_ok(evoreg_register(&scene.view, &tmpl, &cfg, ws, n, &r));
    assert_int_equal(r.pose.x, 70);
    assert_int_equal(r.pose.y, 60);
    assert_int_equal(r.certified, 0x5a5a5a5a);
    free(ws);
    image_free(&scene);
}

/* The scene is the template's pattern 30 grays brighter, so the error at
 * the truth is 900; a smooth pattern (a 64 px sinusoid) changes by so
 * little 2 px away that the objective there is under 1.25 times that: the
 * objective does not place the pose within 1 px, and it is not settled
 * although no neighbour is better. A random texture 30 grays brighter is. */
static int32_t settled_at_offset(int smooth) {
    enum { side = 256, tw = 64, th = 64, at = 96 };
    test_image scene = image_random(side, side, side, 11);
    for (int32_t y = 0; y < side; ++y)
        for (int32_t x = 0; x < side; ++x) {
            uint8_t *p = scene.pixels + (size_t)y * side + (size_t)x;
            if (smooth) {
                const double a = 2.0 * 3.14159265358979 / 64.0;
                *p = (uint8_t)(128.0 + 60.0 * sin(a * x) * sin(a * y) + 0.5);
            } else {
                *p = (uint8_t)(*p * 200 / 255);
            }
        }
    test_image tmpl = image_random(tw, th, tw, 1);
    for (int32_t y = 0; y < th; ++y)
        memcpy(tmpl.pixels + (size_t)y * tw, scene.pixels + (size_t)(at + y) * side + at, tw);
    for (size_t i = 0; i < (size_t)side * side; ++i) scene.pixels[i] += 30;
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, side, side, tw, th));
    cfg.objective = EVOREG_OBJECTIVE_SSD; /* whose minimum the brightness makes shallow */
    const evoreg_result r = register_ok(&scene.view, &tmpl.view, &cfg);
    assert_error_near(r.error, 900.0, 1.0);
    image_free(&tmpl);
    image_free(&scene);
    return r.settled;
}

static void shallow_minimum_is_not_settled(void **state) {
    (void)state;
    assert_int_equal(settled_at_offset(1), 0);
    assert_int_equal(settled_at_offset(0), 1);
}

/* Copies nearer than a well-separated rival: a random scene with a 147 px
 * square tiled by one 21 px tile of smooth random texture (random values
 * box-blurred 7 px, wrapping), and a 100 px crop of the tiling. Every copy
 * lies within half the template's side of the others (no pyramid candidate
 * is one), and all match exactly; the copies lie off the verdict's grid
 * (every 4 px through the result), within its valley. The copy scan finds
 * one, which ties the result, so the result is not reliable. */
static void near_copies_are_rivals(void **state) {
    (void)state;
    enum { side = 256, at = 60, tile = 21, tiled = 7 * tile, crop = 100, blur = 3 };
    test_image scene = image_random(side, side, side, 21);
    test_image noise = image_random(tile, tile, tile, 22);
    uint8_t t[tile * tile];
    for (int32_t y = 0; y < tile; ++y)
        for (int32_t x = 0; x < tile; ++x) {
            int32_t sum = 0;
            for (int32_t j = -blur; j <= blur; ++j)
                for (int32_t i = -blur; i <= blur; ++i)
                    sum += noise.pixels[((y + j + tile) % tile) * tile + (x + i + tile) % tile];
            t[y * tile + x] = (uint8_t)(sum / ((2 * blur + 1) * (2 * blur + 1)));
        }
    for (int32_t y = 0; y < tiled; ++y)
        for (int32_t x = 0; x < tiled; ++x)
            scene.pixels[(size_t)(at + y) * side + (size_t)(at + x)] = t[(y % tile) * tile + x % tile];
    const evoreg_image tmpl = {scene.pixels + (size_t)(at + tile) * side + at + tile, crop, crop, side};
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, side, side, crop, crop));
    const evoreg_result r = register_ok(&scene.view, &tmpl, &cfg);
    assert_true(r.error == 0);
    assert_int_equal((r.pose.x - at) % tile, 0);
    assert_int_equal((r.pose.y - at) % tile, 0);
    assert_int_equal(r.settled, 1);
    assert_true(r.rival_score > EVOREG_REAL(0.99));
    assert_int_equal(r.reliable, 0);
    image_free(&noise);
    image_free(&scene);
}

/* A smooth template pasted twice: camera.png's sky (20, 30, 40x32) copied
 * to (150, 160). The result is one copy; the other, whose match the
 * pyramid carries as a smaller footprint inside it (its coarse levels
 * blur a smooth copy's border into its surround), ties it: not reliable. */
static void smooth_copy_is_a_rival(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    enum { sx = 20, sy = 30, w = 40, h = 32, dx = 150, dy = 160 };
    uint8_t t[w * h];
    for (int32_t y = 0; y < h; ++y)
        memcpy(t + y * w, scene.pixels + (size_t)(sy + y) * 256 + sx, w);
    for (int32_t y = 0; y < h; ++y)
        memcpy(scene.pixels + (size_t)(dy + y) * 256 + dx, t + y * w, w);
    const evoreg_image tmpl = {t, w, h, w};
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 256, 256, w, h));
    const evoreg_result r = register_ok(&scene.view, &tmpl, &cfg);
    assert_true(r.error == 0);
    assert_true((r.pose.x == sx && r.pose.y == sy) || (r.pose.x == dx && r.pose.y == dy));
    assert_true(r.rival_score > EVOREG_REAL(0.99));
    assert_int_equal(r.reliable, 0);
    image_free(&scene);
}

/* A template that is not in the scene is not a reliable match. */
static void noise_is_not_reliable(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    for (uint64_t seed = 1; seed <= 4; ++seed) {
        test_image tmpl = image_random(40 + 10 * (int32_t)seed, 50, 40 + 10 * (size_t)seed, seed);
        evoreg_config c;
        assert_ok(evoreg_config_init(&c, 256, 256, tmpl.view.width, tmpl.view.height));
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &c);
        assert_int_equal(r.reliable, 0);
        assert_true(r.score < EVOREG_REAL(EVOREG_RELIABLE_SCORE));
        image_free(&tmpl);
    }
    image_free(&scene);
}

/* An exact crop at scale 1: score 1, reliable, error 0. */
static void exact_crop_scores_one(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    const evoreg_image crop = {scene.pixels + 90 * 256 + 70, 64, 48, 256};
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, 64, 48));
    const evoreg_result r = register_ok(&scene.view, &crop, &c);
    assert_int_equal(r.pose.x, 70);
    assert_int_equal(r.pose.y, 90);
    assert_int_equal(r.fw, 64);
    assert_int_equal(r.fh, 48);
    assert_true(r.error == 0);
    assert_true(r.score == EVOREG_REAL(1.0));
    assert_int_equal(r.reliable, 1);
    assert_true(r.rival_score < r.score);
    image_free(&scene);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(finds_resized_crops),
        cmocka_unit_test(finds_text_crops),
        cmocka_unit_test(finds_silhouette_crops),
        cmocka_unit_test(finds_texture_crops),
        cmocka_unit_test(finds_crowded_text_crops),
        cmocka_unit_test(finds_whole_scene_templates),
        cmocka_unit_test(certify_proves_the_minimum),
        cmocka_unit_test(older_callers_result_is_not_overrun),
        cmocka_unit_test(repeated_pattern_is_not_reliable),
        cmocka_unit_test(noise_is_not_reliable),
        cmocka_unit_test(shallow_minimum_is_not_settled),
        cmocka_unit_test(near_copies_are_rivals),
        cmocka_unit_test(smooth_copy_is_a_rival),
        cmocka_unit_test(exact_crop_scores_one),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
