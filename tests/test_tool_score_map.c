/* register's score map (--score-map) and the rival its pictures mark
 * (tools/score_map.h), in-process and through the built tool: the map's
 * footprints are every size between the scale limits, each cell the ZNCC
 * a plain loop computes and the verdict's score at the match; its best is
 * the exhaustive method's answer and lies at the match's centre; a map
 * too costly is made at a coarser level and says so; the rival is the
 * other copy of a pasted patch; the picture is the scene's size above its
 * strip, coloured by a scale whose lightness rises with the score, the
 * match white and the rival magenta; the tool writes a valid PNG, marks
 * the rival in --overlay too, and refuses bad paths and what the map
 * cannot show. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include "../include/evoreg.h"
#include "../tools/image_io.h"
#include "../tools/score_map.h"
#include "support.h"
#include "tool_support.h"

/* ---- Cases ------------------------------------------------------------------ */

/* tests/data/NAME (support.h's image_load()) as the tool's image. */
static gray_image load(const char *name) {
    const test_image t = image_load(name);
    const gray_image g = {t.pixels, t.view.width, t.view.height};
    return g;
}

/* The w x h region at (x, y) of src resized to tw x th by the objective's
 * rule (tw = w, th = h: a copy). */
static gray_image crop(const gray_image *src, int32_t x, int32_t y, int32_t w, int32_t h,
                       int32_t tw, int32_t th) {
    gray_image t;
    assert_int_equal(gray_image_alloc(&t, tw, th), 0);
    const evoreg_image region = {src->pixels + (size_t)y * (size_t)src->width + (size_t)x, w, h,
                                 (size_t)src->width};
    assert_ok(evoreg_resample(&region, t.pixels, tw, th, (size_t)tw));
    return t;
}

/* patch pasted into img at (x, y), every pixel's lowest bit flipped where
 * `blur` (a copy that scores just below 1). */
static void paste(gray_image *img, const gray_image *patch, int32_t x, int32_t y, int blur) {
    for (int32_t j = 0; j < patch->height; ++j)
        for (int32_t i = 0; i < patch->width; ++i) {
            const uint8_t v = patch->pixels[(size_t)j * (size_t)patch->width + (size_t)i];
            img->pixels[(size_t)(y + j) * (size_t)img->width + (size_t)(x + i)] =
                (uint8_t)(blur && (i + j) % 2 ? v ^ 1 : v);
        }
}

/* A result at a pose, as the registration gives it. */
static evoreg_result result_at(int32_t x, int32_t y, int32_t fw, int32_t fh) {
    evoreg_result r;
    memset(&r, 0, sizeof r);
    r.pose.x = x, r.pose.y = y, r.fw = fw, r.fh = fh;
    r.rival_score = EVOREG_REAL(-1);
    r.evaluations = 1;
    return r;
}

/* The map of tmpl in scene over every position and the scales [s_min,
 * s_max], the rival apart from matches. */
static score_map map_of(const gray_image *scene, const gray_image *tmpl, double s_min,
                        double s_max, const evoreg_result *matches, uint32_t count,
                        uint64_t max_work) {
    score_map_request q;
    q.s_min = s_min, q.s_max = s_max;
    q.bounds[0] = q.bounds[1] = -EVOREG_MAX_DIMENSION;
    q.bounds[2] = q.bounds[3] = EVOREG_MAX_DIMENSION;
    q.matches = matches, q.match_count = count;
    q.max_work = max_work;
    score_map m;
    char msg[256];
    if (score_map_compute(scene, tmpl, &q, &m, msg, sizeof msg) != 0) fail_msg("%s", msg);
    return m;
}

static float cell_at(const score_map *m, int32_t x, int32_t y) {
    return m->cell[(size_t)y * (size_t)m->width + (size_t)x];
}

/* ZNCC of scene's fw x fh window at (x, y) with tmpl resampled to it, in
 * double by two plain passes (0 if either side is flat). */
