#include "support.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <stb_image.h>

test_image image_load(const char *name) {
    char path[256];
    snprintf(path, sizeof path, "data/%s", name);
    int w = 0, h = 0, channels = 0;
    unsigned char *px = stbi_load(path, &w, &h, &channels, 1);
    if (px == NULL) fail_msg("cannot load %s: %s", path, stbi_failure_reason());
    test_image img = {px, {px, w, h, (size_t)w}};
    return img;
}

test_image image_random(int32_t width, int32_t height, size_t stride, uint64_t seed) {
    uint8_t *px = malloc(stride * (size_t)height);
    assert_non_null(px);
    uint64_t state = seed;
    for (size_t k = 0; k < stride * (size_t)height; ++k) px[k] = (uint8_t)(test_rand(&state) >> 56);
    test_image img = {px, {px, width, height, stride}};
    return img;
}

void image_free(test_image *image) {
    free(image->pixels);
    image->pixels = NULL;
}

test_image paper_template(const evoreg_image *scene) {
    const evoreg_image region = {scene->pixels + PAPER_Y * scene->stride + PAPER_X, 85, 69,
                                 scene->stride};
    uint8_t *px = malloc(170 * 138);
    assert_non_null(px);
    assert_ok(evoreg_resample(&region, px, 170, 138, 170));
    test_image img = {px, {px, 170, 138, 170}};
    return img;
}

evoreg_result register_ok(const evoreg_image *scene, const evoreg_image *tmpl,
                          const evoreg_config *cfg) {
    size_t n;
    assert_ok(evoreg_workspace_size(cfg, scene->width, scene->height, tmpl->width, tmpl->height, &n));
    void *ws = malloc(n);
    assert_non_null(ws);
    evoreg_result r;
    assert_ok(evoreg_register(scene, tmpl, cfg, ws, n, &r));
    free(ws);
    return r;
}

void assert_same_result(const evoreg_result *a, const evoreg_result *b) {
    assert_int_equal(a->pose.x, b->pose.x);
    assert_int_equal(a->pose.y, b->pose.y);
    assert_memory_equal(&a->pose.s, &b->pose.s, sizeof a->pose.s);
    assert_memory_equal(&a->error, &b->error, sizeof a->error);
    assert_int_equal(a->evaluations, b->evaluations);
    assert_int_equal(a->pixel_comparisons, b->pixel_comparisons);
    assert_int_equal(a->preprocess_evaluations, b->preprocess_evaluations);
    assert_int_equal(a->restarts, b->restarts);
    assert_int_equal(a->stop, b->stop);
}

uint64_t test_rand(uint64_t *state) {
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

int32_t test_rand_range(uint64_t *state, int32_t lo, int32_t hi) {
    return lo + (int32_t)(test_rand(state) % (uint64_t)(hi - lo + 1));
}

void assert_near_impl(double a, double b, double tolerance, const char *what, const char *file,
                      int line) {
    if (!(a - b <= tolerance && b - a <= tolerance)) {
        print_error("%s = %.9g, expected %.9g +- %.3g\n", what, a, b, tolerance);
        _fail(file, line);
    }
}

void assert_ok_impl(evoreg_status status, const char *what, const char *file, int line) {
    if (status != EVOREG_OK) {
        print_error("%s returned %d (%s)\n", what, (int)status, evoreg_status_string(status));
        _fail(file, line);
    }
}
