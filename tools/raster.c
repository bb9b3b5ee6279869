#include "raster.h"

#include <math.h>
#include <string.h>

#include "font.h"

void raster_rect(rgb_image *img, int x, int y, int w, int h, uint32_t rgb) {
    const int x0 = x < 0 ? 0 : x, y0 = y < 0 ? 0 : y;
    const int x1 = x + w > img->width ? img->width : x + w;
    const int y1 = y + h > img->height ? img->height : y + h;
    for (int py = y0; py < y1; ++py)
        for (int px = x0; px < x1; ++px) {
            uint8_t *p = img->pixels + 3 * ((size_t)py * (size_t)img->width + (size_t)px);
            p[0] = (uint8_t)(rgb >> 16), p[1] = (uint8_t)(rgb >> 8), p[2] = (uint8_t)rgb;
        }
}

void raster_line(rgb_image *img, double x0, double y0, double x1, double y1, double on,
                 double period, uint32_t rgb) {
    const double length = hypot(x1 - x0, y1 - y0);
    /* Half-pixel steps: the 2 px squares leave no gap. A dash's squares
     * reach 1.5 px past its last step, so that on an axis a dash covers
     * `on` pixels, as raster_rect()'s would. */
    const int steps = (int)ceil(2 * length);
    for (int k = 0; k <= steps; ++k) {
        const double t = steps > 0 ? (double)k / steps : 0, along = t * length;
        if (on < period && fmod(along, period) >= on - 1.5) continue;
        const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
        raster_rect(img, (int)floor(x + 0.5) - 1, (int)floor(y + 0.5) - 1, 2, 2, rgb);
    }
}

void raster_fill(rgb_image *img, uint32_t rgb) { raster_rect(img, 0, 0, img->width, img->height, rgb); }

int raster_text_width(const char *text, int scale) {
    const int n = (int)strlen(text);
    return n > 0 ? (n * FONT_ADVANCE - 1) * scale : 0;
}

void raster_text(rgb_image *img, int x, int y, int scale, int anchor, int vertical,
                 const char *text, uint32_t rgb) {
    const int length = raster_text_width(text, scale), cap = FONT_HEIGHT * scale;
    const int start = anchor < 0 ? 0 : anchor == 0 ? -length / 2 : -length;
    for (int i = 0; text[i] != '\0'; ++i) {
        const uint8_t *rows = font_glyph(text[i]);
        for (int r = 0; r < FONT_HEIGHT; ++r)
            for (int c = 0; c < FONT_WIDTH; ++c) {
                if (!(rows[r] >> (FONT_WIDTH - 1 - c) & 1)) continue;
                const int along = start + (i * FONT_ADVANCE + c) * scale, across = r * scale;
                if (vertical)
                    raster_rect(img, x - cap / 2 + across, y - along - scale, scale, scale, rgb);
                else
                    raster_rect(img, x + along, y + across, scale, scale, rgb);
            }
    }
}
