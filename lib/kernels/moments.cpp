#include "moments.h"

#include "pixel_hook.h"
#include "sums.h"

namespace evoreg {

void add_moments(const uint8_t *a, size_t a_stride, const uint8_t *t, size_t t_stride, int32_t w,
                 int32_t h, PatchMoments *out) {
    EVOREG_COUNT_PIXELS_(uint64_t(w > 0 ? w : 0) * uint64_t(h > 0 ? h : 0));
    for (int32_t j = 0; j < h; ++j) {
        const uint8_t *ar = a + size_t(j) * a_stride, *tr = t + size_t(j) * t_stride;
        // 32-bit row sums: 32767 * 255^2 < 2^31; the loop vectorises.
        uint32_t sa = 0, saa = 0, st = 0, stt = 0, ssd = 0;
        for (int32_t i = 0; i < w; ++i) {
            const uint32_t p = ar[i], q = tr[i];
            const int32_t d = int32_t(p) - int32_t(q);
            sa += p, saa += p * p, st += q, stt += q * q, ssd += uint32_t(d * d);
        }
        out->sa += sa, out->saa += saa, out->st += st, out->stt += stt, out->ssd += ssd;
    }
}

void window_sums(const uint8_t *a, size_t a_stride, int32_t w, int32_t h, int32_t count,
                 uint32_t *sa, uint32_t *saa) {
    for (int32_t k = 0; k < count; ++k) sa[k] = 0, saa[k] = 0;
    for (int32_t j = 0; j < h; ++j) {
        const uint8_t *r = a + size_t(j) * a_stride;
        uint32_t s = 0, ss = 0;
        for (int32_t i = 0; i < w; ++i) s += r[i], ss += uint32_t(r[i]) * r[i];
        for (int32_t k = 0;; ++k) {
            sa[k] += s, saa[k] += ss;
            if (k + 1 == count) break;
            const uint32_t out = r[k], in = r[k + w];
            s += in - out, ss += in * in - out * out;  // modulo 2^32: exact at the end
        }
    }
}

FootprintSums template_sums(const uint8_t *t, size_t n) {
    FootprintSums s;
    for (size_t i = 0; i < n; ++i) s.st += t[i], s.stt += uint64_t(t[i]) * t[i];
    return s;
}

}  // namespace evoreg