static double zncc(const gray_image *scene, const gray_image *tmpl, int32_t x, int32_t y,
                   int32_t fw, int32_t fh) {
    uint8_t *t = malloc((size_t)fw * (size_t)fh);
    assert_non_null(t);
    const evoreg_image tv = gray_image_view(tmpl);
    assert_ok(evoreg_resample(&tv, t, fw, fh, (size_t)fw));
    double sa = 0, st = 0;
    for (int32_t j = 0; j < fh; ++j)
        for (int32_t i = 0; i < fw; ++i) {
            sa += scene->pixels[(size_t)(y + j) * (size_t)scene->width + (size_t)(x + i)];
            st += t[(size_t)j * (size_t)fw + (size_t)i];
        }
    const double n = (double)fw * fh, ma = sa / n, mt = st / n;
    double cov = 0, va = 0, vt = 0;
    for (int32_t j = 0; j < fh; ++j)
        for (int32_t i = 0; i < fw; ++i) {
            const double a = scene->pixels[(size_t)(y + j) * (size_t)scene->width + (size_t)(x + i)] - ma;
            const double b = t[(size_t)j * (size_t)fw + (size_t)i] - mt;
            cov += a * b, va += a * a, vt += b * b;
        }
    free(t);
    return va > 0 && vt > 0 ? cov / sqrt(va * vt) : 0;
}

/* ---- The numbers ------------------------------------------------------------ */

/* Every footprint size between the scale limits that fits the scene, as
 * evoreg_footprint() gives them along a sweep finer than any interval
 * between two sizes; one scale, one size. */
static void sizes_are_every_footprint(void **state) {
    (void)state;
    gray_image scene = load("astronaut.png"), tmpl = crop(&scene, 109, 117, 85, 69, 85, 69);
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 256, 256, 85, 69));
    const double lo[3] = {(double)cfg.s_min, 0.5, 1.01}, hi[3] = {(double)cfg.s_max, 1.5, 1.01};
    for (int c = 0; c < 3; ++c) {
        uint32_t want = 0;
        int32_t last_w = 0, last_h = 0, min_w = 0, max_w = 0;
        for (double s = lo[c]; s <= hi[c] + 1e-12; s += 2e-6) {
            int32_t fw, fh;
            assert_ok(evoreg_footprint(85, 69, (evoreg_real)s, &fw, &fh));
            if ((fw == last_w && fh == last_h) || fw > 256 || fh > 256) continue;
            last_w = fw, last_h = fh;
            if (want++ == 0) min_w = fw;
            max_w = fw;
        }
        score_map m = map_of(&scene, &tmpl, lo[c], hi[c], NULL, 0, SCORE_MAP_MAX_WORK);
        assert_int_equal(m.level, 0);
        assert_int_equal(m.sizes, want);
        assert_int_equal(m.fw_min, min_w);
        assert_int_equal(m.fw_max, max_w);
        score_map_free(&m);
    }
    gray_image_free(&tmpl);
    gray_image_free(&scene);
}

/* One scale: each cell is the one footprint centred there, whose ZNCC is a
 * plain loop's to 1e-9; cells with no footprint centred there are NAN. */
static void cells_are_the_zncc_of_their_footprint(void **state) {
    (void)state;
    gray_image scene = load("camera.png"), tmpl = crop(&scene, 60, 50, 50, 40, 75, 60);
    int32_t w, h;
    assert_ok(evoreg_footprint(75, 60, EVOREG_REAL(0.49), &w, &h));
    score_map m = map_of(&scene, &tmpl, 0.49, 0.49, NULL, 0, SCORE_MAP_MAX_WORK);
    assert_int_equal(m.sizes, 1);
    uint64_t rng = 21;
    for (int k = 0; k < 60; ++k) {
        const int32_t x = test_rand_range(&rng, 0, 256 - w), y = test_rand_range(&rng, 0, 256 - h);
        assert_near(cell_at(&m, x + w / 2, y + h / 2), zncc(&scene, &tmpl, x, y, w, h), 1e-6);
    }
    assert_true(isnan(cell_at(&m, 0, 0)));
    assert_true(isnan(cell_at(&m, 255, 255)));
    assert_false(isnan(cell_at(&m, w / 2, h / 2)));
    score_map_free(&m);
    gray_image_free(&tmpl);
    gray_image_free(&scene);
}

