/* register's score map (--score-map) and the rival its pictures mark:
 * the zero-mean normalised cross-correlation (ZNCC, the verdict's score) of
 * the scene with the template resampled to each footprint size (by
 * evoreg_resample(), the objective's rule), at every position where the
 * footprint lies wholly inside the scene, by FFT; the best at each
 * footprint centre. Computed here, not by the library, whose result has
 * no map: evoreg_evaluate() pose by pose would take about 4 minutes at
 * 256x256 (the README's case: 444 sizes, 1.0e7 calls of about 8 us and
 * 7.0e10 pixel comparisons of about 2 ns, measured), the FFT 0.46 s. The
 * score is the tool's, in double from the exact integer sums; the
 * verdict's rounds the means to integers first (within 1e-3 of it at the
 * match, tests/test_tool_score_map.c). Drawn by score_map_draw.c. */
#ifndef EVOREG_TOOL_SCORE_MAP_H
#define EVOREG_TOOL_SCORE_MAP_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "../include/evoreg.h"
#include "image_io.h"

/* The work one map may take before it is made a level coarser: FFT
 * butterflies (the scene's transform, then two transforms of the level's
 * padded scene a pair of footprint sizes). The README's map, 444 sizes at
 * 256x256, takes 2.3e8 and 0.46 s; the limit, 4.6 times that, about 2 s.
 * The padded scene is also held to SCORE_MAP_MAX_CELLS complex numbers
 * (64 MiB a copy, two copies). */
#define SCORE_MAP_MAX_WORK ((uint64_t)1 << 30)
#define SCORE_MAP_MAX_CELLS ((size_t)1 << 22)

/* A footprint in scene pixels (full resolution) and its ZNCC. */
typedef struct score_map_pose {
    int32_t x, y, fw, fh;
    double score; /* -1..1; SCORE_MAP_NONE if there is no such pose */
} score_map_pose;

#define SCORE_MAP_NONE (-2.0)

/* What a map covers. */
typedef struct score_map_request {
    double s_min, s_max;  /* the scales: every footprint size between (one: s_min = s_max) */
    int32_t bounds[4];    /* x_min, y_min, x_max, y_max of the footprint's corner */
    /* The rival is the best pose whose centre lies more than half the
     * smaller short side from each match's centre on x or y. */
    const evoreg_result *matches;
    uint32_t match_count;
    uint64_t max_work; /* SCORE_MAP_MAX_WORK; tests make it smaller */
} score_map_request;

typedef struct score_map {
    /* The level: the scene and template each averaged over 2^level x
     * 2^level blocks (evoreg_resample() halving them, level times), the
     * finest whose work fits max_work; poses there, scaled back by 2^level. */
    int level;
    int32_t width, height; /* cells, the level's scene: the scene's size >> level */
    int32_t scene_w, scene_h; /* the scene's size */
    int32_t tmpl_w, tmpl_h; /* the template at the level */
    /* width x height: the best ZNCC of a footprint whose centre (x + fw/2,
     * y + fh/2) lies in the cell, NAN where none does. */
    float *cell;
    uint32_t sizes;                         /* footprint sizes scanned (those inside the scene) */
    int32_t fw_min, fh_min, fw_max, fh_max; /* the smallest and largest, at the level */
    uint64_t work;                          /* the butterflies it took */
    score_map_pose best;                    /* the map's best pose */
    score_map_pose rival;                   /* the best well separated from every match */
} score_map;

/* Compute the map of tmpl in scene for q: 0, or -1 with the reason in err
 * (out of memory). Free with score_map_free(). */
int score_map_compute(const gray_image *scene, const gray_image *tmpl, const score_map_request *q,
                      score_map *out, char *err, size_t err_size);
void score_map_free(score_map *m);

/* ---- The picture (score_map_draw.c) ------------------------------------ */

/* The legend's items, each a sentence (the picture wraps them to its
 * width; register's stderr line joins them with "; "). */
#define SCORE_MAP_LEGEND_ITEMS 5
#define SCORE_MAP_LEGEND_CHARS 512
typedef char score_map_legend[SCORE_MAP_LEGEND_ITEMS][SCORE_MAP_LEGEND_CHARS];

/* What the map shows and marks, into items: the score and the footprints
 * scanned (and the level, if coarser than the scene), the matches (white:
 * solid if reliable, else dashed; the first's verdict score), the map's
 * best, the rival (dashed magenta) with the verdict's rival score beside
 * it, and the colour of cells without a footprint if there are any. The
 * number of items. */
int score_map_describe(const score_map *m, const evoreg_result *matches, uint32_t match_count,
                       score_map_legend items);

/* The rival as a sentence ("rival (dashed magenta): 0.5660 at 238,246
 * 11x9, ..."), for the map's legend and the overlay's. */
void score_map_rival_text(const score_map *m, const evoreg_result *first, char *buf, size_t size);

/* The picture: the map in its top-left scene_w x scene_h pixels (a cell
 * 2^level px a side, coloured by the scale; cells without a footprint,
 * and pixels past the level's last whole cell, black), the matches and the
 * rival outlined; below it the scale bar from the scale's low end to 1,
 * its numbers, then the legend, wrapped. Its size: the scene's width (at
 * least SCORE_MAP_MIN_WIDTH) by the scene's height and the strip. 0, or -1
 * without memory. Free img. */
#define SCORE_MAP_MIN_WIDTH 240
int score_map_render(const score_map *m, int32_t scene_w, int32_t scene_h,
                     const evoreg_result *matches, uint32_t match_count,
                     const score_map_legend items, int item_count, rgb_image *img);

/* The scale: the score at the bar's left end (a tenth below the map's
 * least, at least -1), and the colour of a score (0xRRGGBB), lightness
 * rising evenly with it. */
double score_map_scale_low(const score_map *m);
uint32_t score_map_colour(double score, double low);

/* The scale's steps: scores in [low + k (1 - low) / STEPS, low + (k + 1) (1 -
 * low) / STEPS) take its k-th colour (1 the last). */
#define SCORE_MAP_STEPS 32

/* The marks' colours. */
enum { SCORE_MAP_MATCH = 0xffffff, SCORE_MAP_RIVAL = 0xff00ff, SCORE_MAP_EMPTY = 0x000000 };

#endif
