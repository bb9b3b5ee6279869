// The exact exhaustive's lower bounds of the SSD (successive elimination).
// They bound the error of an objective whose kSsdBoundHolds is set
// (error.h: the error non-decreasing in the SSD); the proof (certify.cpp)
// uses them for no other.
//
// For disjoint blocks B inside the footprint's part in the scene,
// Cauchy-Schwarz gives
//
//     sum_B (sum_B a - sum_B t)^2 / |B|  <=  sum_B sum_{i in B} (a_i - t_i)^2
//                                       <=  SSD over the pixels inside,
//
// a the scene, t the resampled template. The scene's block sums come from
// an integral image. The template's are not computed from t: resampling
// every footprint size would cost more than all the bounds. The resampler
// (resample.h) makes each pixel t = (Y + 2^15) >> 16 from an exact integer
// Y, bilinear in the template's pixels, so
//
//     (Y - 32767) / 65536  <=  t  <=  (Y + 32768) / 65536,
//
// and a block's sum of Y is separable: the template's rows weighted by the
// row taps' weights summed over the block's rows, then the source columns
// by the column taps' weights summed over its columns (sum_template()). A
// block's template sum is thus known to lie in [lo, hi], hi - lo <= |B|,
// and the bound takes dist(sum_B a, [lo, hi]) for |sum_B a - sum_B t|: a
// little weaker, and exact. Only a position the bounds cannot skip needs t
// itself (the registration's cache resamples it).
//
// Levels. Level l tiles the footprint with kx x ky blocks, kx = 2^mx and
// ky = 2^my: column p spans [p fw / kx, (p + 1) fw / kx) (integer
// division), so widths are bw or bw + 1 with bw = fw / kx, and likewise
// heights. The exponents only grow from a level to the next, so that every
// block of a level is a union of blocks of the next (p fw / kx = 2p fw / 2kx
// exactly): the sums of Y are added up from the finest level's. The levels
// hold 4, 16 and 64 blocks where the footprint allows (blocks at least
// kMinBlockSide pixels a side, each split along the longer side of its
// blocks). To compare a bound with exact integers, every term is brought to
// one denominator M = Wx * Wy, Wx = bw (bw + 1) if both widths occur and bw
// otherwise (likewise Wy): a block w x h weighs (Wx / w) (Wy / h), an
// integer, and
//
//     numerator = sum_B (Wx / w_B) (Wy / h_B) dist(sum_B a, [lo_B, hi_B])^2,
//     bound on the SSD = numerator / M.
//
// Before the levels, for footprints wholly inside the scene, the whole
// footprint is one block: dist(sum a, [lo, hi])^2 / n <= SSD, tested on a
// whole row of positions at once (row_filter()) as lo - r < sum a < hi + r
// with r the least integer whose square reaches the pruned SSD times n: no
// multiplication, a loop the compiler vectorises.
//
// A block that is not wholly inside the scene is left out, which keeps the
// bound valid at positions partly outside.
//
// Integral image: (cover_w + 1) x (cover_h + 1) uint32_t, sums modulo 2^32.
// A block's sum is at most 255 (bw + 1)(bh + 1), so a level is used only
// when that stays below 2^32; the four-corner difference is then exact
// despite the wrap-around. Products and sums saturate at 2^64 - 1 instead
// of wrapping, which keeps the numerator a lower bound.
#ifndef EVOREG_BLOCK_BOUND_H
#define EVOREG_BLOCK_BOUND_H

#include <stddef.h>
#include <stdint.h>

#include "../common/image_view.h"
#include "../common/workspace.h"

namespace evoreg {

// Blocks of the levels, 2^(sum of the exponents): 4, 16, 64.
constexpr int kBoundLevelExponents[] = {2, 4, 6};
constexpr int kBoundLevelCount = int(sizeof kBoundLevelExponents / sizeof kBoundLevelExponents[0]);
constexpr int32_t kMinBlockSide = 2;
constexpr int kMaxBlockExponent = 5;                       // 32 blocks a side at most
constexpr int32_t kMaxBoundBlocks = 1 << kMaxBlockExponent;

constexpr size_t bound_sums() {
    size_t n = 0;
    for (int e : kBoundLevelExponents) n += size_t(2) << e;
    return n;
}
// The template's block sums over all levels, as [lo, hi] pairs: 168, in
// room for 260 (1040 bytes).
constexpr size_t kBoundSums = bound_sums();
constexpr size_t kBoundSumsRoom = 260;
static_assert(kBoundSums <= kBoundSumsRoom, "the levels' sums outgrow their room");

// One level laid over the current footprint.
struct BlockGrid {
    int32_t kx, ky;                      // blocks across and down; 0: level unused
    int32_t cx[kMaxBoundBlocks + 1];     // block column p spans [cx[p], cx[p + 1])
    int32_t cy[kMaxBoundBlocks + 1];
    uint32_t wx[kMaxBoundBlocks];        // Wx / width of column p
    uint32_t wy[kMaxBoundBlocks];
    uint64_t denominator;                // M = Wx * Wy
    bool saturate;                       // the numerator might pass 2^64 - 1
    uint32_t *lo, *hi;                   // the template's block sums lie in [lo, hi], kx per row
};

// The blocks [p0, p1) x [q0, q1) of a level that lie wholly in the scene.
struct BlockSpan {
    int32_t p0, p1, q0, q1;
    uint32_t count() const { return uint32_t(p1 - p0) * uint32_t(q1 - q0); }
};

// The sums and the levels' grids (BlockGrid, about 550 bytes each: off the
// stack, which a Cortex-M0's 16 KB of RAM shares with the workspace), in
// what exhaustive.h's formula and EVOREG_EXHAUSTIVE_BYTES count besides
// the integral image.
constexpr size_t kBoundScratchRoom = 2720;

class BlockBound {
public:
    // Bytes carve() takes for a cover_w x cover_h region (SIZE_MAX on
    // overflow).
    static size_t bytes(int32_t cover_w, int32_t cover_h);