/* The paper case: the map is the scene's size, its best is the exhaustive
 * method's answer (the ZNCC objective's minimum over every footprint and
 * position), at the match's centre, and the verdict's score there. */
static void best_is_the_exhaustive_match(void **state) {
    (void)state;
    gray_image scene = load("astronaut.png"), tmpl = crop(&scene, 109, 117, 85, 69, 170, 138);
    const evoreg_image sv = gray_image_view(&scene), tv = gray_image_view(&tmpl);
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 256, 256, 170, 138));
    cfg.method = EVOREG_METHOD_EXHAUSTIVE;
    cfg.budget = UINT32_MAX;
    cfg.pixel_budget = 0;
    const evoreg_result r = register_ok(&sv, &tv, &cfg);
    assert_true(r.certified);
    score_map m = map_of(&scene, &tmpl, (double)cfg.s_min, (double)cfg.s_max, &r, 1,
                         SCORE_MAP_MAX_WORK);
    assert_int_equal(m.level, 0);
    assert_int_equal(m.width, 256);
    assert_int_equal(m.height, 256);
    assert_int_equal(m.best.x, r.pose.x);
    assert_int_equal(m.best.y, r.pose.y);
    assert_int_equal(m.best.fw, r.fw);
    assert_int_equal(m.best.fh, r.fh);
    /* The best cell: the match's centre. */
    const int32_t cx = r.pose.x + r.fw / 2, cy = r.pose.y + r.fh / 2;
    for (int32_t y = 0; y < 256; ++y)
        for (int32_t x = 0; x < 256; ++x)
            if (!isnan(cell_at(&m, x, y)) && (x != cx || y != cy))
                assert_true(cell_at(&m, x, y) < cell_at(&m, cx, cy));
    assert_near(cell_at(&m, cx, cy), m.best.score, 1e-6);
    assert_near(m.best.score, (double)r.score, 1e-3);
    /* The rival: well separated from it, below it. */
    assert_true(m.rival.score < m.best.score);
    const int64_t dx = llabs((int64_t)(2 * m.rival.x + m.rival.fw) - (2 * r.pose.x + r.fw));
    const int64_t dy = llabs((int64_t)(2 * m.rival.y + m.rival.fh) - (2 * r.pose.y + r.fh));
    const int64_t side = m.rival.fw < m.rival.fh ? m.rival.fw : m.rival.fh;
    assert_true(dx > (side < 69 ? side : 69) || dy > (side < 69 ? side : 69));
    score_map_free(&m);
    gray_image_free(&tmpl);
    gray_image_free(&scene);
}

/* A map whose work passes the limit is made a level coarser, each cell
 * 2^level px: its best within a cell of the match; a limit no level meets
 * is refused with a reason. */
static void coarse_level_when_the_work_is_too_much(void **state) {
    (void)state;
    gray_image scene = load("astronaut.png"), tmpl = crop(&scene, 109, 117, 85, 69, 170, 138);
    const evoreg_result match = result_at(109, 117, 85, 69);
    score_map full = map_of(&scene, &tmpl, 0.3, 0.7, &match, 1, SCORE_MAP_MAX_WORK);
    score_map m = map_of(&scene, &tmpl, 0.3, 0.7, &match, 1, full.work - 1);
    assert_int_equal(full.level, 0);
    assert_true(m.level >= 1);
    assert_true(m.work < full.work);
    assert_int_equal(m.width, 256 >> m.level);
    assert_int_equal(m.tmpl_w, 170 >> m.level);
    const int32_t unit = 1 << m.level;
    assert_true(abs(m.best.x - 109) <= unit && abs(m.best.y - 117) <= unit);
    assert_true(abs(m.best.fw - 85) <= 2 * unit && abs(m.best.fh - 69) <= 2 * unit);
    assert_true(m.best.score > 0.9);
    score_map_free(&m);
    score_map_free(&full);
    score_map_request q = {0.3, 0.7, {0, 0, 255, 255}, NULL, 0, 1};
    char msg[256];
    assert_int_equal(score_map_compute(&scene, &tmpl, &q, &m, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "no level of the scene fits"));
    gray_image_free(&tmpl);
    gray_image_free(&scene);
}

