/* The benchmark's figure: the distance histograms of every method side by
 * side (the paper's Figure 5), as SVG or PNG. One layout draws both.
 *
 * Layout: one panel per method, PLOT_COLUMNS to a row, left to right then
 * top to bottom; each panel has the method and its success rate above,
 * a bar per bin (the first, d < 1, in green), the y axis "runs" from 0 to the
 * number of runs, the x axis "distance to truth" with bins 0..8 and 9+.
 * The image is plot_size() pixels. */
#ifndef EVOREG_TOOL_PLOT_H
#define EVOREG_TOOL_PLOT_H

#include <stdio.h>

#include "bench.h"

#define PLOT_COLUMNS 4
#define PLOT_PANEL_W 300
#define PLOT_PANEL_H 290
#define PLOT_TITLE_H 40
#define PLOT_MARGIN 10

typedef struct plot_series {
    const char *label;
    bench_summary summary;
} plot_series;

/* width = 2 * margin + max(columns used, 2) * panel width,
 * height = title + rows * panel height + margin. */
void plot_size(int series, int *width, int *height);

/* Write the figure; 0, or -1 if out of memory or the stream failed. */
int plot_svg(FILE *out, const char *title, const plot_series *series, int n);
int plot_png(FILE *out, const char *title, const plot_series *series, int n);

#endif
