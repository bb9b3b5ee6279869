// The exact exhaustive's lower bound (successive elimination): for disjoint
// blocks B inside the footprint's part in the scene, Cauchy-Schwarz gives
//
//     sum_B (sum_B a - sum_B t)^2 / |B|  <=  sum_B sum_{i in B} (a_i - t_i)^2
//                                       <=  SSD over the pixels inside,
//
// a the scene, t the resampled template. The scene's block sums come from
// an integral image, the template's are computed once per footprint size.
//
// A level is a grid of kx x ky blocks tiling the footprint: column p spans
// [p fw / kx, (p + 1) fw / kx) (integer division), so widths are bw or
// bw + 1 with bw = fw / kx, and likewise heights. To compare the bound with
// exact integers, every term is brought to one denominator M = Wx * Wy,
// Wx = bw (bw + 1) if both widths occur and bw otherwise (likewise Wy): a
// block w x h weighs (Wx / w) (Wy / h), an integer, and
//
//     numerator = sum_B (Wx / w_B) (Wy / h_B) (sum_B a - sum_B t)^2,
//     bound on the SSD = numerator / M.
//
// A block that is not wholly inside the scene is left out, which keeps the
// bound valid at positions partly outside.
//
// Integral image: (scene_w + 1) x (scene_h + 1) uint32_t, sums modulo 2^32.
// A block's sum is at most 255 (bw + 1)(bh + 1), so a level is used only
// when that stays below 2^32; the four-corner difference is then exact
// despite the wrap-around. Products and sums saturate at 2^64 - 1 instead
// of wrapping, which keeps the numerator a lower bound.
#ifndef EVOREG_BLOCK_BOUND_H
#define EVOREG_BLOCK_BOUND_H

#include <stddef.h>
#include <stdint.h>

#include "image_view.h"
#include "workspace.h"

namespace evoreg {

// Levels, coarse to fine: at most `blocks` blocks a side, blocks at least
// `min_side` pixels a side (fewer blocks on a short footprint); a level the
// same as the one before is skipped. A level is read block row by block row
// and stops as soon as it suffices, so most positions cost one block row of
// the first level. Paper case (x, y in [0, 255], s in [0.2, 1.5]: 398
// sizes, 26.1M positions), astronaut, with exhaustive.cpp's seeding; best of
// 7 on this 2-core x86-64 (instructions: callgrind, the whole benchmark):
//
//   levels                   full evaluations  bound units  instructions  time
//   {2, 8}, {16, 4}          29                6.0e7        2.6e9         0.155 s
//   {2, 8}, {8, 4}           187               7.3e7        2.5e9         0.141 s
//   {2, 8}, {4, 4}, {16, 4}  29                7.1e7        2.7e9         0.159 s
//   {4, 4}, {16, 4}          29                7.5e7        3.1e9         0.181 s
//   {4, 4}                   1891              1.4e8        2.8e9         0.156 s
//   {16, 4}                  29                1.5e8        5.8e9         0.337 s
//
// {2, 8}, {8, 4} is a hair faster here; {2, 8}, {16, 4} is within 10%,
// leaves 6x fewer full (budgeted) evaluations, and was the faster of the
// two on whole-scene and mid-size crops.
struct BoundLevelSpec {
    int32_t blocks;
    int32_t min_side;
};
constexpr BoundLevelSpec kBoundLevels[] = {{2, 8}, {16, 4}};
constexpr int kBoundLevelCount = int(sizeof kBoundLevels / sizeof kBoundLevels[0]);

constexpr int32_t bound_max_blocks() {
    int32_t m = 1;
    for (const BoundLevelSpec &s : kBoundLevels) m = s.blocks > m ? s.blocks : m;
    return m;
}
constexpr size_t bound_template_sums() {
    size_t n = 0;
    for (const BoundLevelSpec &s : kBoundLevels) n += size_t(s.blocks) * size_t(s.blocks);
    return n;
}
constexpr int32_t kMaxBoundBlocks = bound_max_blocks();  // blocks a side, at most
// Template block sums over all levels (kx * ky <= blocks^2 each): 260, so
// 1040 bytes of scratch (exhaustive.h; EVOREG_EXHAUSTIVE_BYTES counts them).
constexpr size_t kBoundTemplateSums = bound_template_sums();

// One level laid over the current footprint.
struct BlockGrid {
    int32_t kx, ky;                      // blocks across and down; 0: level unused
    int32_t cx[kMaxBoundBlocks + 1];     // block column p spans [cx[p], cx[p + 1])
    int32_t cy[kMaxBoundBlocks + 1];
    uint32_t wx[kMaxBoundBlocks];        // Wx / width of column p
    uint32_t wy[kMaxBoundBlocks];
    uint64_t denominator;                // M = Wx * Wy
    bool saturate;                       // the numerator might pass 2^64 - 1
    uint32_t *tmpl;                      // the template's block sums, kx per row
};

// The blocks [p0, p1) x [q0, q1) of a level that lie wholly in the scene.
struct BlockSpan {
    int32_t p0, p1, q0, q1;
    uint32_t count() const { return uint32_t(p1 - p0) * uint32_t(q1 - q0); }
};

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
    // Builds row j of the integral image (w additions), rows in order from
    // 0 to h - 1, before any bound is used: the caller charges each.
    void build_row(const ImageView &scene, int32_t j);
    int32_t height() const { return height_; }
    int32_t width() const { return width_; }

