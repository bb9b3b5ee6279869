/* Helpers shared by the tests: images from tests/data, synthetic images, the
 * paper case, and a double-tolerance assertion (CMocka 1.1.5's
 * assert_float_equal casts to float). */
#ifndef EVOREG_TEST_SUPPORT_H
#define EVOREG_TEST_SUPPORT_H

#include <stddef.h>
#include <stdint.h>

#include "../include/evoreg.h"

/* An image the tests own (pixels on the heap; free with image_free). */
typedef struct test_image {
    uint8_t *pixels;
    evoreg_image view;
} test_image;

/* tests/data/NAME as 8-bit gray; fails the test if it cannot be read. */
test_image image_load(const char *name);
/* width x height with the given stride, filled from a seeded generator. */
test_image image_random(int32_t width, int32_t height, size_t stride, uint64_t seed);
void image_free(test_image *image);

/* The paper's case (README, "The methods on the paper's protocol"): the 85x69 region at (109, 117) of scene,
 * upscaled by 2.0 to 170x138 with evoreg_resample(). Truth (109, 117, 0.5). */
test_image paper_template(const evoreg_image *scene);
#define PAPER_X 109
#define PAPER_Y 117
#define PAPER_S EVOREG_REAL(0.5)

/* evoreg_register with a workspace of the reported size; fails the test
 * unless it returns EVOREG_OK. */
evoreg_result register_ok(const evoreg_image *scene, const evoreg_image *tmpl,
                          const evoreg_config *cfg);

/* Fails the test unless two results are identical, floats bit for bit. */
void assert_same_result(const evoreg_result *a, const evoreg_result *b);

/* A small deterministic generator (SplitMix64) for test data. */
uint64_t test_rand(uint64_t *state);
/* Uniform integer in [lo, hi]. */
int32_t test_rand_range(uint64_t *state, int32_t lo, int32_t hi);

/* Fails the test unless |a - b| <= tolerance. */
#define assert_near(a, b, tolerance) \
    assert_near_impl((double)(a), (double)(b), (double)(tolerance), #a, __FILE__, __LINE__)
void assert_near_impl(double a, double b, double tolerance, const char *what, const char *file,
                      int line);

/* The same for the library's numbers, in either build: a fixed-point value
 * is also allowed its format's step. */
#ifdef EVOREG_FIXED_POINT
#define TEST_REAL_STEP (1.0 / 65536.0)
#else
#define TEST_REAL_STEP 0.0
#endif
#define assert_real_near(a, b, tolerance) \
    assert_near(EVOREG_REAL_TO_DOUBLE(a), (b), (tolerance) + TEST_REAL_STEP)
#define assert_error_near(a, b, tolerance) \
    assert_near(EVOREG_ERROR_TO_DOUBLE(a), (b), (tolerance) + TEST_REAL_STEP)

/* Fails the test unless status is EVOREG_OK, naming the status. */
#define assert_ok(status) assert_ok_impl((status), #status, __FILE__, __LINE__)
void assert_ok_impl(evoreg_status status, const char *what, const char *file, int line);

/* ---- The header's table of ranges (EVOREG_CONFIG_LIMITS) ---------------- */

/* One row: the field, the method that reads it, its kind, ends and flags
 * (EVOREG_LIMIT_*), as the table gives them. */
typedef struct limit_row {
    const char *name;
    size_t offset; /* in evoreg_config */
    int method, kind;
    double lo, hi;
    int flags;
} limit_row;
extern const limit_row limit_rows[];
extern const size_t limit_row_count;

/* A value of a row's field as its four bytes (each field of the table is a
 * uint32_t, an int32_t or an evoreg_real), and whether the range holds it. */
typedef struct limit_value {
    uint32_t bits;
    int inside;
} limit_value;
#define LIMIT_VALUES_MAX 10
/* The values the tests of the table try: each end (or the value just inside
 * an open one), the value just beyond it, 0 for OR_ZERO, and the extremes
 * of the field's type. Returns how many it wrote. */
size_t limit_values(const limit_row *row, limit_value out[LIMIT_VALUES_MAX]);
void limit_set(evoreg_config *cfg, const limit_row *row, uint32_t bits);
/* "name = value" for a failure's message. */
void limit_describe(const limit_row *row, uint32_t bits, char *buf, size_t size);
/* What the library returns for a value outside the row's range. */
evoreg_status limit_refusal(const limit_row *row);
/* Whether a run of `method` with `preprocess` reads the row's field, by
 * its flags (a method's own checks may read more: see the hostile test). */
int limit_read(const limit_row *row, int method, int preprocess);
/* Sets cfg so that no rule outside the table refuses a value inside the
 * row's range on the tests' images (those rules have cases of their own). */
void limit_only(evoreg_config *cfg, const limit_row *row);

/* The reals one step above and below v: the float's neighbour, or one
 * Q16.16 step (none past the format's ends). */
evoreg_real real_up(evoreg_real v);
evoreg_real real_down(evoreg_real v);

#endif
