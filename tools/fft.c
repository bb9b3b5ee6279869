#include "fft.h"

#include <math.h>
#include <stdlib.h>

int fft_table_init(fft_table *t, size_t n) {
    static const double pi = 3.14159265358979323846;
    t->n = 0, t->w = NULL;
    if (n < 2 || (n & (n - 1)) != 0) return -1;
    if ((t->w = malloc(n * sizeof *t->w)) == NULL) return -1;
    t->n = n;
    for (size_t k = 0; k < n / 2; ++k) {
        const double a = -2 * pi * (double)k / (double)n;
        t->w[2 * k] = cos(a), t->w[2 * k + 1] = sin(a);
    }
    return 0;
}

void fft_table_free(fft_table *t) {
    free(t->w);
    t->w = NULL, t->n = 0;
}

/* n-point transforms of `count` vectors side by side, in place: element j
 * of vector c is the complex number at z + 2 (j * stride + c). The
 * bit-reversed order, then butterflies of spans 2, 4, ..., n, each across
 * the vectors along memory. */
static void transform(double *z, size_t n, size_t stride, size_t count, int inverse,
                      const fft_table *t) {
    const size_t row = 2 * stride, width = 2 * count;
    for (size_t i = 1, j = 0; i < n; ++i) {
        size_t bit = n >> 1;
        for (; j & bit; bit >>= 1) j ^= bit;
        j ^= bit;
        if (i < j)
            for (size_t c = 0; c < width; ++c) {
                const double v = z[i * row + c];
                z[i * row + c] = z[j * row + c], z[j * row + c] = v;
            }
    }
    const double sign = inverse ? -1 : 1;
    for (size_t span = 2; span <= n; span <<= 1) {
        const size_t half = span / 2, step = t->n / span;
        for (size_t i = 0; i < n; i += span)
            for (size_t k = 0; k < half; ++k) {
                const double wr = t->w[2 * k * step], wi = sign * t->w[2 * k * step + 1];
                double *u = z + (i + k) * row, *v = z + (i + k + half) * row;
                for (size_t c = 0; c < width; c += 2) {
                    const double vr = v[c] * wr - v[c + 1] * wi, vi = v[c] * wi + v[c + 1] * wr;
                    v[c] = u[c] - vr, v[c + 1] = u[c + 1] - vi;
                    u[c] += vr, u[c + 1] += vi;
                }
            }
    }
}

void fft(double *z, size_t n, int inverse, const fft_table *t) { transform(z, n, 1, 1, inverse, t); }

void fft_columns(double *z, size_t width, size_t height, int inverse, const fft_table *t) {
    transform(z, height, width, width, inverse, t);
}
