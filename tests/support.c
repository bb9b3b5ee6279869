/* The header's static-linking section: the table of ranges. */
#define EVOREG_STATIC_LINKING_ONLY
#include "support.h"

#include <float.h>
#include <math.h>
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

#define LIMIT_ROW_(field, method, kind, lo, hi, flags) \
    {#field, offsetof(evoreg_config, field), method, kind, lo, hi, flags},
const limit_row limit_rows[] = {EVOREG_CONFIG_LIMITS(LIMIT_ROW_)};
#undef LIMIT_ROW_
const size_t limit_row_count = sizeof limit_rows / sizeof limit_rows[0];

evoreg_real real_up(evoreg_real v) {
#ifdef EVOREG_FIXED_POINT
    return v == INT32_MAX ? v : v + 1;
#else
    return nextafterf(v, INFINITY);
#endif
}

evoreg_real real_down(evoreg_real v) {
#ifdef EVOREG_FIXED_POINT
    return v == INT32_MIN ? v : v - 1;
#else
    return nextafterf(v, -INFINITY);
#endif
}

static uint32_t real_bits(evoreg_real v) {
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    return bits;
}

/* The first value added with given bits wins: an end's "inside" is not
 * undone by an extreme equal to it. */
static void add_value(limit_value *out, size_t *n, uint32_t bits, int inside) {
    for (size_t k = 0; k < *n; ++k)
        if (out[k].bits == bits) return;
    if (*n == LIMIT_VALUES_MAX) fail_msg("LIMIT_VALUES_MAX is too small");
    out[*n].bits = bits;
    out[*n].inside = inside;
    ++*n;
}

size_t limit_values(const limit_row *row, limit_value out[LIMIT_VALUES_MAX]) {
    typedef char four_byte_fields[sizeof(evoreg_real) == sizeof(uint32_t) ? 1 : -1];
    (void)sizeof(four_byte_fields);
    size_t n = 0;
    if (row->kind == EVOREG_LIMIT_REAL) {
        const int open_lo = (row->flags & EVOREG_LIMIT_OPEN_LO) != 0;
        const int open_hi = (row->flags & EVOREG_LIMIT_OPEN_HI) != 0;
        const evoreg_real lo = EVOREG_REAL(row->lo), hi = EVOREG_REAL(row->hi);
        add_value(out, &n, real_bits(open_lo ? real_up(lo) : lo), 1);
        add_value(out, &n, real_bits(open_hi ? real_down(hi) : hi), 1);
        add_value(out, &n, real_bits(open_lo ? lo : real_down(lo)), 0);
        add_value(out, &n, real_bits(open_hi ? hi : real_up(hi)), 0);
        /* The float's -0, equal to 0: inside a closed end at 0, not an open one. */
        if (row->lo == 0) add_value(out, &n, real_bits(EVOREG_REAL(-0.0)), !open_lo);
#ifdef EVOREG_FIXED_POINT
        add_value(out, &n, real_bits(INT32_MIN), 0);
        add_value(out, &n, real_bits(INT32_MAX), 0);
#else
        add_value(out, &n, real_bits(-FLT_MAX), 0);
        add_value(out, &n, real_bits(FLT_MAX), 0);
#endif
    } else {
        /* Closed ranges of uint32_t; an int32_t field's negative values are
         * its bits above 2^31 - 1. */
        const uint32_t lo = (uint32_t)row->lo, hi = (uint32_t)row->hi;
        add_value(out, &n, lo, 1);
        add_value(out, &n, hi, 1);
        if (row->flags & EVOREG_LIMIT_OR_ZERO) add_value(out, &n, 0, 1);
        if (lo > 0) {
            add_value(out, &n, lo - 1, 0);
            add_value(out, &n, 0, 0);
        }
        if (hi < UINT32_MAX) {
            add_value(out, &n, hi + 1, 0);
            add_value(out, &n, INT32_MAX, 0);
            add_value(out, &n, (uint32_t)INT32_MAX + 1, 0); /* INT32_MIN */
            add_value(out, &n, UINT32_MAX, 0);              /* -1 */
        }
    }
    return n;
}

void limit_set(evoreg_config *cfg, const limit_row *row, uint32_t bits) {
    memcpy((unsigned char *)cfg + row->offset, &bits, sizeof bits);
}

void limit_describe(const limit_row *row, uint32_t bits, char *buf, size_t size) {
    if (row->kind == EVOREG_LIMIT_REAL) {
        evoreg_real v;
        memcpy(&v, &bits, sizeof v);
        snprintf(buf, size, "%s = %.9g", row->name, EVOREG_REAL_TO_DOUBLE(v));
    } else {
        snprintf(buf, size, "%s = %lu", row->name, (unsigned long)bits);
    }
}

evoreg_status limit_refusal(const limit_row *row) {
    return row->offset == offsetof(evoreg_config, budget) ? EVOREG_ERR_BUDGET : EVOREG_ERR_CONFIG;
}

int limit_read(const limit_row *row, int method, int preprocess) {
    if (row->flags & EVOREG_LIMIT_EVERY) return 1;
    /* The exhaustive and auto ignore the preprocess field. */
    if (row->flags & EVOREG_LIMIT_PYRAMID)
        return method == EVOREG_METHOD_AUTO ||
               (method != EVOREG_METHOD_EXHAUSTIVE && preprocess == EVOREG_PREPROCESS_PYRAMID);
    return method == row->method;
}

void limit_only(evoreg_config *cfg, const limit_row *row) {
    /* Fewer than 2^24 steps over [s_min, s_max]: a single scale has one
     * point whatever the step. */
    if (row->offset == offsetof(evoreg_config, scale_step))
        cfg->s_min = cfg->s_max = EVOREG_REAL(1.0);
    /* The angle's range holds whichever end the row sets: the other end
     * at its own limit. */
    if (row->offset == offsetof(evoreg_config, angle_min)) cfg->angle_max = EVOREG_REAL(180.0);
    if (row->offset == offsetof(evoreg_config, angle_max)) cfg->angle_min = EVOREG_REAL(-180.0);
}
