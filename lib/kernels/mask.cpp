#include "mask.h"

#include "resample.h"

namespace evoreg {

void resample_mask(const ImageView &mask, uint8_t *dst, int32_t dst_w, int32_t dst_h,
                   size_t dst_stride) {
    AxisTaps rows(mask.height, dst_h);
    for (int32_t j = 0; j < dst_h; ++j) {
        const Tap ty = rows.next();
        AxisTaps columns(mask.width, dst_w);
        uint8_t *out = dst + size_t(j) * dst_stride;
        for (int32_t i = 0; i < dst_w; ++i) out[i] = uint8_t(sample_counts(mask, columns.next(), ty));
    }
}

void mask_shrink(const ImageView &mask, int32_t factor, uint8_t *dst) {
    const int32_t w = mask.width / factor, h = mask.height / factor;
    for (int32_t j = 0; j < h; ++j)
        for (int32_t i = 0; i < w; ++i) {
            uint8_t all = 1;
            for (int32_t q = 0; q < factor && all; ++q) {
                const uint8_t *r = mask.row(j * factor + q) + size_t(i) * size_t(factor);
                for (int32_t p = 0; p < factor; ++p) all &= uint8_t(r[p] != 0);
            }
            dst[size_t(j) * size_t(w) + size_t(i)] = all;
        }
}

void masked_halve(const ImageView &tmpl, const ImageView &mask, uint8_t *pixels, uint8_t *dst) {
    const int32_t w = mask.width / 2, h = mask.height / 2;
    for (int32_t j = 0; j < h; ++j)
        for (int32_t i = 0; i < w; ++i) {
            const size_t at = size_t(j) * size_t(w) + size_t(i);
            uint32_t n = 0, sum = 0;
            for (int32_t q = 0; q < 2; ++q)
                for (int32_t p = 0; p < 2; ++p)
                    if (mask.row(2 * j + q)[2 * i + p] != 0)
                        ++n, sum += tmpl.row(2 * j + q)[2 * i + p];
            dst[at] = uint8_t(n >= 2);
            // Halves up, as box_filter() rounds.
            if (n >= 2) pixels[at] = uint8_t((2 * sum + n) / (2 * n));
        }
}

uint64_t mask_count(const uint8_t *m, size_t stride, int32_t w, int32_t h) {
    uint64_t n = 0;
    for (int32_t j = 0; j < h; ++j) {
        const uint8_t *r = m + size_t(j) * stride;
        for (int32_t i = 0; i < w; ++i) n += r[i] != 0;
    }
    return n;
}

namespace {

// A row's sums in 32 bits (at most EVOREG_MAX_DIMENSION = 2^15 pixels of
// 255^2 < 2^16 each), without branches, so that the compiler vectorises
// it: a pixel that does not count is 0 on both sides and adds nothing. The
// moments only if asked (kMoments).
template <bool kMoments>
void add_masked_rows(FootprintSums &s, const uint8_t *a, size_t a_stride, const uint8_t *t,
                     const uint8_t *m, size_t t_stride, int32_t w, int32_t h) {
    for (int32_t j = 0; j < h; ++j) {
        const uint8_t *ar = a + size_t(j) * a_stride;
        const uint8_t *tr = t + size_t(j) * t_stride, *mr = m + size_t(j) * t_stride;
        uint32_t n = 0, sa = 0, saa = 0, st = 0, stt = 0, ssd = 0;
        for (int32_t i = 0; i < w; ++i) {
            const uint32_t k = mr[i] != 0, p = ar[i] * k, q = tr[i] * k;
            const int32_t d = int32_t(p) - int32_t(q);
            n += k, ssd += uint32_t(d * d);
            if constexpr (kMoments) sa += p, saa += p * p, st += q, stt += q * q;
        }
        s.n_in += n, s.ssd += ssd;
        if constexpr (kMoments) s.sa += sa, s.saa += saa, s.st += st, s.stt += stt;
    }
}

}  // namespace

void add_masked_sums(FootprintSums &s, const uint8_t *a, size_t a_stride, const uint8_t *t,
                     const uint8_t *m, size_t t_stride, int32_t w, int32_t h, bool moments) {
    if (moments)
        add_masked_rows<true>(s, a, a_stride, t, m, t_stride, w, h);
    else
        add_masked_rows<false>(s, a, a_stride, t, m, t_stride, w, h);
}

}  // namespace evoreg
