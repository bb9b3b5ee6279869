#include "block_bound.h"

namespace evoreg {

namespace {

int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }
int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }

// Blocks of a level along an axis of `len` pixels: at most spec.blocks, each
// at least spec.min_side long, at least one.
int32_t blocks_along(int32_t len, const BoundLevelSpec &spec) {
    return max32(1, min32(spec.blocks, len / spec.min_side));
}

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
    const size_t sums = round_up(kBoundTemplateSums * sizeof(uint32_t));
    return integral > SIZE_MAX - sums ? SIZE_MAX : integral + sums;
}

bool BlockBound::carve(Arena &arena, int32_t x0, int32_t y0, int32_t w, int32_t h) {
    const size_t total = bytes(w, h);
    if (total == SIZE_MAX || arena.remaining() < total) return false;
    stride_ = size_t(w) + 1;
    integral_ = arena.take_array<uint32_t>(stride_ * (size_t(h) + 1));
    sums_ = arena.take_array<uint32_t>(kBoundTemplateSums);
    x0_ = x0, y0_ = y0;
    width_ = w;
    height_ = h;
    // Row 0 and column 0 are zero; unsigned arithmetic wraps by definition,
    // and only differences of blocks whose sum is below 2^32 are used.
    for (size_t i = 0; i < stride_; ++i) integral_[i] = 0;
    return true;
}

void BlockBound::build_row(const ImageView &scene, int32_t j) {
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

uint64_t BlockBound::lay(int32_t fw, int32_t fh) {
    uint32_t *sums = sums_;
    uint64_t read = 0;
    fw_ = fw;
    for (int l = 0; l < kBoundLevelCount; ++l) {
        BlockGrid &g = grids_[l];
        g.kx = blocks_along(fw, kBoundLevels[l]);
        g.ky = blocks_along(fh, kBoundLevels[l]);
        // A level equal to the one before adds nothing; one whose block sums
        // could reach 2^32 cannot be read from the 32-bit integral image.
        const bool repeat = l > 0 && g.kx == grids_[l - 1].kx && g.ky == grids_[l - 1].ky;
        const uint64_t largest = uint64_t(fw / g.kx + 1) * uint64_t(fh / g.ky + 1);
        if (repeat || largest > UINT32_MAX / 255u) {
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
        g.tmpl = sums;
        sums += size_t(g.kx) * size_t(g.ky);
        read += uint64_t(fw) * uint64_t(fh);
    }
    return read;
}

void BlockBound::sum_template(const uint8_t *t) {
    for (const BlockGrid &g : grids_) {
        if (g.kx == 0) continue;
        for (int32_t q = 0; q < g.ky; ++q) {
            uint32_t *s = g.tmpl + size_t(q) * size_t(g.kx);
            for (int32_t p = 0; p < g.kx; ++p) s[p] = 0;
            // Below 2^32 each: the level is used only then.
            for (int32_t j = g.cy[q]; j < g.cy[q + 1]; ++j) {
                const uint8_t *row = t + size_t(j) * size_t(fw_);
                for (int32_t p = 0; p < g.kx; ++p)
                    for (int32_t i = g.cx[p]; i < g.cx[p + 1]; ++i) s[p] += row[i];
            }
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

}  // namespace evoreg
