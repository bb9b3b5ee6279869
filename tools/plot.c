#include "plot.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "font.h"
#include "image_io.h"
#include "raster.h"

enum { AREA_LEFT = 60, AREA_TOP = 40, AREA_W = 220, AREA_H = 180, TEXT_SCALE = 2 };
static const uint32_t ink = 0x000000, grid = 0xdddddd, bar = 0x3366cc, hit = 0x2ca02c,
                      paper = 0xffffff;

/* What a drawing needs from its target: filled rectangles and text (see
 * raster_text for anchor, vertical and scale). */
typedef struct plot_target {
    void (*rect)(void *ctx, int x, int y, int w, int h, uint32_t rgb);
    void (*text)(void *ctx, int x, int y, int anchor, int vertical, int scale, const char *s);
    void *ctx;
} plot_target;

static void text(const plot_target *t, int x, int y, int anchor, int vertical, const char *s) {
    t->text(t->ctx, x, y, anchor, vertical, TEXT_SCALE, s);
}

void plot_size(int series, int *width, int *height) {
    const int cols = series < PLOT_COLUMNS ? series : PLOT_COLUMNS;
    const int rows = (series + PLOT_COLUMNS - 1) / PLOT_COLUMNS;
    *width = 2 * PLOT_MARGIN + (cols < 2 ? 2 : cols) * PLOT_PANEL_W;
    *height = PLOT_TITLE_H + (rows < 1 ? 1 : rows) * PLOT_PANEL_H + PLOT_MARGIN;
}

/* A tick step of 1, 2 or 5 times a power of ten giving at most 5 steps. */
static int tick_step(int max) {
    static const int mantissa[] = {1, 2, 5};
    for (int step = 1;; step *= 10)
        for (int m = 0; m < 3; ++m)
            if (max <= 5 * step * mantissa[m]) return step * mantissa[m];
}

static void draw_panel(const plot_target *t, int px, int py, const plot_series *s) {
    const int left = px + AREA_LEFT, top = py + AREA_TOP, bottom = top + AREA_H;
    const int runs = s->summary.runs > 0 ? s->summary.runs : 1;
    char buf[96];
    snprintf(buf, sizeof buf, "%s %d%%", s->label, 100 * s->summary.successes / runs);
    /* A long label (a preset and a pre-processing) at half size, to stay
     * inside its panel. */
    const int wide = (int)strlen(buf) * FONT_ADVANCE * TEXT_SCALE > PLOT_PANEL_W - 2 * PLOT_MARGIN;
    t->text(t->ctx, px + PLOT_PANEL_W / 2, py + (wide ? 14 : 10), 0, 0,
            wide ? TEXT_SCALE / 2 : TEXT_SCALE, buf);
    const int step = tick_step(runs);
    for (int v = 0; v <= runs; v += step) {
        const int y = bottom - v * AREA_H / runs;
        t->rect(t->ctx, left, y, AREA_W, 1, grid);
        t->rect(t->ctx, left - 5, y, 5, 1, ink);
        snprintf(buf, sizeof buf, "%d", v);
        text(t, left - 8, y - FONT_HEIGHT * TEXT_SCALE / 2, 1, 0, buf);
    }
    const int bin_w = AREA_W / BENCH_BINS;
    for (int b = 0; b < BENCH_BINS; ++b) {
        const int h = s->summary.histogram[b] * AREA_H / runs, x = left + b * bin_w;
        if (h > 0) t->rect(t->ctx, x + 2, bottom - h, bin_w - 4, h, b == 0 ? hit : bar);
        snprintf(buf, sizeof buf, b + 1 < BENCH_BINS ? "%d" : "%d+", b);
        text(t, x + bin_w / 2, bottom + 6, 0, 0, buf);
    }
    t->rect(t->ctx, left, top, 1, AREA_H + 1, ink);
    t->rect(t->ctx, left, bottom, AREA_W, 1, ink);
    text(t, left + AREA_W / 2, bottom + 28, 0, 0, "distance to truth");
    text(t, px + 14, top + AREA_H / 2, 0, 1, "runs");
}

static void draw_figure(const plot_target *t, const char *title, const plot_series *series, int n) {
    int w, h;
    plot_size(n, &w, &h);
    t->rect(t->ctx, 0, 0, w, h, paper);
    text(t, w / 2, 12, 0, 0, title);
    for (int k = 0; k < n; ++k)
        draw_panel(t, PLOT_MARGIN + (k % PLOT_COLUMNS) * PLOT_PANEL_W,
                   PLOT_TITLE_H + (k / PLOT_COLUMNS) * PLOT_PANEL_H, &series[k]);
}

/* ---- SVG ---------------------------------------------------------------- */

static void svg_rect(void *ctx, int x, int y, int w, int h, uint32_t rgb) {
    fprintf((FILE *)ctx, "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"#%06x\"/>\n",
            x, y, w, h, (unsigned)rgb);
}

static void svg_text(void *ctx, int x, int y, int anchor, int vertical, int scale, const char *s) {
    FILE *out = ctx;
    const int cap = FONT_HEIGHT * scale;
    const char *align = anchor < 0 ? "start" : anchor == 0 ? "middle" : "end";
    /* (x, y) is the top of the glyphs (their centre when vertical); SVG
     * places the baseline. */
    const int bx = vertical ? x + cap / 2 : x, by = vertical ? y : y + cap;
    fprintf(out, "<text x=\"%d\" y=\"%d\" font-size=\"%d\" text-anchor=\"%s\"", bx, by,
            cap * 10 / 7, align);
    if (vertical) fprintf(out, " transform=\"rotate(-90 %d %d)\"", bx, by);
    fputc('>', out);
    for (; *s; ++s) {
        if (*s == '<') fputs("&lt;", out);
        else if (*s == '>') fputs("&gt;", out);
        else if (*s == '&') fputs("&amp;", out);
        else if (*s == '"') fputs("&quot;", out);
        else fputc(*s, out);
    }
    fputs("</text>\n", out);
}

int plot_svg(FILE *out, const char *title, const plot_series *series, int n) {
    int w, h;
    plot_size(n, &w, &h);
    fprintf(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
                 "viewBox=\"0 0 %d %d\" font-family=\"sans-serif\">\n",
            w, h, w, h);
    const plot_target t = {svg_rect, svg_text, out};
    draw_figure(&t, title, series, n);
    fputs("</svg>\n", out);
    return ferror(out) ? -1 : 0;
}

/* ---- PNG ---------------------------------------------------------------- */

static void png_rect(void *ctx, int x, int y, int w, int h, uint32_t rgb) {
    raster_rect(ctx, x, y, w, h, rgb);
}

static void png_text(void *ctx, int x, int y, int anchor, int vertical, int scale, const char *s) {
    raster_text(ctx, x, y, scale, anchor, vertical, s, ink);
}

int plot_png(FILE *out, const char *title, const plot_series *series, int n) {
    int w, h;
    plot_size(n, &w, &h);
    rgb_image img;
    if (rgb_image_alloc(&img, w, h) != 0) return -1;
    const plot_target t = {png_rect, png_text, &img};
    draw_figure(&t, title, series, n);
    const int rc = rgb_image_write_png_stream(out, &img);
    rgb_image_free(&img);
    return rc != 0 || ferror(out) ? -1 : 0;
}
