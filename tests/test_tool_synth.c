/* The tool's synthesis, distortions, plots and method configs, in-process
 * through the tool's own modules (the headers in tools/): crops that follow
 * the objective's rule, each distortion deterministic and measurable, the
 * paper case still found under mild distortion, turned crops by the
 * header's convention and the library's turned footprint, the overlay's
 * lines the outlines' rectangles, plots that parse and
 * decode, bench's configs the paper's protocol, a variant's other name
 * the same config, and the method rows the library's own. */
#define _POSIX_C_SOURCE 200809L
#define EVOREG_STATIC_LINKING_ONLY /* evoreg_method_info() */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>
#include <stb_image.h>

#include "../include/evoreg.h"
#include "../tools/distort.h"
#include "../tools/font.h"
#include "../tools/image_io.h"
#include "../tools/config_build.h"
#include "../tools/paper_case.h"
#include "../tools/plot.h"
#include "../tools/raster.h"
#include "support.h"

static gray_image load(const char *name) {
    char path[128], err[256];
    snprintf(path, sizeof path, "data/%s", name);
    gray_image img;
    if (gray_image_load(path, &img, err, sizeof err) != 0) fail_msg("%s", err);
    return img;
}

static gray_image paper_case(const gray_image *scene, const distortion_list *list, uint64_t seed,
                             evoreg_pose *truth) {
    gray_image t;
    char err[256];
    if (synth_case(scene, &paper_crop, list, seed, &t, truth, err, sizeof err) != 0)
        fail_msg("%s", err);
    return t;
}

static double mean_abs_diff(const gray_image *a, const gray_image *b) {
    assert_int_equal(a->width, b->width);
    assert_int_equal(a->height, b->height);
    const size_t n = (size_t)a->width * (size_t)a->height;
    double sum = 0;
    for (size_t k = 0; k < n; ++k) sum += fabs((double)a->pixels[k] - b->pixels[k]);
    return sum / (double)n;
}

static int same_bytes(const gray_image *a, const gray_image *b) {
    return a->width == b->width && a->height == b->height &&
           memcmp(a->pixels, b->pixels, (size_t)a->width * (size_t)a->height) == 0;
}

/* A crop is the scene region resampled by the library's rule, and its truth
 * is (x, y, 1/F) with a footprint of the region's size. */
static void crops_follow_the_objective_rule(void **state) {
    (void)state;
    gray_image scene = load("camera.png");
    uint64_t rng = 7;
    for (int k = 0; k < 10; ++k) {
        crop_spec spec;
        spec.angle = 0;
        spec.width = test_rand_range(&rng, 40, 110), spec.height = test_rand_range(&rng, 40, 110);
        spec.x = test_rand_range(&rng, 0, 256 - spec.width);
        spec.y = test_rand_range(&rng, 0, 256 - spec.height);
        spec.upscale = 1.2 + 1.8 * (double)test_rand_range(&rng, 0, 1000) / 1000.0;
        gray_image t;
        evoreg_pose truth;
        char err[256];
        assert_int_equal(synth_case(&scene, &spec, NULL, 1, &t, &truth, err, sizeof err), 0);
        assert_int_equal(t.width, (int32_t)floor(spec.width * spec.upscale + 0.5));
        assert_int_equal(t.height, (int32_t)floor(spec.height * spec.upscale + 0.5));
        const evoreg_image region = {scene.pixels + spec.y * 256 + spec.x, spec.width,
                                     spec.height, 256};
        uint8_t *expect = malloc((size_t)t.width * (size_t)t.height);
        assert_ok(evoreg_resample(&region, expect, t.width, t.height, (size_t)t.width));
        assert_memory_equal(expect, t.pixels, (size_t)t.width * (size_t)t.height);
        free(expect);
        assert_int_equal(truth.x, spec.x);
        assert_int_equal(truth.y, spec.y);
        assert_near(truth.s, 1.0 / spec.upscale, 1e-6);
        int32_t fw, fh;
        assert_ok(evoreg_footprint(t.width, t.height, truth.s, &fw, &fh));
        assert_int_equal(fw, spec.width);
        assert_int_equal(fh, spec.height);
        gray_image_free(&t);
    }
    gray_image_free(&scene);
}

static void crops_outside_the_scene_fail(void **state) {
    (void)state;
    gray_image scene = load("camera.png");
    /* The --crop ones first (the last turned out of the scene), then the
     * --upscale ones (the last turned). */
    const crop_spec bad[] = {{200, 0, 100, 50, 2.0, 0}, {-1, 0, 10, 10, 2.0, 0},
                             {0, 0, 0, 10, 2.0, 0},     {0, 0, 60, 50, 1.5, 30},
                             {0, 0, 10, 10, 0.0, 0},    {0, 0, 10, 10, 1e6, 0},
                             {100, 100, 10, 10, 1e6, -45}};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        gray_image t = {NULL, 0, 0};
        evoreg_pose truth;
        char err[256] = "";
        assert_int_equal(synth_case(&scene, &bad[k], NULL, 1, &t, &truth, err, sizeof err), -1);
        assert_non_null(strstr(err, k < 4 ? "--crop" : "--upscale"));
        assert_null(t.pixels);
    }
    gray_image_free(&scene);
}