/* A patch pasted twice: with one copy the match, the rival is the other,
 * score 1; with both matches, neither. */
static void rival_is_the_other_copy(void **state) {
    (void)state;
    gray_image scene = load("camera.png"), patch = crop(&scene, 120, 40, 40, 32, 40, 32);
    paste(&scene, &patch, 20, 180, 0);
    const evoreg_result copies[2] = {result_at(120, 40, 40, 32), result_at(20, 180, 40, 32)};
    score_map m = map_of(&scene, &patch, 0.8, 1.25, copies, 1, SCORE_MAP_MAX_WORK);
    assert_int_equal(m.rival.x, 20);
    assert_int_equal(m.rival.y, 180);
    assert_int_equal(m.rival.fw, 40);
    assert_near(m.rival.score, 1, 1e-9);
    assert_near(m.best.score, 1, 1e-9);
    score_map_free(&m);
    m = map_of(&scene, &patch, 0.8, 1.25, copies, 2, SCORE_MAP_MAX_WORK);
    assert_true(m.rival.score < 0.99);
    assert_true(abs(m.rival.x - 120) > 16 || abs(m.rival.y - 40) > 16);
    assert_true(abs(m.rival.x - 20) > 16 || abs(m.rival.y - 180) > 16);
    score_map_free(&m);
    gray_image_free(&patch);
    gray_image_free(&scene);
}

/* ---- The picture ------------------------------------------------------------ */

/* Relative luminance of 0xRRGGBB: L* rises with it. */
static double luminance(uint32_t rgb) {
    double y = 0;
    const double weight[3] = {0.2126, 0.7152, 0.0722};
    for (int k = 0; k < 3; ++k) {
        const double v = ((rgb >> (16 - 8 * k)) & 0xff) / 255.0;
        y += weight[k] * (v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4));
    }
    return y;
}

/* The scale's lightness rises step by step from its low end to 1, and no
 * step is a mark's colour or black. */
static void scale_lightness_rises(void **state) {
    (void)state;
    const double low = -0.5;
    double last = -1;
    for (int k = 0; k < SCORE_MAP_STEPS; ++k) {
        const double score = low + (1 - low) * (k + 0.5) / SCORE_MAP_STEPS;
        const uint32_t c = score_map_colour(score, low);
        assert_true(luminance(c) > last + 1e-3);
        last = luminance(c);
        assert_true(c != SCORE_MAP_MATCH && c != SCORE_MAP_RIVAL && c != SCORE_MAP_EMPTY);
    }
    assert_int_equal(score_map_colour(1, low), score_map_colour(1, 0.3));
    assert_int_equal(score_map_colour(1, low), score_map_colour(1 - 0.01, low));
}

/* The picture: the scene's width (at least the minimum) by its height and
 * the strip; the best cell in the scale's top colour, the match's outline
 * white just outside it, the rival's magenta, empty cells black, the bar
 * below the map. */
