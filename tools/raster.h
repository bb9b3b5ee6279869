/* Drawing on an RGB image for the PNG plots: filled rectangles and text in
 * the built-in font (font.h), everything clipped to the image. */
#ifndef EVOREG_TOOL_RASTER_H
#define EVOREG_TOOL_RASTER_H

#include <stdint.h>

#include "image_io.h"

/* Colours are 0xRRGGBB. */
void raster_fill(rgb_image *img, uint32_t rgb);
void raster_rect(rgb_image *img, int x, int y, int w, int h, uint32_t rgb);

/* Width in pixels of text drawn at an integer scale. */
int raster_text_width(const char *text, int scale);

/* Text whose glyph tops are at y, left-aligned at x (anchor < 0), centred
 * on x (anchor 0) or right-aligned at x (anchor > 0); vertical text reads
 * bottom to top and is centred on (x, y). */
void raster_text(rgb_image *img, int x, int y, int scale, int anchor, int vertical,
                 const char *text, uint32_t rgb);

#endif
