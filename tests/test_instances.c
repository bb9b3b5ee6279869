/* Every instance (evoreg_register_all): a scene with several pasted copies
 * of a textured patch, each at its own size, all found, also where the
 * pyramid search leaves a candidate inside a copy (and with a mask); the
 * first match evoreg_register()'s, bit for bit; no two matches the same
 * match; the minimum score; the capacity; bad arguments. Both builds. */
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

#define MAX_COPIES 5

/* A scene (coins.png) with `copies` copies of a 40x32 patch of camera.png
 * pasted, each resampled (evoreg_resample) to its own size, in a row of
 * cells that keep them apart; the template is the patch itself. */
typedef struct pasted {
    test_image scene, tmpl;
    int32_t copies;
    int32_t x[MAX_COPIES], y[MAX_COPIES], w[MAX_COPIES], h[MAX_COPIES];
} pasted;

/* Sizes of the copies, hundredths of the patch: within 0.6..1.5 of each
 * other, none the patch's own. */
static const int32_t kSizes[MAX_COPIES] = {90, 120, 75, 135, 105};

static pasted paste_copies(int32_t copies) {
    pasted p;
    p.copies = copies;
    p.scene = image_load("coins.png");
    test_image camera = image_load("camera.png");
    const int32_t pw = 40, ph = 32;
    p.tmpl.pixels = malloc((size_t)pw * ph);
    assert_non_null(p.tmpl.pixels);
    for (int32_t j = 0; j < ph; ++j)
        memcpy(p.tmpl.pixels + (size_t)j * pw,
               camera.view.pixels + (size_t)(70 + j) * camera.view.stride + 110, (size_t)pw);
    p.tmpl.view = (evoreg_image){p.tmpl.pixels, pw, ph, (size_t)pw};
    image_free(&camera);
    uint8_t copy[64 * 64];
    for (int32_t k = 0; k < copies; ++k) {
        const int32_t w = (pw * kSizes[k] + 50) / 100, h = (ph * kSizes[k] + 50) / 100;
        assert_ok(evoreg_resample(&p.tmpl.view, copy, w, h, (size_t)w));
        /* Cells of 64 px in a 4 x 3 grid: (k % 3, k / 3), with an offset. */
        const int32_t x = 8 + 82 * (k % 3) + 3 * k, y = 12 + 120 * (k / 3) + 5 * k;
        for (int32_t j = 0; j < h; ++j)
            memcpy(p.scene.pixels + (size_t)(y + j) * p.scene.view.stride + x, copy + (size_t)j * w,
                   (size_t)w);
        p.x[k] = x, p.y[k] = y, p.w[k] = w, p.h[k] = h;
    }
    return p;
}

/* A scene `into` with `copies` copies of the cw x ch patch of `from` at
 * (cx, cy), copy k resampled to boxes[k][2] x boxes[k][3] and pasted at
 * (boxes[k][0], boxes[k][1]); the template is the patch itself. */
static pasted paste_at(const char *into, const char *from, int32_t cx, int32_t cy, int32_t cw,
                       int32_t ch, int32_t copies, const int32_t boxes[][4]) {
    pasted p;
    p.copies = copies;
    p.scene = image_load(into);
    test_image source = image_load(from);
    p.tmpl.pixels = malloc((size_t)cw * ch);
    assert_non_null(p.tmpl.pixels);
    for (int32_t j = 0; j < ch; ++j)
        memcpy(p.tmpl.pixels + (size_t)j * cw,
               source.view.pixels + (size_t)(cy + j) * source.view.stride + cx, (size_t)cw);
    p.tmpl.view = (evoreg_image){p.tmpl.pixels, cw, ch, (size_t)cw};
    image_free(&source);
    uint8_t copy[64 * 64];
    for (int32_t k = 0; k < copies; ++k) {
        const int32_t x = boxes[k][0], y = boxes[k][1], w = boxes[k][2], h = boxes[k][3];
        assert_true(w <= 64 && h <= 64);
        assert_ok(evoreg_resample(&p.tmpl.view, copy, w, h, (size_t)w));
        for (int32_t j = 0; j < h; ++j)
            memcpy(p.scene.pixels + (size_t)(y + j) * p.scene.view.stride + x, copy + (size_t)j * w,
                   (size_t)w);
        p.x[k] = x, p.y[k] = y, p.w[k] = w, p.h[k] = h;
    }
    return p;
}

static void pasted_free(pasted *p) {
    image_free(&p->scene);
    image_free(&p->tmpl);
}

static int32_t abs32(int32_t v) { return v < 0 ? -v : v; }

