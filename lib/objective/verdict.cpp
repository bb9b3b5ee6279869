#include "verdict.h"

namespace evoreg {

namespace {

int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }
int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }

// The sample grid: every `every` px, gx x gy samples, centred at (ox, oy).
struct SampleGrid {
    int32_t every, gx, gy, ox, oy;
};

SampleGrid sample_grid(int32_t fw, int32_t fh) {
    SampleGrid g;
    g.every = max32(1, min32(fw, fh) / 8);
    for (;;) {
        g.gx = (fw + g.every - 1) / g.every, g.gy = (fh + g.every - 1) / g.every;
        if (g.gx * g.gy <= kRivalSamples) break;
        ++g.every;
    }
    g.ox = (fw - 1 - (g.gx - 1) * g.every) / 2;
    g.oy = (fh - 1 - (g.gy - 1) * g.every) / 2;
    return g;
}

// The scan's corners that keep the footprint inside the scene.
struct ScanBox {
    int32_t x0, y0, x1, y1;
};

ScanBox scan_box(int32_t fw, int32_t fh, const RivalScan &scan, int32_t scene_w, int32_t scene_h) {
    ScanBox b;
    b.x0 = max32(scan.region[0], 0), b.y0 = max32(scan.region[1], 0);
    b.x1 = min32(scan.region[2], scene_w - fw), b.y1 = min32(scan.region[3], scene_h - fh);
    return b;
}

}  // namespace

// Two passes in integers: the means in 1/128ths of a gray level (rounded),
// then the sums of the pixels centred on them, in the same units: a
// product below 2^30, each sum below n * 2^30 <= 2^56 (n <= 2^26 pixels),
// so nothing overflows. The means' rounding moves a centred sum by at most
// n / 4 of those units, a 2^-16 share of a template whose spread is a gray
// level (a flat crop): rounded to whole levels, as first written, it moved
// such a score by 0.05.
real match_score(const ImageView &scene, FootprintRows &t, int32_t fw, int32_t fh, int32_t x,
                 int32_t y) {
    const int32_t i0 = max32(0, -x), i1 = min32(fw, scene.width - x);
    const int32_t j0 = max32(0, -y), j1 = min32(fh, scene.height - y);
    if (i1 <= i0 || j1 <= j0) return real(0);
    // Over the pixels that count (a mask's; all of them without one).
    const auto counts = [&](int32_t j, int32_t i) {
        const uint8_t *m = t.mask_row(j);
        return m == nullptr || m[i] != 0;
    };
    uint64_t n = 0, sa = 0, st = 0;
    for (int32_t j = j0; j < j1; ++j) {
        const uint8_t *a = scene.row(y + j) + x, *b = t.row(j, i0, i1);
        for (int32_t i = i0; i < i1; ++i)
            if (counts(j, i)) sa += a[i], st += b[i], ++n;
    }
    if (n == 0) return real(0);
    const int32_t ma = int32_t(((sa << 7) + n / 2) / n), mt = int32_t(((st << 7) + n / 2) / n);
    int64_t cov = 0, va = 0, vt = 0;
    for (int32_t j = j0; j < j1; ++j) {
        const uint8_t *a = scene.row(y + j) + x, *b = t.row(j, i0, i1);
        for (int32_t i = i0; i < i1; ++i) {
            if (!counts(j, i)) continue;
            const int32_t da = (int32_t(a[i]) << 7) - ma, dt = (int32_t(b[i]) << 7) - mt;
            cov += da * dt;
            va += da * da;
            vt += dt * dt;
        }
    }
    if (va == 0 || vt == 0) return real(0);
    // sqrt(va * vt): the larger side's bits dropped two at a time until the
    // product fits 64 bits, each pair a bit of the root (a root of at least
    // 2^31 then: precise), else one root of the product itself.
    uint64_t ua = uint64_t(va), ut = uint64_t(vt);
    int32_t dropped = 0;
    while ((ua >> 32) != 0 || (ut >> 32) != 0) {
        if (ua > ut) ua >>= 2;
        else ut >>= 2;
        ++dropped;
    }
    uint64_t den = isqrt64(ua * ut) << dropped;
    if (den == 0) return real(0);
    uint64_t num = uint64_t(cov < 0 ? -cov : cov);
    if (num > den) num = den;
    // (real_ratio() takes a divisor below 2^47.)
    while ((den >> 47) != 0) num >>= 1, den >>= 1;
    real r = real_ratio(num, den);
    return cov < 0 ? real(0) - r : r;
}

uint64_t rival_scan_cost(int32_t fw, int32_t fh, const RivalScan &scan) {
    const SampleGrid g = sample_grid(fw, fh);
    // Corners lie within +-(EVOREG_MAX_DIMENSION + half a footprint): their
    // differences and quotients are exact in 32 bits (no 64-bit division).
    const int32_t w = scan.region[2] - scan.region[0], h = scan.region[3] - scan.region[1];
    if (w < 0 || h < 0) return 0;
    const uint64_t nx = uint64_t(w / scan.step + 1), ny = uint64_t(h / scan.step + 1);
    // Each position once, and at most one in six its six neighbours off
    // the row (sampled_minima() stops checking there).
    return 2 * nx * ny * uint64_t(g.gx) * uint64_t(g.gy);
}

