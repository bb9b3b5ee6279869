/* Hostile arguments to every entry point of evoreg.h, in both builds: NULL
 * for each pointer, sizes and strides at and past their limits, every
 * config field at and past its documented range (the size field too; NaN
 * and infinities in the float build's reals, out-of-range ints stored into
 * the enums), short, NULL, misaligned and overlapping workspaces, and
 * callbacks that stop, never stop or wreck the caller's config. Every call must return a documented status,
 * write nothing through its outputs unless it returns EVOREG_OK, and never
 * crash; where the header says which, the status is checked too.
 *
 * CASES THAT DEPENDED ON LIBRARY CHANGES (written against cbe545d, where
 * they failed; they pass since 2b40518, "the config is read once", which
 * also added EVOREG_ERR_OVERLAP, so they are no longer guarded):
 *   - callback_wrecks_config: a callback that clears the caller's config
 *     (cfg->progress = NULL, memset 0, memset 0xFF) during the run; needs
 *     the library to copy the config at entry (cbe545d kept reading the
 *     caller's struct and called the NULL progress pointer: SIGSEGV);
 *   - workspace_overlaps_images, and resample_hostile's overlapping
 *     output: refused with EVOREG_ERR_OVERLAP (cbe545d accepted them and
 *     the carve overwrote the images);
 *   - callbacks_stop_and_continue, grid_polls_the_callback: the callback
 *     asked before any work and during the simplex's grid (cbe545d called
 *     it after work only, and never during the grid);
 *   - negative enum values (-1, INT32_MIN) in evoreg_config.method and as
 *     the enum arguments of evoreg_status_string(), evoreg_method_name(),
 *     evoreg_stop_string() and evoreg_swarm_set_preset(): the header allows
 *     any int, but a C++ load of one as its enum type (values 0..INT32_MAX)
 *     is undefined, which UBSan reports (make sanitize; cbe545d:
 *     lib/validate.cpp:81 on method -1).
 *
 * Library bugs found by fuzz/ and fixed (reproducers in
 * fuzz/corpus/register/): genetic, asked to stop after its last
 * evaluation, reported EVOREG_STOP_CONVERGED (callback_stop_is_reported);
 * ssd() stepped its row pointers past the last row by a stride that a
 * one-row image may make huge (one_row_any_stride, under make sanitize). A
 * run stopped by the budget's coarse allowance before its first evaluation
 * is documented (evoreg_result.evaluations). The simplex without
 * pre-processing stepped its grid by an unchecked preprocess_factor of 0,
 * SIGFPE in the fixed build (simplex_grid_step_zero; fixed in 75eed69).
 * The pyramid's test of each footprint size was work outside the budget's
 * allowance, seconds for footprints far larger than the scene
 * (pyramid_size_tests_within_allowance). */
/* The header's static-linking section: EVOREG_CONFIG_SIZE_MIN and EVOREG_WORKSPACE_ALIGN. */
#define EVOREG_STATIC_LINKING_ONLY
#include <float.h>
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "../include/evoreg.h"
#include "method_runs.h"
#include "support.h"

#define SENTINEL 0xA5
#define WS_CAPACITY (8u << 20) /* holds every valid case here, population 65536 included */
#define BUDGET 20

/* What a case must return: OK, some error, or anything documented. */
enum { MUST_OK = 0, MUST_FAIL = -1, ANY = -2 };

/* Ints stored into enum fields and arguments: beyond the list, and below
 * zero (see the top). */
static const int32_t kBadEnums[] = {1000, INT32_MAX, -1, INT32_MIN};
#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

static int untouched(const void *p, size_t n) {
    const uint8_t *b = p;
    for (size_t k = 0; k < n; ++k)
        if (b[k] != SENTINEL) return 0;
    return 1;
}

/* A status in the header's list; EVOREG_ERR_INTERNAL, "a library invariant
 * failed (a bug)", counts as a failure here. */
static int documented(evoreg_status st) {
    int32_t v;
    memcpy(&v, &st, sizeof v);
    return v >= EVOREG_OK && v < EVOREG_STATUS_COUNT_ && v != EVOREG_ERR_INTERNAL;
}