    // Takes the integral image and the template sums from the arena, for
    // the scene's region [x0, x0 + w) x [y0, y0 + h): every pixel a
    // footprint of the search can cover. Positions stay scene coordinates;
    // blocks outside the region count as outside the scene, which only a
    // footprint partly off the scene has. False, taking nothing, if the
    // arena is too small.
    bool carve(Arena &arena, int32_t x0, int32_t y0, int32_t w, int32_t h);
    // The integral image's bytes, free until build_row() is first called
    // (room for work before the bound is built).
    uint8_t *spare(size_t *bytes) const {
        *bytes = stride_ * (size_t(height_) + 1) * sizeof(uint32_t);
        return reinterpret_cast<uint8_t *>(integral_);
    }
    // Builds row j of the integral image (w additions), rows in order from
    // 0 to h - 1, before any bound is used: the caller charges each.
    void build_row(const ImageView &scene, int32_t j);
    int32_t height() const { return height_; }
    int32_t width() const { return width_; }
    int32_t x0() const { return x0_; }
    int32_t y0() const { return y0_; }

    // Lays the levels over a fw x fh footprint.
    void lay(int32_t fw, int32_t fh);
    // The template resampled to the footprint of the last lay(), summed
    // over the levels' blocks and whole, as intervals (above), from the
    // template itself. Returns the work: template pixels weighted and taps
    // applied.
    uint64_t sum_template(const ImageView &tmpl);
    // What sum_template() will return, without doing it.
    uint64_t template_work(const ImageView &tmpl) const;

    const BlockGrid &grid(int level) const { return grids_[level]; }

    // The blocks of `level` inside the scene with the footprint at (x, y).
    BlockSpan inside(int level, int32_t x, int32_t y) const;

    // The numerator over the span's blocks (saturating at 2^64 - 1).
    uint64_t numerator(int level, int32_t x, int32_t y, const BlockSpan &span) const;

    // Reads a span block row by block row: begin() reads the span's top
    // corner row, each next_row() the corner row below and returns that
    // block row's share of the numerator (saturating). Nothing is charged
    // here.
    struct Rows {
        const BlockGrid *grid;
        const uint32_t *left;     // the integral image at the span's left column, row 0
        int32_t y;                // the footprint's top row
        int32_t q;                // the block row next_row() reads
        int32_t p0, n;            // the span's first column and column count
        uint32_t above[kMaxBoundBlocks];  // strip sums down to the last corner row
    };
    void begin(int level, int32_t x, int32_t y, const BlockSpan &span, Rows *rows) const;
    uint64_t next_row(Rows *rows) const;

    // The whole-footprint test on a tile of positions [x0, x1] x [y0, y1],
    // every footprint wholly inside the region: each one's sum a lies
    // between the sums over the tile's core (the pixels every footprint
    // covers) and its union, so the tile is skipped whole when
    // dist([core, union], [lo, hi]) >= r (r at least the whole footprint's
    // test's: the halves' r is). Reads 2 boxes; valid when
    // tile_ok(x1 - x0, y1 - y0).
    bool tile_ok(int32_t dx, int32_t dy) const {
        return whole_ok_ && 255 * (uint64_t(fw_) + dx) * (uint64_t(fh_) + dy) <= (uint64_t(1) << 31) && 4 * (uint64_t(dx) * fh_ + uint64_t(dy) * fw_) <= uint64_t(fw_) * fh_;
    }
    bool tile_skipped(int32_t x0, int32_t x1, int32_t y0, int32_t y1, uint32_t r) const;

