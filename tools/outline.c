#include "outline.h"

#include <math.h>

#include "raster.h"

/* A side of the outline from (x, y), len px along x (horizontal) or y, 2 px
 * across; dashed: 6 px drawn, 4 px left out, in turn. */
static void outline_side(rgb_image *img, int x, int y, int len, int horizontal, int dashed,
                         uint32_t rgb) {
    const int on = dashed ? 6 : len, period = dashed ? 10 : len;
    for (int at = 0; at < len; at += period) {
        const int n = len - at < on ? len - at : on;
        if (horizontal) raster_rect(img, x + at, y, n, 2, rgb);
        else raster_rect(img, x, y + at, 2, n, rgb);
    }
}

int rects_meet(int ax, int ay, int aw, int ah, int bx, int by, int bw, int bh) {
    return ax < bx + bw && bx < ax + aw && ay < by + bh && by < ay + ah;
}

/* The corners of o turned by its angle about its centre, in pixel-edge
 * coordinates: the unturned footprint's top-left, top-right, bottom-right
 * and bottom-left. */
static void turned_corners(const outline *o, double cx[4], double cy[4]) {
    static const double pi = 3.14159265358979323846;
    static const double du[4] = {-0.5, 0.5, 0.5, -0.5}, dv[4] = {-0.5, -0.5, 0.5, 0.5};
    const double a = o->angle * pi / 180, c = cos(a), s = sin(a);
    const double x0 = o->x + 0.5 * o->w, y0 = o->y + 0.5 * o->h;
    for (int k = 0; k < 4; ++k) {
        const double u = du[k] * o->w, v = dv[k] * o->h;
        cx[k] = x0 + c * u - s * v;
        cy[k] = y0 + s * u + c * v;
    }
}

void outline_box(const outline *o, int *x, int *y, int *w, int *h) {
    if (o->angle == 0) {
        *x = o->x - 1, *y = o->y - 1, *w = o->w + 2, *h = o->h + 2;
        return;
    }
    double cx[4], cy[4];
    turned_corners(o, cx, cy);
    double x0 = cx[0], x1 = cx[0], y0 = cy[0], y1 = cy[0];
    for (int k = 1; k < 4; ++k) {
        x0 = fmin(x0, cx[k]), x1 = fmax(x1, cx[k]);
        y0 = fmin(y0, cy[k]), y1 = fmax(y1, cy[k]);
    }
    *x = (int)floor(x0) - 1, *y = (int)floor(y0) - 1;
    *w = (int)ceil(x1) + 1 - *x, *h = (int)ceil(y1) + 1 - *y;
}

void outline_draw(rgb_image *img, const outline *o, int dashed, uint32_t rgb) {
    if (o->angle != 0) {
        double cx[4], cy[4];
        turned_corners(o, cx, cy);
        for (int k = 0; k < 4; ++k)
            raster_line(img, cx[k], cy[k], cx[(k + 1) % 4], cy[(k + 1) % 4], dashed ? 6 : 1,
                        dashed ? 10 : 1, rgb);
        return;
    }
    const int x = o->x, y = o->y, w = o->w, h = o->h;
    outline_side(img, x - 1, y - 1, w + 2, 1, dashed, rgb);
    outline_side(img, x - 1, y + h - 1, w + 2, 1, dashed, rgb);
    outline_side(img, x - 1, y - 1, h + 2, 0, dashed, rgb);
    outline_side(img, x + w - 1, y - 1, h + 2, 0, dashed, rgb);
}
