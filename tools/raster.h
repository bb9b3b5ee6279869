/* Drawing on an RGB image for the PNG plots: filled rectangles and text in
 * the built-in font (font.h), everything clipped to the image. */
#ifndef EVOREG_TOOL_RASTER_H
#define EVOREG_TOOL_RASTER_H

#include <stdint.h>

#include "image_io.h"

/* Colours are 0xRRGGBB. */
void raster_fill(rgb_image *img, uint32_t rgb);
void raster_rect(rgb_image *img, int x, int y, int w, int h, uint32_t rgb);

/* A line 2 px wide from (x0, y0) to (x1, y1), in pixel-edge coordinates
 * (pixel (i, j) spans [i, i + 1) x [j, j + 1)), centred on it as an outline
 * of raster_rect()s 2 px across is on a rectangle's edge; dashed: `on` px
 * (2 or more) drawn of every `period` px along it, from (x0, y0), as such
 * an outline's dashes on an axis (on >= period: solid). */
void raster_line(rgb_image *img, double x0, double y0, double x1, double y1, double on,
                 double period, uint32_t rgb);

/* Width in pixels of text drawn at an integer scale. */
int raster_text_width(const char *text, int scale);

/* Text whose glyph tops are at y, left-aligned at x (anchor < 0), centred
 * on x (anchor 0) or right-aligned at x (anchor > 0); vertical text reads
 * bottom to top and is centred on (x, y). */
void raster_text(rgb_image *img, int x, int y, int scale, int anchor, int vertical,
                 const char *text, uint32_t rgb);

#endif
