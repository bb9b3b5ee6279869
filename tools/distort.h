/* The paper's distortions of a template (its section 3.2), each with a
 * strength and, where it draws random numbers, a seed: the same seed and
 * input give the same bytes. */
#ifndef EVOREG_TOOL_DISTORT_H
#define EVOREG_TOOL_DISTORT_H

#include <stddef.h>
#include <stdint.h>

#include "image_io.h"

typedef enum distortion_kind {
    DISTORT_BLUR,     /* a = sigma, px: Gaussian blur, kernel radius ceil(3 sigma) */
    DISTORT_NOISE,    /* a = sigma, gray levels: additive Gaussian noise, clamped */
    DISTORT_VORTEX,   /* a = angle, degrees; b = radius, px (0: half the short side) */
    DISTORT_SMUDGE,   /* a = length, px: centred smear along a random direction */
    DISTORT_STRETCH   /* a, b = factors in x and y: non-uniform stretching */
} distortion_kind;

typedef struct distortion {
    distortion_kind kind;
    double a, b;
} distortion;

#define MAX_DISTORTIONS 16

/* The distortions of a command line, applied in the order given. */
typedef struct distortion_list {
    distortion items[MAX_DISTORTIONS];
    int count;
} distortion_list;

/* If argv[*k] is a distortion option, parse its value (advancing *k) and
 * return 1; 0 if it is not one; -1 after a message if its value is bad. */
int distortion_option(const char *command, int argc, char **argv, int *k, distortion_list *list);

/* "blur 1.5", "vortex 30,42.5", ... into buf. */
void distortion_describe(const distortion *d, char *buf, size_t size);

/* Apply d to in, writing a new image to out (the caller frees it). Item
 * `index` of a list seeded with `seed` draws from its own stream, so adding
 * a distortion does not change the noise of the others. 0, or -1 with a
 * reason in err. */
int distortion_apply(const distortion *d, uint64_t seed, int index, const gray_image *in,
                     gray_image *out, char *err, size_t err_size);

/* Apply every item of list in turn; *image is replaced by the result. */
int distortion_apply_all(const distortion_list *list, uint64_t seed, gray_image *image, char *err,
                         size_t err_size);

#endif