/* A turned crop (issue 20's convention: a positive angle turns clockwise
 * on screen): by 90 degrees a square region's template at upscale 1 is the
 * region turned a quarter, pixel for pixel (its top-left the region's
 * top-right: T(i, j) = S(x + w - 1 - j, y + i)), by 180 any region's is it
 * upside down (T(i, j) = S(x + w - 1 - i, y + h - 1 - j)); the truth is the
 * region's (x, y, 1/F) at any angle, its angle the spec's; a turned region
 * that leaves the scene fails, naming --angle; and angle 0 is the unturned
 * crop. */
static void turned_crops_follow_the_convention(void **state) {
    (void)state;
    gray_image scene = load("camera.png");
    const uint8_t *px = scene.pixels;
    char err[256];
    gray_image t;
    evoreg_pose truth;
    const crop_spec quarter = {40, 60, 50, 50, 1.0, 90.0};
    assert_int_equal(synth_case(&scene, &quarter, NULL, 1, &t, &truth, err, sizeof err), 0);
    assert_int_equal(t.width, 50);
    assert_int_equal(t.height, 50);
    for (int j = 0; j < 50; ++j)
        for (int i = 0; i < 50; ++i)
            if (t.pixels[j * 50 + i] != px[(60 + i) * 256 + 40 + 49 - j])
                fail_msg("90 degrees: T(%d, %d) = %d, want S(%d, %d) = %d", i, j,
                         t.pixels[j * 50 + i], 89 - j, 60 + i, px[(60 + i) * 256 + 89 - j]);
    assert_int_equal(truth.x, 40);
    assert_int_equal(truth.y, 60);
    assert_near(truth.s, 1.0, 1e-6);
    gray_image_free(&t);
    const crop_spec half = {30, 20, 70, 40, 1.0, 180.0};
    assert_int_equal(synth_case(&scene, &half, NULL, 1, &t, &truth, err, sizeof err), 0);
    for (int j = 0; j < 40; ++j)
        for (int i = 0; i < 70; ++i)
            assert_int_equal(t.pixels[j * 70 + i], px[(20 + 39 - j) * 256 + 30 + 69 - i]);
    gray_image_free(&t);
    /* Upscaled and turned by 30 degrees: the size and the truth the unturned
     * crop's; the pixels not. */
    crop_spec spec = {100, 100, 60, 50, 1.5, 30.0};
    gray_image flat;
    evoreg_pose flat_truth;
    assert_int_equal(synth_case(&scene, &spec, NULL, 1, &t, &truth, err, sizeof err), 0);
    spec.angle = 0;
    assert_int_equal(synth_case(&scene, &spec, NULL, 1, &flat, &flat_truth, err, sizeof err), 0);
    assert_int_equal(t.width, flat.width);
    assert_int_equal(t.height, flat.height);
    assert_int_equal(truth.x, flat_truth.x);
    assert_int_equal(truth.y, flat_truth.y);
    assert_true(truth.s == flat_truth.s);
    assert_true(mean_abs_diff(&t, &flat) > 5);
    gray_image_free(&t);
    gray_image_free(&flat);
    /* Inside unturned, not turned: refused with the reach of the turn. */
    const crop_spec corner = {0, 0, 60, 50, 1.5, 30.0};
    t.pixels = NULL;
    assert_int_equal(synth_case(&scene, &corner, NULL, 1, &t, &truth, err, sizeof err), -1);
    assert_non_null(strstr(err, "--crop: 0,0,60,50 turned by 30 degrees (--angle) reaches "));
    assert_null(t.pixels);
    gray_image_free(&scene);
}

/* The objective (the default's, any turn allowed) at a turned pose. */
static float turned_error_at(const evoreg_image *scene, const evoreg_image *tmpl,
                             evoreg_turned_pose pose) {
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, scene->width, scene->height, tmpl->width, tmpl->height));
    c.angle_min = -180, c.angle_max = 180;
    size_t n;
    assert_ok(evoreg_workspace_size(&c, scene->width, scene->height, tmpl->width, tmpl->height, &n));
    void *ws = malloc(n);
    assert_non_null(ws);
    evoreg_evaluation e;
    assert_ok(evoreg_evaluate_turned(scene, tmpl, &c, pose, ws, n, &e));
    free(ws);
    return e.error;
}

/* A turned crop is what the library's turned footprint reads (both by
 * evoreg.h's convention): on both images the paper's region turned by 30
 * degrees fits the library's turned objective at its truth and angle far
 * better than a degree or two, or a pixel, away, or unturned. */