#define CHECK(cond, what)                                                     \
    do {                                                                      \
        if (!(cond)) fail_msg("%s: %s (line %d)", (what), #cond, __LINE__); \
    } while (0)

static void set_enum(void *field, int32_t v) { memcpy(field, &v, sizeof v); }

/* Values no range admits, and the least and largest positive reals. */
#ifdef EVOREG_FIXED_POINT
static const evoreg_real kWildReals[] = {INT32_MIN, INT32_MAX, -1, 0, 1, INT32_MIN + 1};
#define TINY ((evoreg_real)1)
#define HUGE_REAL ((evoreg_real)INT32_MAX)
#else
static const evoreg_real kWildReals[] = {NAN, -NAN, INFINITY, -INFINITY, 0.0f, -0.0f, -1.0f,
                                         FLT_MAX, -FLT_MAX, 1.4e-45f, 1e30f};
#define TINY 1.4e-45f /* the least positive float (C99 has no FLT_TRUE_MIN) */
#define HUGE_REAL FLT_MAX
#endif

static int real_is_nan_or_inf(evoreg_real v) {
#ifdef EVOREG_FIXED_POINT
    (void)v;
    return 0;
#else
    return !isfinite(v);
#endif
}

/* ---- The fixture: a small valid case --------------------------------------- */

#define SW 48
#define SH 40
#define TW 16
#define TH 16
typedef struct fixture {
    test_image scene, tmpl;
    evoreg_config cfg; /* defaults with BUDGET */
    uint8_t *ws;       /* WS_CAPACITY bytes */
} fixture;

static int setup(void **state) {
    fixture *f = calloc(1, sizeof *f);
    f->scene = image_random(SW, SH, SW + 3, 11);
    f->tmpl = image_random(TW, TH, TW, 12);
    assert_ok(evoreg_config_init(&f->cfg, SW, SH, TW, TH));
    f->cfg.budget = BUDGET;
    f->ws = malloc(WS_CAPACITY);
    assert_non_null(f->ws);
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

/* Method numbers, and the simplex with its grid. */
#define GRID_SIMPLEX 100
static const int kMethods[] = {EVOREG_METHOD_EXHAUSTIVE, EVOREG_METHOD_SIMPLEX,
                               EVOREG_METHOD_ANNEALING,  EVOREG_METHOD_GENETIC,
                               EVOREG_METHOD_SWARM,      EVOREG_METHOD_AUTO,
                               GRID_SIMPLEX};

static evoreg_config config_for(const fixture *f, int method) {
    evoreg_config c = f->cfg;
    if (method == GRID_SIMPLEX) {
        c.method = EVOREG_METHOD_SIMPLEX;
        c.preprocess = EVOREG_PREPROCESS_GRID;
    } else {
        c.method = (evoreg_method)method;
    }
    return c;
}

/* ---- Checked calls ----------------------------------------------------------- */

/* A successful result: within the budget, the bounds and the limits. */
static void check_result(const evoreg_config *c, const evoreg_result *r, const char *what) {
    int32_t stop;
    memcpy(&stop, &r->stop, sizeof stop);
    CHECK(stop >= EVOREG_STOP_BUDGET && stop <= EVOREG_STOP_PIXEL_BUDGET, what);
    CHECK(r->evaluations <= evoreg_budget(c), what);
    if (c->pixel_budget != 0) CHECK(r->pixel_comparisons <= c->pixel_budget, what);
    if (r->evaluations == 0) {
        /* Why: no_evaluation_only_by_pixels_or_callback. */
        CHECK(!r->reliable, what);
        CHECK(r->pose.x == c->x_min && r->pose.y == c->y_min, what);
        CHECK(memcmp(&r->pose.s, &c->s_min, sizeof r->pose.s) == 0, what);
        return;
    }
    CHECK(r->pose.x >= c->x_min && r->pose.x <= c->x_max, what);
    CHECK(r->pose.y >= c->y_min && r->pose.y <= c->y_max, what);
    CHECK(r->pose.s >= c->s_min && r->pose.s <= c->s_max, what);
#ifndef EVOREG_FIXED_POINT
    CHECK(isfinite(r->error) && r->error >= 0.0f, what);
#else
    CHECK(r->error >= 0, what);
#endif
}

static evoreg_status checked_register(const evoreg_image *scene, const evoreg_image *tmpl,
                                      const evoreg_config *cfg, void *ws, size_t ws_size,
                                      const char *what) {
    evoreg_result r;
    memset(&r, SENTINEL, sizeof r);
    const evoreg_status st = evoreg_register(scene, tmpl, cfg, ws, ws_size, &r);
    CHECK(documented(st), what);
    if (st != EVOREG_OK)
        CHECK(untouched(&r, sizeof r), what);
    else
        check_result(cfg, &r, what);
    return st;
}

static evoreg_status checked_evaluate(const evoreg_image *scene, const evoreg_image *tmpl,
                                      const evoreg_config *cfg, evoreg_pose pose, void *ws,
                                      size_t ws_size, const char *what) {
    evoreg_evaluation e;
    memset(&e, SENTINEL, sizeof e);
    const evoreg_status st = evoreg_evaluate(scene, tmpl, cfg, pose, ws, ws_size, &e);
    CHECK(documented(st), what);
    if (st != EVOREG_OK) {
        CHECK(untouched(&e, sizeof e), what);
    } else {
        CHECK(e.fw >= 1 && e.fw <= EVOREG_MAX_DIMENSION && e.fh >= 1 && e.fh <= EVOREG_MAX_DIMENSION,
              what);
        CHECK(e.n_in + e.n_out == (uint64_t)e.fw * (uint64_t)e.fh, what);
    }
    return st;
}

static evoreg_status checked_size(const evoreg_config *cfg, int32_t sw, int32_t sh, int32_t tw,
                                  int32_t th, size_t *need, const char *what) {
    size_t n;
    memset(&n, SENTINEL, sizeof n);
    const evoreg_status st = evoreg_workspace_size(cfg, sw, sh, tw, th, &n);
    CHECK(documented(st), what);
    if (st != EVOREG_OK) CHECK(untouched(&n, sizeof n), what);
    *need = n;
    return st;
}

static void expect(evoreg_status st, int expected, const char *what) {
    if (expected == ANY) return;
    if (expected == MUST_FAIL) {
        if (st == EVOREG_OK) fail_msg("%s: accepted, expected an error", what);
    } else if ((int)st != expected) {
        fail_msg("%s: returned %d (%s), expected %d (%s)", what, (int)st, evoreg_status_string(st),
                 expected, evoreg_status_string((evoreg_status)expected));
    }
}

/* A config on the fixture's images through all three calls that judge
 * it: the size query, evaluate and register. They judge it alike. */
static void config_case(fixture *f, const evoreg_config *c, int expected, const char *what) {
    size_t need;
    const evoreg_status size_st = checked_size(c, SW, SH, TW, TH, &need, what);
    expect(size_st, expected, what);
    const int fits = size_st == EVOREG_OK && need <= WS_CAPACITY;
    const size_t ws_size = fits ? need : WS_CAPACITY;
    const evoreg_pose pose = {c->x_min, c->y_min, c->s_min};
    const evoreg_status reg_st =
        checked_register(&f->scene.view, &f->tmpl.view, c, f->ws, ws_size, what);
    const evoreg_status eval_st =
        checked_evaluate(&f->scene.view, &f->tmpl.view, c, pose, f->ws, ws_size, what);
    if (size_st != EVOREG_OK) {
        expect(reg_st, (int)size_st, what);
        CHECK(eval_st == size_st || eval_st == EVOREG_ERR_POSE, what);
    } else if (fits) {
        expect(reg_st, EVOREG_OK, what);
        expect(eval_st, EVOREG_OK, what);
    } else {
        expect(reg_st, EVOREG_ERR_WORKSPACE, what);
    }
}

/* ---- The helpers ---------------------------------------------------------------- */

static void version_and_names(void **state) {
    (void)state;
    assert_int_equal(evoreg_version(), EVOREG_VERSION_NUMBER);
    for (size_t k = 0; k < COUNT(kBadEnums); ++k) {
        evoreg_status st;
        evoreg_method m;
        evoreg_stop stop;
        evoreg_swarm_preset preset;
        set_enum(&st, kBadEnums[k]);
        set_enum(&m, kBadEnums[k]);
        set_enum(&stop, kBadEnums[k]);
        set_enum(&preset, kBadEnums[k]);
        assert_string_equal(evoreg_status_string(st), "unknown status");
        assert_null(evoreg_method_name(m));
        assert_string_equal(evoreg_stop_string(stop), "unknown stop reason");
        evoreg_swarm_config sc;
        memset(&sc, SENTINEL, sizeof sc);
        assert_int_equal(evoreg_swarm_set_preset(&sc, preset), EVOREG_ERR_CONFIG);
        assert_true(untouched(&sc, sizeof sc));
    }
    /* One past each list. */
    assert_string_equal(evoreg_status_string(EVOREG_STATUS_COUNT_), "unknown status");
    assert_null(evoreg_method_name(EVOREG_METHOD_COUNT_));
    assert_string_equal(evoreg_stop_string(EVOREG_STOP_COUNT_), "unknown stop reason");
    assert_int_equal(evoreg_swarm_set_preset(NULL, EVOREG_SWARM_CONSTRICTION), EVOREG_ERR_NULL);
    evoreg_swarm_preset two;
    set_enum(&two, 2);
    evoreg_swarm_config sc;
    memset(&sc, SENTINEL, sizeof sc);
    assert_int_equal(evoreg_swarm_set_preset(&sc, two), EVOREG_ERR_CONFIG);
    assert_true(untouched(&sc, sizeof sc));
}

static const int32_t kBadSides[] = {0, -1, INT32_MIN, EVOREG_MAX_DIMENSION + 1, INT32_MAX};
static const int32_t kGoodSides[] = {1, 2, EVOREG_MAX_DIMENSION};

static void footprint_and_distance(void **state) {
    (void)state;
    const evoreg_real scales[] = {EVOREG_REAL(1.0), EVOREG_REAL(0.5), TINY, HUGE_REAL};
    for (size_t a = 0; a < COUNT(kBadSides); ++a)
        for (size_t s = 0; s < COUNT(scales); ++s) {
            int32_t fw = 7, fh = 7;
            const int32_t bad = kBadSides[a];
            assert_int_not_equal(evoreg_footprint(bad, 5, scales[s], &fw, &fh), EVOREG_OK);
            assert_int_not_equal(evoreg_footprint(5, bad, scales[s], &fw, &fh), EVOREG_OK);
            assert_int_equal(fw, 7);
            assert_int_equal(fh, 7);
        }
    /* Scales: none but finite positive ones, and none whose footprint is
     * too large. */
    for (size_t k = 0; k < COUNT(kWildReals); ++k)
        for (size_t a = 0; a < COUNT(kGoodSides); ++a) {
            int32_t fw = 7, fh = 7;
            const evoreg_real s = kWildReals[k];
            const int32_t w = kGoodSides[a];
            const evoreg_status st = evoreg_footprint(w, 3, s, &fw, &fh);
            assert_true(documented(st));
            if (st != EVOREG_OK) {
                assert_int_equal(fw, 7);
                assert_int_equal(fh, 7);
                continue;
            }
            assert_false(real_is_nan_or_inf(s));
            assert_true(s > EVOREG_REAL(0.0));
            assert_true(fw >= 1 && fw <= EVOREG_MAX_DIMENSION && fh >= 1 && fh <= EVOREG_MAX_DIMENSION);
            assert_true(fabs(fw - w * EVOREG_REAL_TO_DOUBLE(s)) <= 1.0 || fw == 1);
        }
    /* The largest footprint, and one pixel more. */
    int32_t fw = 0, fh = 0;
    assert_ok(evoreg_footprint(EVOREG_MAX_DIMENSION, 1, EVOREG_REAL(1.0), &fw, &fh));
    assert_int_equal(fw, EVOREG_MAX_DIMENSION);
    assert_int_equal(evoreg_footprint(EVOREG_MAX_DIMENSION, 1, EVOREG_REAL(1.0) + EVOREG_REAL(0.001),
                                      &fw, &fh),
                     EVOREG_ERR_TOO_LARGE);
    assert_int_equal(evoreg_footprint(4, 4, EVOREG_REAL(1.0), NULL, &fh), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_footprint(4, 4, EVOREG_REAL(1.0), &fw, NULL), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_footprint(4, 4, EVOREG_REAL(1.0), NULL, NULL), EVOREG_ERR_NULL);

    /* Distance: positions up to the limit on either side, and past it. */
    const int32_t xs[] = {0, EVOREG_MAX_DIMENSION, -EVOREG_MAX_DIMENSION, EVOREG_MAX_DIMENSION + 1,
                          -EVOREG_MAX_DIMENSION - 1, INT32_MIN, INT32_MAX};
    for (size_t i = 0; i < COUNT(xs); ++i)
        for (size_t j = 0; j < COUNT(xs); ++j)
            for (size_t k = 0; k < COUNT(kWildReals); ++k) {
                const evoreg_pose a = {xs[i], xs[j], EVOREG_REAL(1.0)};
                const evoreg_pose b = {xs[j], xs[i], kWildReals[k]};
                evoreg_real d;
                memset(&d, SENTINEL, sizeof d);
                const evoreg_status st = evoreg_distance(5, 5, a, b, &d);
                assert_true(documented(st));
                const int in_range = i < 3 && j < 3;
                if (!in_range) assert_int_not_equal(st, EVOREG_OK);
                if (st != EVOREG_OK) {
                    assert_true(untouched(&d, sizeof d));
                } else {
                    assert_false(real_is_nan_or_inf(d));
                    assert_true(d >= EVOREG_REAL(0.0));
                }
            }
    for (size_t a = 0; a < COUNT(kBadSides); ++a) {
        const evoreg_pose p = {0, 0, EVOREG_REAL(1.0)};
        evoreg_real d;
        memset(&d, SENTINEL, sizeof d);
        assert_int_not_equal(evoreg_distance(kBadSides[a], 5, p, p, &d), EVOREG_OK);
        assert_int_not_equal(evoreg_distance(5, kBadSides[a], p, p, &d), EVOREG_OK);
        assert_true(untouched(&d, sizeof d));
    }
    const evoreg_pose p = {0, 0, EVOREG_REAL(1.0)};
    assert_int_equal(evoreg_distance(5, 5, p, p, NULL), EVOREG_ERR_NULL);
}

static void resample_hostile(void **state) {
    (void)state;
    uint8_t src_px[64], dst[256];
    for (size_t k = 0; k < sizeof src_px; ++k) src_px[k] = (uint8_t)(k * 37);
    const evoreg_image good = {src_px, 8, 8, 8};
    evoreg_image bad;
    const char *what = "resample";
#define RESAMPLE_FAILS(src, d, w, h, stride)                                  \
    do {                                                                      \
        memset(dst, SENTINEL, sizeof dst);                                    \
        const evoreg_status st_ = evoreg_resample((src), (d), (w), (h), (stride)); \
        CHECK(documented(st_) && st_ != EVOREG_OK, what);                    \
        CHECK(untouched(dst, sizeof dst), what);                              \
    } while (0)
    RESAMPLE_FAILS(NULL, dst, 4, 4, 4);
    RESAMPLE_FAILS(&good, NULL, 4, 4, 4);
    bad = good, bad.pixels = NULL;
    RESAMPLE_FAILS(&bad, dst, 4, 4, 4);
    for (size_t k = 0; k < COUNT(kBadSides); ++k) {
        bad = good, bad.width = kBadSides[k];
        RESAMPLE_FAILS(&bad, dst, 4, 4, 4);
        bad = good, bad.height = kBadSides[k];
        RESAMPLE_FAILS(&bad, dst, 4, 4, 4);
        RESAMPLE_FAILS(&good, dst, kBadSides[k], 4, 4);
        RESAMPLE_FAILS(&good, dst, 4, kBadSides[k], 4);
    }
    /* Strides short of the width, or whose last row's offset overflows. */
    const size_t strides[] = {0, 7, SIZE_MAX, SIZE_MAX / 2, (SIZE_MAX - 8) / 8 + 1};
    for (size_t k = 0; k < COUNT(strides); ++k) {
        bad = good, bad.stride = strides[k];
        RESAMPLE_FAILS(&bad, dst, 4, 4, 4);
    }
    const size_t dst_strides[] = {0, 3, SIZE_MAX, SIZE_MAX / 2, (SIZE_MAX - 4) / 4 + 1};
    for (size_t k = 0; k < COUNT(dst_strides); ++k) RESAMPLE_FAILS(&good, dst, 4, 4, dst_strides[k]);
#undef RESAMPLE_FAILS
    /* An output overlapping the input is refused (EVOREG_ERR_OVERLAP today;
     * the header's resample comment names no status), untouched; one right
     * after it is fine. */
    uint8_t block[128], before[128];
    for (size_t k = 0; k < sizeof block; ++k) block[k] = (uint8_t)(k * 11);
    memcpy(before, block, sizeof block);
    const evoreg_image in_block = {block, 8, 8, 8};
    const size_t starts[] = {0, 1, 48, 63};
    for (size_t k = 0; k < COUNT(starts); ++k) {
        const evoreg_status st = evoreg_resample(&in_block, block + starts[k], 4, 4, 4);
        assert_true(documented(st) && st != EVOREG_OK);
        assert_memory_equal(block, before, sizeof block);
    }
    assert_ok(evoreg_resample(&in_block, block + 64, 4, 4, 4));
    assert_memory_equal(block, before, 64);
    /* A one-row source: any stride whose offsets fit is valid, however
     * large, since no second row is addressed. (dst must hold dst_stride *
     * dst_h bytes, so its stride stays real.) */
    memset(dst, SENTINEL, sizeof dst);
    const evoreg_image one_row = {src_px, 8, 1, SIZE_MAX - 8};
    assert_ok(evoreg_resample(&one_row, dst, 4, 2, 4));
    assert_true(untouched(dst + 8, sizeof dst - 8));
    /* The largest side, both ways. */
    uint8_t *wide = malloc(EVOREG_MAX_DIMENSION);
    assert_non_null(wide);
    memset(wide, 9, EVOREG_MAX_DIMENSION);
    const evoreg_image row = {wide, EVOREG_MAX_DIMENSION, 1, EVOREG_MAX_DIMENSION};
    assert_ok(evoreg_resample(&row, dst, 1, 1, 1));
    assert_int_equal(dst[0], 9);
    uint8_t *column = malloc(EVOREG_MAX_DIMENSION);
    assert_non_null(column);
    assert_ok(evoreg_resample(&good, column, 1, EVOREG_MAX_DIMENSION, 1));
    free(column);
    free(wide);
}

/* ---- config_init and the size query --------------------------------------------- */

static void config_init_hostile(void **state) {
    (void)state;
    const int32_t sides[] = {0, -1, INT32_MIN, 1, 2, 8, 9, EVOREG_MAX_DIMENSION,
                             EVOREG_MAX_DIMENSION + 1, INT32_MAX};
    char what[96];
    for (size_t a = 0; a < COUNT(sides); ++a)
        for (size_t b = 0; b < COUNT(sides); ++b)
            for (size_t t = 0; t < 3; ++t) {
                /* Scene a x b; template 1 x 1, b x a, or a x a. */
                const int32_t sw = sides[a], sh = sides[b];
                const int32_t tw = t == 0 ? 1 : t == 1 ? sh : sw, th = t == 0 ? 1 : t == 1 ? sw : sw;
                snprintf(what, sizeof what, "config_init(%d, %d, %d, %d)", sw, sh, tw, th);
                evoreg_config c;
                memset(&c, SENTINEL, sizeof c);
                const evoreg_status st = evoreg_config_init(&c, sw, sh, tw, th);
                CHECK(documented(st), what);
                const int valid = sw >= 1 && sh >= 1 && tw >= 1 && th >= 1 &&
                                  sw <= EVOREG_MAX_DIMENSION && sh <= EVOREG_MAX_DIMENSION &&
                                  tw <= EVOREG_MAX_DIMENSION && th <= EVOREG_MAX_DIMENSION;
                if (!valid) CHECK(st != EVOREG_OK, what);
                if (st != EVOREG_OK) {
                    CHECK(untouched(&c, sizeof c), what);
                    continue;
                }
                /* The defaults are a config the library accepts. */
                size_t need;
                CHECK(checked_size(&c, sw, sh, tw, th, &need, what) == EVOREG_OK, what);
            }
    assert_int_equal(evoreg_config_init(NULL, 10, 10, 2, 2), EVOREG_ERR_NULL);
}

static void size_query_hostile(void **state) {
    fixture *f = *state;
    char what[96];
    size_t need;
    for (size_t k = 0; k < COUNT(kBadSides); ++k)
        for (int which = 0; which < 4; ++which) {
            int32_t d[4] = {SW, SH, TW, TH};
            d[which] = kBadSides[k];
            snprintf(what, sizeof what, "workspace_size side %d = %d", which, kBadSides[k]);
            CHECK(checked_size(&f->cfg, d[0], d[1], d[2], d[3], &need, what) != EVOREG_OK, what);
        }
    assert_int_equal(evoreg_workspace_size(NULL, SW, SH, TW, TH, &need), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_workspace_size(&f->cfg, SW, SH, TW, TH, NULL), EVOREG_ERR_NULL);
    /* A footprint at the largest side: valid, and far too large to allocate,
     * so refused with the fixture's workspace. */
    evoreg_config c = f->cfg;
    c.s_max = EVOREG_REAL((double)EVOREG_MAX_DIMENSION / TW);
    int32_t fw, fh;
    assert_ok(evoreg_footprint(TW, TH, c.s_max, &fw, &fh));
    assert_int_equal(fw, EVOREG_MAX_DIMENSION);
    config_case(f, &c, MUST_OK, "s_max at the largest footprint");
    c.s_max = real_up(c.s_max);
    while (evoreg_footprint(TW, TH, c.s_max, &fw, &fh) == EVOREG_OK) c.s_max = real_up(c.s_max);
    config_case(f, &c, EVOREG_ERR_TOO_LARGE, "s_max one step past the largest footprint");
}

/* The config's size field: only EVOREG_CONFIG_SIZE_MIN..sizeof is taken,
 * anything else refused by every entry point with EVOREG_ERR_CONFIG_SIZE,
 * and no more of the config read than the field allows: each config sits
 * in a buffer of exactly that many bytes (at least the field's own), which
 * ASan (make sanitize) holds the library to. */
static void config_size_hostile(void **state) {
    fixture *f = *state;
    const uint32_t full = (uint32_t)sizeof(evoreg_config), min = (uint32_t)EVOREG_CONFIG_SIZE_MIN;
    const uint32_t sizes[] = {0, 1, 3, 4, 8, min - 1, min, full, full + 1, full + 8,
                              0x80000000u, UINT32_MAX};
    char what[64];
    for (size_t k = 0; k < COUNT(sizes); ++k) {
        const uint32_t n = sizes[k];
        const size_t bytes = n < sizeof n ? sizeof n : n > full ? full : n;
        evoreg_config *c = malloc(bytes);
        assert_non_null(c);
        memcpy(c, &f->cfg, bytes);
        memcpy(c, &n, sizeof n); /* the size field comes first */
        snprintf(what, sizeof what, "config size %u", n);
        const int expected = n >= min && n <= full ? MUST_OK : EVOREG_ERR_CONFIG_SIZE;
        size_t need;
        expect(checked_size(c, SW, SH, TW, TH, &need, what), expected, what);
        const evoreg_pose pose = {0, 0, f->cfg.s_min};
        expect(checked_register(&f->scene.view, &f->tmpl.view, c, f->ws, WS_CAPACITY, what), expected,
               what);
        expect(checked_evaluate(&f->scene.view, &f->tmpl.view, c, pose, f->ws, WS_CAPACITY, what),
               expected, what);
        free(c);
    }
}

/* ---- Images ------------------------------------------------------------------------ */

static void images_hostile(void **state) {
    fixture *f = *state;
    const evoreg_config *c = &f->cfg;
    size_t need;
    assert_ok(evoreg_workspace_size(c, SW, SH, TW, TH, &need));
    const evoreg_pose pose = {0, 0, c->s_min};
    char what[96];
    for (int t = 0; t < 2; ++t) {
        const evoreg_image *good = t ? &f->tmpl.view : &f->scene.view;
        evoreg_image bad;
        /* Replaces the scene (t = 0) or the template (t = 1) with `bad`. */
#define IMAGE_FAILS(name, status)                                                               \
    do {                                                                                        \
        snprintf(what, sizeof what, "%s: %s", t ? "template" : "scene", name);                 \
        const evoreg_image *s_ = t ? &f->scene.view : &bad, *t_ = t ? &bad : &f->tmpl.view;     \
        expect(checked_register(s_, t_, c, f->ws, need, what), status, what);                   \
        expect(checked_evaluate(s_, t_, c, pose, f->ws, need, what), status, what);             \
    } while (0)
        bad = *good, bad.pixels = NULL;
        IMAGE_FAILS("pixels NULL", EVOREG_ERR_NULL);
        for (size_t k = 0; k < COUNT(kBadSides); ++k) {
            const int status = kBadSides[k] > 0 ? EVOREG_ERR_TOO_LARGE : EVOREG_ERR_IMAGE_SIZE;
            bad = *good, bad.width = kBadSides[k];
            IMAGE_FAILS("width", status);
            bad = *good, bad.height = kBadSides[k];
            IMAGE_FAILS("height", status);
        }
        bad = *good, bad.stride = (size_t)good->width - 1;
        IMAGE_FAILS("stride = width - 1", EVOREG_ERR_STRIDE);
        bad = *good, bad.stride = 0;
        IMAGE_FAILS("stride 0", EVOREG_ERR_STRIDE);
        const size_t h = (size_t)good->height, w = (size_t)good->width;
        const size_t huge[] = {SIZE_MAX, SIZE_MAX - 1, SIZE_MAX / 2, (SIZE_MAX - w) / h + 1};
        for (size_t k = 0; k < COUNT(huge); ++k) {
            bad = *good, bad.stride = huge[k];
            IMAGE_FAILS("stride near SIZE_MAX", EVOREG_ERR_TOO_LARGE);
        }
#undef IMAGE_FAILS
    }
    expect(checked_register(NULL, &f->tmpl.view, c, f->ws, need, "NULL scene"), EVOREG_ERR_NULL, "NULL scene");
    expect(checked_register(&f->scene.view, NULL, c, f->ws, need, "NULL template"), EVOREG_ERR_NULL,
           "NULL template");
    expect(checked_register(&f->scene.view, &f->tmpl.view, NULL, f->ws, need, "NULL config"),
           EVOREG_ERR_NULL, "NULL config");
    expect(checked_evaluate(NULL, &f->tmpl.view, c, pose, f->ws, need, "NULL scene"), EVOREG_ERR_NULL,
           "NULL scene");
    expect(checked_evaluate(&f->scene.view, NULL, c, pose, f->ws, need, "NULL template"),
           EVOREG_ERR_NULL, "NULL template");
    expect(checked_evaluate(&f->scene.view, &f->tmpl.view, NULL, pose, f->ws, need, "NULL config"),
           EVOREG_ERR_NULL, "NULL config");
    assert_int_equal(evoreg_register(&f->scene.view, &f->tmpl.view, c, f->ws, need, NULL),
                     EVOREG_ERR_NULL);
    assert_int_equal(evoreg_evaluate(&f->scene.view, &f->tmpl.view, c, pose, f->ws, need, NULL),
                     EVOREG_ERR_NULL);
    assert_int_equal(evoreg_register(NULL, NULL, NULL, NULL, 0, NULL), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_evaluate(NULL, NULL, NULL, pose, NULL, 0, NULL), EVOREG_ERR_NULL);
}

/* Runs every method on one valid case, with a small budget. */
static void register_every_method(const evoreg_image *scene, const evoreg_image *tmpl,
                                  const char *name) {
    const int32_t sw = scene->width, sh = scene->height, tw = tmpl->width, th = tmpl->height;
    char what[160];
    for (size_t m = 0; m < COUNT(kMethods); ++m) {
        snprintf(what, sizeof what, "%s, scene %dx%d stride %zu, template %dx%d, method %d", name,
                 sw, sh, scene->stride, tw, th, kMethods[m]);
        evoreg_config c;
        assert_ok(evoreg_config_init(&c, sw, sh, tw, th));
        if (kMethods[m] == GRID_SIMPLEX) {
            c.method = EVOREG_METHOD_SIMPLEX;
            c.preprocess = EVOREG_PREPROCESS_GRID; /* factor 1: short sides under 32 */
        } else {
            c.method = (evoreg_method)kMethods[m];
        }
        c.budget = 8;
        c.pixel_budget = 1u << 20; /* keeps the 32767 px cases quick */
        size_t need;
        CHECK(checked_size(&c, sw, sh, tw, th, &need, what) == EVOREG_OK, what);
        void *ws = malloc(need);
        assert_non_null(ws);
        expect(checked_register(scene, tmpl, &c, ws, need, what), EVOREG_OK, what);
        const evoreg_pose pose = {c.x_max, c.y_max, c.s_max};
        expect(checked_evaluate(scene, tmpl, &c, pose, ws, need, what), EVOREG_OK, what);
        free(ws);
    }
}

/* Valid extremes: one-pixel images and the largest side. */
static void images_at_the_limits(void **state) {
    (void)state;
    const int32_t cases[][4] = {
        /* scene w, h, template w, h */
        {1, 1, 1, 1}, {EVOREG_MAX_DIMENSION, 1, 1, 1}, {1, EVOREG_MAX_DIMENSION, 1, 1},
        {EVOREG_MAX_DIMENSION, 2, 3, 2}, {EVOREG_MAX_DIMENSION, 1, EVOREG_MAX_DIMENSION, 1},
    };
    for (size_t k = 0; k < COUNT(cases); ++k) {
        test_image scene = image_random(cases[k][0], cases[k][1], (size_t)cases[k][0], 100 + k);
        test_image tmpl = image_random(cases[k][2], cases[k][3], (size_t)cases[k][2], 200 + k);
        register_every_method(&scene.view, &tmpl.view, "at the limits");
        image_free(&scene);
        image_free(&tmpl);
    }
}

/* One-row images accept any stride whose offsets fit, however large: no
 * second row is addressed. Fails under sanitizers on main at cbe545d:
 * ssd() (lib/kernels/ssd.cpp) steps its row pointers by the stride after the last
 * row too, pointer arithmetic that wraps (undefined behaviour) for these
 * strides: clang's UBSan reports SIZE_MAX - w, GCC's (make sanitize; it
 * reads the offset as signed) 2^63. Last in the list, since the report
 * aborts the program. */
static void one_row_any_stride(void **state) {
    (void)state;
    const size_t strides[] = {(SIZE_MAX >> 1) + 1, SIZE_MAX - 40};
    for (size_t k = 0; k < COUNT(strides); ++k) {
        test_image scene = image_random(40, 1, 40, 300);
        test_image tmpl = image_random(5, 1, 5, 301);
        scene.view.stride = tmpl.view.stride = strides[k];
        register_every_method(&scene.view, &tmpl.view, "one row");
        image_free(&scene);
        image_free(&tmpl);
    }
}

/* ---- Config fields ------------------------------------------------------------------------ */

/* Every real field, with the method that reads it: none admits NaN or an
 * infinity, and no wild value may crash. */
typedef struct real_field {
    const char *name;
    size_t offset;
    int method; /* -1: every method */
} real_field;
#define RF(member, method) {#member, offsetof(evoreg_config, member), method}
static const real_field kRealFields[] = {
    RF(s_min, -1),
    RF(s_max, -1),
    RF(penalty, -1),
    RF(scale_step, EVOREG_METHOD_EXHAUSTIVE),
    RF(simplex.tolerance_s, EVOREG_METHOD_SIMPLEX),
    RF(simplex.tolerance_s, GRID_SIMPLEX),
    RF(simplex.tolerance_s, EVOREG_METHOD_ANNEALING),
    RF(annealing.t_start, EVOREG_METHOD_ANNEALING),
    RF(annealing.t_end, EVOREG_METHOD_ANNEALING),
    RF(annealing.initial_step, EVOREG_METHOD_ANNEALING),
    RF(genetic.q, EVOREG_METHOD_GENETIC),
    RF(swarm.inertia, EVOREG_METHOD_SWARM),
    RF(swarm.c_personal, EVOREG_METHOD_SWARM),
    RF(swarm.c_neighbour, EVOREG_METHOD_SWARM),
    RF(swarm.initial_velocity, EVOREG_METHOD_SWARM),
    RF(swarm.tolerance_s, EVOREG_METHOD_SWARM),
};
#undef RF

static void real_fields_wild(void **state) {
    fixture *f = *state;
    char what[128];
    for (size_t k = 0; k < COUNT(kRealFields); ++k)
        for (size_t m = 0; m < COUNT(kMethods); ++m) {
            const real_field *rf = &kRealFields[k];
            if (rf->method != -1 && rf->method != kMethods[m]) continue;
            for (size_t v = 0; v < COUNT(kWildReals); ++v) {
                evoreg_config c = config_for(f, kMethods[m]);
                memcpy((uint8_t *)&c + rf->offset, &kWildReals[v], sizeof(evoreg_real));
                snprintf(what, sizeof what, "method %d, %s = %g", kMethods[m], rf->name,
                         EVOREG_REAL_TO_DOUBLE(kWildReals[v]));
                config_case(f, &c, real_is_nan_or_inf(kWildReals[v]) ? MUST_FAIL : ANY, what);
            }
        }
}

/* Every row of the header's table of ranges (EVOREG_CONFIG_LIMITS), on
 * every run (method and pre-processing) and through every call that takes
 * a config: the values support.c's limit_values() gives (each end or just
 * inside an open one, just beyond each end, OR_ZERO's 0, the extremes of
 * the field's type) accepted inside the range and refused outside it with
 * the library's status where the run reads the field, every one accepted
 * where it does not (the row's value matters only to its readers). Then, by
 * hand, the rules the table does not hold. */
static void fields_at_their_ranges(void **state) {
    fixture *f = *state;
    evoreg_config c;
    char what[192], value[96];
    for (size_t k = 0; k < limit_row_count; ++k) {
        const limit_row *row = &limit_rows[k];
        limit_value values[LIMIT_VALUES_MAX];
        const size_t n = limit_values(row, values);
        for (size_t r = 0; r < RUN_COUNT; ++r) {
            const int method = kRuns[r][0], preprocess = kRuns[r][1];
            /* Annealing reads the simplex's tolerance_s: a hand case below. */
            if (row->offset == offsetof(evoreg_config, simplex.tolerance_s) &&
                method == EVOREG_METHOD_ANNEALING)
                continue;
            const int read = limit_read(row, method, preprocess);
            /* A run that cannot turn refuses any angle range but [0, 0]:
             * a hand case below. */
            const int angle_row = row->offset == offsetof(evoreg_config, angle_min) ||
                                  row->offset == offsetof(evoreg_config, angle_max);
            if (angle_row && (method == EVOREG_METHOD_EXHAUSTIVE || preprocess == EVOREG_PREPROCESS_GRID))
                continue;
            for (size_t v = 0; v < n; ++v) {
                c = f->cfg;
                c.method = (evoreg_method)method;
                c.preprocess = (evoreg_preprocess)preprocess;
                limit_only(&c, row);
                limit_set(&c, row, values[v].bits);
                limit_describe(row, values[v].bits, value, sizeof value);
                snprintf(what, sizeof what, "%s, preprocess %d: %s (%s, %s)",
                         evoreg_method_name((evoreg_method)method), preprocess, value,
                         values[v].inside ? "inside" : "outside", read ? "read" : "not read");
                config_case(f, &c, !read || values[v].inside ? MUST_OK : (int)limit_refusal(row),
                            what);
            }
        }
    }

    const int32_t M = EVOREG_MAX_DIMENSION;
#define EDGE(method, change, expected)                                      \
    do {                                                                    \
        c = config_for(f, method);                                          \
        change;                                                             \
        snprintf(what, sizeof what, "method %d: %s", (method), #change);   \
        config_case(f, &c, expected, what);                                 \
    } while (0)
    for (size_t m = 0; m < COUNT(kMethods); ++m) {
        const int meth = kMethods[m];
        /* Not in the table, statuses of their own. Bounds: |value| <= M,
         * max - min <= M, min <= max. */
        /* The grid over the widest box has more than 2^22 points: refused. */
        const int widest = meth == GRID_SIMPLEX ? ANY : MUST_OK;
        EDGE(meth, c.x_min = -M; c.x_max = 0, widest);
        EDGE(meth, c.x_min = 0; c.x_max = M, widest);
        EDGE(meth, c.x_min = M; c.x_max = M, MUST_OK);
        EDGE(meth, c.y_min = -M; c.y_max = -M, MUST_OK);
        EDGE(meth, c.x_min = -M - 1; c.x_max = -1, EVOREG_ERR_BOUNDS);
        EDGE(meth, c.x_min = -1; c.x_max = M, EVOREG_ERR_BOUNDS);
        EDGE(meth, c.y_min = M + 1; c.y_max = M + 1, EVOREG_ERR_BOUNDS);
        EDGE(meth, c.y_min = INT32_MIN; c.y_max = INT32_MAX, EVOREG_ERR_BOUNDS);
        EDGE(meth, c.x_min = 1; c.x_max = 0, EVOREG_ERR_BOUNDS);
        EDGE(meth, c.x_min = INT32_MAX; c.x_max = INT32_MIN, EVOREG_ERR_BOUNDS);
        /* Scales: 0 < s_min <= s_max, finite. */
        EDGE(meth, c.s_min = c.s_max, MUST_OK);
        EDGE(meth, c.s_min = real_up(c.s_max), EVOREG_ERR_SCALE);
        EDGE(meth, c.s_min = EVOREG_REAL(0.0), EVOREG_ERR_SCALE);
        EDGE(meth, c.s_min = TINY, MUST_OK);
        EDGE(meth, c.s_min = TINY; c.s_max = TINY, MUST_OK);
        EDGE(meth, c.s_min = real_down(EVOREG_REAL(0.0)), EVOREG_ERR_SCALE);
        EDGE(meth, c.s_max = HUGE_REAL, MUST_FAIL); /* too large, or too many exhaustive steps */
        /* Angles: min <= max (not in the table); a range but [0, 0] only
         * where the method turns (not the grid), with certify too (the
         * exhaustive's turned walk proves it). */
        const int turns = meth != GRID_SIMPLEX;
        EDGE(meth, c.angle_min = EVOREG_REAL(10.0); c.angle_max = EVOREG_REAL(-10.0), EVOREG_ERR_CONFIG);
        EDGE(meth, c.angle_min = EVOREG_REAL(-180.0); c.angle_max = EVOREG_REAL(180.0),
             turns ? MUST_OK : EVOREG_ERR_CONFIG);
        EDGE(meth, c.angle_min = c.angle_max = EVOREG_REAL(30.0), turns ? MUST_OK : EVOREG_ERR_CONFIG);
        EDGE(meth, c.angle_min = EVOREG_REAL(-5.0); c.angle_max = EVOREG_REAL(5.0); c.certify = 1,
             turns ? MUST_OK : EVOREG_ERR_CONFIG);
        EDGE(meth, c.angle_min = c.angle_max = EVOREG_REAL(0.0), MUST_OK);
        /* Not in the table, any value: the pixel budget and the seed. */
        EDGE(meth, c.pixel_budget = 0, MUST_OK);
        EDGE(meth, c.pixel_budget = 1, MUST_OK);
        EDGE(meth, c.pixel_budget = UINT64_MAX, MUST_OK);
        EDGE(meth, c.seed = 0, MUST_OK);
        EDGE(meth, c.seed = UINT64_MAX, MUST_OK);
    }
    const int E = EVOREG_METHOD_EXHAUSTIVE, S = EVOREG_METHOD_SIMPLEX, G = GRID_SIMPLEX;
    const int A = EVOREG_METHOD_ANNEALING, GA = EVOREG_METHOD_GENETIC, W = EVOREG_METHOD_SWARM;
    const int AU = EVOREG_METHOD_AUTO;
    /* Exhaustive: the table's (0, 30000] for scale_step, and a rule it does
     * not hold, fewer than 2^24 steps over [s_min, s_max]. */
#ifdef EVOREG_FIXED_POINT
    EDGE(E, c.scale_step = TINY, MUST_OK); /* 2^-16: 2^17 steps over [0.5, 2.5] */
#else
    EDGE(E, c.scale_step = TINY, EVOREG_ERR_CONFIG); /* far more than 2^24 steps */
#endif
    /* Annealing converges by the simplex's tolerance_s, (0, 30000], a rule
     * of its own: the table's row is the simplex's. */
    EDGE(A, c.simplex.tolerance_s = TINY, MUST_OK);
    EDGE(A, c.simplex.tolerance_s = EVOREG_REAL(30000.0), MUST_OK);
    EDGE(A, c.simplex.tolerance_s = real_up(EVOREG_REAL(30000.0)), EVOREG_ERR_CONFIG);
    EDGE(A, c.simplex.tolerance_s = HUGE_REAL, EVOREG_ERR_CONFIG);
    EDGE(A, c.simplex.tolerance_s = EVOREG_REAL(0.0), EVOREG_ERR_CONFIG);
    EDGE(A, c.simplex.tolerance_s = real_down(EVOREG_REAL(0.0)), EVOREG_ERR_CONFIG);
    /* The grid's factor within the table's 1..16 is also bound by both
     * images' short sides, with the grid only: 16 fits the fixture's
     * template, not one a pixel narrower. */
    c = config_for(f, G);
    c.simplex.preprocess_factor = 16;
    config_case(f, &c, MUST_OK, "grid factor 16, the template's side");
    evoreg_image narrow = f->tmpl.view;
    narrow.width = TW - 1;
    const evoreg_pose pose = {0, 0, c.s_min};
    size_t need;
    for (int grid = 1; grid >= 0; --grid) {
        c.preprocess = grid ? EVOREG_PREPROCESS_GRID : EVOREG_PREPROCESS_NONE;
        const int expected = grid ? EVOREG_ERR_CONFIG : EVOREG_OK;
        snprintf(what, sizeof what, "factor 16, a %d px template, preprocess %d", TW - 1,
                 (int)c.preprocess);
        expect(checked_size(&c, SW, SH, TW - 1, TH, &need, what), expected, what);
        expect(checked_register(&f->scene.view, &narrow, &c, f->ws, WS_CAPACITY, what), expected,
               what);
        expect(checked_evaluate(&f->scene.view, &narrow, &c, pose, f->ws, WS_CAPACITY, what),
               expected, what);
    }
    /* Enums, not in the table. Annealing's restart 0..1. */
    EDGE(A, c.annealing.restart = EVOREG_RESTART_KEEP_BEST, MUST_OK);
    EDGE(A, set_enum(&c.annealing.restart, 2), EVOREG_ERR_CONFIG);
    EDGE(A, set_enum(&c.annealing.restart, -1), EVOREG_ERR_CONFIG);      /* read as an int */
    EDGE(A, set_enum(&c.annealing.restart, INT32_MIN), EVOREG_ERR_CONFIG);
    EDGE(A, set_enum(&c.annealing.restart, INT32_MAX), EVOREG_ERR_CONFIG);
    /* The pre-processing: NONE and PYRAMID for the four methods, GRID for
     * the simplex only; ignored by exhaustive and auto. */
    const int preprocessed[] = {S, A, GA, W};
    for (size_t k = 0; k < COUNT(preprocessed); ++k) {
        const int meth = preprocessed[k];
        EDGE(meth, c.preprocess = EVOREG_PREPROCESS_NONE, MUST_OK);
        EDGE(meth, set_enum(&c.preprocess, 3), EVOREG_ERR_CONFIG);
        EDGE(meth, set_enum(&c.preprocess, -1), EVOREG_ERR_CONFIG); /* read as an int */
        EDGE(meth, set_enum(&c.preprocess, INT32_MIN), EVOREG_ERR_CONFIG);
        EDGE(meth, set_enum(&c.preprocess, INT32_MAX), EVOREG_ERR_CONFIG);
    }
    EDGE(A, c.preprocess = EVOREG_PREPROCESS_GRID, EVOREG_ERR_CONFIG);
    EDGE(E, set_enum(&c.preprocess, -1), MUST_OK);
    EDGE(AU, set_enum(&c.preprocess, INT32_MIN), MUST_OK);
    /* The method itself. */
    for (size_t k = 0; k < COUNT(kBadEnums); ++k) EDGE(AU, set_enum(&c.method, kBadEnums[k]), EVOREG_ERR_METHOD);
    EDGE(AU, set_enum(&c.method, EVOREG_METHOD_COUNT_), EVOREG_ERR_METHOD);
#undef EDGE
}

/* ---- Workspaces ------------------------------------------------------------------------------ */

static void workspaces_hostile(void **state) {
    fixture *f = *state;
    char what[96];
    for (size_t m = 0; m < COUNT(kMethods); ++m) {
        const evoreg_config c = config_for(f, kMethods[m]);
        size_t need;
        assert_ok(evoreg_workspace_size(&c, SW, SH, TW, TH, &need));
        const evoreg_pose pose = {1, 1, c.s_min};
        uint8_t *block = malloc(need + 32);
        assert_non_null(block);
#define WS_CASE(ws, size, expected, name)                                                   \
    do {                                                                                    \
        snprintf(what, sizeof what, "method %d: %s", kMethods[m], name);                   \
        expect(checked_register(&f->scene.view, &f->tmpl.view, &c, (ws), (size), what),     \
               expected, what);                                                             \
        expect(checked_evaluate(&f->scene.view, &f->tmpl.view, &c, pose, (ws), (size), what), \
               expected, what);                                                             \
    } while (0)
        WS_CASE(NULL, need, EVOREG_ERR_NULL, "NULL workspace");
        WS_CASE(NULL, 0, MUST_FAIL, "NULL workspace of size 0");
        WS_CASE(block, 0, EVOREG_ERR_WORKSPACE, "size 0");
        WS_CASE(block, 1, EVOREG_ERR_WORKSPACE, "size 1");
        /* The reported size holds the worst alignment: 1..7 bytes off (and
         * every offset to 15) succeeds; one byte short at the worst
         * address fails, 16 short fails everywhere. */
        uint8_t *worst = block;
        while ((uintptr_t)worst % EVOREG_WORKSPACE_ALIGN != 1) ++worst;
        WS_CASE(worst, need - 1, EVOREG_ERR_WORKSPACE, "one byte short, worst alignment");
        for (size_t off = 0; off < EVOREG_WORKSPACE_ALIGN; ++off) {
            WS_CASE(block + off, need, MUST_OK, "exact size, misaligned");
            WS_CASE(block + off, need - 16, EVOREG_ERR_WORKSPACE, "16 bytes short");
        }
        WS_CASE(block, need + 16, MUST_OK, "16 bytes more");
#undef WS_CASE
        free(block);
    }
}

/* A workspace right next to the images, touching neither, is fine. */
static void workspace_beside_images(void **state) {
    fixture *f = *state;
    const evoreg_config *c = &f->cfg;
    size_t need;
    assert_ok(evoreg_workspace_size(c, SW, SH, TW, TH, &need));
    const size_t scene_bytes = (size_t)SW * SH, tmpl_bytes = (size_t)TW * TH;
    uint8_t *block = malloc(scene_bytes + need + tmpl_bytes);
    assert_non_null(block);
    memcpy(block, f->scene.view.pixels, scene_bytes);
    memcpy(block + scene_bytes + need, f->tmpl.view.pixels, tmpl_bytes);
    const evoreg_image scene = {block, SW, SH, SW}, tmpl = {block + scene_bytes + need, TW, TH, TW};
    const evoreg_pose pose = {2, 3, c->s_max};
    expect(checked_register(&scene, &tmpl, c, block + scene_bytes, need, "beside"), EVOREG_OK,
           "workspace between scene and template");
    expect(checked_evaluate(&scene, &tmpl, c, pose, block + scene_bytes, need, "beside"), EVOREG_OK,
           "workspace between scene and template");
    /* The images were only read. */
    assert_memory_equal(block, f->scene.view.pixels, scene_bytes);
    assert_memory_equal(block + scene_bytes + need, f->tmpl.view.pixels, tmpl_bytes);
    free(block);
}

/* A workspace overlapping either image is refused (see the top). */
static void workspace_overlaps_images(void **state) {
    fixture *f = *state;
    const evoreg_config *c = &f->cfg;
    size_t need;
    assert_ok(evoreg_workspace_size(c, SW, SH, TW, TH, &need));
    const size_t scene_bytes = (size_t)SW * SH, tmpl_bytes = (size_t)TW * TH;
    uint8_t *block = malloc(scene_bytes + need + tmpl_bytes);
    assert_non_null(block);
    const evoreg_pose pose = {2, 3, c->s_min};
    /* Scene, workspace and template laid out in one block, the workspace
     * starting `shift` bytes early (into the scene) or late (into the
     * template). */
    const ptrdiff_t shifts[] = {-(ptrdiff_t)scene_bytes, -1, 1, (ptrdiff_t)tmpl_bytes};
    char what[96];
    for (size_t k = 0; k < COUNT(shifts); ++k) {
        memcpy(block, f->scene.view.pixels, scene_bytes);
        memcpy(block + scene_bytes + need, f->tmpl.view.pixels, tmpl_bytes);
        const evoreg_image scene = {block, SW, SH, SW}, tmpl = {block + scene_bytes + need, TW, TH, TW};
        uint8_t *ws = block + scene_bytes + shifts[k];
        snprintf(what, sizeof what, "workspace shifted %td bytes into an image", shifts[k]);
        expect(checked_register(&scene, &tmpl, c, ws, need, what), EVOREG_ERR_OVERLAP, what);
        expect(checked_evaluate(&scene, &tmpl, c, pose, ws, need, what), EVOREG_ERR_OVERLAP, what);
    }
    /* The workspace is the scene itself, or the template itself. */
    assert_true(need >= scene_bytes);
    uint8_t *same = malloc(need);
    assert_non_null(same);
    memcpy(same, f->scene.view.pixels, scene_bytes);
    const evoreg_image scene = {same, SW, SH, SW};
    expect(checked_register(&scene, &f->tmpl.view, c, same, need, "workspace = scene"),
           EVOREG_ERR_OVERLAP, "workspace = scene");
    memcpy(same, f->tmpl.view.pixels, tmpl_bytes);
    const evoreg_image tmpl = {same, TW, TH, TW};
    expect(checked_register(&f->scene.view, &tmpl, c, same, need, "workspace = template"),
           EVOREG_ERR_OVERLAP, "workspace = template");
    /* A workspace larger than needed is judged by its whole size. */
    uint8_t *wide = malloc(need + scene_bytes);
    assert_non_null(wide);
    memcpy(wide + need, f->scene.view.pixels, scene_bytes);
    const evoreg_image after = {wide + need, SW, SH, SW};
    expect(checked_register(&after, &f->tmpl.view, c, wide, need + 1, "one byte into the scene"),
           EVOREG_ERR_OVERLAP, "one byte into the scene");
    expect(checked_register(&after, &f->tmpl.view, c, wide, need, "ending at the scene"), EVOREG_OK,
           "ending at the scene");
    free(wide);
    free(same);
    free(block);
}

/* ---- Callbacks ------------------------------------------------------------------------------------ */

typedef struct watch {
    evoreg_config *cfg; /* the caller's, for the callback that wrecks it */
    evoreg_config saved;
    uint32_t calls;
    int mode;
} watch;

enum { STOP_AT_ONCE, NEVER_STOP, CLEAR_PROGRESS, ZERO_CONFIG, FILL_CONFIG };

static int on_progress(void *user, const evoreg_progress *p) {
    watch *w = user;
    ++w->calls;
    /* What it is shown is within the budget of the config passed in. */
    if (p == NULL || p->evaluations > evoreg_budget(&w->saved)) {
        w->calls = UINT32_MAX;
        return 1;
    }
    switch (w->mode) {
    case STOP_AT_ONCE: return 1;
    case CLEAR_PROGRESS: w->cfg->progress = NULL, w->cfg->progress_user = NULL; return 0;
    case ZERO_CONFIG: memset(w->cfg, 0, sizeof *w->cfg); return 0;
    case FILL_CONFIG: memset(w->cfg, 0xFF, sizeof *w->cfg); return 0;
    default: return 0;
    }
}

static void run_with_callback(fixture *f, int method, int mode, evoreg_result *r) {
    evoreg_config c = config_for(f, method);
    watch w = {&c, c, 0, mode};
    c.progress = on_progress;
    c.progress_user = &w;
    w.saved = c;
    size_t need;
    assert_ok(evoreg_workspace_size(&c, SW, SH, TW, TH, &need));
    memset(r, SENTINEL, sizeof *r);
    assert_ok(evoreg_register(&f->scene.view, &f->tmpl.view, &c, f->ws, need, r));
    char what[64];
    snprintf(what, sizeof what, "method %d, callback mode %d", method, mode);
    CHECK(w.calls != UINT32_MAX, what);
    check_result(&w.saved, r, what);
    int32_t stop;
    memcpy(&stop, &r->stop, sizeof stop);
    /* Called before any work and after every budgeted evaluation; a stop
     * at the first call comes before any work, the verdict's included. */
    if (mode == STOP_AT_ONCE) {
        CHECK(w.calls == 1 && stop == EVOREG_STOP_CALLBACK, what);
        CHECK(r->evaluations == 0 && r->pixel_comparisons == 0 && r->settled == 0, what);
    } else {
        CHECK(stop != EVOREG_STOP_CALLBACK && w.calls >= 1 + r->evaluations, what);
    }
}

static void callbacks_stop_and_continue(void **state) {
    fixture *f = *state;
    for (size_t m = 0; m < COUNT(kMethods); ++m) {
        evoreg_result r;
        run_with_callback(f, kMethods[m], STOP_AT_ONCE, &r);
        run_with_callback(f, kMethods[m], NEVER_STOP, &r);
    }
}

/* The callback is asked before any work that would take the run 65536
 * pixel comparisons past its previous call, the simplex's grid included
 * (on main before 2b40518, Run::evaluate_coarse() never asked: the grid's
 * millions of comparisons passed without a call). */
static void grid_polls_the_callback(void **state) {
    fixture *f = *state;
    evoreg_result r;
    evoreg_config c = config_for(f, GRID_SIMPLEX);
    watch w = {&c, c, 0, NEVER_STOP};
    c.progress = on_progress;
    c.progress_user = &w;
    w.saved = c;
    size_t need;
    assert_ok(evoreg_workspace_size(&c, SW, SH, TW, TH, &need));
    assert_ok(evoreg_register(&f->scene.view, &f->tmpl.view, &c, f->ws, need, &r));
    /* The grid's coarse evaluations are far smaller than 65536 pixels. */
    assert_true(r.preprocess_pixel_comparisons >= 4u << 16);
    assert_true(w.calls - r.evaluations >= r.preprocess_pixel_comparisons / (1u << 16));
}

/* The library copies the config at entry (see the top), so a callback that
 * clears or scribbles over the caller's struct changes nothing: the run
 * gives the result of the config as passed. */
static void callback_wrecks_config(void **state) {
    fixture *f = *state;
    for (size_t m = 0; m < COUNT(kMethods); ++m) {
        evoreg_result plain, r;
        run_with_callback(f, kMethods[m], NEVER_STOP, &plain);
        const int modes[] = {CLEAR_PROGRESS, ZERO_CONFIG, FILL_CONFIG};
        for (size_t k = 0; k < COUNT(modes); ++k) {
            run_with_callback(f, kMethods[m], modes[k], &r);
            assert_same_result(&plain, &r);
        }
    }
}

/* A callback that asks to stop gets stop = EVOREG_STOP_CALLBACK (header:
 * "A nonzero return stops the run (stop = EVOREG_STOP_CALLBACK) ... before
 * that work"), and is not asked again. Failed before 6591988 for genetic:
 * asked to stop after its initial population, it went on to a generation
 * (children equal to their parents cost no evaluation, so nothing refused
 * it), found that it evaluated nothing and reported EVOREG_STOP_CONVERGED.
 * The one-point box makes every child equal its parent. */
static int stop_at_call(void *user, const evoreg_progress *p) {
    uint32_t *counts = user; /* [0]: calls, [1]: the call that stops */
    (void)p;
    return ++counts[0] >= counts[1];
}

static void callback_stop_is_reported(void **state) {
    fixture *f = *state;
    {
        evoreg_config c = config_for(f, EVOREG_METHOD_GENETIC);
        c.preprocess = EVOREG_PREPROCESS_NONE; /* its own population first */
        c.x_min = c.x_max = 5;
        c.y_min = c.y_max = 7;
        c.s_min = c.s_max = EVOREG_REAL(1.0);
        c.genetic.population = 10;
        /* The first call comes before any work, then one after each of the
         * 10 initial evaluations: the 11th asks at the end of the population. */
        uint32_t counts[2] = {0, 11};
        c.progress = stop_at_call;
        c.progress_user = counts;
        size_t need;
        assert_ok(evoreg_workspace_size(&c, SW, SH, TW, TH, &need));
        evoreg_result r;
        assert_ok(evoreg_register(&f->scene.view, &f->tmpl.view, &c, f->ws, need, &r));
        check_result(&c, &r, "genetic stopped after its population");
        assert_int_equal(counts[0], 11); /* never asked again */
        assert_int_equal(r.evaluations, 10);
        int32_t stop;
        memcpy(&stop, &r.stop, sizeof stop);
        if (stop != EVOREG_STOP_CALLBACK)
            fail_msg("asked to stop, the run reports stop %d (%s)", stop, evoreg_stop_string(r.stop));
    }
    /* Every method, asked at each call in turn, in the default box and in a
     * one-point box (where methods end soonest): since 6591988 a stop asked
     * after a method's last evaluation stands too. */
    char what[96];
    for (size_t m = 0; m < COUNT(kMethods); ++m)
        for (int box = 0; box < 2; ++box)
            for (uint32_t k = 1; k <= BUDGET + 2; ++k) {
                evoreg_config c = config_for(f, kMethods[m]);
                if (box) {
                    c.x_min = c.x_max = 5;
                    c.y_min = c.y_max = 7;
                    c.s_min = c.s_max = EVOREG_REAL(1.0);
                }
                uint32_t counts[2] = {0, k};
                c.progress = stop_at_call;
                c.progress_user = counts;
                size_t need;
                assert_ok(evoreg_workspace_size(&c, SW, SH, TW, TH, &need));
                evoreg_result r;
                assert_ok(evoreg_register(&f->scene.view, &f->tmpl.view, &c, f->ws, need, &r));
                snprintf(what, sizeof what, "method %d, %s box, stop at call %u", kMethods[m],
                         box ? "one-point" : "default", k);
                check_result(&c, &r, what);
                int32_t stop;
                memcpy(&stop, &r.stop, sizeof stop);
                CHECK(counts[0] <= k, what); /* never asked again */
                CHECK((counts[0] == k) == (stop == EVOREG_STOP_CALLBACK), what);
            }
}

/* The simplex without the grid pre-processing (NONE, or a pyramid that left
 * no starts) walks its own grid over the box, every preprocess_factor px,
 * so the grid's settings hold whatever the pre-processing. Before 75eed69
 * they were checked for the grid pre-processing only, and in the fixed
 * build factor 0 reached real_grid_count() (lib/common/numeric.h) as a zero
 * divisor: SIGFPE. fuzz/corpus/register/bug-q16-simplex-factor-zero is the
 * fuzzer's case. */
static void simplex_grid_step_zero(void **state) {
    fixture *f = *state;
    char what[64];
    const uint32_t factors[] = {0, 1, 16, 17, UINT32_MAX};
    const uint32_t scales[] = {0, 1, 14, 32767, 32768};
    for (size_t i = 0; i < COUNT(factors); ++i)
        for (size_t k = 0; k < COUNT(scales); ++k) {
            evoreg_config c = config_for(f, EVOREG_METHOD_SIMPLEX);
            c.preprocess = EVOREG_PREPROCESS_NONE;
            c.simplex.preprocess_factor = factors[i];
            c.simplex.preprocess_scales = scales[k];
            snprintf(what, sizeof what, "simplex, no pre-processing, factor %u, scales %u", factors[i],
                     scales[k]);
            const int valid = factors[i] >= 1 && factors[i] <= 16 && scales[k] >= 1 && scales[k] <= 32767;
            config_case(f, &c, valid ? MUST_OK : EVOREG_ERR_CONFIG, what);
        }
}

/* The header: a result has 0 evaluations only "if the pixel budget or the
 * callback stopped the run before the first". Fails on main at 7809635:
 * the budget's allowance for work outside evaluations (2^24 + budget * 2 *
 * scene pixels, 2b40518) can stop the simplex's grid first, and the run
 * returns 0 evaluations with stop = EVOREG_STOP_BUDGET ("evaluation budget
 * used up", 0 of 1 used). fuzz/corpus/register/bug-no-evaluation-stop-budget
 * is the fuzzer's case. */
static void no_evaluation_only_by_pixels_or_callback(void **state) {
    fixture *f = *state;
    evoreg_config c = config_for(f, GRID_SIMPLEX);
    c.budget = 1;
    c.simplex.preprocess_factor = 1;
    c.simplex.preprocess_scales = 32767; /* a grid far over the allowance */
    c.pixel_budget = UINT64_MAX;         /* so that the allowance, not it, stops the grid */
    size_t need;
    assert_ok(evoreg_workspace_size(&c, SW, SH, TW, TH, &need));
    evoreg_result r;
    assert_ok(evoreg_register(&f->scene.view, &f->tmpl.view, &c, f->ws, need, &r));
    check_result(&c, &r, "a grid over the budget's allowance");
    int32_t stop;
    memcpy(&stop, &r.stop, sizeof stop);
    /* The header allows it: the budget's allowance for coarse work stopped
     * the grid before the first evaluation, and the result says so. */
    if (r.evaluations == 0 && stop != EVOREG_STOP_BUDGET)
        fail_msg("0 evaluations, stop %d (%s): not the budget's allowance", stop,
                 evoreg_stop_string(r.stop));
    assert_true(r.preprocess_pixel_comparisons <= ((uint64_t)1 << 24) + 2u * SW * SH + 1000u * 128u);
}

/* Any turn, and every corner the bounds allow puts the footprint partly
 * off the scene: the turned search ranks only places where the unturned
 * footprint lies inside it, so it found none, and auto (simplex,
 * annealing, genetic and swarm with it) ended "converged" with nothing
 * evaluated, the error 1e30 (found by a review's fuzzing of the API). The
 * registration now falls back on the unturned search's places. Neither
 * the budget nor a callback stopped these runs, so each must evaluate. */
static void turned_with_no_inner_corner(void **state) {
    (void)state;
    test_image scene = image_random(64, 64, 64, 31);
    test_image tmpl = image_random(16, 16, 16, 32);
    const int methods[] = {EVOREG_METHOD_AUTO, EVOREG_METHOD_SIMPLEX, EVOREG_METHOD_ANNEALING,
                           EVOREG_METHOD_GENETIC, EVOREG_METHOD_SWARM};
    const float ranges[][2] = {{-180, 180}, {45, 45}, {170, 180}};
    char what[120];
    for (size_t m = 0; m < COUNT(methods); ++m)
        for (size_t k = 0; k < COUNT(ranges); ++k) {
            snprintf(what, sizeof what, "method %d, angles [%g, %g]", methods[m], (double)ranges[k][0],
                     (double)ranges[k][1]);
            evoreg_config c;
            assert_ok(evoreg_config_init(&c, 64, 64, 16, 16));
            c.method = (evoreg_method)methods[m];
            c.x_min = -8, c.x_max = -4, c.y_min = 10, c.y_max = 20;
            c.s_min = c.s_max = 1;
            c.angle_min = ranges[k][0], c.angle_max = ranges[k][1];
            size_t need;
            CHECK(checked_size(&c, 64, 64, 16, 16, &need, what) == EVOREG_OK, what);
            void *ws = malloc(need);
            assert_non_null(ws);
            evoreg_result r;
            expect(evoreg_register(&scene.view, &tmpl.view, &c, ws, need, &r), EVOREG_OK, what);
            check_result(&c, &r, what);
            CHECK(r.evaluations > 0, what);
            free(ws);
        }
    image_free(&scene);
    image_free(&tmpl);
}

/* The header: with a pixel budget, the budget bounds the work outside
 * evaluations too, "the pyramid's levels" among it, to 2^24 + budget * 2 *
 * scene pixels units. Fails on main at fed5359: the pyramid tests every
 * footprint size of a band for resolvability (its template resampled at
 * the size's home level, then read twice) before it skips the size, and
 * none of that was charged. With footprints far larger than the scene (an
 * s_max far past the default) the top level cannot shrink them: 32 x 24
 * scene, 8 x 6 template, s_max 512, so up to 1024 x 768 at level 2 for each
 * of some 7000 sizes, 7 s of CPU at -O2 for one position, however small the
 * budget. Now charged (Run::charge_reads()), the run stops by the
 * allowance in some 60 ms. fuzz/corpus/register/bug-pyramid-size-
 * tests-outside-allowance (and -float) are the fuzzer's cases. */
static void pyramid_size_tests_within_allowance(void **state) {
    (void)state;
    test_image scene = image_random(32, 24, 32, 21), tmpl = image_random(8, 6, 8, 22);
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 32, 24, 8, 6));
    c.budget = 1;
    c.s_max = EVOREG_REAL(512.0);
    c.x_max = c.x_min, c.y_max = c.y_min; /* one position: no scan reaches the allowance */
    c.cache_slots = 1;                    /* a 12 MB workspace */
    c.pixel_budget = UINT64_MAX;          /* so that the allowance, not it, bounds the run */
    const clock_t start = clock();
    const evoreg_result r = register_ok(&scene.view, &tmpl.view, &c);
    const double seconds = (double)(clock() - start) / CLOCKS_PER_SEC;
    check_result(&c, &r, "footprints far larger than the scene");
    /* 0.06 s at -O2, 0.2 s at -O0 --coverage. */
    if (seconds > 1.0) fail_msg("%.2f s of CPU for a budget of 1: work outside the allowance", seconds);
    image_free(&tmpl);
    image_free(&scene);
}

/* ---- Poses ------------------------------------------------------------------------------------------- */

static void poses_hostile(void **state) {
    fixture *f = *state;
    const evoreg_config *c = &f->cfg;
    size_t need;
    assert_ok(evoreg_workspace_size(c, SW, SH, TW, TH, &need));
    const int32_t M = EVOREG_MAX_DIMENSION;
    const int32_t good_xy[] = {0, -M, M, 1};
    const int32_t bad_xy[] = {-M - 1, M + 1, INT32_MIN, INT32_MAX};
    const evoreg_real good_s[] = {c->s_min, c->s_max};
    const evoreg_real bad_s[] = {real_down(c->s_min), real_up(c->s_max), EVOREG_REAL(0.0), real_down(EVOREG_REAL(0.0)),
                                 HUGE_REAL};
    char what[96];
    for (size_t i = 0; i < COUNT(good_xy); ++i)
        for (size_t j = 0; j < COUNT(good_xy); ++j)
            for (size_t k = 0; k < COUNT(good_s); ++k) {
                const evoreg_pose p = {good_xy[i], good_xy[j], good_s[k]};
                snprintf(what, sizeof what, "pose (%d, %d, limit %zu)", p.x, p.y, k);
                expect(checked_evaluate(&f->scene.view, &f->tmpl.view, c, p, f->ws, need, what),
                       EVOREG_OK, what);
                for (size_t b = 0; b < COUNT(bad_xy); ++b) {
                    const evoreg_pose px = {bad_xy[b], p.y, p.s}, py = {p.x, bad_xy[b], p.s};
                    expect(checked_evaluate(&f->scene.view, &f->tmpl.view, c, px, f->ws, need, what),
                           EVOREG_ERR_POSE, what);
                    expect(checked_evaluate(&f->scene.view, &f->tmpl.view, c, py, f->ws, need, what),
                           EVOREG_ERR_POSE, what);
                }
            }
    for (size_t k = 0; k < COUNT(bad_s); ++k) {
        const evoreg_pose p = {0, 0, bad_s[k]};
        expect(checked_evaluate(&f->scene.view, &f->tmpl.view, c, p, f->ws, need, "bad scale"),
               EVOREG_ERR_POSE, "bad scale");
    }
    for (size_t k = 0; k < COUNT(kWildReals); ++k) {
        const evoreg_pose p = {0, 0, kWildReals[k]};
        const evoreg_status st =
            checked_evaluate(&f->scene.view, &f->tmpl.view, c, p, f->ws, need, "wild scale");
        if (real_is_nan_or_inf(kWildReals[k])) expect(st, EVOREG_ERR_POSE, "NaN or infinite scale");
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(version_and_names),
        cmocka_unit_test(footprint_and_distance),
        cmocka_unit_test(resample_hostile),
        cmocka_unit_test(config_init_hostile),
        cmocka_unit_test_setup_teardown(size_query_hostile, setup, teardown),
        cmocka_unit_test_setup_teardown(config_size_hostile, setup, teardown),
        cmocka_unit_test_setup_teardown(images_hostile, setup, teardown),
        cmocka_unit_test(images_at_the_limits),
        cmocka_unit_test_setup_teardown(real_fields_wild, setup, teardown),
        cmocka_unit_test_setup_teardown(fields_at_their_ranges, setup, teardown),
        cmocka_unit_test_setup_teardown(workspaces_hostile, setup, teardown),
        cmocka_unit_test_setup_teardown(workspace_beside_images, setup, teardown),
        cmocka_unit_test_setup_teardown(callbacks_stop_and_continue, setup, teardown),
        cmocka_unit_test_setup_teardown(grid_polls_the_callback, setup, teardown),
        cmocka_unit_test_setup_teardown(callback_stop_is_reported, setup, teardown),
        cmocka_unit_test_setup_teardown(simplex_grid_step_zero, setup, teardown),
        cmocka_unit_test_setup_teardown(no_evaluation_only_by_pixels_or_callback, setup, teardown),
        cmocka_unit_test(pyramid_size_tests_within_allowance),
        cmocka_unit_test(turned_with_no_inner_corner),
        cmocka_unit_test_setup_teardown(poses_hostile, setup, teardown),
        cmocka_unit_test_setup_teardown(workspace_overlaps_images, setup, teardown),
        cmocka_unit_test_setup_teardown(callback_wrecks_config, setup, teardown),
        cmocka_unit_test(one_row_any_stride),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
