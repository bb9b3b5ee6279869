#include "distort.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const double pi = 3.14159265358979323846;

/* SplitMix64: a small, well-mixed generator for the tool's random draws. */
static uint64_t next_u64(uint64_t *state) {
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in (0, 1]: never 0, so that log() below is finite. */
static double uniform(uint64_t *state) { return (double)((next_u64(state) >> 11) + 1) * 0x1p-53; }

/* Standard normal by Box-Muller (one of the pair, for simplicity). */
static double normal(uint64_t *state) {
    const double u = uniform(state), v = uniform(state);
    return sqrt(-2.0 * log(u)) * cos(2.0 * pi * v);
}

static uint8_t to_byte(double v) { return (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : floor(v + 0.5)); }

/* Bilinear sample of in at pixel-centre coordinates (u, v), clamped. */
static double sample(const gray_image *in, double u, double v) {
    u = u < 0 ? 0 : u > in->width - 1 ? in->width - 1 : u;
    v = v < 0 ? 0 : v > in->height - 1 ? in->height - 1 : v;
    const int x0 = (int)u, y0 = (int)v;
    const int x1 = x0 + 1 < in->width ? x0 + 1 : x0, y1 = y0 + 1 < in->height ? y0 + 1 : y0;
    const double fx = u - x0, fy = v - y0;
    const uint8_t *r0 = in->pixels + (size_t)y0 * (size_t)in->width;
    const uint8_t *r1 = in->pixels + (size_t)y1 * (size_t)in->width;
    const double top = r0[x0] + fx * (r0[x1] - r0[x0]);
    const double bottom = r1[x0] + fx * (r1[x1] - r1[x0]);
    return top + fy * (bottom - top);
}

/* One pass of a 1-D kernel along x (dx = 1) or y, clamping at the edges. */
static void convolve(const double *src, double *dst, int32_t w, int32_t h, const double *kernel,
                     int radius, int along_x) {
    for (int32_t y = 0; y < h; ++y)
        for (int32_t x = 0; x < w; ++x) {
            double acc = 0;
            for (int t = -radius; t <= radius; ++t) {
                int32_t sx = along_x ? x + t : x, sy = along_x ? y : y + t;
                sx = sx < 0 ? 0 : sx >= w ? w - 1 : sx;
                sy = sy < 0 ? 0 : sy >= h ? h - 1 : sy;
                acc += kernel[t + radius] * src[(size_t)sy * (size_t)w + (size_t)sx];
            }
            dst[(size_t)y * (size_t)w + (size_t)x] = acc;
        }
}

static int blur(double sigma, const gray_image *in, gray_image *out) {
    const int radius = (int)ceil(3.0 * sigma);
    const size_t n = (size_t)in->width * (size_t)in->height;
    double *kernel = malloc(sizeof(double) * (size_t)(2 * radius + 1));
    double *a = calloc(n, sizeof(double)), *b = calloc(n, sizeof(double));
    int rc = -1;
    if (kernel != NULL && a != NULL && b != NULL) {
        double sum = 0;
        for (int t = -radius; t <= radius; ++t)
            sum += kernel[t + radius] = exp(-0.5 * t * t / (sigma * sigma));
        for (int t = 0; t <= 2 * radius; ++t) kernel[t] /= sum;
        for (size_t k = 0; k < n; ++k) a[k] = in->pixels[k];
        convolve(a, b, in->width, in->height, kernel, radius, 1);
        convolve(b, a, in->width, in->height, kernel, radius, 0);
        for (size_t k = 0; k < n; ++k) out->pixels[k] = to_byte(a[k]);
        rc = 0;
    }
    free(kernel), free(a), free(b);
    return rc;
}

static void noise(double sigma, uint64_t *rng, const gray_image *in, gray_image *out) {
    const size_t n = (size_t)in->width * (size_t)in->height;
    for (size_t k = 0; k < n; ++k) out->pixels[k] = to_byte(in->pixels[k] + sigma * normal(rng));
}

/* Swirl about the centre: a pixel at distance r < R turns by
 * angle * (1 - r/R)^2, full at the centre, fading to none at R. */
static void vortex(double degrees, double radius, const gray_image *in, gray_image *out) {
    const double cx = 0.5 * in->width, cy = 0.5 * in->height;
    if (radius <= 0) radius = 0.5 * (in->width < in->height ? in->width : in->height);
    for (int32_t y = 0; y < in->height; ++y)
        for (int32_t x = 0; x < in->width; ++x) {
            const double dx = x + 0.5 - cx, dy = y + 0.5 - cy, r = sqrt(dx * dx + dy * dy);
            const double fade = r < radius ? (1 - r / radius) * (1 - r / radius) : 0;
            const double t = -degrees * pi / 180.0 * fade, c = cos(t), s = sin(t);
            const double u = cx + c * dx - s * dy - 0.5, v = cy + s * dx + c * dy - 0.5;
            out->pixels[(size_t)y * (size_t)in->width + (size_t)x] = to_byte(sample(in, u, v));
        }
}

/* Smear along a random direction: each pixel becomes the mean of the
 * samples on that line within length/2 px either side of it, weights
 * falling linearly from the pixel outwards. Centred, so that the smear
 * blurs the template without moving it: the truth stays where it was. */
static void smudge(double length, uint64_t *rng, const gray_image *in, gray_image *out) {
    const double angle = 2.0 * pi * uniform(rng), ux = cos(angle), uy = sin(angle);
    const int steps = (int)ceil(length / 2);
    for (int32_t y = 0; y < in->height; ++y)
        for (int32_t x = 0; x < in->width; ++x) {
            double acc = 0, weights = 0;
            for (int t = -steps; t <= steps; ++t) {
                const double d = 0.5 * length * t / (steps > 0 ? steps : 1);
                const double w = steps + 1.0 - (t < 0 ? -t : t);
                acc += w * sample(in, x + d * ux, y + d * uy);
                weights += w;
            }
            out->pixels[(size_t)y * (size_t)in->width + (size_t)x] = to_byte(acc / weights);
        }
}

int distortion_apply(const distortion *d, uint64_t seed, int index, const gray_image *in,
                     gray_image *out, char *err, size_t err_size) {
    int32_t w = in->width, h = in->height;
    if (d->kind == DISTORT_STRETCH) {
        const double sw = floor(in->width * d->a + 0.5), sh = floor(in->height * d->b + 0.5);
        if (sw > EVOREG_MAX_DIMENSION || sh > EVOREG_MAX_DIMENSION || sw * sh > TOOL_MAX_PIXELS) {
            snprintf(err, err_size, "--stretch: the stretched template (%.0fx%.0f) is too large",
                     sw, sh);
            return -1;
        }
        w = sw < 1 ? 1 : (int32_t)sw, h = sh < 1 ? 1 : (int32_t)sh;
    }
    if (gray_image_alloc(out, w, h) != 0) {
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    /* Each item its own stream: the seed and the item's place mixed. */
    uint64_t rng = seed ^ (0xD1B54A32D192ED03ull * (uint64_t)(index + 1));
    next_u64(&rng);
    int rc = 0;
    switch (d->kind) {
    case DISTORT_BLUR: rc = blur(d->a, in, out); break;
    case DISTORT_NOISE: noise(d->a, &rng, in, out); break;
    case DISTORT_VORTEX: vortex(d->a, d->b, in, out); break;
    case DISTORT_SMUDGE: smudge(d->a, &rng, in, out); break;
    case DISTORT_STRETCH: {
        const evoreg_image src = gray_image_view(in);
        rc = evoreg_resample(&src, out->pixels, w, h, (size_t)w) == EVOREG_OK ? 0 : -1;
        break;
    }
    }
    if (rc != 0) {
        snprintf(err, err_size, "out of memory");
        gray_image_free(out);
    }
    return rc;
}

int distortion_apply_all(const distortion_list *list, uint64_t seed, gray_image *image, char *err,
                         size_t err_size) {
    for (int k = 0; k < list->count; ++k) {
        gray_image next;
        if (distortion_apply(&list->items[k], seed, k, image, &next, err, err_size) != 0) return -1;
        gray_image_free(image);
        *image = next;
    }
    return 0;
}

/* Option name, value count (min, max) and ranges of each kind's values. */
typedef struct distortion_syntax {
    const char *option;
    int n_min, n_max;
    double lo, hi, lo_b, hi_b;
} distortion_syntax;

static const distortion_syntax syntax[] = {
    [DISTORT_BLUR] = {"--blur", 1, 1, 0.01, 100, 0, 0},
    [DISTORT_NOISE] = {"--noise", 1, 1, 0, 255, 0, 0},
    [DISTORT_VORTEX] = {"--vortex", 1, 2, -3600, 3600, 0, EVOREG_MAX_DIMENSION},
    [DISTORT_SMUDGE] = {"--smudge", 1, 1, 0, 1000, 0, 0},
    [DISTORT_STRETCH] = {"--stretch", 2, 2, 0.05, 20, 0.05, 20},
};

int distortion_option(const char *command, int argc, char **argv, int *k, distortion_list *list) {
    int kind = -1;
    for (int i = 0; i < (int)(sizeof syntax / sizeof syntax[0]); ++i)
        if (strcmp(argv[*k], syntax[i].option) == 0) kind = i;
    if (kind < 0) return 0;
    const distortion_syntax *s = &syntax[kind];
    const char *val = cli_value(command, argc, argv, k);
    double v[2] = {0, 0};
    int n = 0;
    if (val == NULL || cli_doubles(command, s->option, val, s->n_min, s->n_max, v, &n) != 0)
        return -1;
    if (v[0] < s->lo || v[0] > s->hi || (n == 2 && (v[1] < s->lo_b || v[1] > s->hi_b))) {
        if (n == 1)
            cli_error(command, "%s: '%s' is not in [%g, %g]", s->option, val, s->lo, s->hi);
        else
            cli_error(command, "%s: '%s' is not in [%g, %g],[%g, %g]", s->option, val, s->lo,
                      s->hi, s->lo_b, s->hi_b);
        return -1;
    }
    if (list->count == MAX_DISTORTIONS) {
        cli_error(command, "%s: more than %d distortions", s->option, MAX_DISTORTIONS);
        return -1;
    }
    const distortion d = {(distortion_kind)kind, v[0], v[1]};
    list->items[list->count++] = d;
    return 1;
}

void distortion_describe(const distortion *d, char *buf, size_t size) {
    const char *name = syntax[d->kind].option + 2;
    if ((d->kind == DISTORT_VORTEX && d->b > 0) || d->kind == DISTORT_STRETCH)
        snprintf(buf, size, "%s %g,%g", name, d->a, d->b);
    else
        snprintf(buf, size, "%s %g", name, d->a);
}