static void turned_crops_are_the_librarys_turned_footprint(void **state) {
    (void)state;
    const char *images[] = {"astronaut.png", "camera.png"};
    for (size_t i = 0; i < 2; ++i) {
        gray_image scene = load(images[i]);
        crop_spec spec = paper_crop;
        spec.angle = 30;
        gray_image t;
        evoreg_pose p;
        char err[256];
        assert_int_equal(synth_case(&scene, &spec, NULL, 1, &t, &p, err, sizeof err), 0);
        const evoreg_image sv = gray_image_view(&scene), tv = gray_image_view(&t);
        const evoreg_turned_pose truth = {p.x, p.y, p.s, 30};
        const float at = turned_error_at(&sv, &tv, truth);
        const evoreg_turned_pose near[] = {{p.x, p.y, p.s, 28}, {p.x, p.y, p.s, 32},
                                           {p.x, p.y, p.s, 0},  {p.x + 1, p.y, p.s, 30},
                                           {p.x, p.y - 1, p.s, 30}};
        for (size_t k = 0; k < sizeof near / sizeof near[0]; ++k) {
            const float there = turned_error_at(&sv, &tv, near[k]);
            if (!(there > 2 * at))
                fail_msg("%s: error %g at the truth, %g at (%d, %d, %g, %g)", images[i],
                         (double)at, (double)there, near[k].x, near[k].y, (double)near[k].s,
                         (double)near[k].angle);
        }
        gray_image_free(&t);
        gray_image_free(&scene);
    }
}

/* raster_line() on an axis is the outline raster_rect() draws, 2 px across
 * the edge (so that the overlay's turned footprint is outlined as its
 * unturned one is); dashed, 6 px on and 4 off from its start, as the
 * overlay's unturned dashes; a diagonal one stays within a pixel and a half
 * of its segment. */
static void lines_are_outlines(void **state) {
    (void)state;
    rgb_image a, b;
    assert_int_equal(rgb_image_alloc(&a, 64, 48), 0);
    assert_int_equal(rgb_image_alloc(&b, 64, 48), 0);
    raster_fill(&a, 0), raster_fill(&b, 0);
    raster_line(&a, 10, 12, 40, 12, 1, 1, 0xff0000);
    raster_line(&a, 50, 5, 50, 30, 1, 1, 0xff0000);
    raster_rect(&b, 9, 11, 32, 2, 0xff0000);
    raster_rect(&b, 49, 4, 2, 27, 0xff0000);
    assert_memory_equal(a.pixels, b.pixels, (size_t)64 * 48 * 3);
    raster_fill(&a, 0);
    raster_line(&a, 10, 20, 40, 20, 6, 10, 0xff0000);
    for (int x = 0; x < 64; ++x) {
        const int on = a.pixels[3 * (19 * 64 + x)] == 0xff;
        const int want = x >= 9 && x <= 40 && (x - 9) % 10 < 6;
        if (on != want) fail_msg("dashed at x = %d: %d, want %d", x, on, want);
    }
    raster_fill(&a, 0);
    raster_line(&a, 5.3, 4.1, 55.7, 41.9, 1, 1, 0xffffff);
    int drawn = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) {
            if (a.pixels[3 * (y * 64 + x)] == 0) continue;
            ++drawn;
            /* The pixel's centre from the line, across it. */
            const double dx = 55.7 - 5.3, dy = 41.9 - 4.1;
            const double d = fabs((x + 0.5 - 5.3) * dy - (y + 0.5 - 4.1) * dx) / hypot(dx, dy);
            if (d > 1.5) fail_msg("pixel (%d, %d) is %.2f px off the line", x, y, d);
        }
    assert_true(drawn > 2 * 60);
    rgb_image_free(&a);
    rgb_image_free(&b);
}

/* Every distortion at two strengths: repeatable to the byte, a measurable
 * change that grows with the strength; the seeded ones change with the seed. */
typedef struct distortion_case {
    distortion mild, strong;
    int seeded;
    double min_change;  /* mean absolute difference of the mild one, gray levels */
} distortion_case;

static const distortion_case distortions[] = {
    {{DISTORT_BLUR, 1.0, 0}, {DISTORT_BLUR, 4.0, 0}, 0, 0.5},
    {{DISTORT_NOISE, 5.0, 0}, {DISTORT_NOISE, 30.0, 0}, 1, 2.0},
    {{DISTORT_VORTEX, 20.0, 0}, {DISTORT_VORTEX, 90.0, 0}, 0, 0.5},
    {{DISTORT_SMUDGE, 3.0, 0}, {DISTORT_SMUDGE, 15.0, 0}, 1, 0.5},
};

static void distortions_are_deterministic_and_measurable(void **state) {
    (void)state;
    gray_image scene = load("astronaut.png");
    evoreg_pose truth;
    gray_image clean = paper_case(&scene, NULL, 1, &truth);
    for (size_t k = 0; k < sizeof distortions / sizeof distortions[0]; ++k) {
        const distortion_case *c = &distortions[k];
        gray_image a, b, other, strong;
        char err[256];
        assert_int_equal(distortion_apply(&c->mild, 42, 0, &clean, &a, err, sizeof err), 0);
        assert_int_equal(distortion_apply(&c->mild, 42, 0, &clean, &b, err, sizeof err), 0);
        assert_int_equal(distortion_apply(&c->mild, 43, 0, &clean, &other, err, sizeof err), 0);
        assert_int_equal(distortion_apply(&c->strong, 42, 0, &clean, &strong, err, sizeof err), 0);
        assert_true(same_bytes(&a, &b));
        assert_int_equal(same_bytes(&a, &other), !c->seeded);
        const double mild = mean_abs_diff(&clean, &a), hard = mean_abs_diff(&clean, &strong);
        print_message("%-7s mild %.2f strong %.2f gray levels\n",
                      k == 0 ? "blur" : k == 1 ? "noise" : k == 2 ? "vortex" : "smudge", mild, hard);
        assert_true(mild >= c->min_change);
        assert_true(hard > 1.5 * mild);
        gray_image_free(&a), gray_image_free(&b), gray_image_free(&other), gray_image_free(&strong);
    }
    gray_image_free(&clean);
    gray_image_free(&scene);
}

