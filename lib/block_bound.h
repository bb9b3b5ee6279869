// The exact exhaustive's lower bound (successive elimination): for disjoint
// blocks B inside the footprint's part in the scene, Cauchy-Schwarz gives
//
//     sum_B (sum_B a - sum_B t)^2 / |B|  <=  sum_B sum_{i in B} (a_i - t_i)^2
//                                       <=  SSD over the pixels inside,
//
// a the scene, t the resampled template. The scene's block sums come from
// an integral image, the template's are computed once per footprint size.
//
// Each level is a grid of kx x ky equal blocks of bw x bh pixels anchored at
// the footprint's top-left corner, bw = fw / kx, bh = fh / ky; the last
// fw % kx columns and fh % ky rows belong to no block. Equal blocks make the
// bound one integer numerator over one denominator, bw * bh, so that it is
// compared with exact integers; the margin only weakens it a little. A
// block that is not wholly inside the scene is left out, which keeps the
// bound valid at positions partly outside.
//
// Integral image: (scene_w + 1) x (scene_h + 1) uint32_t, sums modulo 2^32.
// A block's sum is at most 255 * bw * bh, so a level is used only when that
// stays below 2^32; the four-corner difference is then exact despite the
// wrap-around. A level's numerator saturates at 2^64 - 1, which keeps it a
// lower bound of the true sum.
#ifndef EVOREG_BLOCK_BOUND_H
#define EVOREG_BLOCK_BOUND_H

#include <stddef.h>
#include <stdint.h>

#include "image_view.h"
#include "workspace.h"

namespace evoreg {

// Levels, coarse to fine: at most `blocks` blocks a side, blocks at least
// `min_side` pixels a side (fewer blocks on a short footprint). Measured
// on the paper case (README): a 4x4 level that rejects most positions for
// 25 reads, then a 16x16 level, read block row by block row, for the rest.
struct BoundLevelSpec {
    int32_t blocks;
    int32_t min_side;
};
constexpr BoundLevelSpec kBoundLevels[] = {{8, 4}, {32, 4}};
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
    int32_t kx, ky;    // blocks across and down; 0 if the level is unused
    int32_t bw, bh;    // block size
    uint64_t area;     // bw * bh, the numerator's denominator
    uint32_t *tmpl;    // the template's block sums, kx per row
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
    // sum_template() will read (at most fw * fh per level).
    uint64_t lay(int32_t fw, int32_t fh);
    // Sums the template t, resampled to the footprint of the last lay()
    // (rows fw apart), over the levels' blocks.
    void sum_template(const uint8_t *t);

    const BlockGrid &grid(int level) const { return grids_[level]; }

    // The blocks of `level` inside the scene with the footprint at (x, y).
    BlockSpan inside(int level, int32_t x, int32_t y) const;

    // Reads a span block row by block row: begin() reads the span's top
    // corner row, each next_row() the corner row below and returns that
    // block row's sum of (scene block sum - template block sum)^2, below
    // 2^64 (a block's difference is below 2^32). Nothing is charged here.
    struct Rows {
        const uint32_t *corners;  // the current corner row, at the span's left
        const uint32_t *tmpl;     // the template sums of the next block row
        uint32_t above[kMaxBoundBlocks];
        int32_t n, bw, bh, kx;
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
