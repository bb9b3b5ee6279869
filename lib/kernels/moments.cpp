#include "moments.h"

#include "pixel_hook.h"
#include "sums.h"

namespace evoreg {

void add_box_sums(const uint8_t *a, size_t a_stride, int32_t w, int32_t h, uint64_t *sum,
                  uint64_t *squares) {
    for (int32_t j = 0; j < h; ++j) {
        const uint8_t *r = a + size_t(j) * a_stride;
        // 32-bit row sums: 32767 * 255^2 < 2^31; the loop vectorises.
        uint32_t s = 0, ss = 0;
        for (int32_t i = 0; i < w; ++i) s += r[i], ss += uint32_t(r[i]) * r[i];
        *sum += s, *squares += ss;
    }
}

void add_scene_moments(const uint8_t *a, size_t a_stride, const uint8_t *t, size_t t_stride,
                       int32_t w, int32_t h, PatchMoments *out) {
    EVOREG_COUNT_PIXELS_(uint64_t(w > 0 ? w : 0) * uint64_t(h > 0 ? h : 0));
    for (int32_t j = 0; j < h; ++j) {
        const uint8_t *ar = a + size_t(j) * a_stride, *tr = t + size_t(j) * t_stride;
        // 32-bit row sums (32767 * 255^2 < 2^31); three sums a pass
        // vectorise, as the SSD's one.
        uint32_t sa = 0, saa = 0, ssd = 0;
        for (int32_t i = 0; i < w; ++i) {
            const uint32_t p = ar[i];
            const int32_t d = int32_t(p) - int32_t(tr[i]);
            sa += p, saa += p * p, ssd += uint32_t(d * d);
        }
        out->sa += sa, out->saa += saa, out->ssd += ssd;
    }
}

void add_moments(const uint8_t *a, size_t a_stride, const uint8_t *t, size_t t_stride, int32_t w,
                 int32_t h, PatchMoments *out) {
    add_scene_moments(a, a_stride, t, t_stride, w, h, out);
    add_box_sums(t, t_stride, w, h, &out->st, &out->stt);
}

void column_sums(const uint8_t *a, size_t a_stride, int32_t columns, int32_t rows, uint32_t *ca,
                 uint32_t *caa) {
    for (int32_t i = 0; i < columns; ++i) ca[i] = 0, caa[i] = 0;
    for (int32_t j = 0; j < rows; ++j) {
        const uint8_t *r = a + size_t(j) * a_stride;
        for (int32_t i = 0; i < columns; ++i) ca[i] += r[i], caa[i] += uint32_t(r[i]) * r[i];
    }
}

void move_columns(const uint8_t *leaving, const uint8_t *entering, int32_t columns, uint32_t *ca,
                  uint32_t *caa) {
    for (int32_t i = 0; i < columns; ++i) {
        const uint32_t p = leaving[i], q = entering[i];
        ca[i] += q - p, caa[i] += q * q - p * p;  // modulo 2^32: exact as a sum
    }
}

void column_windows(const uint32_t *ca, const uint32_t *caa, int32_t w, int32_t count,
                    uint32_t *sa, uint32_t *saa) {
    uint32_t s = 0, ss = 0;
    for (int32_t i = 0; i < w; ++i) s += ca[i], ss += caa[i];
    for (int32_t k = 0;; ++k) {
        sa[k] = s, saa[k] = ss;
        if (k + 1 == count) break;
        s += ca[k + w] - ca[k], ss += caa[k + w] - caa[k];
    }
}

FootprintSums template_sums(const uint8_t *t, size_t n) {
    FootprintSums s;
    // 32-bit sums of 65536 pixels at a time (65536 * 255^2 < 2^32), which
    // vectorise as add_box_sums()'s rows.
    constexpr size_t kChunk = 65536;
    for (size_t i = 0; i < n; i += kChunk) {
        const size_t m = n - i < kChunk ? n - i : kChunk;
        uint32_t sum = 0, squares = 0;
        for (size_t k = 0; k < m; ++k) sum += t[i + k], squares += uint32_t(t[i + k]) * t[i + k];
        s.st += sum, s.stt += squares;
    }
    return s;
}

}  // namespace evoreg