/* Noise has the standard deviation asked for (mid-gray, so nothing clamps);
 * blur keeps the mean and removes the high frequencies; a vortex leaves the
 * pixels beyond its radius alone; length 0 and angle 0 change nothing. */
static void distortions_do_what_they_say(void **state) {
    (void)state;
    gray_image flat, out;
    char err[256];
    assert_int_equal(gray_image_alloc(&flat, 200, 100), 0);
    memset(flat.pixels, 128, 200 * 100);
    const distortion noise = {DISTORT_NOISE, 12.0, 0};
    assert_int_equal(distortion_apply(&noise, 5, 0, &flat, &out, err, sizeof err), 0);
    double sum = 0, sq = 0;
    for (int k = 0; k < 200 * 100; ++k) sum += out.pixels[k] - 128.0, sq += (out.pixels[k] - 128.0) * (out.pixels[k] - 128.0);
    const double mean = sum / 20000, sd = sqrt(sq / 20000 - mean * mean);
    assert_near(mean, 0, 0.5);
    assert_near(sd, 12.0, 0.5);
    gray_image_free(&out);
    gray_image_free(&flat);

    gray_image scene = load("astronaut.png");
    evoreg_pose truth;
    gray_image t = paper_case(&scene, NULL, 1, &truth);
    const distortion blur = {DISTORT_BLUR, 2.0, 0};
    assert_int_equal(distortion_apply(&blur, 1, 0, &t, &out, err, sizeof err), 0);
    double m0 = 0, m1 = 0, g0 = 0, g1 = 0;
    for (int y = 0; y < t.height; ++y)
        for (int x = 0; x + 1 < t.width; ++x) {
            const size_t i = (size_t)y * (size_t)t.width + (size_t)x;
            m0 += t.pixels[i], m1 += out.pixels[i];
            g0 += fabs((double)t.pixels[i + 1] - t.pixels[i]);
            g1 += fabs((double)out.pixels[i + 1] - out.pixels[i]);
        }
    assert_near(m1 / m0, 1.0, 0.01);
    assert_true(g1 < 0.7 * g0);
    gray_image_free(&out);

    const distortion swirl = {DISTORT_VORTEX, 60.0, 30.0};
    assert_int_equal(distortion_apply(&swirl, 1, 0, &t, &out, err, sizeof err), 0);
    int changed_inside = 0, changed_outside = 0;
    for (int y = 0; y < t.height; ++y)
        for (int x = 0; x < t.width; ++x) {
            const double dx = x + 0.5 - t.width / 2.0, dy = y + 0.5 - t.height / 2.0;
            const size_t i = (size_t)y * (size_t)t.width + (size_t)x;
            const int changed = t.pixels[i] != out.pixels[i];
            if (sqrt(dx * dx + dy * dy) >= 30.0) changed_outside += changed;
            else changed_inside += changed;
        }
    assert_int_equal(changed_outside, 0);
    assert_true(changed_inside > 500);
    gray_image_free(&out);

    const distortion nothing[] = {{DISTORT_VORTEX, 0.0, 0}, {DISTORT_SMUDGE, 0.0, 0}, {DISTORT_NOISE, 0.0, 0}};
    for (size_t k = 0; k < 3; ++k) {
        assert_int_equal(distortion_apply(&nothing[k], 1, 0, &t, &out, err, sizeof err), 0);
        assert_true(same_bytes(&t, &out));
        gray_image_free(&out);
    }
    gray_image_free(&t);
    gray_image_free(&scene);
}

/* Stretching changes the size, and the truth follows: the mean scale of the
 * two axes, footprint centred on the region. */
static void stretch_moves_the_truth(void **state) {
    (void)state;
    gray_image scene = load("camera.png");
    distortion_list list = {{{DISTORT_STRETCH, 1.2, 0.9}}, 1};
    evoreg_pose truth;
    gray_image t = paper_case(&scene, &list, 1, &truth);
    assert_int_equal(t.width, 204);   /* round(170 * 1.2) */
    assert_int_equal(t.height, 124);  /* round(138 * 0.9) */
    assert_near(truth.s, sqrt(85.0 / 204 * (69.0 / 124)), 1e-6);
    int32_t fw, fh;
    assert_ok(evoreg_footprint(t.width, t.height, truth.s, &fw, &fh));
    assert_near(truth.x + fw / 2.0, 109 + 85 / 2.0, 0.51);
    assert_near(truth.y + fh / 2.0, 117 + 69 / 2.0, 0.51);
    gray_image_free(&t);
    gray_image_free(&scene);
}

/* A list applies in order, each item its own stream: adding an item after
 * the noise leaves the noise as it was. */