/* evoreg.h's "same match": sides within a quarter of each other, centres
 * within half the smaller short side on both axes. */
static int same_match(const evoreg_result *a, const evoreg_result *b) {
    const int32_t dx = abs32((2 * a->pose.x + a->fw) - (2 * b->pose.x + b->fw));
    const int32_t dy = abs32((2 * a->pose.y + a->fh) - (2 * b->pose.y + b->fh));
    int32_t short_side = a->fw;
    if (a->fh < short_side) short_side = a->fh;
    if (b->fw < short_side) short_side = b->fw;
    if (b->fh < short_side) short_side = b->fh;
    const int32_t mw = a->fw > b->fw ? a->fw : b->fw, mh = a->fh > b->fh ? a->fh : b->fh;
    return 4 * abs32(a->fw - b->fw) <= mw && 4 * abs32(a->fh - b->fh) <= mh && dx <= short_side &&
           dy <= short_side;
}

/* No two of results[0 .. count) the same match. */
static void assert_apart(const evoreg_result *results, uint32_t count) {
    for (uint32_t i = 0; i < count; ++i)
        for (uint32_t j = 0; j < i; ++j) assert_false(same_match(&results[i], &results[j]));
}

/* Copy k among results[0 .. count): corner and footprint within 1 px. */
static int found(const pasted *p, int32_t k, const evoreg_result *results, uint32_t count) {
    for (uint32_t i = 0; i < count; ++i)
        if (abs32(results[i].pose.x - p->x[k]) <= 1 && abs32(results[i].pose.y - p->y[k]) <= 1 &&
            abs32(results[i].fw - p->w[k]) <= 1 && abs32(results[i].fh - p->h[k]) <= 1)
            return 1;
    return 0;
}

/* Every field, the numbers bit for bit (not the padding). */
static void assert_identical(const evoreg_result *a, const evoreg_result *b) {
    assert_same_result(a, b);
    assert_int_equal(a->fw, b->fw);
    assert_int_equal(a->fh, b->fh);
    assert_int_equal(a->preprocess_pixel_comparisons, b->preprocess_pixel_comparisons);
    assert_int_equal(a->saturated, b->saturated);
    assert_memory_equal(&a->score, &b->score, sizeof a->score);
    assert_memory_equal(&a->rival_score, &b->rival_score, sizeof a->rival_score);
    assert_int_equal(a->settled, b->settled);
    assert_int_equal(a->reliable, b->reliable);
    assert_int_equal(a->certified, b->certified);
}

static evoreg_config config_for(const pasted *p, uint32_t candidates) {
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, p->scene.view.width, p->scene.view.height,
                                 p->tmpl.view.width, p->tmpl.view.height));
    c.pyramid.candidates = candidates;
    return c;
}

/* evoreg_register_all with a workspace of the reported size; its status. */
static evoreg_status register_all(const pasted *p, const evoreg_config *c, evoreg_result *results,
                                  uint32_t capacity, uint32_t *count) {
    size_t n;
    assert_ok(evoreg_workspace_size(c, p->scene.view.width, p->scene.view.height,
                                    p->tmpl.view.width, p->tmpl.view.height, &n));
    void *ws = malloc(n);
    assert_non_null(ws);
    const evoreg_status st =
        evoreg_register_all(&p->scene.view, &p->tmpl.view, c, ws, n, results, capacity, count);
    free(ws);
    return st;
}

/* 2..5 copies, asked for as many (the pyramid carrying one more): each
 * found, the first evoreg_register()'s, none the same match as another,
 * best error first after the first, each within the budgets. */
static void finds_every_copy(void **state) {
    (void)state;
    for (int32_t copies = 2; copies <= MAX_COPIES; ++copies) {
        pasted p = paste_copies(copies);
        const evoreg_config c = config_for(&p, (uint32_t)copies + 1);
        evoreg_result results[EVOREG_MAX_CANDIDATES];
        uint32_t count = 0;
        assert_ok(register_all(&p, &c, results, (uint32_t)copies, &count));
        assert_int_equal(count, copies);
        for (int32_t k = 0; k < copies; ++k) {
            if (!found(&p, k, results, count))
                fail_msg("%d copies: copy %d (%d, %d, %dx%d) not found", copies, k, p.x[k], p.y[k],
                         p.w[k], p.h[k]);
        }
        const evoreg_result single = register_ok(&p.scene.view, &p.tmpl.view, &c);
        assert_identical(&results[0], &single);
        for (uint32_t i = 0; i < count; ++i) {
            assert_true(results[i].evaluations <= evoreg_budget(&c));
            assert_true(results[i].pixel_comparisons <= c.pixel_budget);
            assert_true(results[i].score >= c.min_score);
            assert_true(i < 2 || !(results[i].error < results[i - 1].error));
        }
        assert_apart(results, count);
        pasted_free(&p);
    }
}