static void picture_marks_and_scale(void **state) {
    (void)state;
    gray_image scene = load("camera.png"), patch = crop(&scene, 120, 40, 40, 32, 40, 32);
    paste(&scene, &patch, 20, 180, 1);
    evoreg_result match = result_at(120, 40, 40, 32);
    match.reliable = 1;
    match.score = EVOREG_REAL(1);
    score_map m = map_of(&scene, &patch, 0.8, 1.25, &match, 1, SCORE_MAP_MAX_WORK);
    score_map_legend items;
    const int n = score_map_describe(&m, &match, 1, items);
    assert_int_equal(n, 5);
    assert_non_null(strstr(items[0], "ZNCC (1 = perfect), the best of "));
    assert_non_null(strstr(items[1], "match (white, solid if reliable): 1.0000 at 120,40 40x32, reliable"));
    assert_non_null(strstr(items[2], "the map's best: 1.0000, the match"));
    /* The rival: the flipped copy, just below 1. */
    const double copy = zncc(&scene, &patch, 20, 180, 40, 32);
    assert_true(copy > 0.9 && copy < 1);
    char want[96];
    snprintf(want, sizeof want, "rival (dashed magenta): %.4f at 20,180 40x32", copy);
    if (strstr(items[3], want) == NULL) fail_msg("'%s' lacks '%s'", items[3], want);
    assert_non_null(strstr(items[3], "the verdict's rival none"));
    assert_non_null(strstr(items[4], "black: no footprint centred there"));
    rgb_image img;
    assert_int_equal(score_map_render(&m, 256, 256, &match, 1, items, n, &img), 0);
    assert_int_equal(img.width, 256);
    assert_true(img.height > 256 + 40);
    const uint8_t *p = img.pixels;
    assert_int_equal(rgb_at(p, img.width, 140, 56), score_map_colour(1, 0));
    assert_int_equal(rgb_at(p, img.width, 119, 39), SCORE_MAP_MATCH);
    assert_int_equal(rgb_at(p, img.width, 160, 72), SCORE_MAP_MATCH);
    assert_int_equal(rgb_at(p, img.width, 19, 179), SCORE_MAP_RIVAL);
    assert_int_equal(rgb_at(p, img.width, 0, 0), SCORE_MAP_EMPTY);
    /* The bar's left end, its low colour, in the strip. */
    const double low = score_map_scale_low(&m);
    int found = 0;
    for (int32_t x = 0; x < 64 && !found; ++x)
        found = rgb_at(p, img.width, x, 256 + 8) == score_map_colour(low, low);
    assert_true(found);
    rgb_image_free(&img);
    /* A narrow scene: the picture is the minimum width. */
    gray_image small = crop(&scene, 0, 0, 100, 80, 100, 80);
    score_map s = map_of(&small, &patch, 1, 1, NULL, 0, SCORE_MAP_MAX_WORK);
    const int k = score_map_describe(&s, NULL, 0, items);
    assert_int_equal(score_map_render(&s, 100, 80, NULL, 0, items, k, &img), 0);
    assert_int_equal(img.width, SCORE_MAP_MIN_WIDTH);
    rgb_image_free(&img);
    score_map_free(&s);
    gray_image_free(&small);
    score_map_free(&m);
    gray_image_free(&patch);
    gray_image_free(&scene);
}

/* ---- The tool ---------------------------------------------------------------- */

static int is_png(const char *name) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", scratch, name);
    unsigned char head[8] = {0};
    FILE *f = fopen(path, "rb");
    if (f == NULL) return 0;
    const size_t n = fread(head, 1, sizeof head, f);
    fclose(f);
    return n == 8 && memcmp(head, "\x89PNG\r\n\x1a\n", 8) == 0;
}

/* register --score-map writes a PNG as wide as the scene, the map above
 * its strip, the match's centre in the top colour and its outline white;
 * one line on stderr says where and what; stdout is what it is without. */