static void list_items_have_their_own_streams(void **state) {
    (void)state;
    gray_image scene = load("astronaut.png");
    evoreg_pose truth;
    distortion_list one = {{{DISTORT_NOISE, 10, 0}}, 1};
    distortion_list two = {{{DISTORT_NOISE, 10, 0}, {DISTORT_SMUDGE, 0, 0}}, 2};
    gray_image a = paper_case(&scene, &one, 9, &truth), b = paper_case(&scene, &two, 9, &truth);
    assert_true(same_bytes(&a, &b));
    gray_image_free(&a), gray_image_free(&b);
    gray_image_free(&scene);
}

/* The objective at pose. */
static float error_at(const evoreg_image *scene, const evoreg_image *tmpl, const evoreg_config *c,
                      evoreg_pose pose) {
    size_t n;
    assert_ok(evoreg_workspace_size(c, scene->width, scene->height, tmpl->width, tmpl->height, &n));
    void *ws = malloc(n);
    assert_non_null(ws);
    evoreg_evaluation e;
    assert_ok(evoreg_evaluate(scene, tmpl, c, pose, ws, n, &e));
    free(ws);
    return e.error;
}

/* The robustness check: at a mild strength of each distortion the
 * paper case is still found by the library's default method (auto), on
 * both images: within distance 1 of the truth, except that a stretch's
 * truth is a convention (synth), which the objective's own minimum may miss
 * by a pixel (README, "Distorted templates": d = 1.00 for 1.05,0.95); there
 * the result must fit at least as well as the truth, and lie within 2. */
static void mild_distortions_still_register(void **state) {
    (void)state;
    const distortion mild[] = {{DISTORT_BLUR, 1.0, 0}, {DISTORT_NOISE, 10.0, 0},
                               {DISTORT_VORTEX, 10.0, 0}, {DISTORT_SMUDGE, 3.0, 0},
                               {DISTORT_STRETCH, 1.05, 0.95}};
    const char *images[] = {"astronaut.png", "camera.png"};
    for (size_t i = 0; i < 2; ++i) {
        gray_image scene = load(images[i]);
        const evoreg_image sv = gray_image_view(&scene);
        for (size_t k = 0; k < sizeof mild / sizeof mild[0]; ++k) {
            distortion_list list = {{mild[k]}, 1};
            evoreg_pose truth;
            gray_image t = paper_case(&scene, &list, 1, &truth);
            const evoreg_image tv = gray_image_view(&t);
            evoreg_config c;
            assert_ok(evoreg_config_init(&c, 256, 256, t.width, t.height));
            c.x_min = 0, c.x_max = 255, c.y_min = 0, c.y_max = 255;
            c.s_min = 0.2f, c.s_max = 1.5f;
            const evoreg_result r = register_ok(&sv, &tv, &c);
            float d;
            assert_ok(evoreg_distance(t.width, t.height, r.pose, truth, &d));
            char what[64];
            distortion_describe(&mild[k], what, sizeof what);
            print_message("%-10s %-14s d = %.3f\n", images[i], what, (double)d);
            if (mild[k].kind != DISTORT_STRETCH) {
                assert_true(d < 1.0f);
            } else {
                assert_true(d < 2.0f);
                assert_true(r.error <= error_at(&sv, &tv, &c, truth));
            }
            gray_image_free(&t);
        }
        gray_image_free(&scene);
    }
}

/* Any turn (angles [-180, 180]) finds turned crops that the turned search
 * lost before it kept several angles a place (issue 20): camera's at 23.4
 * degrees was found 4 px off at a smaller size and called reliable; coins'
 * at -137.3 degrees 45 px away; and two it lost before its sweep tried the
 * corners around each ranked place: coins' at 12.9 degrees (another coin,
 * 100 px away) and camera's at 20.9 (a 9 x 8 blob); and two it lost while
 * its lists took footprints at one place and angle whose sides differ by
 * up to a quarter for one candidate: coins' at -102.9 degrees and camera's
 * at 154.5. The centre within 1 px, the angle within 1 degree, as
 * bench_user's rotated groups judge. */
static void any_turn_finds_turned_crops(void **state) {
    (void)state;
    const struct {
        const char *image;
        crop_spec spec;
    } cases[] = {{"camera.png", {135, 178, 58, 34, 1.99, 23.4}},
                 {"coins.png", {128, 83, 26, 44, 1.96, -137.3}},
                 {"coins.png", {166, 12, 33, 49, 0.89, 12.9}},
                 {"camera.png", {10, 171, 55, 50, 0.89, 20.9}},
                 {"coins.png", {115, 120, 34, 31, 1.13, -102.9}},
                 {"camera.png", {192, 149, 26, 53, 1.26, 154.5}}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        gray_image scene = load(cases[k].image);
        const evoreg_image sv = gray_image_view(&scene);
        char err[256];
        gray_image t;
        evoreg_pose truth;
        assert_int_equal(synth_case(&scene, &cases[k].spec, NULL, 1, &t, &truth, err, sizeof err),
                         0);
        const evoreg_image tv = gray_image_view(&t);
        evoreg_config c;
        assert_ok(evoreg_config_init(&c, sv.width, sv.height, t.width, t.height));
        c.angle_min = EVOREG_REAL(-180.0), c.angle_max = EVOREG_REAL(180.0);
        const evoreg_result r = register_ok(&sv, &tv, &c);
        const double cx = cases[k].spec.x + 0.5 * cases[k].spec.width;
        const double cy = cases[k].spec.y + 0.5 * cases[k].spec.height;
        double off = fabs((double)r.angle - cases[k].spec.angle);
        if (off > 180) off = 360 - off;
        print_message("%-10s centre (%.1f, %.1f), truth (%.1f, %.1f); angle %.2f, truth %.2f\n",
                      cases[k].image, (double)r.centre_x, (double)r.centre_y, cx, cy,
                      (double)r.angle, cases[k].spec.angle);
        assert_true(hypot((double)r.centre_x - cx, (double)r.centre_y - cy) <= 1.0);
        assert_true(off <= 1.0);
        gray_image_free(&t);
        gray_image_free(&scene);
    }
}

