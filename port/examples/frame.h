/* The example's camera: a QQVGA (160x120) 8-bit gray frame as a camera
 * driver would leave it in RAM, synthesised deterministically in integers:
 * a shaded bench, three distractors, the part (part.h) where it truly lies,
 * drawn at its scale by the library's resampler, and sensor noise. Shared by
 * the example firmware (find_part.c) and the whole-registration benchmark
 * (../tests/target_register.cpp). Include evoreg.h first. */
#ifndef EVOREG_EXAMPLE_FRAME_H
#define EVOREG_EXAMPLE_FRAME_H

#include <stdint.h>

#include "part.h"

#define FRAME_W 160
#define FRAME_H 120

/* Where the part truly lies: its footprint's top-left corner and its scale
 * (footprint 52x39). */
#define PART_TRUE_X 87
#define PART_TRUE_Y 38
#define PART_TRUE_S EVOREG_REAL(1.3)

/* Fills frame[FRAME_W * FRAME_H] (rows FRAME_W apart); 0, or -1 if the
 * library refuses to draw the part. */
static int frame_fill(uint8_t *frame) {
    int32_t x, y, fw, fh;
    for (y = 0; y < FRAME_H; ++y)
        for (x = 0; x < FRAME_W; ++x) {
            const int32_t dx = x - 80, dy = y - 60;
            int32_t v = 70 + x / 3 + y / 4 - (dx * dx + dy * dy) / 256; /* light falls off */
            if (x >= 12 && x < 44 && y >= 72 && y < 104)                /* a dark box */
                v = (x == 12 || x == 43 || y == 72 || y == 103) ? 90 : 48;
            if ((x - 36) * (x - 36) + (y - 34) * (y - 34) < 15 * 15) v = 205; /* a lamp */
            {
                const int32_t r2 = (x - 132) * (x - 132) + (y - 96) * (y - 96);
                if (r2 < 14 * 14 && r2 >= 10 * 10) v = 165; /* a washer */
            }
            frame[y * FRAME_W + x] = (uint8_t)(v < 0 ? 0 : (v > 255 ? 255 : v));
        }
    {
        const evoreg_image part = {part_pixels, PART_W, PART_H, PART_W};
        if (evoreg_footprint(PART_W, PART_H, PART_TRUE_S, &fw, &fh) != EVOREG_OK ||
            evoreg_resample(&part, frame + PART_TRUE_Y * FRAME_W + PART_TRUE_X, fw, fh, FRAME_W) !=
                EVOREG_OK)
            return -1;
    }
    /* Sensor noise: +-5 gray levels from a hash of the position. */
    for (y = 0; y < FRAME_H; ++y)
        for (x = 0; x < FRAME_W; ++x) {
            const uint32_t h = ((uint32_t)x * 73856093u) ^ ((uint32_t)y * 19349663u) ^ 0x5bd1e995u;
            const int32_t v = frame[y * FRAME_W + x] + (int32_t)((h >> 11) % 11u) - 5;
            frame[y * FRAME_W + x] = (uint8_t)(v < 0 ? 0 : (v > 255 ? 255 : v));
        }
    return 0;
}

#endif
