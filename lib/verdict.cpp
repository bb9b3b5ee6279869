#include "verdict.h"

namespace evoreg {

namespace {

int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }
int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }

// The copy scan's grid: samples every `every` px, gx x gy of them; offsets
// `step` px apart, `reach / step` either way.
struct CopyGrid {
    int32_t every, gx, gy, reach, step, n;
};

CopyGrid copy_grid(int32_t fw, int32_t fh) {
    CopyGrid g;
    const int32_t short_side = min32(fw, fh);
    g.every = max32(1, short_side / 8);
    for (;;) {
        g.gx = (fw + g.every - 1) / g.every, g.gy = (fh + g.every - 1) / g.every;
        if (g.gx * g.gy <= kCopySamples) break;
        ++g.every;
    }
    g.reach = short_side / 2;
    g.step = max32(1, (2 * g.reach + kCopyColumns - 2) / (kCopyColumns - 1));
    g.n = g.reach / g.step;
    return g;
}

}  // namespace

uint64_t copy_cost(int32_t fw, int32_t fh) {
    const CopyGrid g = copy_grid(fw, fh);
    const uint64_t side = uint64_t(2 * g.n + 1);
    return side * side * uint64_t(g.gx) * uint64_t(g.gy);
}

void nearest_copies(const ImageView &scene, FootprintRows &t, int32_t fw, int32_t fh, int32_t x,
                    int32_t y, const int32_t bounds[4], CopyOffsets *out) {
    const CopyGrid g = copy_grid(fw, fh);
    out->count = 0;
    out->step = g.step;
    // A copy must lie beyond the near poses the settled test asks (2 px).
    if (g.reach < 3) return;
    // The samples, centred in the footprint.
    const int32_t ox = (fw - 1 - (g.gx - 1) * g.every) / 2, oy = (fh - 1 - (g.gy - 1) * g.every) / 2;
    uint8_t samples[kCopySamples];
    for (int32_t j = 0; j < g.gy; ++j) {
        const uint8_t *row = t.row(oy + j * g.every, 0, fw);
        for (int32_t i = 0; i < g.gx; ++i) samples[j * g.gx + i] = row[ox + i * g.every];
    }
    constexpr uint32_t kNone = UINT32_MAX;  // off the bounds or the scene
    const auto sampled = [&](int32_t k, int32_t l) {
        const int32_t px = x + k * g.step, py = y + l * g.step;
        if (px < bounds[0] || py < bounds[1] || px > bounds[2] || py > bounds[3]) return kNone;
        if (px < 0 || py < 0 || px + fw > scene.width || py + fh > scene.height) return kNone;
        uint32_t sum = 0;  // below kCopySamples * 255^2 < 2^24
        for (int32_t j = 0; j < g.gy; ++j) {
            const uint8_t *a = scene.row(py + oy + j * g.every) + px + ox;
            const uint8_t *b = samples + j * g.gx;
            for (int32_t i = 0; i < g.gx; ++i) {
                const int32_t d = int32_t(a[i * g.every]) - int32_t(b[i]);
                sum += uint32_t(d * d);
            }
        }
        return sum;
    };
    // Three rows of the scan at a time: row l is judged once l + 1 is in.
    uint32_t rows[3][kCopyColumns];
    const int32_t cols = 2 * g.n + 1;
    uint32_t found[kCopies];
    for (int32_t l = -g.n; l <= g.n; ++l) {
        uint32_t *r = rows[(l + g.n) % 3];
        for (int32_t k = -g.n; k <= g.n; ++k) r[k + g.n] = sampled(k, l);
        const int32_t m = l - 1;  // the row judged now
        if (m <= -g.n) continue;
        const uint32_t *above = rows[(m - 1 + g.n) % 3], *mid = rows[(m + g.n) % 3];
        for (int32_t k = 1; k + 1 < cols; ++k) {
            const uint32_t e = mid[k];
            if (e == kNone || (out->count == kCopies && !(e < found[kCopies - 1]))) continue;
            const int32_t du = (k - g.n) * g.step, dv = m * g.step;
            if (du >= -2 && du <= 2 && dv >= -2 && dv <= 2) continue;
            // Below the neighbours before it in scan order, not above those
            // after: a plateau's first position counts (a copy halfway
            // between two offsets of the grid is one).
            bool minimum = e < mid[k - 1] && !(mid[k + 1] < e);
            for (int32_t d = -1; d <= 1 && minimum; ++d) minimum = e < above[k + d] && !(r[k + d] < e);
            if (!minimum) continue;
            // Into the list, best first.
            int32_t at = out->count < kCopies ? out->count++ : kCopies - 1;
            for (; at > 0 && e < found[at - 1]; --at) {
                found[at] = found[at - 1];
                out->u[at] = out->u[at - 1], out->v[at] = out->v[at - 1];
            }
            found[at] = e, out->u[at] = du, out->v[at] = dv;
        }
    }
}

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