/* A turned template with copies at its own angle is not reliable: crops
 * of the chessboard (kinds/256), each turned as `evoreg synth --angle`
 * turns it, lie again at their angle wherever the board repeats (a square
 * pair's period away), so whichever copy the search returns, the verdict
 * must see another nearly as good. Three crops whose copies the turned
 * search's few candidates did not hold, whose verdict called them reliable
 * before its scans at the result's angle (each fails without them, tried).
 * The rival's score within 0.001 of the result's: a copy, not a blob. */
static void turned_copies_are_not_reliable(void **state) {
    (void)state;
    const crop_spec crops[] = {
        {7, 119, 71, 63, 1.73, -90.3}, {28, 95, 33, 40, 1.36, -91.2}, {118, 27, 46, 79, 1.51, 101.2}};
    gray_image scene = load("kinds/256/chessboard_GRAY.png");
    const evoreg_image sv = gray_image_view(&scene);
    for (size_t k = 0; k < sizeof crops / sizeof crops[0]; ++k) {
        char err[256];
        gray_image t;
        evoreg_pose truth;
        assert_int_equal(synth_case(&scene, &crops[k], NULL, 1, &t, &truth, err, sizeof err), 0);
        const evoreg_image tv = gray_image_view(&t);
        evoreg_config c;
        assert_ok(evoreg_config_init(&c, sv.width, sv.height, t.width, t.height));
        c.angle_min = EVOREG_REAL(-180.0), c.angle_max = EVOREG_REAL(180.0);
        const evoreg_result r = register_ok(&sv, &tv, &c);
        print_message("crop %zu: score %.6f, rival %.6f, reliable %d\n", k, (double)r.score,
                      (double)r.rival_score, r.reliable);
        assert_true(r.score >= EVOREG_RELIABLE_SCORE_REAL);
        assert_false(r.reliable);
        assert_true((double)r.rival_score >= (double)r.score - 0.001);
        gray_image_free(&t);
    }
    gray_image_free(&scene);
}

/* Every character the plots draw has a glyph of its own, and text lands
 * where the glyph says. */
static void font_covers_the_plots(void **state) {
    (void)state;
    const uint8_t *unknown = font_glyph('?');
    assert_non_null(unknown);
    const char *needed = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 .,:;-+/()[]%=_<>'\"*#!";
    for (const char *p = needed; *p; ++p) assert_true(font_glyph(*p) != unknown);
    assert_true(font_glyph('~') == unknown);
    rgb_image img;
    assert_int_equal(rgb_image_alloc(&img, 20, 20), 0);
    raster_fill(&img, 0xffffff);
    raster_text(&img, 3, 4, 1, -1, 0, "7", 0x000000);
    const uint8_t *seven = font_glyph('7');
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 20; ++x) {
            const int in = x >= 3 && x < 3 + FONT_WIDTH && y >= 4 && y < 4 + FONT_HEIGHT;
            const int ink = in && (seven[y - 4] >> (FONT_WIDTH - 1 - (x - 3)) & 1);
            assert_int_equal(img.pixels[3 * (y * 20 + x)], ink ? 0 : 255);
        }
    assert_int_equal(raster_text_width("ab", 2), 22);
    rgb_image_free(&img);
}

static plot_series sample_series(int k) {
    plot_series s;
    memset(&s, 0, sizeof s);
    static const char *labels[] = {"simplex", "annealing/keep-best", "genetic", "swarm", "exhaustive"};
    s.label = labels[k % 5];
    s.summary.runs = 50;
    s.summary.histogram[0] = 10 * k;
    s.summary.histogram[9] = 50 - 10 * k;
    s.summary.successes = 10 * k;
    return s;
}

/* SVG parses as XML (xmllint) and names every method; the PNG decodes with
 * stb_image at plot_size()'s size, with the success bar in green. */
