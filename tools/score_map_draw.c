/* The score map as a picture (score_map.h): its colour scale, the marks,
 * the scale bar and the legend. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "font.h"
#include "outline.h"
#include "raster.h"
#include "score_map.h"

/* ---- The colour scale ------------------------------------------------------
 * Drawn for this tool in CIE L*C*h (D65): lightness L* rising evenly from
 * 14 to 96 with the score, so that equal steps of score look equally
 * lighter (the property that makes a scale perceptual), while the hue
 * turns from blue-violet (285 degrees) through cyan and green to yellow
 * (95): neighbouring scores stay told apart by hue as well. The chroma is
 * 48 at the dark end and 72 at the light end, lowered where sRGB cannot
 * show it (keeping L* and hue): no red or magenta in it, which the marks
 * use. */

static double srgb_gamma(double v) {
    return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1 / 2.4) - 0.055;
}

static double lab_f_inverse(double t) {
    const double d = 6.0 / 29.0;
    return t > d ? t * t * t : 3 * d * d * (t - 4.0 / 29.0);
}

/* L*, C*, h (degrees) to sRGB in [0, 1]; 0 if out of gamut. */
static int lch_to_srgb(double l, double c, double h, double rgb[3]) {
    static const double pi = 3.14159265358979323846;
    const double a = c * cos(h * pi / 180), b = c * sin(h * pi / 180);
    const double fy = (l + 16) / 116, fx = fy + a / 500, fz = fy - b / 200;
    const double x = 0.95047 * lab_f_inverse(fx), y = lab_f_inverse(fy), z = 1.08883 * lab_f_inverse(fz);
    const double lin[3] = {3.2404542 * x - 1.5371385 * y - 0.4985314 * z,
                           -0.9692660 * x + 1.8760108 * y + 0.0415560 * z,
                           0.0556434 * x - 0.2040259 * y + 1.0572252 * z};
    for (int k = 0; k < 3; ++k) {
        if (lin[k] < 0 || lin[k] > 1) return 0;
        rgb[k] = srgb_gamma(lin[k]);
    }
    return 1;
}

/* The colour at t in [0, 1] of the scale. */
static uint32_t scale_colour(double t) {
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    const double l = 14 + 82 * t, h = 285 - 190 * t;
    double c = 48 + 24 * t, rgb[3] = {0, 0, 0};
    /* The most chroma up to c that sRGB shows, to 1/64 of a unit. */
    double lo = 0, hi = c;
    if (!lch_to_srgb(l, c, h, rgb)) {
        for (int k = 0; k < 12; ++k) {
            const double mid = 0.5 * (lo + hi);
            if (lch_to_srgb(l, mid, h, rgb)) lo = mid;
            else hi = mid;
        }
        c = lo;
        lch_to_srgb(l, c, h, rgb);
    }
    uint32_t out = 0;
    for (int k = 0; k < 3; ++k) out = out << 8 | (uint32_t)lrint(255 * rgb[k]);
    return out;
}

double score_map_scale_low(const score_map *m) {
    double least = 1;
    const size_t n = (size_t)m->width * (size_t)m->height;
    for (size_t k = 0; k < n; ++k)
        if (m->cell[k] < least) least = m->cell[k];
    double low = floor(10 * least - 1e-9) / 10;
    if (low > 0.9) low = 0.9;
    return low < -1 ? -1 : low;
}

/* In SCORE_MAP_STEPS steps: flat runs of a colour, which PNG packs (the
 * 256x256 map of README takes 2/3 of the bytes it would unstepped). */
uint32_t score_map_colour(double score, double low) {
    const double t = (score - low) / (1 - low);
    return scale_colour(floor(t * SCORE_MAP_STEPS) / (SCORE_MAP_STEPS - 1));
}

/* ---- The legend ------------------------------------------------------------ */

static int same_pose(const score_map_pose *p, const evoreg_result *r) {
    return p->x == r->pose.x && p->y == r->pose.y && p->fw == r->fw && p->fh == r->fh;
}

void score_map_rival_text(const score_map *m, const evoreg_result *first, char *buf, size_t size) {
    char verdict[48];
    if ((double)first->rival_score == -1) snprintf(verdict, sizeof verdict, "none");
    else snprintf(verdict, sizeof verdict, "%.4f", (double)first->rival_score);
    if (m->rival.score == SCORE_MAP_NONE)
        snprintf(buf, size, "rival: none well separated; the verdict's rival %s", verdict);
    else
        snprintf(buf, size, "rival (dashed magenta): %.4f at %d,%d %dx%d, the best with its "
                 "centre over half the short side from the match's on x or y; the verdict's "
                 "rival %s", m->rival.score, m->rival.x, m->rival.y, m->rival.fw, m->rival.fh,
                 verdict);
}