int32_t rival_scan_step(FootprintRows &t, int32_t fw, int32_t fh, int32_t most) {
    // Sums over pairs `shift` px apart along rows, in integers, on every
    // k-th row so that they stay below 2^20 pairs (the products below 2^59).
    const int32_t k = 1 + int32_t((uint64_t(fw) * uint64_t(fh)) >> 20);
    // Whether r = 1 - msd / (2 var) >= 1/2, var over both sides of the
    // pairs: msd <= var, i.e. 2n sum (a - b)^2 <= (2n sum of squares - sum^2).
    const auto correlates = [&](int32_t shift) {
        uint64_t s = 0, ss = 0, d2 = 0, n = 0;
        for (int32_t j = 0; j < fh; j += k) {
            const uint8_t *a = t.row(j, 0, fw), *m = t.mask_row(j);
            for (int32_t i = 0; i + shift < fw; ++i) {
                // Pairs that both count (a mask's).
                if (m != nullptr && (m[i] == 0 || m[i + shift] == 0)) continue;
                const uint64_t p = a[i], q = a[i + shift];
                s += p + q;
                ss += p * p + q * q;
                d2 += (p - q) * (p - q);
                ++n;
            }
        }
        const uint64_t var_num = ss * 2 * n - s * s;
        return var_num > 0 && 2 * n * d2 <= var_num;
    };
    int32_t step = 1;
    while (2 * step <= most && 2 * step < fw && correlates(2 * step)) step *= 2;
    return step;
}

void sampled_minima(const ImageView &scene, FootprintRows &t, int32_t fw, int32_t fh,
                    const RivalScan &scan, SampledMinima *out) {
    out->count = 0;
    const SampleGrid g = sample_grid(fw, fh);
    const ScanBox b = scan_box(fw, fh, scan, scene.width, scene.height);
    if (b.x1 < b.x0 || b.y1 < b.y0) return;
    uint8_t samples[kRivalSamples];
    // A sample the mask does not count weighs 0 (its difference is not
    // summed).
    uint8_t weights[kRivalSamples];
    for (int32_t j = 0; j < g.gy; ++j) {
        const uint8_t *row = t.row(g.oy + j * g.every, 0, fw);
        const uint8_t *m = t.mask_row(g.oy + j * g.every);
        for (int32_t i = 0; i < g.gx; ++i) {
            samples[j * g.gx + i] = row[g.ox + i * g.every];
            weights[j * g.gx + i] = m == nullptr || m[g.ox + i * g.every] != 0;
        }
    }
    const int32_t p = scan.step;
    // Corners on the grid through the scan's centre (a repeated pattern's
    // copies a multiple of the step away fall on it exactly); off the box,
    // none: larger than any sum.
    constexpr uint32_t kNone = UINT32_MAX;
    const auto sampled = [&](int32_t x, int32_t y) {
        if (x < b.x0 || y < b.y0 || x > b.x1 || y > b.y1) return kNone;
        uint32_t sum = 0;  // below kRivalSamples * 255^2 < 2^25
        for (int32_t j = 0; j < g.gy; ++j) {
            const uint8_t *a = scene.row(y + g.oy + j * g.every) + x + g.ox;
            const uint8_t *s = samples + j * g.gx, *wt = weights + j * g.gx;
            for (int32_t i = 0; i < g.gx; ++i) {
                const int32_t d = int32_t(a[i * g.every]) - int32_t(s[i]);
                sum += uint32_t(d * d) * wt[i];
            }
        }
        return sum;
    };
    uint32_t found[kRivals];
    // The least corner of the grid at or above lo on each axis.
    const auto first = [p](int32_t lo, int32_t centre) {
        // In 32 bits, as in rival_scan_cost().
        int32_t c = centre - (centre - lo) / p * p;  // the quotient rounded towards 0
        if (c < lo) c += p;
        return c;
    };
    const int32_t xs = first(b.x0, scan.cx), ys = first(b.y0, scan.cy);
    // The positions the checks off the row may sample: as many as the scan's.
    int64_t checks = int64_t((b.x1 - xs) / p + 1) * ((b.y1 - ys) / p + 1);
    for (int32_t y = ys; y <= b.y1; y += p) {
        uint32_t before = kNone, here = kNone;
        for (int32_t x = xs; x <= b.x1 + p; x += p) {
            const uint32_t next = sampled(x, y);
            const int32_t hx = x - p;  // the position judged: below the one
            // before it, not above the one after (a plateau's first counts)
            if (here != kNone && here < before && !(next < here) && !scan.excludes(hx, y) &&
                (out->count < kRivals || here < found[kRivals - 1]) && checks >= 6) {
                checks -= 6;
                bool minimum = true;
                for (int32_t d = -1; d <= 1 && minimum; ++d)
                    minimum = here < sampled(hx + d * p, y - p) && !(sampled(hx + d * p, y + p) < here);
                if (minimum) {
                    int32_t at = out->count < kRivals ? out->count++ : kRivals - 1;
                    for (; at > 0 && here < found[at - 1]; --at) {
                        found[at] = found[at - 1];
                        out->x[at] = out->x[at - 1], out->y[at] = out->y[at - 1];
                    }
                    found[at] = here, out->x[at] = hx, out->y[at] = y;
                }
            }
            before = here, here = next;
        }
    }
}

}  // namespace evoreg