static void plots_parse_and_decode(void **state) {
    (void)state;
    for (int n = 1; n <= 5; n += 4) {
        plot_series series[5];
        for (int k = 0; k < n; ++k) series[k] = sample_series(k);
        char svg_path[] = "/tmp/evoreg-plot-XXXXXX";
        const int fd = mkstemp(svg_path);
        assert_true(fd >= 0);
        FILE *f = fdopen(fd, "w+b");
        assert_int_equal(plot_svg(f, "title & <escapes>", series, n), 0);
        fclose(f);
        char command[128];
        snprintf(command, sizeof command, "xmllint --noout %s", svg_path);
        assert_int_equal(system(command), 0);
        f = fopen(svg_path, "rb");
        char text[65536];
        const size_t len = fread(text, 1, sizeof text - 1, f);
        text[len] = '\0';
        fclose(f);
        unlink(svg_path);
        for (int k = 0; k < n; ++k) assert_non_null(strstr(text, series[k].label));
        assert_non_null(strstr(text, "distance to truth"));

        FILE *png = tmpfile();
        assert_int_equal(plot_png(png, "title", series, n), 0);
        const long size = ftell(png);
        rewind(png);
        unsigned char *bytes = malloc((size_t)size);
        assert_int_equal(fread(bytes, 1, (size_t)size, png), (size_t)size);
        fclose(png);
        int w, h, ch;
        unsigned char *px = stbi_load_from_memory(bytes, (int)size, &w, &h, &ch, 3);
        assert_non_null(px);
        int ew, eh;
        plot_size(n, &ew, &eh);
        assert_int_equal(w, ew);
        assert_int_equal(h, eh);
        assert_int_equal(ew, 20 + 300 * (n < 2 ? 2 : n > 4 ? 4 : n));
        assert_int_equal(eh, 50 + 290 * ((n + 3) / 4));
        int green = 0;
        for (int k = 0; k < w * h; ++k) green += px[3 * k] == 0x2c && px[3 * k + 1] == 0xa0;
        assert_true(n == 1 || green > 0);
        stbi_image_free(px);
        free(bytes);
    }
}

static const variant *find(const char *label) {
    const variant *v = variant_find(label, strlen(label));
    if (v == NULL) fail_msg("no variant %s", label);
    return v;
}

static evoreg_config make(const char *label, int preprocess, const config_options *o,
                          config_defaults defaults, const evoreg_image *scene,
                          const evoreg_image *tmpl) {
    evoreg_config c;
    size_t need;
    assert_int_equal(config_make("test", find(label), preprocess, o, defaults, scene, tmpl,
                                 "tmpl", &c, &need), 0);
    return c;
}

/* bench runs the paper's protocol: its box, 1000 evaluations, no pixel
 * budget, the simplex on its grid and the others without pre-processing;
 * register the library's defaults, exhaustive unbounded unless told. */
static void bench_configs_are_the_papers(void **state) {
    (void)state;
    gray_image scene = load("astronaut.png");
    evoreg_pose truth;
    gray_image t = paper_case(&scene, NULL, 1, &truth);
    const evoreg_image sv = gray_image_view(&scene), tv = gray_image_view(&t);
    config_options none;
    memset(&none, 0, sizeof none);
    const char *labels[] = {"simplex", "annealing", "genetic", "swarm", "auto"};
    const evoreg_preprocess paper[] = {EVOREG_PREPROCESS_GRID, EVOREG_PREPROCESS_NONE,
                                       EVOREG_PREPROCESS_NONE, EVOREG_PREPROCESS_NONE};
    for (size_t k = 0; k < 5; ++k) {
        const evoreg_config c = make(labels[k], PREPROCESS_DEFAULT, &none, DEFAULTS_BENCH, &sv, &tv);
        assert_int_equal(c.budget, 1000);
        assert_true(c.pixel_budget == 0);
        assert_int_equal(c.x_min, 0);
        assert_int_equal(c.x_max, 255);
        assert_int_equal(c.y_max, 255);
        assert_true(c.s_min == 0.2f && c.s_max == 1.5f);
        if (k < 4) assert_int_equal(c.preprocess, paper[k]);
        else assert_int_equal(c.method, EVOREG_METHOD_AUTO);
    }
    const evoreg_config p = make("swarm", EVOREG_PREPROCESS_PYRAMID, &none, DEFAULTS_BENCH, &sv, &tv);
    assert_int_equal(p.preprocess, EVOREG_PREPROCESS_PYRAMID);
    evoreg_config lib;
    assert_ok(evoreg_config_init(&lib, sv.width, sv.height, tv.width, tv.height));
    const evoreg_config r = make("simplex", PREPROCESS_DEFAULT, &none, DEFAULTS_LIBRARY, &sv, &tv);
    assert_int_equal(r.preprocess, lib.preprocess);
    assert_true(r.pixel_budget == lib.pixel_budget);
    assert_int_equal(r.budget, evoreg_budget(&lib)); /* the library's choice, made explicit */
    const evoreg_config e = make("exhaustive", PREPROCESS_DEFAULT, &none, DEFAULTS_LIBRARY, &sv, &tv);
    assert_int_equal(e.budget, UINT32_MAX);
    assert_true(e.pixel_budget == 0);
    /* Options given win over every default. */
    config_options o;
    memset(&o, 0, sizeof o);
    char a0[] = "--pixel-budget", a1[] = "5000", a2[] = "--min-side", a3[] = "12";
    char *argv[] = {a0, a1, a2, a3};
    for (int k = 0; k < 4; ++k) assert_int_equal(config_option("test", 4, argv, &k, &o), 1);
    const evoreg_config g = make("exhaustive", PREPROCESS_DEFAULT, &o, DEFAULTS_BENCH, &sv, &tv);
    assert_true(g.pixel_budget == 5000);
    assert_int_equal(g.pyramid.min_side, 12);
    gray_image_free(&t);
    gray_image_free(&scene);
}