/* Scenes of bench_user --group instances (cases 41 and 113, the copies
 * resampled with evoreg_resample()) where the pyramid search leaves a
 * candidate inside a copy rather than on it, 1.1-1.4 times smaller and on
 * one of its edges, which the polish alone does not grow (it found 1 and
 * 2 of the 4 copies): each copy found, with either objective, the first
 * evoreg_register()'s, none the same match as another, best error first
 * after the first. */
static const int32_t kCopies41[4][4] = {
    {196, 7, 37, 26}, {129, 89, 39, 28}, {65, 71, 44, 31}, {175, 132, 42, 30}};
static const int32_t kCopies113[4][4] = {
    {71, 84, 33, 39}, {95, 15, 31, 36}, {43, 173, 34, 41}, {108, 83, 33, 38}};

static pasted paste_scene(int32_t which) {
    return which == 0 ? paste_at("coins.png", "camera.png", 129, 28, 41, 29, 4, kCopies41)
                      : paste_at("coins.png", "astronaut.png", 27, 34, 28, 33, 4, kCopies113);
}

/* Copies 0 .. copies - 1 of p each among the matches, the first match
 * evoreg_register()'s, none the same match as another. */
static void assert_copies_found(const pasted *p, const evoreg_config *c, int32_t copies,
                                const evoreg_result *results, uint32_t count, const char *what) {
    for (int32_t k = 0; k < copies; ++k)
        if (!found(p, k, results, count))
            fail_msg("%s: copy %d (%d, %d, %dx%d) not found", what, k, p->x[k], p->y[k], p->w[k], p->h[k]);
    const evoreg_result single = register_ok(&p->scene.view, &p->tmpl.view, c);
    assert_identical(&results[0], &single);
    assert_apart(results, count);
}

static void grows_parts_into_their_copies(void **state) {
    (void)state;
    for (int32_t which = 0; which < 2; ++which)
        for (int32_t ssd = 0; ssd <= 1; ++ssd) {
            pasted p = paste_scene(which);
            evoreg_config c = config_for(&p, 4);
            if (ssd) c.objective = EVOREG_OBJECTIVE_SSD;
            evoreg_result results[EVOREG_MAX_CANDIDATES];
            uint32_t count = 0;
            assert_ok(register_all(&p, &c, results, 4, &count));
            assert_int_equal(count, 4);
            char what[32];
            snprintf(what, sizeof what, "scene %d (%s)", which, ssd ? "SSD" : "ZNCC");
            assert_copies_found(&p, &c, 4, results, count, what);
            for (uint32_t i = 0; i < count; ++i) {
                assert_true(results[i].evaluations <= evoreg_budget(&c));
                assert_true(results[i].pixel_comparisons <= c.pixel_budget);
                assert_true(i < 2 || !(results[i].error < results[i - 1].error));
            }
            pasted_free(&p);
        }
}

/* Scenes of bench_user --group instances (seed 1, cases 27 and 93, the
 * copies resampled with evoreg_resample()) where copies at sizes between
 * the pyramid's scanned ones err at its coarse levels as much as the
 * clutter does, so that the registration's search, which carries a band's
 * best few, drops them before full resolution (it found 3 of the 5 and 3
 * of the 4 copies): the search for every instance carries each band's
 * whole list to full resolution, where the objective ranks the copies
 * first. Each copy found, with either objective, the first
 * evoreg_register()'s, none the same match as another. */
static const int32_t kCopies27[5][4] = {
    {157, 114, 29, 39}, {190, 151, 31, 40}, {117, 154, 30, 39}, {179, 205, 30, 39}, {190, 37, 32, 42}};
static const int32_t kCopies93[4][4] = {{4, 115, 33, 37}, {29, 16, 38, 44}, {71, 181, 36, 41}, {207, 115, 42, 48}};

static void carries_every_copy_down(void **state) {
    (void)state;
    for (int32_t which = 0; which < 2; ++which)
        for (int32_t ssd = 0; ssd <= 1; ++ssd) {
            pasted p = which == 0 ? paste_at("coins.png", "text.png", 52, 9, 32, 42, 5, kCopies27)
                                  : paste_at("coins.png", "camera.png", 168, 10, 34, 39, 4, kCopies93);
            evoreg_config c = config_for(&p, (uint32_t)p.copies);
            if (c.pyramid.candidates < 4) c.pyramid.candidates = 4;
            if (ssd) c.objective = EVOREG_OBJECTIVE_SSD;
            evoreg_result results[EVOREG_MAX_CANDIDATES];
            uint32_t count = 0;
            assert_ok(register_all(&p, &c, results, (uint32_t)p.copies, &count));
            assert_int_equal(count, p.copies);
            char what[32];
            snprintf(what, sizeof what, "case %d (%s)", which == 0 ? 27 : 93, ssd ? "SSD" : "ZNCC");
            assert_copies_found(&p, &c, p.copies, results, count, what);
            for (uint32_t i = 2; i < count; ++i) assert_false(results[i].error < results[i - 1].error);
            pasted_free(&p);
        }
}