static void register_writes_the_map(void **state) {
    (void)state;
    assert_int_equal(run("synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %s/paper.png", scratch), 0);
    assert_int_equal(run("register data/astronaut.png %s/paper.png --json", scratch), 0);
    static char plain[1 << 16];
    snprintf(plain, sizeof plain, "%s", out);
    assert_int_equal(run("register data/astronaut.png %s/paper.png --json --score-map %s/map.png",
                         scratch, scratch), 0);
    assert_string_equal(out, plain);
    char want[512];
    snprintf(want, sizeof want, "evoreg register: wrote the score map %s/map.png (ZNCC (1 = "
             "perfect), the best of 444 footprints 10x8 to 256x208 wholly inside the scene, at "
             "each footprint centre; match (white, solid if reliable): ", scratch);
    if (strncmp(err, want, strlen(want)) != 0) fail_msg("stderr: %s", err);
    assert_non_null(strstr(err, " at 109,117 85x69, reliable; the map's best: "));
    assert_non_null(strstr(err, ", the match; rival (dashed magenta): "));
    assert_int_equal(strchr(err, '\n')[1], '\0');
    assert_true(is_png("map.png"));
    int w, h;
    unsigned char *px = load_image("map.png", 3, &w, &h);
    assert_int_equal(w, 256);
    assert_true(h > 256);
    assert_int_equal(rgb_at(px, w, 109 + 42, 117 + 34), score_map_colour(1, 0));
    assert_int_equal(rgb_at(px, w, 108, 116), SCORE_MAP_MATCH);
    stbi_image_free(px);
    /* With the overlay: both, each its line. */
    assert_int_equal(run("register data/astronaut.png %s/paper.png --score-map %s/m2.png --overlay "
                         "%s/o2.png", scratch, scratch, scratch), 0);
    assert_true(is_png("m2.png") && is_png("o2.png"));
    assert_non_null(strstr(err, "\nevoreg register: wrote the overlay "));
}

/* The scene with a patch pasted twice, as files; the template the patch. */
static void write_two_copies(void) {
    gray_image scene = load("camera.png"), patch = crop(&scene, 120, 40, 40, 32, 40, 32);
    paste(&scene, &patch, 20, 180, 0);
    char msg[256], path[256];
    snprintf(path, sizeof path, "%s/copies.png", scratch);
    assert_int_equal(gray_image_write_png(path, &scene, msg, sizeof msg), 0);
    snprintf(path, sizeof path, "%s/patch.png", scratch);
    assert_int_equal(gray_image_write_png(path, &patch, msg, sizeof msg), 0);
    gray_image_free(&patch);
    gray_image_free(&scene);
}

/* --overlay marks the rival, dashed magenta: of two copies, whichever the
 * match is not; stderr gives its score. With --angles it marks none, and
 * says why. */
static void overlay_marks_the_rival(void **state) {
    (void)state;
    write_two_copies();
    /* Two exact copies. (The verdict may not see the other: its rival is
     * the pyramid's candidates' and a scan near the match.) */
    const int status = run("register %s/copies.png %s/patch.png --json --overlay %s/o.png",
                           scratch, scratch, scratch);
    assert_true(status == 0 || status == 1);
    const int x = (int)json_number(out, "x"), y = (int)json_number(out, "y");
    assert_true((x == 120 && y == 40) || (x == 20 && y == 180));
    assert_non_null(strstr(err, "; rival 1.0000 (magenta))"));
    const int rx = x == 120 ? 20 : 120, ry = y == 40 ? 180 : 40;
    int w, h;
    unsigned char *px = load_image("o.png", 3, &w, &h);
    assert_int_equal(rgb_at(px, w, rx - 1, ry - 1), SCORE_MAP_RIVAL);
    assert_int_equal(rgb_at(px, w, rx + 40, ry + 32), SCORE_MAP_RIVAL);
    /* The match: solid red if reliable, else dashed yellow. */
    assert_int_equal(rgb_at(px, w, x - 1, y - 1), status == 0 ? 0xff0000 : 0xffff00);
    stbi_image_free(px);
    /* Turned: no rival marked, and why. */
    assert_int_equal(run("register %s/copies.png %s/patch.png --angles -5,5 --overlay %s/t.png "
                         "--accept-unreliable", scratch, scratch, scratch), 0);
    assert_non_null(strstr(err, "; no rival marked: the rival's scan is of unturned footprints"));
}