    // The numerator of a level of at most 4 blocks (the first), all of
    // them, for a footprint wholly inside the region at (x, y): straight-
    // line code, for the positions the whole-footprint test keeps. False
    // (nothing computed) where the level needs the general path.
    bool small_numerator(int level, int32_t x, int32_t y, uint64_t *out) const;

    // The whole-footprint test on `count` consecutive positions x0 + k of
    // row y, each footprint (of the last lay()) wholly inside the region:
    // keep[k] = 1 where dist(sum a, [lo, hi]) < r (it may survive), else 0.
    // Valid when whole_ok(): then sums and differences fit 32 bits.
    bool whole_ok() const { return whole_ok_; }
    // Where the footprint's long side allows, the row test takes its two
    // halves along it instead (blocks of the finest level): with d1, d2
    // their distances and B the larger half's pixels,
    //     SSD >= d1^2 / |B1| + d2^2 / |B2| >= (d1 + d2)^2 / (2 B),
    // so a position is skipped where d1 + d2 >= r, r^2 >= 2 B least.
    // filter_weight() is what multiplies the least SSD skipped under r^2:
    // n for the whole footprint, 2 B for the halves.
    uint64_t filter_weight() const { return filter_weight_; }
    void row_filter(int32_t x0, int32_t y, int32_t count, uint32_t r, uint8_t *keep) const;

private:
    void summing_grid(int32_t *kx, int32_t *ky, const int32_t **cx, const int32_t **cy) const;
    template <bool kSum>
    uint64_t template_pass(const ImageView &tmpl, uint64_t *sum_y) const;
    void finish_sums(const uint64_t *sum_y);

