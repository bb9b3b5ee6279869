/* The discrete Fourier transform of complex doubles, radix 2, in place:
 * what the score map (score_map.c) correlates a template with a scene by.
 * A complex number is two doubles, real then imaginary. */
#ifndef EVOREG_TOOL_FFT_H
#define EVOREG_TOOL_FFT_H

#include <stddef.h>

/* The twiddle factors of transforms of every power of two up to n. */
typedef struct fft_table {
    size_t n;  /* a power of two, >= 2 */
    double *w; /* n / 2 complex numbers: w[k] = exp(-2 pi i k / n) */
} fft_table;

/* 0, or -1 without memory (or n not a power of two >= 2). Free with
 * fft_table_free(). */
int fft_table_init(fft_table *t, size_t n);
void fft_table_free(fft_table *t);

/* The transform of z[0 .. n) (n a power of two, 1 <= n <= t->n), in place:
 * Z[k] = sum_j z[j] exp(-+2 pi i j k / n), the sign + if `inverse`;
 * unscaled (an inverse after a forward multiplies by n). */
void fft(double *z, size_t n, int inverse, const fft_table *t);

/* The transform of each column of a `width` x `height` array (row after
 * row, height a power of two <= t->n), in place. */
void fft_columns(double *z, size_t width, size_t height, int inverse, const fft_table *t);

#endif
