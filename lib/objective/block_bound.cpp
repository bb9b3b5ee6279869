#include "block_bound.h"

#include "../kernels/resample.h"

namespace evoreg {

namespace {

// Splits `len` into k parts at c[i] = i len / k, and gives each part the
// weight W / width, W = b (b + 1) if both widths b = len / k and b + 1
// occur, else b. Returns W.
uint32_t split(int32_t len, int32_t k, int32_t *c, uint32_t *w) {
    for (int32_t i = 0; i <= k; ++i) c[i] = int32_t(int64_t(i) * len / k);
    const uint32_t b = uint32_t(len / k);
    const uint32_t whole = len % k == 0 ? b : b * (b + 1);
    for (int32_t i = 0; i < k; ++i) w[i] = whole / uint32_t(c[i + 1] - c[i]);
    return whole;
}

// The blocks [first, last) of boundaries c (count blocks) from `origin` that
// lie wholly in [0, limit).
void span_along(int32_t origin, const int32_t *c, int32_t count, int32_t limit, int32_t *first,
                int32_t *last) {
    int32_t lo = 0, hi = count;
    while (lo < count && origin + c[lo] < 0) ++lo;
    while (hi > lo && origin + c[hi] > limit) --hi;
    *first = lo;
    *last = hi;
}

}  // namespace

size_t BlockBound::bytes(int32_t cover_w, int32_t cover_h) {
    const size_t integral =
        checked_area(size_t(cover_w + 1) * sizeof(uint32_t), size_t(cover_h + 1));
    static_assert(round_up(kBoundSumsRoom * sizeof(uint32_t)) +
                          round_up(kBoundLevelCount * sizeof(BlockGrid)) <=
                      kBoundScratchRoom,
                  "the sums and the grids outgrow their room");
    return integral > SIZE_MAX - kBoundScratchRoom ? SIZE_MAX : integral + kBoundScratchRoom;
}

bool BlockBound::carve(Arena &arena, int32_t x0, int32_t y0, int32_t w, int32_t h) {
    const size_t total = bytes(w, h);
    if (total == SIZE_MAX || arena.remaining() < total) return false;
    stride_ = size_t(w) + 1;
    integral_ = arena.take_array<uint32_t>(stride_ * (size_t(h) + 1));
    sums_ = arena.take_array<uint32_t>(kBoundSumsRoom);
    grids_ = arena.take_array<BlockGrid>(kBoundLevelCount);
    for (int l = 0; l < kBoundLevelCount; ++l) grids_[l] = BlockGrid{};
    x0_ = x0, y0_ = y0;
    width_ = w;
    height_ = h;
    return true;
}

void BlockBound::build_row(const ImageView &scene, int32_t j) {
    // Row 0 and column 0 are zero; unsigned arithmetic wraps by definition,
    // and only differences of blocks whose sum is below 2^32 are used.
    if (j == 0)
        for (size_t i = 0; i < stride_; ++i) integral_[i] = 0;
    const uint8_t *a = scene.row(y0_ + j) + x0_;
    const uint32_t *above = integral_ + size_t(j) * stride_;
    uint32_t *here = integral_ + size_t(j + 1) * stride_;
    uint32_t run = 0;
    here[0] = 0;
    for (int32_t i = 0; i < width_; ++i) {
        run += a[i];
        here[i + 1] = above[i + 1] + run;
    }
}

void BlockBound::lay(int32_t fw, int32_t fh) {
    uint32_t *sums = sums_;
    fw_ = fw;
    whole_x_[1] = fw, whole_y_[1] = fh;
    fh_ = fh;
    const uint64_t area = uint64_t(fw) * uint64_t(fh);
    whole_ok_ = 255 * area <= (uint64_t(1) << 29);
    int mx = 0, my = 0, last_mx = 0, last_my = 0;
    for (int l = 0; l < kBoundLevelCount; ++l) {
        BlockGrid &g = grids_[l];
        g.kx = g.ky = 0;
        // Split the longer side of the blocks while both halves keep
        // kMinBlockSide pixels: each level refines the one before.
        while (mx + my < kBoundLevelExponents[l]) {
            const bool can_x = mx < kMaxBlockExponent && (fw >> (mx + 1)) >= kMinBlockSide;
            const bool can_y = my < kMaxBlockExponent && (fh >> (my + 1)) >= kMinBlockSide;
            if (!can_x && !can_y) break;
            if (can_x && (!can_y || (fw >> mx) >= (fh >> my)))
                ++mx;
            else
                ++my;
        }
        // No more blocks than the level before (or than one): nothing new.
        if (mx + my == 0 || (mx == last_mx && my == last_my)) continue;
        last_mx = mx, last_my = my;
        g.kx = 1 << mx;
        g.ky = 1 << my;
        // A level whose block sums could reach 2^32 cannot be read from the
        // 32-bit integral image.
        const uint64_t largest = uint64_t(fw / g.kx + 1) * uint64_t(fh / g.ky + 1);
        if (largest > UINT32_MAX / 255u) {
            g.kx = g.ky = 0;
            continue;
        }
        const uint64_t wx = split(fw, g.kx, g.cx, g.wx), wy = split(fh, g.ky, g.cy, g.wy);
        g.denominator = wx * wy;
        // Every term is (block difference)^2 (Wx / w)(Wy / h) <= 255^2 w h Wx Wy
        // <= 255^2 (bw + 1)(bh + 1) M: below 2^64 / blocks for usual sizes,
        // which lets the sums skip their overflow checks.
        const uint64_t blocks = uint64_t(g.kx) * uint64_t(g.ky);
        const uint64_t term = 65025 * largest;  // largest < 2^32 / 255
        g.saturate =
            g.denominator > UINT64_MAX / term || term * g.denominator > UINT64_MAX / blocks;
        g.lo = sums;
        g.hi = sums + blocks;
        sums += 2 * size_t(blocks);
    }
    // The first level's straight-line form.
    small_ = 0;
    const BlockGrid &g0 = grids_[0];
    if (g0.kx != 0 && g0.kx * g0.ky <= 4 && !g0.saturate) {
        small_ = g0.kx * 8 + g0.ky;
        for (int32_t q = 0; q <= g0.ky; ++q)
            for (int32_t p = 0; p <= g0.kx; ++p)
                small_off_[q * (g0.kx + 1) + p] = size_t(g0.cy[q]) * stride_ + size_t(g0.cx[p]);
        for (int32_t q = 0; q < g0.ky; ++q)
            for (int32_t p = 0; p < g0.kx; ++p)
                small_w_[q * g0.kx + p] = uint64_t(g0.wx[p]) * uint64_t(g0.wy[q]);
    }
    // The row test's halves along the long side, where the finest level
    // splits it (sum_template() gives their intervals).
    int finest = -1;
    for (int l = 0; l < kBoundLevelCount; ++l)
        if (grids_[l].kx != 0) finest = l;
    split_ = 0;
    filter_weight_ = area;
    if (finest >= 0) {
        const BlockGrid &f = grids_[finest];
        if (f.kx >= 2 && (fw >= fh || f.ky < 2)) {
            split_ = 1;
            split_at_ = f.cx[f.kx / 2];
        } else if (f.ky >= 2) {
            split_ = 2;
            split_at_ = f.cy[f.ky / 2];
        }
    }
    if (split_ != 0) {
        const int32_t along = split_ == 1 ? fw : fh, across = split_ == 1 ? fh : fw;
        const int32_t larger = split_at_ > along - split_at_ ? split_at_ : along - split_at_;
        filter_weight_ = 2 * uint64_t(larger) * uint64_t(across);
    }
}

namespace {

// The interval [lo, hi] of a block's template sum from its sum of Y
// (block_bound.h): n pixels, each t with Y - 32767 <= 65536 t <= Y + 32768
// and t <= 255.
void interval(uint64_t sum_y, uint64_t n, uint32_t *lo, uint32_t *hi) {
    const uint64_t below = 32767 * n, above = 32768 * n;
    const uint64_t l = sum_y > below ? (sum_y - below + 65535) >> 16 : 0;
    uint64_t h = (sum_y + above) >> 16;
    if (h > 255 * n) h = 255 * n;
    *lo = uint32_t(l);
    *hi = uint32_t(h);
}

// Source columns a chunk of the vertical pass spans (its weights live on
// the stack).
constexpr int32_t kColumnChunk = 256;

}  // namespace

// The template's pixels and taps that sum_template() weighs, counted by
// its own loops without reading a pixel (so that they are charged first).
uint64_t BlockBound::template_work(const ImageView &tmpl) const {
    return template_pass<false>(tmpl, nullptr);
}

uint64_t BlockBound::sum_template(const ImageView &tmpl) {
    uint64_t sum_y[kMaxBoundBlocks * 2] = {};  // finest levels hold at most 64 blocks
    static_assert(kMaxBoundBlocks * 2 >= (1 << 6), "the finest level's blocks");
    const uint64_t work = template_pass<true>(tmpl, sum_y);
    finish_sums(sum_y);
    return work;
}

// The finest level used (every other is a union of its blocks), or the
// whole footprint as one block.
void BlockBound::summing_grid(int32_t *kx, int32_t *ky, const int32_t **cx, const int32_t **cy) const {
    int finest = -1;
    for (int l = 0; l < kBoundLevelCount; ++l)
        if (grids_[l].kx != 0) finest = l;
    if (finest < 0) {
        *kx = *ky = 1;
        *cx = whole_x_, *cy = whole_y_;
        return;
    }
    *kx = grids_[finest].kx, *ky = grids_[finest].ky;
    *cx = grids_[finest].cx, *cy = grids_[finest].cy;
}

// The sums of Y over the finest blocks (kSum), or only the work they take.
template <bool kSum>
uint64_t BlockBound::template_pass(const ImageView &tmpl, uint64_t *sum_y) const {
    int32_t kx, ky;
    const int32_t *cx, *cy;
    summing_grid(&kx, &ky, &cx, &cy);
    const int32_t src_w = tmpl.width, src_h = tmpl.height;
    uint64_t work = 0;
    uint32_t v[kColumnChunk + 1];
    AxisTaps scan(src_w, fw_);
    int32_t next_i = 0;
    for (int32_t k0 = 0; k0 < src_w; k0 += kColumnChunk) {
        const int32_t k1 = src_w - k0 < kColumnChunk ? src_w : k0 + kColumnChunk;
        const int32_t len = (k1 < src_w ? k1 + 1 : src_w) - k0;  // with each tap's neighbour
        // The footprint columns whose left tap falls in [k0, k1).
        const int32_t i_begin = next_i;
        while (next_i < fw_) {
            AxisTaps peek = scan;
            if (int32_t(peek.next().i0) >= k1) break;
            scan = peek;
            ++next_i;
        }
        const int32_t i_end = next_i;
        if (i_begin == i_end) continue;
        for (int32_t q = 0; q < ky; ++q) {
            if (kSum)
                for (int32_t k = 0; k < len; ++k) v[k] = 0;
            // The block row's footprint rows, those with the same source
            // rows merged: v = their column sums of Y before the columns'
            // weights (below 2^32: 255 * 256 * rows).
            AxisTaps rows(src_h, fh_, cy[q]);
            for (int32_t j = cy[q]; j < cy[q + 1];) {
                const Tap t = rows.next();
                uint32_t w0 = 256u - t.frac, w1 = t.frac;
                for (++j; j < cy[q + 1]; ++j) {
                    AxisTaps peek = rows;
                    const Tap u = peek.next();
                    if (u.i0 != t.i0 || u.step != t.step) break;
                    rows = peek;
                    w0 += 256u - u.frac;
                    w1 += u.frac;
                }
                work += (t.step == 0 ? 1 : 2) * uint64_t(len);
                if (!kSum) continue;
                const uint8_t *r0 = tmpl.row(t.i0) + k0;
                const uint8_t *r1 = t.step == 0 ? r0 : r0 + tmpl.stride;
                if (w0 + w1 <= 256u) {
                    // One footprint row: its sum of Y below 2^16 a column,
                    // 16-bit products (the vector unit's cheapest).
                    const uint16_t a0 = uint16_t(w0), a1 = uint16_t(w1);
                    for (int32_t k = 0; k < len; ++k)
                        v[k] += uint16_t(a0 * r0[k] + a1 * r1[k]);
                } else {
                    for (int32_t k = 0; k < len; ++k) v[k] += w0 * r0[k] + w1 * r1[k];
                }
            }
            // Then the columns: each footprint column's two taps.
            work += 2 * uint64_t(i_end - i_begin);
            if (!kSum) continue;
            AxisTaps cols(src_w, fw_, i_begin);
            int32_t p = 0;
            while (cx[p + 1] <= i_begin) ++p;
            uint64_t *row = sum_y + size_t(q) * size_t(kx);
            for (int32_t i = i_begin; i < i_end; ++i) {
                const Tap t = cols.next();
                while (cx[p + 1] <= i) ++p;
                const int32_t a = int32_t(t.i0) - k0;
                row[p] += uint64_t(v[a]) * (256u - t.frac) + uint64_t(v[a + t.step]) * t.frac;
            }
        }
    }
    return work;
}

// The intervals from the finest blocks' sums of Y: the whole footprint's,
// the halves', each level's.
void BlockBound::finish_sums(const uint64_t *sum_y) {
    int32_t kx, ky;
    const int32_t *cx, *cy;
    summing_grid(&kx, &ky, &cx, &cy);
    (void)cx, (void)cy;
    int finest = -1;
    for (int l = 0; l < kBoundLevelCount; ++l)
        if (grids_[l].kx != 0) finest = l;
    uint64_t all = 0;
    for (int32_t b = 0; b < kx * ky; ++b) all += sum_y[b];
    uint32_t lo, hi;
    interval(all, uint64_t(fw_) * uint64_t(fh_), &lo, &hi);
    total_lo_ = lo, total_hi_ = hi;
    if (split_ != 0) {
        uint64_t half[2] = {0, 0};
        for (int32_t q = 0; q < ky; ++q)
            for (int32_t p = 0; p < kx; ++p)
                half[split_ == 1 ? (p >= kx / 2) : (q >= ky / 2)] += sum_y[size_t(q) * size_t(kx) + size_t(p)];
        const int32_t along = split_ == 1 ? fw_ : fh_, across = split_ == 1 ? fh_ : fw_;
        interval(half[0], uint64_t(split_at_) * uint64_t(across), &half_lo_[0], &half_hi_[0]);
        interval(half[1], uint64_t(along - split_at_) * uint64_t(across), &half_lo_[1], &half_hi_[1]);
    }
    for (int l = 0; l <= finest; ++l) {
        const BlockGrid &g = grids_[l];
        if (g.kx == 0) continue;
        const int32_t rx = kx / g.kx, ry = ky / g.ky;
        for (int32_t q = 0; q < g.ky; ++q)
            for (int32_t p = 0; p < g.kx; ++p) {
                uint64_t s = 0;
                for (int32_t b = q * ry; b < (q + 1) * ry; ++b)
                    for (int32_t a = p * rx; a < (p + 1) * rx; ++a)
                        s += sum_y[size_t(b) * size_t(kx) + size_t(a)];
                const uint64_t n = uint64_t(g.cx[p + 1] - g.cx[p]) * uint64_t(g.cy[q + 1] - g.cy[q]);
                const size_t at = size_t(q) * size_t(g.kx) + size_t(p);
                interval(s, n, &g.lo[at], &g.hi[at]);
            }
    }
}

BlockSpan BlockBound::inside(int level, int32_t x, int32_t y) const {
    const BlockGrid &g = grids_[level];
    BlockSpan s;
    span_along(x - x0_, g.cx, g.kx, width_, &s.p0, &s.p1);
    span_along(y - y0_, g.cy, g.ky, height_, &s.q0, &s.q1);
    return s;
}

uint64_t BlockBound::numerator(int level, int32_t x, int32_t y, const BlockSpan &span) const {
    Rows r;
    begin(level, x, y, span, &r);
    uint64_t acc = 0;
    for (int32_t q = span.q0; q < span.q1; ++q)
        acc = block_bound_detail::saturating_add(acc, next_row(&r));
    return acc;
}

namespace {

// Twice a block sum's distance from [lo, hi]: max(|2 s - (lo + hi)| -
// (hi - lo), 0), in 32-bit signed lanes (s, lo, hi <= 2^29).
inline int32_t twice_distance(int32_t s, int32_t mid2, int32_t width) {
    int32_t t = 2 * s - mid2;
    t = (t < 0 ? -t : t) - width;
    return t < 0 ? 0 : t;
}

}  // namespace

void BlockBound::row_filter(int32_t x0, int32_t y, int32_t count, uint32_t r,
                            uint8_t *keep) const {
    const uint32_t *top = integral_ + size_t(y - y0_) * stride_ + size_t(x0 - x0_);
    const uint32_t *bottom = top + size_t(fh_) * stride_;
    if (split_ == 0) {
        const uint32_t *top_right = top + fw_, *bottom_right = bottom + fw_;
        // The sum a and lo, hi are below 2^29: kept where lo - r < a < hi + r,
        // that is (a - lo + r - 1) mod 2^32 < hi - lo + 2r - 1 (1 <= r <= 2^30).
        const uint32_t shift = r - 1u - total_lo_, span = total_hi_ - total_lo_ + 2u * r - 1u;
        for (int32_t k = 0; k < count; ++k) {
            const uint32_t sum = bottom_right[k] - top_right[k] - bottom[k] + top[k];
            keep[k] = uint8_t(sum + shift < span);
        }
        return;
    }
    // The halves: kept where d1 + d2 < r, doubled (2 r <= 2^31 - 2).
    const int32_t mid0 = int32_t(half_lo_[0] + half_hi_[0]), width0 = int32_t(half_hi_[0] - half_lo_[0]);
    const int32_t mid1 = int32_t(half_lo_[1] + half_hi_[1]), width1 = int32_t(half_hi_[1] - half_lo_[1]);
    const int32_t limit = int32_t(2 * r);
    if (split_ == 1) {
        const int32_t c = split_at_, w = fw_;
        for (int32_t k = 0; k < count; ++k) {
            const uint32_t s0 = bottom[k + c] - top[k + c] - bottom[k] + top[k];
            const uint32_t s1 = bottom[k + w] - top[k + w] - bottom[k + c] + top[k + c];
            const int32_t d = twice_distance(int32_t(s0), mid0, width0) +
                              twice_distance(int32_t(s1), mid1, width1);
            keep[k] = uint8_t(d < limit);
        }
        return;
    }
    const uint32_t *middle = top + size_t(split_at_) * stride_;
    const int32_t w = fw_;
    for (int32_t k = 0; k < count; ++k) {
        const uint32_t s0 = middle[k + w] - top[k + w] - middle[k] + top[k];
        const uint32_t s1 = bottom[k + w] - middle[k + w] - bottom[k] + middle[k];
        const int32_t d = twice_distance(int32_t(s0), mid0, width0) +
                          twice_distance(int32_t(s1), mid1, width1);
        keep[k] = uint8_t(d < limit);
    }
}

}  // namespace evoreg