    // Lays the levels over a fw x fh footprint; returns the template pixels
    // sum_template() will read (fw * fh per level used).
    uint64_t lay(int32_t fw, int32_t fh);
    // Sums the template t, resampled to the footprint of the last lay()
    // (rows fw apart), over the levels' blocks.
    void sum_template(const uint8_t *t);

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

private:
    uint32_t *integral_ = nullptr;        // (width_ + 1) per row
    size_t stride_ = 0;
    int32_t x0_ = 0, y0_ = 0;             // the region's corner in the scene
    int32_t width_ = 0, height_ = 0;      // the region's size
    int32_t fw_ = 0;
    uint32_t *sums_ = nullptr;            // kBoundTemplateSums
    BlockGrid grids_[kBoundLevelCount] = {};
};

namespace block_bound_detail {

inline uint64_t saturating_add(uint64_t a, uint64_t b) {
    return a > UINT64_MAX - b ? UINT64_MAX : a + b;
}
inline uint64_t saturating_mul(uint64_t a, uint64_t b) {
    uint64_t p;
    return __builtin_mul_overflow(a, b, &p) ? UINT64_MAX : p;
}

// One block row: columns c[0..n] of corner row `row` (offsets from c[0]),
// `above` the strip sums down to the previous corner row (updated), t the
// template's sums and w the column weights. The row's numerator share
// before the row weight.
template <bool kSaturate>
inline uint64_t row_sum(const uint32_t *row, const int32_t *c, int32_t n, uint32_t *above,
                        const uint32_t *t, const uint32_t *w) {
    uint64_t acc = 0;
    uint32_t left = row[0];
    for (int32_t p = 0; p < n; ++p) {
        const uint32_t right = row[c[p + 1] - c[0]];
        const uint32_t strip = right - left;
        left = right;
        const uint32_t block = strip - above[p];  // exact: the sum is below 2^32
        above[p] = strip;
        const uint32_t d = block > t[p] ? block - t[p] : t[p] - block;
        const uint64_t d2 = uint64_t(d) * uint64_t(d);
        if (kSaturate)
            acc = saturating_add(acc, saturating_mul(d2, w[p]));
        else
            acc += d2 * w[p];
    }
    return acc;
}

}  // namespace block_bound_detail

// Inline: called for nearly every position, most of which one block row rejects.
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

inline uint64_t BlockBound::next_row(Rows *r) const {
    const BlockGrid &g = *r->grid;
    const uint32_t *row = r->left + size_t(r->y + g.cy[r->q + 1]) * stride_;
    const int32_t *c = g.cx + r->p0;
    const uint32_t *t = g.tmpl + size_t(r->q) * size_t(g.kx) + size_t(r->p0);
    const uint32_t *w = g.wx + r->p0;
    const uint32_t wy = g.wy[r->q++];
    using namespace block_bound_detail;
    if (g.saturate) return saturating_mul(row_sum<true>(row, c, r->n, r->above, t, w), wy);
    return row_sum<false>(row, c, r->n, r->above, t, w) * wy;
}

}  // namespace evoreg

#endif
