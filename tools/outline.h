/* A footprint's outline on a picture: register's overlay and score map.
 * 2 px just outside the footprint, solid or dashed (6 px drawn, 4 left
 * out, in turn), turned by its angle about its centre as evoreg.h's
 * evoreg_turned_pose says (centre + R(angle) (u, v), positive angles
 * clockwise on screen): then four lines between its turned corners. */
#ifndef EVOREG_TOOL_OUTLINE_H
#define EVOREG_TOOL_OUTLINE_H

#include <stdint.h>

#include "image_io.h"

/* A footprint: its unturned corner (x, y), size and angle in degrees. */
typedef struct outline {
    int32_t x, y, w, h;
    double angle;
} outline;

/* o drawn (clipped) in rgb, 0xRRGGBB. */
void outline_draw(rgb_image *img, const outline *o, int dashed, uint32_t rgb);

/* The box [*x, *x + *w) x [*y, *y + *h) that o's outline covers. */
void outline_box(const outline *o, int *x, int *y, int *w, int *h);

/* Whether rectangles [x, x + w) x [y, y + h) meet. */
int rects_meet(int ax, int ay, int aw, int ah, int bx, int by, int bw, int bh);

#endif