/* The same with a mask (every fifth diagonal band of 5 x 4 blocks left
 * out) and SSD: the rescan samples only the pixels that count; the copies
 * the unmasked run finds after the first are found (the polish alone found
 * one), the first evoreg_register()'s. */
static void grows_parts_with_a_mask(void **state) {
    (void)state;
    pasted p = paste_scene(0);
    uint8_t mask[41 * 29];
    for (int32_t j = 0; j < 29; ++j)
        for (int32_t i = 0; i < 41; ++i) mask[j * 41 + i] = (i / 5 + j / 4) % 5 != 0;
    evoreg_config c = config_for(&p, 4);
    c.objective = EVOREG_OBJECTIVE_SSD;
    c.mask = (evoreg_image){mask, 41, 29, 41};
    evoreg_result results[EVOREG_MAX_CANDIDATES];
    uint32_t count = 0;
    assert_ok(register_all(&p, &c, results, 4, &count));
    assert_int_equal(count, 4);
    assert_copies_found(&p, &c, 3, results, count, "masked");
    pasted_free(&p);
}

/* More matches asked than copies: the rest are well separated from the
 * copies and from each other (the suppression), and the copies come first. */
static void suppression_keeps_matches_apart(void **state) {
    (void)state;
    pasted p = paste_copies(3);
    evoreg_config c = config_for(&p, 8);
    c.min_score = EVOREG_REAL(-1);
    evoreg_result results[EVOREG_MAX_CANDIDATES];
    uint32_t count = 0;
    assert_ok(register_all(&p, &c, results, 8, &count));
    assert_true(count > 3);
    for (int32_t k = 0; k < 3; ++k) assert_true(found(&p, k, results, 3));
    assert_apart(results, count);
    pasted_free(&p);
}

/* A minimum score between the copies' and the rest's ends the list at the
 * copies; one above every score returns nothing; the order is the same as
 * without it. */
static void min_score_stops_early(void **state) {
    (void)state;
    pasted p = paste_copies(2);
    evoreg_config c = config_for(&p, 6);
    c.min_score = EVOREG_REAL(-1);
    evoreg_result all[EVOREG_MAX_CANDIDATES], some[EVOREG_MAX_CANDIDATES];
    uint32_t n_all = 0, n_some = 0;
    assert_ok(register_all(&p, &c, all, 6, &n_all));
    assert_true(n_all > 2);
    assert_true(all[1].score >= EVOREG_REAL(0.9) && all[2].score < EVOREG_REAL(0.9));
    c.min_score = EVOREG_REAL(0.9);
    assert_ok(register_all(&p, &c, some, 6, &n_some));
    assert_int_equal(n_some, 2);
    for (uint32_t i = 0; i < n_some; ++i) assert_identical(&some[i], &all[i]);
    /* Above results[0]'s score: nothing, and nothing written. */
    c.min_score = EVOREG_REAL(1);
    memset(some, 0xab, sizeof some);
    const evoreg_result untouched = some[0];
    assert_ok(register_all(&p, &c, some, 6, &n_some));
    if (all[0].score < EVOREG_REAL(1)) {
        assert_int_equal(n_some, 0);
        assert_memory_equal(&some[0], &untouched, sizeof untouched);
    }
    pasted_free(&p);
}

/* Capacity 1: evoreg_register()'s result alone; a method without the
 * pyramid search returns its one result too; equal calls equal results. */