/* annealing/fresh and swarm/paper are the plain methods' configs; `all`
 * holds neither, nor exhaustive, and starts with auto. */
static void other_names_are_the_same_config(void **state) {
    (void)state;
    gray_image scene = load("camera.png");
    evoreg_pose truth;
    gray_image t = paper_case(&scene, NULL, 1, &truth);
    const evoreg_image sv = gray_image_view(&scene), tv = gray_image_view(&t);
    config_options none;
    memset(&none, 0, sizeof none);
    int others = 0;
    size_t count;
    const variant *table = variant_table(&count);
    for (size_t k = 0; k < count; ++k) {
        const variant *v = &table[k];
        if (v->same_as == NULL) continue;
        ++others;
        assert_false(variant_in_all(v));
        assert_ptr_equal(variant_canonical(v), find(v->same_as));
        const evoreg_config a = make(v->label, PREPROCESS_DEFAULT, &none, DEFAULTS_LIBRARY, &sv, &tv);
        const evoreg_config b = make(v->same_as, PREPROCESS_DEFAULT, &none, DEFAULTS_LIBRARY, &sv, &tv);
        assert_int_equal(a.method, b.method);
        assert_memory_equal(&a.annealing, &b.annealing, sizeof a.annealing);
        assert_memory_equal(&a.swarm, &b.swarm, sizeof a.swarm);
        assert_memory_equal(&a.genetic, &b.genetic, sizeof a.genetic);
        assert_memory_equal(&a.simplex, &b.simplex, sizeof a.simplex);
    }
    assert_int_equal(others, 2);
    assert_string_equal(table[0].label, "auto");
    assert_int_equal(table[count - 1].method, EVOREG_METHOD_EXHAUSTIVE);
    assert_false(variant_in_all(&table[count - 1]));
    gray_image_free(&t);
    gray_image_free(&scene);
}

/* The tool's method rows are the library's list (EVOREG_METHOD_LIST): one
 * plain row a method, labelled with its name, the default (auto) first and
 * the prover (exhaustive) last, each preset after its method's row; and what
 * the tool says a method reads is what evoreg_method_info() says of it. */
static void method_rows_are_the_library_list(void **state) {
    (void)state;
    size_t count;
    const variant *table = variant_table(&count);
    for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
        const variant *v = find(evoreg_method_name((evoreg_method)m));
        assert_int_equal(v->method, m);
        assert_null(v->tweak);
        evoreg_method_traits t;
        t.size = sizeof t;
        assert_ok(evoreg_method_info((evoreg_method)m, &t));
        assert_int_equal(variant_reads_preprocess(v), t.preprocessings != 0);
        assert_int_equal(variant_reads_seed(v), t.random);
        assert_int_equal(variant_proves(v), t.proves);
        assert_int_equal(variant_in_all(v), !t.proves);
        for (int p = 0; p < PREPROCESS_KINDS; ++p) {
            assert_int_equal(method_accepts((evoreg_method)m, (evoreg_preprocess)p),
                             t.preprocessings >> p & 1u);
            const evoreg_preprocess runs = variant_preprocess(v, (evoreg_preprocess)p);
            if (t.preprocessings != 0) assert_int_equal(runs, p);
            else assert_int_equal(runs, t.pyramid == EVOREG_PYRAMID_ALWAYS ? EVOREG_PREPROCESS_PYRAMID
                                                                           : EVOREG_PREPROCESS_NONE);
        }
    }
    size_t plain = 0;
    const variant *method = NULL;
    for (size_t k = 0; k < count; ++k) {
        if (table[k].tweak == NULL) {
            method = &table[k];
            ++plain;
            continue;
        }
        assert_non_null(method);
        assert_int_equal(table[k].method, method->method);
        const size_t n = strlen(method->label);
        assert_int_equal(strncmp(table[k].label, method->label, n), 0);
        assert_int_equal(table[k].label[n], '/');
    }
    assert_int_equal(plain, EVOREG_METHOD_COUNT_);
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 64, 64, 16, 16));
    assert_int_equal(table[0].method, c.method);
    assert_true(variant_proves(method));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(crops_follow_the_objective_rule),
        cmocka_unit_test(crops_outside_the_scene_fail),
        cmocka_unit_test(turned_crops_follow_the_convention),
        cmocka_unit_test(turned_crops_are_the_librarys_turned_footprint),
        cmocka_unit_test(lines_are_outlines),
        cmocka_unit_test(distortions_are_deterministic_and_measurable),
        cmocka_unit_test(distortions_do_what_they_say),
        cmocka_unit_test(stretch_moves_the_truth),
        cmocka_unit_test(list_items_have_their_own_streams),
        cmocka_unit_test(mild_distortions_still_register),
        cmocka_unit_test(any_turn_finds_turned_crops),
        cmocka_unit_test(turned_copies_are_not_reliable),
        cmocka_unit_test(font_covers_the_plots),
        cmocka_unit_test(plots_parse_and_decode),
        cmocka_unit_test(bench_configs_are_the_papers),
        cmocka_unit_test(other_names_are_the_same_config),
        cmocka_unit_test(method_rows_are_the_library_list),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