int score_map_describe(const score_map *m, const evoreg_result *matches, uint32_t match_count,
                       score_map_legend items) {
    int n = 0;
    char level[160] = "";
    if (m->level > 0)
        snprintf(level, sizeof level, " at level %d (scene and template in %dx%d means, the "
                 "template %dx%d; a cell %d px)", m->level, 1 << m->level, 1 << m->level,
                 m->tmpl_w, m->tmpl_h, 1 << m->level);
    if (m->sizes == 0)
        snprintf(items[n++], SCORE_MAP_LEGEND_CHARS, "ZNCC: no footprint between the scale "
                 "limits lies wholly inside the scene%s", level);
    else
        snprintf(items[n++], SCORE_MAP_LEGEND_CHARS, "ZNCC (1 = perfect), the best of %u "
                 "footprints %dx%d to %dx%d%s wholly inside the scene, at each footprint centre",
                 m->sizes, m->fw_min, m->fh_min, m->fw_max, m->fh_max, level);
    const evoreg_result *first = match_count > 0 ? &matches[0] : NULL;
    if (first == NULL)
        snprintf(items[n++], SCORE_MAP_LEGEND_CHARS, "no match");
    else
        snprintf(items[n++], SCORE_MAP_LEGEND_CHARS, "match%s (white, solid if reliable): "
                 "%.4f at %d,%d %dx%d, %s", match_count > 1 ? "es" : "", (double)first->score,
                 first->pose.x, first->pose.y, first->fw, first->fh,
                 first->reliable ? "reliable" : "not reliable");
    if (m->best.score != SCORE_MAP_NONE) {
        if (first != NULL && same_pose(&m->best, first))
            snprintf(items[n++], SCORE_MAP_LEGEND_CHARS, "the map's best: %.4f, the match",
                     m->best.score);
        else
            snprintf(items[n++], SCORE_MAP_LEGEND_CHARS, "the map's best: %.4f at %d,%d %dx%d",
                     m->best.score, m->best.x, m->best.y, m->best.fw, m->best.fh);
    }
    if (first != NULL) score_map_rival_text(m, first, items[n++], SCORE_MAP_LEGEND_CHARS);
    const size_t cells = (size_t)m->width * (size_t)m->height;
    size_t empty = 0;
    for (size_t k = 0; k < cells; ++k) empty += isnan(m->cell[k]) != 0;
    if (empty > 0 || (m->width << m->level) < m->scene_w || (m->height << m->level) < m->scene_h)
        snprintf(items[n++], SCORE_MAP_LEGEND_CHARS, "black: no footprint centred there");
    return n;
}

/* ---- The picture ----------------------------------------------------------- */

/* The legend's lines: each item broken at spaces to at most `chars`
 * characters a line, the first `capacity` into lines (each up to
 * SCORE_MAP_LEGEND_CHARS); their count. */
static int wrap(const score_map_legend items, int item_count, int chars,
                char (*lines)[SCORE_MAP_LEGEND_CHARS], int capacity) {
    int n = 0;
    for (int k = 0; k < item_count; ++k)
        for (const char *p = items[k]; *p != '\0';) {
            int len = (int)strlen(p);
            if (len > chars) {
                len = chars;
                while (len > 0 && p[len] != ' ') --len;
                if (len == 0) len = chars;
            }
            if (n < capacity) snprintf(lines[n], SCORE_MAP_LEGEND_CHARS, "%.*s", len, p);
            ++n;
            p += len;
            while (*p == ' ') ++p;
        }
    return n;
}

/* The strip's measures at a text scale. */
typedef struct strip {
    int scale, pad, bar_h, line_h, chars, lines, height;
} strip;

static strip strip_of(int32_t width, const score_map_legend items, int item_count) {
    strip s;
    s.scale = 1 + width / 640;
    s.pad = 4 * s.scale;
    s.bar_h = 10 * s.scale;
    s.line_h = (FONT_HEIGHT + 3) * s.scale;
    s.chars = (width - 2 * s.pad + s.scale) / (FONT_ADVANCE * s.scale);
    s.lines = wrap(items, item_count, s.chars, NULL, 0);
    /* pad, bar, tick, numbers, pad, the lines, pad */
    s.height = s.pad + s.bar_h + 2 * s.scale + s.line_h + s.pad + s.lines * s.line_h + s.pad;
    return s;
}