    uint32_t *integral_ = nullptr;        // (width_ + 1) per row
    size_t stride_ = 0;
    int32_t x0_ = 0, y0_ = 0;             // the region's corner in the scene
    int32_t width_ = 0, height_ = 0;      // the region's size
    int32_t fw_ = 0, fh_ = 0;
    int32_t whole_x_[2] = {0, 0}, whole_y_[2] = {0, 0};  // the footprint as one block
    uint32_t total_lo_ = 0, total_hi_ = 0;
    bool whole_ok_ = false;
    int split_ = 0;                       // 0 none, 1 left | right at split_at_, 2 top / bottom
    int32_t split_at_ = 0;
    uint32_t half_lo_[2] = {}, half_hi_[2] = {};
    uint64_t filter_weight_ = 0;
    // The first level when it has at most 4 blocks and cannot saturate:
    // kx * 8 + ky (0: the general path), corner offsets, block weights.
    int small_ = 0;
    size_t small_off_[10] = {};
    uint64_t small_w_[4] = {};
    uint32_t *sums_ = nullptr;            // kBoundSums
    BlockGrid *grids_ = nullptr;  // kBoundLevelCount of them, carved with the sums
};

namespace block_bound_detail {

inline uint64_t saturating_add(uint64_t a, uint64_t b) {
    return a > UINT64_MAX - b ? UINT64_MAX : a + b;
}
inline uint64_t saturating_mul(uint64_t a, uint64_t b) {
    uint64_t p;
    return __builtin_mul_overflow(a, b, &p) ? UINT64_MAX : p;
}

// A block sum's distance from [lo, hi], without branches: half of
// max(|2 s - lo - hi| - (hi - lo), 0), which is even.
inline uint64_t distance(uint32_t s, uint32_t lo, uint32_t hi) {
    int64_t t = 2 * int64_t(s) - int64_t(lo) - int64_t(hi);
    t = (t < 0 ? -t : t) - (int64_t(hi) - int64_t(lo));
    return uint64_t(t < 0 ? 0 : t) >> 1;
}

// One block row: columns c[0..n] of corner row `row` (offsets from c[0]),
// `above` the strip sums down to the previous corner row (updated), [lo,
// hi] the template's sums and w the column weights. The row's numerator
// share before the row weight.
template <bool kSaturate>
inline uint64_t row_sum(const uint32_t *row, const int32_t *c, int32_t n, uint32_t *above,
                        const uint32_t *lo, const uint32_t *hi, const uint32_t *w) {
    uint64_t acc = 0;
    uint32_t left = row[0];
    for (int32_t p = 0; p < n; ++p) {
        const uint32_t right = row[c[p + 1] - c[0]];
        const uint32_t strip = right - left;
        left = right;
        const uint32_t block = strip - above[p];  // exact: the sum is below 2^32
        above[p] = strip;
        const uint64_t d = distance(block, lo[p], hi[p]);
        const uint64_t d2 = d * d;
        if (kSaturate)
            acc = saturating_add(acc, saturating_mul(d2, w[p]));
        else
            acc += d2 * w[p];
    }
    return acc;
}

}  // namespace block_bound_detail

// Inline: called for every position the whole-footprint test keeps.
inline void BlockBound::begin(int level, int32_t x, int32_t y, const BlockSpan &span,
                              Rows *r) const {
    const BlockGrid &g = grids_[level];
    r->grid = &g;
    r->y = y - y0_;
    r->q = span.q0;
    r->p0 = span.p0;
    r->n = span.p1 - span.p0;
    r->left = integral_ + size_t(x - x0_ + g.cx[span.p0]);
    // Strip sums from the region's top to this corner row, one per block column.
    const uint32_t *row = r->left + size_t(r->y + g.cy[span.q0]) * stride_;
    const int32_t *c = g.cx + span.p0;
    uint32_t left = row[0];
    for (int32_t p = 0; p < r->n; ++p) {
        const uint32_t right = row[c[p + 1] - c[0]];
        r->above[p] = right - left;
        left = right;
    }
}

namespace block_bound_detail {

// The first level's corners at offsets off[] from the footprint's corner
// in the integral image ((kY + 1) rows of kX + 1), its blocks' weights
// w[] = (Wx / w_p)(Wy / h_q) and sums' intervals.
template <int kX, int kY>
inline uint64_t small_sum(const uint32_t *base, const size_t *off, const uint64_t *w,
                          const uint32_t *lo, const uint32_t *hi) {
    uint32_t c[(kY + 1) * (kX + 1)];
#pragma GCC unroll 10
    for (int i = 0; i < (kY + 1) * (kX + 1); ++i) c[i] = base[off[i]];
    uint64_t acc = 0;
#pragma GCC unroll 4
    for (int q = 0; q < kY; ++q)
#pragma GCC unroll 4
        for (int p = 0; p < kX; ++p) {
            const int a = q * (kX + 1) + p, b = q * kX + p;
            const uint32_t block = c[a + kX + 2] - c[a + 1] - c[a + kX + 1] + c[a];
            const uint64_t d = distance(block, lo[b], hi[b]);
            acc += d * d * w[b];
        }
    return acc;
}

}  // namespace block_bound_detail

inline bool BlockBound::tile_skipped(int32_t x0, int32_t x1, int32_t y0, int32_t y1,
                                     uint32_t r) const {
    const uint32_t *top = integral_ + size_t(y0 - y0_) * stride_ + size_t(x0 - x0_);
    const int32_t dx = x1 - x0, dy = y1 - y0;
    const uint32_t *bottom = top + size_t(fh_ + dy) * stride_;
    const uint32_t whole = bottom[fw_ + dx] - top[fw_ + dx] - bottom[0] + top[0];
    uint32_t core = 0;
    if (dx < fw_ && dy < fh_) {
        const uint32_t *ct = top + size_t(dy) * stride_ + size_t(dx);
        const uint32_t *cb = top + size_t(fh_) * stride_ + size_t(dx);
        const int32_t w = fw_ - dx;
        core = cb[w] - ct[w] - cb[0] + ct[0];
    }
    const uint32_t d = (whole < total_lo_ ? total_lo_ - whole : 0) + (core > total_hi_ ? core - total_hi_ : 0);
    return d >= r;
}

inline bool BlockBound::small_numerator(int level, int32_t x, int32_t y, uint64_t *out) const {
    if (level != 0 || small_ == 0) return false;
    const BlockGrid &g = grids_[0];
    const uint32_t *base = integral_ + size_t(y - y0_) * stride_ + size_t(x - x0_);
    using namespace block_bound_detail;
    switch (small_) {
    case 2 * 8 + 2: *out = small_sum<2, 2>(base, small_off_, small_w_, g.lo, g.hi); return true;
    case 1 * 8 + 4: *out = small_sum<1, 4>(base, small_off_, small_w_, g.lo, g.hi); return true;
    case 4 * 8 + 1: *out = small_sum<4, 1>(base, small_off_, small_w_, g.lo, g.hi); return true;
    case 2 * 8 + 1: *out = small_sum<2, 1>(base, small_off_, small_w_, g.lo, g.hi); return true;
    case 1 * 8 + 2: *out = small_sum<1, 2>(base, small_off_, small_w_, g.lo, g.hi); return true;
    default: return false;
    }
}

inline uint64_t BlockBound::next_row(Rows *r) const {
    const BlockGrid &g = *r->grid;
    const uint32_t *row = r->left + size_t(r->y + g.cy[r->q + 1]) * stride_;
    const int32_t *c = g.cx + r->p0;
    const size_t at = size_t(r->q) * size_t(g.kx) + size_t(r->p0);
    const uint32_t *w = g.wx + r->p0;
    const uint32_t wy = g.wy[r->q++];
    using namespace block_bound_detail;
    if (g.saturate)
        return saturating_mul(row_sum<true>(row, c, r->n, r->above, g.lo + at, g.hi + at, w), wy);
    return row_sum<false>(row, c, r->n, r->above, g.lo + at, g.hi + at, w) * wy;
}

}  // namespace evoreg

#endif