/* Bad paths are refused before any work, one line, status 2, no file left;
 * so is what the map cannot show (turned footprints, a mask) and an
 * option of register's given to batch or twice. */
static void bad_paths_and_refusals(void **state) {
    (void)state;
    write_two_copies();
    static const struct {
        const char *args, *message;
    } cases[] = {
        {"register data/camera.png data/coins.png --score-map %s/nowhere/m.png",
         "--score-map: %s/nowhere/m.png: cannot create"},
        {"register data/camera.png data/coins.png --score-map %s/m.jpg",
         "--score-map: %s/m.jpg"},
        {"register data/camera.png data/coins.png --score-map", "--score-map: missing value"},
        {"register data/camera.png data/coins.png --score-map %s/a.png --score-map %s/b.png",
         "--score-map: given more than once"},
        {"batch data/camera.png data/coins.png --score-map %s/m.png",
         "--score-map applies to register only"},
        {"register data/camera.png data/coins.png --score-map %s/m.png --angles -10,10",
         "--score-map: the map is of unturned footprints; not with --angles"},
        {"register data/camera.png data/coins.png --score-map %s/m.png --mask data/coins.png",
         "--score-map: the map counts every template pixel; not with --mask"},
        {"register %s/missing.png data/coins.png --score-map %s/m.png",
         "missing.png: cannot read image"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        const int status = run(cases[k].args, scratch, scratch);
        char want[256];
        snprintf(want, sizeof want, cases[k].message, scratch);
        const char *nl = strchr(err, '\n');
        if (status != 2 || nl == NULL || nl[1] != '\0' || strstr(err, want) == NULL ||
            out[0] != '\0')
            fail_msg("evoreg %s: status %d, stderr '%s'; want 2 and one line with '%s'",
                     cases[k].args, status, err, want);
        assert_false(exists("m.png") || exists("a.png") || exists("b.png"));
    }
    /* A template with alpha masks the run: refused, --no-mask named. */
    gray_image scene = load("camera.png"), patch = crop(&scene, 120, 40, 40, 32, 40, 32);
    unsigned char rgba[40 * 32 * 4];
    for (int k = 0; k < 40 * 32; ++k) {
        memset(rgba + 4 * k, patch.pixels[k], 3);
        rgba[4 * k + 3] = k % 7 ? 255 : 0;
    }
    char path[256];
    snprintf(path, sizeof path, "%s/alpha.png", scratch);
    assert_true(stbi_write_png(path, 40, 32, 4, rgba, 40 * 4) != 0);
    gray_image_free(&patch);
    gray_image_free(&scene);
    assert_int_equal(run("register data/camera.png %s/alpha.png --score-map %s/m.png", scratch, scratch), 2);
    assert_non_null(strstr(err, "--score-map: the map counts every template pixel, and "));
    assert_non_null(strstr(err, "alpha.png's alpha masks the run; give --no-mask"));
    assert_false(exists("m.png"));
    assert_int_equal(run("register data/camera.png %s/alpha.png --score-map %s/m.png --no-mask "
                         "--accept-unreliable", scratch, scratch), 0);
    assert_true(is_png("m.png"));
}

int main(int argc, char **argv) {
    (void)argc;
    if (tool_run_setup(argv[0], "/tmp/evoreg-map-XXXXXX") != 0) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sizes_are_every_footprint),
        cmocka_unit_test(cells_are_the_zncc_of_their_footprint),
        cmocka_unit_test(best_is_the_exhaustive_match),
        cmocka_unit_test(coarse_level_when_the_work_is_too_much),
        cmocka_unit_test(rival_is_the_other_copy),
        cmocka_unit_test(scale_lightness_rises),
        cmocka_unit_test(picture_marks_and_scale),
        cmocka_unit_test(register_writes_the_map),
        cmocka_unit_test(overlay_marks_the_rival),
        cmocka_unit_test(bad_paths_and_refusals),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    tool_run_cleanup();
    return failed;
}