/* The tick step: the least of 0.1, 0.2, 0.5, 1 whose numbers stand apart. */
static double tick_step(double low, int bar_w, int scale) {
    static const double steps[] = {0.1, 0.2, 0.5, 1};
    for (int k = 0; k < 3; ++k)
        if (bar_w * steps[k] / (1 - low) >= 6 * FONT_ADVANCE * scale) return steps[k];
    return steps[3];
}

static void draw_bar(rgb_image *img, int y, const strip *s, double low) {
    const int x0 = s->pad + 3 * FONT_ADVANCE * s->scale / 2, bar_w = img->width - 2 * x0;
    for (int i = 0; i < bar_w; ++i)
        raster_rect(img, x0 + i, y, 1, s->bar_h,
                    score_map_colour(low + (1 - low) * i / (bar_w - 1), low));
    const double step = tick_step(low, bar_w, s->scale);
    /* Ticks at the multiples of step from low's up to 1. */
    for (int k = (int)ceil(low / step - 1e-9); (double)k * step <= 1 + 1e-9; ++k) {
        const double v = (double)k * step;
        const int x = x0 + (int)lrint((v - low) / (1 - low) * (bar_w - 1));
        raster_rect(img, x, y + s->bar_h, s->scale, 2 * s->scale, 0xffffff);
        char label[16];
        snprintf(label, sizeof label, "%.1f", v == 0 ? 0.0 : v);
        raster_text(img, x, y + s->bar_h + 3 * s->scale, s->scale, 0, 0, label, 0xffffff);
    }
}

int score_map_render(const score_map *m, int32_t scene_w, int32_t scene_h,
                     const evoreg_result *matches, uint32_t match_count,
                     const score_map_legend items, int item_count, rgb_image *img) {
    const int32_t width = scene_w > SCORE_MAP_MIN_WIDTH ? scene_w : SCORE_MAP_MIN_WIDTH;
    const strip s = strip_of(width, items, item_count);
    if (rgb_image_alloc(img, width, scene_h + s.height) != 0) return -1;
    raster_fill(img, SCORE_MAP_EMPTY);
    const double low = score_map_scale_low(m);
    for (int32_t y = 0; y < scene_h; ++y)
        for (int32_t x = 0; x < scene_w; ++x) {
            const int32_t cx = x >> m->level, cy = y >> m->level;
            if (cx >= m->width || cy >= m->height) continue;
            const float v = m->cell[(size_t)cy * (size_t)m->width + (size_t)cx];
            if (!isnan(v)) raster_rect(img, x, y, 1, 1, score_map_colour(v, low));
        }
    /* Marks inside the map only: the strip stays the legend's. */
    rgb_image map = {img->pixels, width, scene_h};
    if (m->rival.score != SCORE_MAP_NONE) {
        const outline o = {m->rival.x, m->rival.y, m->rival.fw, m->rival.fh, 0};
        outline_draw(&map, &o, 1, SCORE_MAP_RIVAL);
    }
    for (uint32_t k = match_count; k-- > 0;) {
        const evoreg_result *r = &matches[k];
        const outline o = {r->pose.x, r->pose.y, r->fw, r->fh, (double)r->angle};
        outline_draw(&map, &o, !r->reliable, SCORE_MAP_MATCH);
    }
    const int bar_y = scene_h + s.pad;
    draw_bar(img, bar_y, &s, low);
    /* Each item's words at least chars / 2 a line: at most 2 x 256 / 39
     * lines an item at the narrowest (240 px: 39 characters). */
    char lines[SCORE_MAP_LEGEND_ITEMS * 24][SCORE_MAP_LEGEND_CHARS];
    const int capacity = (int)(sizeof lines / sizeof lines[0]);
    const int n = s.lines < capacity ? s.lines : capacity;
    wrap(items, item_count, s.chars, lines, capacity);
    for (int k = 0; k < n; ++k)
        raster_text(img, s.pad, bar_y + s.bar_h + 2 * s.scale + s.line_h + s.pad + k * s.line_h,
                    s.scale, -1, 0, lines[k], 0xffffff);
    return 0;
}
