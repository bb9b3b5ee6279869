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
// same as the one before is skipped. Measured on the paper case (README):
// a 4x4 level rejects most positions for 25 reads, a 16x16 level read block
// row by block row the rest.
struct BoundLevelSpec {
    int32_t blocks;
    int32_t min_side;
};
constexpr BoundLevelSpec kBoundLevels[] = {{2, 8}, {4, 4}, {8, 4}};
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
// Template block sums over all levels (kx * ky <= blocks^2 each): 272.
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
    // Bytes carve() takes for a scene_w x scene_h scene (SIZE_MAX on overflow).
    static size_t bytes(int32_t scene_w, int32_t scene_h);

    // Takes the integral image and the template sums from the arena and
    // builds the integral image (scene_w * scene_h additions); false,
    // taking nothing, if the arena is too small.
    bool carve(Arena &arena, const ImageView &scene);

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
    const uint32_t *integral_ = nullptr;  // (width_ + 1) per row
    size_t stride_ = 0;
    int32_t width_ = 0, height_ = 0;
    int32_t fw_ = 0;
    uint32_t *sums_ = nullptr;            // kBoundTemplateSums
    BlockGrid grids_[kBoundLevelCount] = {};
};

}  // namespace evoreg

#endif
