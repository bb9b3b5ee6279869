// The exact exhaustive's lower bound of the zero-mean objective (error.h's
// ZeroMeanError), for footprints wholly inside the scene: an upper bound of
// the correlation r of the footprint's pixels a and the resampled template
// t, from block sums (the SSD's bounds are block_bound.h; certify.cpp uses
// this one for the zero-mean objective without a mask).
//
// Regression form. For r > 0 the least squares fit of a by t leaves
//
//     min_{alpha >= 0, beta} sum_i (a_i - alpha t_i - beta)^2 = V_a (1 - r^2),
//
// V_a = sum (a - mean a)^2. For any disjoint blocks B of m pixels each
// inside the footprint, Cauchy-Schwarz bounds each block's share below by
// (A_B - alpha T_B - beta m)^2 / m (A_B, T_B the block sums of a and t),
// and leaving pixels out only lowers the sum; so the least of the blocks'
// form over alpha >= 0 and beta,
//
//     R = X / (K^2 m),   X = Q - P+^2 / T2  (P+ = max(P, 0); X = Q if T2 = 0),
//     d_B = K A_B - sum A,  e_B = K T_B - sum T,
//     Q = sum d_B^2,  P = sum d_B e_B,  T2 = sum e_B^2,
//
// (K blocks) is at most V_a (1 - r^2), and
//
//     r^2 <= 1 - n X / (K n_sub aa),   aa = n sum a^2 - (sum a)^2 = n V_a,
//
// n_sub = K m the pixels the blocks cover. For r <= 0 that holds trivially
// (its right side is at least 0), so it bounds max(r, 0). Blocks are laid
// bw x bh = (fw / kx) x (fh / ky) from the footprint's corner (the strips
// right and below are left out), at three levels: 2 x 2, 4 x 4 and 8 x 8
// blocks where the footprint has 2 px a block side (fewer across a narrow
// one), the coarsest first: it is the cheapest, and on a photo it skips
// most positions alone.
//
// Exactness. Every quantity is an integer: A_B, sum A and sum a^2 from two
// integral images of the cover (uint32_t modulo 2^32, exact differences
// while a footprint's sum of a^2 stays below 2^32: 65025 (fw + 1)(fh + 1)
// < 2^32, about 256 x 256 pixels; a larger footprint is not bounded);
// |d_B|, |e_B| <= 255 n_sub < 2^25, Q, T2 < 2^56; P+^2 / T2 is rounded up,
// so X down; the test "r^2 < theta / 2^32" is
//
//     n X 2^32 > (2^32 - theta) K n_sub aa
//
// in 128-bit products (common/wide.h), the same in every build. theta
// comes from the objective (ZeroMeanError::correlation_limit()): below it
// every error, as computed, exceeds the best. A flat scene footprint (aa =
// 0) or template (tt = 0) has the error `scale` exactly.
#ifndef EVOREG_ZERO_MEAN_BOUND_H
#define EVOREG_ZERO_MEAN_BOUND_H

#include <stddef.h>
#include <stdint.h>

#include "../common/image_view.h"
#include "../common/workspace.h"

namespace evoreg {

constexpr int kZeroMeanLevels = 3;
constexpr int32_t kZeroMeanSides[kZeroMeanLevels] = {2, 4, 8};  // blocks a side at most
constexpr int32_t kZeroMeanBlocks = 2 * 2 + 4 * 4 + 8 * 8;

class ZeroMeanBound {
public:
    // Bytes carve() takes for a cover_w x cover_h region: two integral
    // images and the template's block terms, in what
    // EVOREG_EXHAUSTIVE_ZNCC_BYTES counts (SIZE_MAX on overflow).
    static size_t bytes(int32_t cover_w, int32_t cover_h);
    bool carve(Arena &arena, int32_t x0, int32_t y0, int32_t w, int32_t h);
    // The integral images' bytes, free until build_row() is first called.
    uint8_t *spare(size_t *bytes) const {
        *bytes = 2 * stride_ * (size_t(height_) + 1) * sizeof(uint32_t);
        return reinterpret_cast<uint8_t *>(sum_);
    }
    // Row j of both integral images (2 w additions), rows in order.
    void build_row(const ImageView &scene, int32_t j);
    int32_t width() const { return width_; }
    int32_t height() const { return height_; }

    // Lays the levels over a fw x fh footprint; false if the footprint is
    // too large for the 32-bit sums (then nothing is bounded).
    bool lay(int32_t fw, int32_t fh);
    int32_t blocks(int level) const { return kx_[level] * ky_[level]; }
    // The template resampled to the footprint (fw x fh, rows of fw): its
    // centred block sums and tt. Returns the work (pixels read).
    uint64_t set_template(const uint8_t *t);
    // What set_template() will return, without doing it.
    uint64_t template_work() const;
    uint64_t tt() const { return tt_; }

    // For the footprint at (x, y), wholly inside the region: aa.
    uint64_t centred_scene(int32_t x, int32_t y) const;
    // Whether `level` shows max(r, 0)^2 < theta / 2^32 at (x, y), aa its
    // centred_scene() (not 0).
    bool below(int level, int32_t x, int32_t y, uint64_t aa, uint64_t theta) const;

private:
    uint32_t *sum_ = nullptr;      // integral image of a, (width_ + 1) per row
    uint32_t *squares_ = nullptr;  // of a^2
    size_t stride_ = 0;
    int32_t x0_ = 0, y0_ = 0, width_ = 0, height_ = 0;
    int32_t fw_ = 0, fh_ = 0;
    int32_t kx_[kZeroMeanLevels] = {}, ky_[kZeroMeanLevels] = {};
    int32_t bw_[kZeroMeanLevels] = {}, bh_[kZeroMeanLevels] = {};
    uint64_t t2_[kZeroMeanLevels] = {};
    int64_t *e_ = nullptr;         // kZeroMeanBlocks: each level's e_B, row by row
    uint64_t tt_ = 0;
};

}  // namespace evoreg

#endif
