#include "turned.h"

#include "mask.h"
#include "resample.h"
#include "../common/wide.h"

// The interior run's samples eight at a time on x86-64 CPUs with AVX2,
// chosen at run time (x86/turned_avx2.inc); the same integers as the loop
// every other build runs.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define EVOREG_TURNED_AVX2_ 1
#include <immintrin.h>
#endif
// A span's sums sixteen pixels at once on x86-64 (x86/turned_sums_sse2.inc;
// EVOREG_TURNED_SSE2_ in turned.h).
#if defined(EVOREG_TURNED_SSE2_)
#include <emmintrin.h>
#endif

namespace evoreg {

namespace {

// A footprint's half-pixel coordinates at the box corner's pixel, and
// their steps a pixel right and a pixel down (Q30).
struct Walk {
    int64_t u, v;               // U, V at the first pixel of the row
    int64_t du_x, dv_x;         // a pixel right: D_x + 2
    int64_t du_y, dv_y;         // a pixel down: D_y + 2
    int64_t fw30, fh30;         // the half-open limits
};

// Inlined always, as row_span() and SourceRow's constructor: with the
// proof's kernels as their callers too, -Os would call them, and the
// turned search's deepest stack on a Cortex-M grew by their frames.
__attribute__((always_inline)) inline Walk walk_from(int32_t fw, int32_t fh, Turn t, int32_t i, int32_t j) {
    const int64_t dx = 2 * int64_t(i) + 1 - fw, dy = 2 * int64_t(j) + 1 - fh;
    Walk w;
    w.u = int64_t(t.cos) * dx + int64_t(t.sin) * dy;
    w.v = -int64_t(t.sin) * dx + int64_t(t.cos) * dy;
    w.du_x = 2 * int64_t(t.cos), w.dv_x = -2 * int64_t(t.sin);
    w.du_y = 2 * int64_t(t.sin), w.dv_y = 2 * int64_t(t.cos);
    w.fw30 = int64_t(fw) << 30, w.fh30 = int64_t(fh) << 30;
    return w;
}

// floor(a / b) and ceil(a / b) for b > 0.
int64_t floor_div(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
int64_t ceil_div(int64_t a, int64_t b) { return a >= 0 ? (a + b - 1) / b : -((-a) / b); }

// Narrows [*lo, *hi] to the i for which lo_limit <= t + i d < hi_limit.
void narrow_to(int64_t t, int64_t d, int64_t lo_limit, int64_t hi_limit, int64_t *lo, int64_t *hi) {
    if (d == 0) {
        if (t < lo_limit || t >= hi_limit) *lo = 1, *hi = 0;
        return;
    }
    // t + i d >= lo_limit and t + i d <= hi_limit - 1.
    int64_t a, b;
    if (d > 0) {
        a = ceil_div(lo_limit - t, d), b = floor_div(hi_limit - 1 - t, d);
    } else {
        a = ceil_div(t - (hi_limit - 1), -d), b = floor_div(t - lo_limit, -d);
    }
    if (a > *lo) *lo = a;
    if (b < *hi) *hi = b;
}

// The pixels k in [0, n) of a line of pixels from (u, v), (du, dv) apart,
// whose centres lie inside the turned footprint (the half-open test of
// turned.h), exactly: [*k0, *k1), empty when *k0 >= *k1 (one run: the
// footprint is convex).
void line_span(const Walk &w, int64_t u, int64_t v, int64_t du, int64_t dv, int32_t n, int32_t *k0,
               int32_t *k1) {
    int64_t lo = 0, hi = n - 1;
    narrow_to(u, du, -w.fw30, w.fw30, &lo, &hi);
    narrow_to(v, dv, -w.fh30, w.fh30, &lo, &hi);
    *k0 = int32_t(lo);
    *k1 = hi < lo ? int32_t(lo) : int32_t(hi + 1);
}

// A row's span: its columns [*i0, *i1) inside, the row starting at (u, v).
__attribute__((always_inline)) inline void row_span(const Walk &w, int64_t u, int64_t v, int32_t n, int32_t *i0,
                                                   int32_t *i1) {
    line_span(w, u, v, w.du_x, w.dv_x, n, i0, i1);
}


// The source positions of a row's pixels along one axis (turned.h's
// rule): X, the position in 1/256 of a source pixel in Q32, at the row's
// first pixel from its footprint coordinate P, then a step dX a pixel,
// both rounded up, so that X lies in [E, E + (1 + i) 2^-32) for E the
// exact position of the row's pixel i. Where E's denominator is at most
// 2n < 2^16 (a turn by a multiple of 90 degrees) that is E's own floor
// (i <= n), resample()'s, bit for bit; an add a pixel, where the floor
// of a division per pixel took three times the instructions.
class SourceRow {
public:
    // m source pixels onto n footprint pixels (1..EVOREG_MAX_DIMENSION), P
    // stepping by dp (Q30, either sign) a pixel.
    __attribute__((always_inline)) SourceRow(int32_t m, int32_t n, int64_t dp)
        : m9_(uint64_t(m) << 9), narrow_(((uint64_t(1) << 63) - 1) / m9_), n_(n),
          last_(int64_t(m - 1) << 8) {
        // |dp| m 2^9 < 2^33 2^24.
        step_ = ceil_div(dp * int64_t(m9_), n_);
    }

    // Starts at a pixel of footprint coordinate p30 (0 <= p30 < 2n 2^30):
    // X = ceil((P m 2^9 + n 2^31) / n) - 2^39, the position
    // floor(P m 2^8 / (n 2^31) + 1/2) - 2^7 in Q32 (turned.h).
    void start(int64_t p30) {
        const uint64_t p = uint64_t(p30), half = uint64_t(n_) << 31, n = uint64_t(n_);
        uint64_t q;
        if (p <= narrow_) {
            const uint64_t num = p * m9_ + half;  // below 2^63 + 2^46
            q = num / n + (num % n != 0 ? 1u : 0u);
        } else {
            const Wide prod = wide_times(p, m9_);
            const uint64_t lo = prod.lo + half;
            q = wide_divided(Wide{prod.hi + (lo < half ? 1u : 0u), lo}, n, true);
        }
        x_ = int64_t(q) - (int64_t(1) << 39);
    }

    // The clamped position (in 1/256, [0, (m - 1) 2^8]) of the current
    // pixel, then X steps to the next.
    __attribute__((always_inline)) uint32_t next() {
        const int64_t uq = x_ >> 32;
        x_ += step_;
        return uint32_t(uq < 0 ? 0 : uq > last_ ? last_ : uq);
    }

    // Whether the pixel `ahead` pixels from the current one has a position
    // that needs no clamp and weighs two source pixels, 0 <= uq < (m - 1)
    // 2^8. X is linear along the row, so those pixels are one run.
    bool interior(int64_t ahead) const {
        return uint64_t(x_ + ahead * step_) < uint64_t(last_) << 32;
    }
    int64_t position() const { return x_; }
    int64_t step() const { return step_; }
    void skip(int64_t pixels) { x_ += pixels * step_; }

private:
    uint64_t m9_;
    uint64_t narrow_;  // the largest P whose P m 2^9 is below 2^63
    int64_t n_, last_;
    int64_t step_ = 0, x_ = 0;
};

// The tap of a clamped source position uq on an axis of m pixels.
Tap tap_at(uint32_t uq, int32_t m) {
    const uint32_t i0 = uq >> 8;
    return Tap{uint16_t(i0), uint8_t(i0 + 1 < uint32_t(m) ? 1 : 0), uint8_t(uq & 255u)};
}

#if defined(EVOREG_TURNED_AVX2_)
#include "x86/turned_avx2.inc"
#endif

// count pixels of a row from xs's and ys's current positions, each
// interior on both axes (SourceRow::interior()): resample.h's
// bilinear sample with both taps' second pixel, as tap_at() gives them
// there, their sum and sum of squares added to *sum and *squares. The
// walks are left at the pixel after them.
void interior_samples(const ImageView &tmpl, SourceRow &xs, SourceRow &ys, uint8_t *out,
                      int32_t count, bool vectors, uint32_t *sum, uint32_t *squares) {
    int64_t x = xs.position(), y = ys.position();
    const int64_t dx = xs.step(), dy = ys.step();
    const size_t stride = tmpl.stride;
    int32_t i = 0;
#if defined(EVOREG_TURNED_AVX2_)
    // A run shorter than a group of eight (most rows of a coarse level's
    // footprint) costs the vectors' set-up more than the loop's pixels.
    if (vectors && count >= 8 && cpu_has_avx2()) {
        i = interior_samples_avx2(tmpl, x, y, dx, dy, out, count, sum, squares);
        x += int64_t(i) * dx, y += int64_t(i) * dy;
    }
#else
    (void)vectors;
#endif
    uint32_t s = 0, q = 0;
    for (; i < count; ++i, x += dx, y += dy) {
        const uint32_t ux = uint32_t(x >> 32), uy = uint32_t(y >> 32);
        const uint8_t *r0 = tmpl.row(int32_t(uy >> 8)) + (ux >> 8), *r1 = r0 + stride;
        // p (256 - f) + q f as 256 p + f (q - p): one product a blend, the
        // same integers.
        const int32_t fx = int32_t(ux & 255u), fy = int32_t(uy & 255u);
        const int32_t top = (int32_t(r0[0]) << 8) + fx * (int32_t(r0[1]) - int32_t(r0[0]));
        const int32_t bottom = (int32_t(r1[0]) << 8) + fx * (int32_t(r1[1]) - int32_t(r1[0]));
        const uint32_t v = uint32_t((top << 8) + fy * (bottom - top) + (1 << 15)) >> 16;
        out[i] = uint8_t(v);
        s += v, q += v * v;
    }
    *sum += s, *squares += q;
    xs.skip(count);
    ys.skip(count);
}

// A span's sums of the scene's pixels a against the template's t (mask m:
// kMasked), len of them, added to s: the SSD, the scene's side of the
// moments if asked, and the template's side (the count, and its moments if
// asked) only where the box leaves the scene (kTemplate). 32-bit row sums,
// as add_masked_sums()' (a row of at most 2^16 pixels of 255^2 each, below
// 2^32); without branches, so that the compiler vectorises them. A pixel
// that does not count is 0 in t, and its scene pixel is taken as 0.
template <bool kMoments, bool kMasked, bool kTemplate>
void add_span(FootprintSums &s, const uint8_t *a, const uint8_t *t, const uint8_t *m, int32_t len) {
    uint32_t n = 0, sa = 0, saa = 0, st = 0, stt = 0, ssd = 0;
    for (int32_t i = 0; i < len; ++i) {
        const uint32_t k = kMasked ? uint32_t(m[i] != 0) : 1u;
        const uint32_t p = kMasked ? a[i] * k : a[i], q = t[i];
        const int32_t d = int32_t(p) - int32_t(q);
        ssd += uint32_t(d * d);
        if constexpr (kMoments) sa += p, saa += p * p;
        if constexpr (kTemplate && kMasked) n += k;
        if constexpr (kTemplate && kMoments) st += q, stt += q * q;
    }
    s.ssd += ssd;
    if constexpr (kMoments) s.sa += sa, s.saa += saa;
    if constexpr (kTemplate) s.n_in += kMasked ? n : uint32_t(len);
    if constexpr (kTemplate && kMoments) s.st += st, s.stt += stt;
}

#if defined(EVOREG_TURNED_SSE2_)
#include "x86/turned_sums_sse2.inc"
#endif

// turned_sums() over the box's rows [j0, j1) and columns [c0, c1) (those
// inside the scene), the box's corner at (x, y).
template <bool kMoments, bool kMasked, bool kTemplate>
void add_spans(FootprintSums &s, const ImageView &scene, const TurnedFootprint &f, int32_t x,
               int32_t y, int32_t j0, int32_t j1, int32_t c0, int32_t c1) {
    const size_t w = size_t(f.box.w), area = w * size_t(f.box.h);
    const uint8_t *mask = f.pixels + area;
#if defined(EVOREG_TURNED_SSE2_)
    SpanLanes lanes;
#endif
    for (int32_t j = j0; j < j1; ++j) {
        const int32_t i0 = f.spans[j].i0 > c0 ? f.spans[j].i0 : c0;
        const int32_t i1 = f.spans[j].i1 < c1 ? f.spans[j].i1 : c1;
        if (i0 >= i1) continue;
        const size_t at = size_t(j) * w + size_t(i0);
        const uint8_t *a = scene.row(y + j) + (x + i0);
#if defined(EVOREG_TURNED_SSE2_)
        // The bytes readable from the span's first: the scene's to its last
        // pixel, the footprint's to its mask plane's end (its own, masked).
        int64_t room = (y + j + 1 < scene.height ? int64_t(scene.stride) : 0) + scene.width - (x + i0);
        const int64_t planes = int64_t(kMasked ? area - at : 2 * area - at);
        if (planes < room) room = planes;
        if (add_span_sse2<kMoments, kMasked, kTemplate>(lanes, s, a, f.pixels + at, mask + at, i1 - i0, room))
            continue;
#endif
        add_span<kMoments, kMasked, kTemplate>(s, a, f.pixels + at, mask + at, i1 - i0);
    }
#if defined(EVOREG_TURNED_SSE2_)
    lanes.flush(s);
#endif
}

template <bool kMoments, bool kMasked>
void add_turned(FootprintSums &s, const ImageView &scene, const TurnedFootprint &f, int32_t x,
                int32_t y) {
    const TurnedBox &b = f.box;
    if (x >= 0 && y >= 0 && x <= scene.width - b.w && y <= scene.height - b.h) {
        // Wholly inside: the template's side is the footprint's own.
        s.n_in = f.totals.n;
        if constexpr (kMoments) s.st = f.totals.st, s.stt = f.totals.stt;
        add_spans<kMoments, kMasked, false>(s, scene, f, x, y, 0, b.h, 0, b.w);
        return;
    }
    const int32_t j0 = y < 0 ? -y : 0, j1 = y > scene.height - b.h ? scene.height - y : b.h;
    const int32_t c0 = x < 0 ? -x : 0, c1 = x > scene.width - b.w ? scene.width - x : b.w;
    if (j0 < j1 && c0 < c1) add_spans<kMoments, kMasked, true>(s, scene, f, x, y, j0, j1, c0, c1);
}

}  // namespace

TurnedBox turned_box(int32_t fw, int32_t fh, Turn t) {
    // The turned rectangle's half extents in half pixels, rounded up, and
    // the columns and rows they can reach (one more each way), then the
    // least box of the pixels inside: its first and last rows and columns
    // with a pixel inside, a line or two from those ends (the rectangle
    // reaches them within a pixel).
    const int64_t ac = t.cos < 0 ? -int64_t(t.cos) : t.cos, as = t.sin < 0 ? -int64_t(t.sin) : t.sin;
    const int64_t one = int64_t(1) << 30;
    const int64_t ex = (ac * fw + as * fh + one - 1) >> 30, ey = (as * fw + ac * fh + one - 1) >> 30;
    const int32_t i0 = int32_t((fw - 1 - ex) / 2 - 1), i1 = int32_t((fw - 1 + ex) / 2 + 1);
    const int32_t j0 = int32_t((fh - 1 - ey) / 2 - 1), j1 = int32_t((fh - 1 + ey) / 2 + 1);
    const Walk w = walk_from(fw, fh, t, i0, j0);
    const auto row_has = [&](int32_t j) {
        int32_t a, b;
        row_span(w, w.u + (j - j0) * w.du_y, w.v + (j - j0) * w.dv_y, i1 - i0 + 1, &a, &b);
        return a < b;
    };
    const auto column_has = [&](int32_t i) {
        int32_t a, b;
        line_span(w, w.u + (i - i0) * w.du_x, w.v + (i - i0) * w.dv_x, w.du_y, w.dv_y, j1 - j0 + 1, &a, &b);
        return a < b;
    };
    // The centre's pixel lies inside at every angle: none of these passes it.
    int32_t lo_j = j0, hi_j = j1, lo_i = i0, hi_i = i1;
    while (lo_j < j1 && !row_has(lo_j)) ++lo_j;
    while (hi_j > lo_j && !row_has(hi_j)) --hi_j;
    while (lo_i < i1 && !column_has(lo_i)) ++lo_i;
    while (hi_i > lo_i && !column_has(hi_i)) --hi_i;
    return TurnedBox{lo_i, lo_j, hi_i - lo_i + 1, hi_j - lo_j + 1};
}

int32_t turned_line_pixels(int32_t fw, int32_t fh, Turn t, const TurnedBox &box, bool column, int32_t k) {
    const Walk w = walk_from(fw, fh, t, box.ox, box.oy);
    int32_t a, b;
    if (column)
        line_span(w, w.u + k * w.du_x, w.v + k * w.dv_x, w.du_y, w.dv_y, box.h, &a, &b);
    else
        row_span(w, w.u + k * w.du_y, w.v + k * w.dv_y, box.w, &a, &b);
    return b - a;
}

namespace {

// floor((n0 + j step) / d) for j = 0, 1, ... (d > 0), exactly, by a
// quotient and a remainder carried from a row to the next: no division a
// row.
class FloorWalk {
public:
    FloorWalk(int64_t n0, int64_t step, int64_t d) : d_(d) {
        q_ = floor_div(n0, d), r_ = n0 - q_ * d;
        qs_ = floor_div(step, d), rs_ = step - qs_ * d;
    }
    int64_t value() const { return q_; }
    void next() {
        q_ += qs_, r_ += rs_;
        if (r_ >= d_) r_ -= d_, ++q_;
    }

private:
    int64_t d_, q_, r_, qs_, rs_;
};

// narrow_to()'s bounds on i for t + i d in [lo_limit, hi_limit) as t
// steps by dt a row (d != 0): the least i, ceil, and the greatest, floor.
struct LineWalk {
    FloorWalk least, most;
    LineWalk(int64_t t, int64_t dt, int64_t d, int64_t lo_limit, int64_t hi_limit)
        : least(d > 0 ? lo_limit - t + d - 1 : t - (hi_limit - 1) - d - 1, d > 0 ? -dt : dt, d > 0 ? d : -d),
          most(d > 0 ? hi_limit - 1 - t : t - lo_limit, d > 0 ? -dt : dt, d > 0 ? d : -d) {}
    void next() { least.next(), most.next(); }
};

}  // namespace

uint64_t turned_spans(int32_t fw, int32_t fh, Turn t, const TurnedBox &box, TurnedSpan *spans) {
    Walk w = walk_from(fw, fh, t, box.ox, box.oy);
    uint64_t n = 0;
    if (w.du_x == 0 || w.dv_x == 0) {
        // A quarter turn: one coordinate constant along a row.
        for (int32_t j = 0; j < box.h; ++j, w.u += w.du_y, w.v += w.dv_y) {
            row_span(w, w.u, w.v, box.w, &spans[j].i0, &spans[j].i1);
            n += uint64_t(spans[j].i1 - spans[j].i0);
        }
        return n;
    }
    // row_span()'s bounds, each row's from the last's.
    LineWalk u(w.u, w.du_y, w.du_x, -w.fw30, w.fw30), v(w.v, w.dv_y, w.dv_x, -w.fh30, w.fh30);
    for (int32_t j = 0; j < box.h; ++j, u.next(), v.next()) {
        int64_t lo = u.least.value(), hi = u.most.value();
        if (v.least.value() > lo) lo = v.least.value();
        if (v.most.value() < hi) hi = v.most.value();
        if (lo < 0) lo = 0;
        if (hi > box.w - 1) hi = box.w - 1;
        spans[j].i0 = int32_t(lo);
        spans[j].i1 = hi < lo ? int32_t(lo) : int32_t(hi + 1);
        n += uint64_t(spans[j].i1 - spans[j].i0);
    }
    return n;
}

uint64_t turned_block_sum(const ImageView &tmpl, int32_t fw, int32_t fh, Turn t, const TurnedBox &box,
                          int32_t i0, int32_t j0, int32_t side, bool vectors) {
#if !defined(EVOREG_TURNED_AVX2_)
    (void)vectors;
#endif
    const int32_t m = tmpl.width, mh = tmpl.height;
    Walk w = walk_from(fw, fh, t, box.ox, box.oy);
    w.u += int64_t(j0) * w.du_y, w.v += int64_t(j0) * w.dv_y;
    SourceRow xs(m, fw, w.du_x), ys(mh, fh, w.dv_x);
    uint64_t sum = 0;
    for (int32_t j = j0; j < j0 + side; ++j, w.u += w.du_y, w.v += w.dv_y) {
        // The row's walk from its span's start, as turned_resample()'s, on
        // to the block's first column (the walk is linear: the same X).
        int32_t a, b;
        row_span(w, w.u, w.v, box.w, &a, &b);
        xs.start(w.u + int64_t(a) * w.du_x + w.fw30);
        ys.start(w.v + int64_t(a) * w.dv_x + w.fh30);
        xs.skip(i0 - a), ys.skip(i0 - a);
        const auto edge = [&]() __attribute__((always_inline)) {
            sum += bilinear_sample(tmpl, tap_at(xs.next(), m), tap_at(ys.next(), mh));
        };
#if defined(EVOREG_TURNED_AVX2_)
        if (vectors) {
            // turned_resample()'s split: the pixels whose taps are interior
            // on both axes (one run) through interior_samples(), a chunk at
            // a time, the others one by one.
            int32_t p = 0;
            while (p < side && !(xs.interior(0) && ys.interior(0))) edge(), ++p;
            int32_t q = side;
            while (q > p && !(xs.interior(q - 1 - p) && ys.interior(q - 1 - p))) --q;
            uint32_t row_sum = 0, row_squares = 0;
            uint8_t chunk[64];
            for (int32_t k = p; k < q; k += 64)
                interior_samples(tmpl, xs, ys, chunk, q - k < 64 ? q - k : 64, true, &row_sum, &row_squares);
            sum += row_sum;
            for (int32_t i = q; i < side; ++i) edge();
            continue;
        }
#endif
        // Without the vector code, every pixel one by one (the same).
        for (int32_t i = 0; i < side; ++i) edge();
    }
    return sum;
}

uint64_t turned_resample(const ImageView &tmpl, const ImageView *mask, int32_t fw, int32_t fh,
                         Turn t, const TurnedBox &box, uint8_t *out, TurnedSpan *spans,
                         TurnedTotals *totals, bool vectors) {
    const size_t area = size_t(box.w) * size_t(box.h);
    uint8_t *pixels = out, *counts = out + area;
    const int32_t m = tmpl.width, mh = tmpl.height;
    uint64_t n = 0, st = 0, stt = 0;
    __builtin_memset(out, 0, 2 * area);
    Walk w = walk_from(fw, fh, t, box.ox, box.oy);
    SourceRow xs(m, fw, w.du_x), ys(mh, fh, w.dv_x);
    for (int32_t j = 0; j < box.h; ++j, w.u += w.du_y, w.v += w.dv_y) {
        uint8_t *row = pixels + size_t(j) * size_t(box.w), *row_mask = counts + size_t(j) * size_t(box.w);
        int32_t a, b;
        row_span(w, w.u, w.v, box.w, &a, &b);
        if (spans != nullptr) spans[j] = TurnedSpan{a, b};
        if (a >= b) continue;
        xs.start(w.u + int64_t(a) * w.du_x + w.fw30);
        ys.start(w.v + int64_t(a) * w.dv_x + w.fh30);
        if (mask == nullptr) {
            // The run of pixels whose taps are interior on both axes
            // (most of them) without the clamps and tap_at()'s tests,
            // bit for bit the pixels before and after it: the run's ends
            // found by peeling the row's (both tests are of a linear walk,
            // so what lies between two interior pixels is interior). Every
            // pixel counts: the row's totals are summed as they are made
            // (below 2^32, at most 2^16 pixels of 255^2).
            uint32_t row_sum = 0, row_squares = 0;
            const auto edge = [&](int32_t i) __attribute__((always_inline)) {
                const uint32_t v = bilinear_sample(tmpl, tap_at(xs.next(), m), tap_at(ys.next(), mh));
                row[i] = uint8_t(v);
                row_sum += v, row_squares += v * v;
            };
            int32_t p = a;
            while (p < b && !(xs.interior(0) && ys.interior(0))) edge(p++);
            int32_t q = b;
            while (q > p && !(xs.interior(q - 1 - p) && ys.interior(q - 1 - p))) --q;
            interior_samples(tmpl, xs, ys, row + p, q - p, vectors, &row_sum, &row_squares);
            for (int32_t i = q; i < b; ++i) edge(i);
            __builtin_memset(row_mask + a, 1, size_t(b - a));
            n += uint64_t(b - a), st += row_sum, stt += row_squares;
            continue;
        }
        for (int32_t i = a; i < b; ++i) {
            const Tap tx = tap_at(xs.next(), m), ty = tap_at(ys.next(), mh);
            // mask.h's rule: every template pixel the sample weighs counts.
            if (!sample_counts(*mask, tx, ty)) continue;
            row[i] = bilinear_sample(tmpl, tx, ty);
            row_mask[i] = 1;
        }
        // With a mask, the row's totals a pass of their own (a pixel left
        // out is 0 in both planes).
        uint32_t row_n = 0, row_sum = 0, row_squares = 0;
        for (int32_t i = a; i < b; ++i)
            row_n += row_mask[i], row_sum += row[i], row_squares += uint32_t(row[i]) * row[i];
        n += row_n, st += row_sum, stt += row_squares;
    }
    if (totals != nullptr) *totals = TurnedTotals{n, st, stt};
    return n;
}

FootprintSums turned_sums(const ImageView &scene, const TurnedFootprint &f, int32_t x, int32_t y,
                          bool moments) {
    FootprintSums s;
    if (moments) {
        if (f.masked)
            add_turned<true, true>(s, scene, f, x, y);
        else
            add_turned<true, false>(s, scene, f, x, y);
    } else {
        if (f.masked)
            add_turned<false, true>(s, scene, f, x, y);
        else
            add_turned<false, false>(s, scene, f, x, y);
    }
    s.n_out = f.totals.n - s.n_in;
    return s;
}

void turned_sums_around(const ImageView &scene, const TurnedFootprint &f, int32_t x, int32_t y,
                        bool moments, FootprintSums sums[9]) {
    const TurnedBox &b = f.box;
    if (f.masked || x < 1 || y < 1 || x > scene.width - b.w - 1 || y > scene.height - b.h - 1) {
        for (int32_t k = 0; k < 9; ++k) sums[k] = turned_sums(scene, f, x + k % 3 - 1, y + k / 3 - 1, moments);
        return;
    }
    // Every box wholly inside: the template's side is the footprint's own.
    for (int32_t k = 0; k < 9; ++k) {
        sums[k] = FootprintSums();
        sums[k].n_in = f.totals.n;
        if (moments) sums[k].st = f.totals.st, sums[k].stt = f.totals.stt;
    }
#if defined(EVOREG_TURNED_SSE2_)
    if (moments)
        add_spans_around_sse2<true>(sums, scene, f, x, y);
    else
        add_spans_around_sse2<false>(sums, scene, f, x, y);
#else
    for (int32_t k = 0; k < 9; ++k) {
        const int32_t cx = x + k % 3 - 1, cy = y + k / 3 - 1;
        if (moments)
            add_spans<true, false, false>(sums[k], scene, f, cx, cy, 0, b.h, 0, b.w);
        else
            add_spans<false, false, false>(sums[k], scene, f, cx, cy, 0, b.h, 0, b.w);
    }
#endif
}

}  // namespace evoreg
