#include "verdict.h"

namespace evoreg {

namespace {

int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }
int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }

}  // namespace

// Two passes in integers: the means (rounded), then the centred sums, each
// below n * 255^2 <= 2^46, so nothing overflows; rounding the means changes
// the covariance by at most n / 4, far below what the thresholds resolve.
real match_score(const ImageView &scene, FootprintRows &t, int32_t fw, int32_t fh, int32_t x,
                 int32_t y) {
    const int32_t i0 = max32(0, -x), i1 = min32(fw, scene.width - x);
    const int32_t j0 = max32(0, -y), j1 = min32(fh, scene.height - y);
    if (i1 <= i0 || j1 <= j0) return real(0);
    const uint64_t n = uint64_t(i1 - i0) * uint64_t(j1 - j0);
    uint64_t sa = 0, st = 0;
    for (int32_t j = j0; j < j1; ++j) {
        const uint8_t *a = scene.row(y + j) + x, *b = t.row(j, i0, i1);
        for (int32_t i = i0; i < i1; ++i) sa += a[i], st += b[i];
    }
    const int32_t ma = int32_t((sa + n / 2) / n), mt = int32_t((st + n / 2) / n);
    int64_t cov = 0, va = 0, vt = 0;
    for (int32_t j = j0; j < j1; ++j) {
        const uint8_t *a = scene.row(y + j) + x, *b = t.row(j, i0, i1);
        for (int32_t i = i0; i < i1; ++i) {
            const int32_t da = int32_t(a[i]) - ma, dt = int32_t(b[i]) - mt;
            cov += da * dt;
            va += da * da;
            vt += dt * dt;
        }
    }
    if (va == 0 || vt == 0) return real(0);
    // sqrt(va * vt): one root while the product fits 64 bits, else the
    // product of the roots (both large then, so precise).
    const uint64_t ua = uint64_t(va), ut = uint64_t(vt);
    const uint64_t den = (ua < (uint64_t(1) << 31) && ut < (uint64_t(1) << 31))
                             ? isqrt64(ua * ut)
                             : isqrt64(ua) * isqrt64(ut);
    if (den == 0) return real(0);
    const uint64_t num = uint64_t(cov < 0 ? -cov : cov);
    real r = real_ratio(num > den ? den : num, den);
    return cov < 0 ? real(0) - r : r;
}

}  // namespace evoreg