static void capacity_one_and_other_methods(void **state) {
    (void)state;
    pasted p = paste_copies(3);
    evoreg_config c = config_for(&p, 4);
    evoreg_result results[EVOREG_MAX_CANDIDATES], again[EVOREG_MAX_CANDIDATES];
    uint32_t count = 0, count_again = 0;
    assert_ok(register_all(&p, &c, results, 1, &count));
    assert_int_equal(count, 1);
    const evoreg_result single = register_ok(&p.scene.view, &p.tmpl.view, &c);
    assert_identical(&results[0], &single);
    /* Deterministic. */
    assert_ok(register_all(&p, &c, results, 4, &count));
    assert_ok(register_all(&p, &c, again, 4, &count_again));
    assert_int_equal(count, count_again);
    for (uint32_t i = 0; i < count; ++i) assert_identical(&results[i], &again[i]);
    /* Simplex on its grid (no pyramid): one. */
    c.method = EVOREG_METHOD_SIMPLEX;
    c.preprocess = EVOREG_PREPROCESS_GRID;
    c.budget = 200;
    assert_ok(register_all(&p, &c, results, 4, &count));
    assert_int_equal(count, 1);
    const evoreg_result simplex = register_ok(&p.scene.view, &p.tmpl.view, &c);
    assert_identical(&results[0], &simplex);
    /* Simplex after the pyramid: further matches too, the first its own. */
    c.preprocess = EVOREG_PREPROCESS_PYRAMID;
    assert_ok(register_all(&p, &c, results, 3, &count));
    assert_true(count > 1);
    const evoreg_result refined = register_ok(&p.scene.view, &p.tmpl.view, &c);
    assert_identical(&results[0], &refined);
    pasted_free(&p);
}

/* NULL pointers, a capacity outside 1..EVOREG_MAX_CANDIDATES, a minimum
 * score outside [-1, 1], a small workspace: each its status, nothing
 * written. */
static void bad_arguments_write_nothing(void **state) {
    (void)state;
    pasted p = paste_copies(2);
    evoreg_config c = config_for(&p, 4);
    size_t n;
    assert_ok(evoreg_workspace_size(&c, p.scene.view.width, p.scene.view.height, p.tmpl.view.width,
                                    p.tmpl.view.height, &n));
    void *ws = malloc(n);
    assert_non_null(ws);
    evoreg_result results[EVOREG_MAX_CANDIDATES + 1], before[EVOREG_MAX_CANDIDATES + 1];
    memset(results, 0xab, sizeof results);
    memcpy(before, results, sizeof before);
    uint32_t count = 77;
    const evoreg_image *s = &p.scene.view, *t = &p.tmpl.view;
    assert_int_equal(evoreg_register_all(s, t, &c, ws, n, NULL, 2, &count), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_register_all(s, t, &c, ws, n, results, 2, NULL), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_register_all(NULL, t, &c, ws, n, results, 2, &count), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_register_all(s, NULL, &c, ws, n, results, 2, &count), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_register_all(s, t, NULL, ws, n, results, 2, &count), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_register_all(s, t, &c, NULL, n, results, 2, &count), EVOREG_ERR_NULL);
    assert_int_equal(evoreg_register_all(s, t, &c, ws, n, results, 0, &count), EVOREG_ERR_CAPACITY);
    assert_int_equal(evoreg_register_all(s, t, &c, ws, n, results, EVOREG_MAX_CANDIDATES + 1, &count),
                     EVOREG_ERR_CAPACITY);
    assert_int_equal(evoreg_register_all(s, t, &c, ws, n - 1, results, 2, &count),
                     EVOREG_ERR_WORKSPACE);
    c.min_score = EVOREG_REAL(1.5);
    assert_int_equal(evoreg_register_all(s, t, &c, ws, n, results, 2, &count), EVOREG_ERR_CONFIG);
    c.min_score = EVOREG_REAL(-1.5);
    assert_int_equal(evoreg_register_all(s, t, &c, ws, n, results, 2, &count), EVOREG_ERR_CONFIG);
    assert_int_equal(count, 77);
    assert_memory_equal(results, before, sizeof results);
    assert_string_equal(evoreg_status_string(EVOREG_ERR_CAPACITY),
                        "the results' capacity is 0 or above EVOREG_MAX_CANDIDATES");
    /* The largest capacity is taken; only results[0 .. count) written. */
    c.min_score = EVOREG_REAL(0);
    assert_ok(evoreg_register_all(s, t, &c, ws, n, results, EVOREG_MAX_CANDIDATES, &count));
    assert_true(count >= 1 && count <= EVOREG_MAX_CANDIDATES);
    assert_memory_equal(&results[count], &before[count],
                        sizeof(evoreg_result) * (EVOREG_MAX_CANDIDATES + 1 - count));
    free(ws);
    pasted_free(&p);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(finds_every_copy),
        cmocka_unit_test(grows_parts_into_their_copies),
        cmocka_unit_test(carries_every_copy_down),
        cmocka_unit_test(grows_parts_with_a_mask),
        cmocka_unit_test(suppression_keeps_matches_apart),
        cmocka_unit_test(min_score_stops_early),
        cmocka_unit_test(capacity_one_and_other_methods),
        cmocka_unit_test(bad_arguments_write_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
