#include "zero_mean_bound.h"

#include "../common/wide.h"

namespace evoreg {

size_t ZeroMeanBound::bytes(int32_t cover_w, int32_t cover_h) {
    const size_t planes =
        checked_area(2 * size_t(cover_w + 1) * sizeof(uint32_t), size_t(cover_h + 1));
    constexpr size_t room = round_up(kZeroMeanBlocks * sizeof(int64_t));
    static_assert(room == 672, "the block terms changed: update EVOREG_EXHAUSTIVE_ZNCC_BYTES");
    return planes > SIZE_MAX - room ? SIZE_MAX : planes + room;
}

bool ZeroMeanBound::carve(Arena &arena, int32_t x0, int32_t y0, int32_t w, int32_t h) {
    const size_t total = bytes(w, h);
    if (total == SIZE_MAX || arena.remaining() < total) return false;
    stride_ = size_t(w) + 1;
    const size_t plane = stride_ * (size_t(h) + 1);
    sum_ = arena.take_array<uint32_t>(2 * plane);
    squares_ = sum_ + plane;
    e_ = arena.take_array<int64_t>(kZeroMeanBlocks);
    x0_ = x0, y0_ = y0;
    width_ = w, height_ = h;
    return true;
}

void ZeroMeanBound::build_row(const ImageView &scene, int32_t j) {
    // Row 0 and column 0 are zero; the sums wrap modulo 2^32 by definition
    // and only differences below 2^32 are read.
    if (j == 0)
        for (size_t i = 0; i < stride_; ++i) sum_[i] = squares_[i] = 0;
    const uint8_t *a = scene.row(y0_ + j) + x0_;
    const size_t above = size_t(j) * stride_, here = above + stride_;
    uint32_t run = 0, run2 = 0;
    sum_[here] = squares_[here] = 0;
    for (int32_t i = 0; i < width_; ++i) {
        const uint32_t v = a[i];
        run += v;
        run2 += v * v;
        sum_[here + size_t(i) + 1] = sum_[above + size_t(i) + 1] + run;
        squares_[here + size_t(i) + 1] = squares_[above + size_t(i) + 1] + run2;
    }
}

bool ZeroMeanBound::lay(int32_t fw, int32_t fh) {
    fw_ = fw, fh_ = fh;
    // The footprint's sum of a^2 must stay below 2^32 (exact differences).
    const bool ok = 65025 * uint64_t(fw) * uint64_t(fh) <= UINT32_MAX;
    for (int l = 0; l < kZeroMeanLevels; ++l) {
        int32_t kx = fw / 2 < kZeroMeanSides[l] ? fw / 2 : kZeroMeanSides[l];
        int32_t ky = fh / 2 < kZeroMeanSides[l] ? fh / 2 : kZeroMeanSides[l];
        // Fewer than two blocks, or the level before again: nothing to add.
        if (!ok || kx * ky < 2 || (l > 0 && kx == kx_[l - 1] && ky == ky_[l - 1])) kx = ky = 0;
        kx_[l] = kx, ky_[l] = ky;
        bw_[l] = kx == 0 ? 0 : fw / kx;
        bh_[l] = ky == 0 ? 0 : fh / ky;
    }
    return ok && kx_[0] != 0;
}

uint64_t ZeroMeanBound::template_work() const {
    uint64_t work = uint64_t(fw_) * uint64_t(fh_);
    for (int l = 0; l < kZeroMeanLevels; ++l)
        if (kx_[l] != 0) work += uint64_t(kx_[l] * bw_[l]) * uint64_t(ky_[l] * bh_[l]);
    return work;
}

uint64_t ZeroMeanBound::set_template(const uint8_t *t) {
    const uint64_t n = uint64_t(fw_) * uint64_t(fh_);
    uint64_t sum = 0, squares = 0;
    for (uint64_t i = 0; i < n; ++i) {
        sum += t[i];
        squares += uint64_t(t[i]) * t[i];
    }
    tt_ = n * squares - sum * sum;
    uint64_t work = n;
    int64_t *e = e_;
    for (int l = 0; l < kZeroMeanLevels; ++l) {
        const int32_t kx = kx_[l], ky = ky_[l], bw = bw_[l], bh = bh_[l];
        if (kx == 0) continue;
        const int32_t blocks = kx * ky;
        for (int32_t b = 0; b < blocks; ++b) e[b] = 0;
        for (int32_t j = 0; j < ky * bh; ++j) {
            const uint8_t *row = t + size_t(j) * size_t(fw_);
            int64_t *block_row = e + size_t(j / bh) * size_t(kx);
            for (int32_t i = 0; i < kx * bw; ++i) block_row[i / bw] += row[i];
        }
        work += uint64_t(kx * bw) * uint64_t(ky * bh);
        int64_t total = 0;
        for (int32_t b = 0; b < blocks; ++b) total += e[b];
        uint64_t t2 = 0;
        for (int32_t b = 0; b < blocks; ++b) {
            e[b] = int64_t(blocks) * e[b] - total;
            t2 += uint64_t(e[b] * e[b]);
        }
        t2_[l] = t2;
        e += blocks;
    }
    return work;
}

uint64_t ZeroMeanBound::centred_scene(int32_t x, int32_t y) const {
    const size_t top = size_t(y - y0_) * stride_ + size_t(x - x0_);
    const size_t bottom = top + size_t(fh_) * stride_;
    const uint32_t s = sum_[bottom + size_t(fw_)] - sum_[top + size_t(fw_)] - sum_[bottom] + sum_[top];
    const uint32_t q = squares_[bottom + size_t(fw_)] - squares_[top + size_t(fw_)] -
                       squares_[bottom] + squares_[top];
    const uint64_t n = uint64_t(fw_) * uint64_t(fh_);
    return n * q - uint64_t(s) * s;
}

namespace {

// below() for a level of kx x ky blocks, KX and KY its counts when known
// at compile time (0: read from kx, ky), so that the common levels' loops
// unroll: the corners read once each, a corner row at a time.
template <int32_t KX, int32_t KY>
bool level_below(const uint32_t *base, size_t stride, int32_t kx_, int32_t ky_, int32_t bw,
                 int32_t bh, const int64_t *e, uint64_t t2, uint64_t n, uint64_t aa,
                 uint64_t theta) {
    const int32_t kx = KX != 0 ? KX : kx_, ky = KY != 0 ? KY : ky_;
    const int32_t blocks = kx * ky;
    uint32_t a[8 * 8];
    uint32_t above[8 + 1];
    for (int32_t p = 0; p <= kx; ++p) above[p] = base[size_t(p) * size_t(bw)];
    uint32_t total = 0;  // below 255 n < 2^32
    const size_t down = size_t(bh) * stride;
    const uint32_t *row = base;
    for (int32_t q = 0; q < ky; ++q) {
        row += down;
        uint32_t left = row[0], left_above = above[0];
        above[0] = left;
        for (int32_t p = 0; p < kx; ++p) {
            const uint32_t right = row[size_t(p + 1) * size_t(bw)], right_above = above[p + 1];
            const uint32_t s = right - right_above - left + left_above;
            a[q * kx + p] = s;
            total += s;
            above[p + 1] = right;
            left = right, left_above = right_above;
        }
    }
    uint64_t squares = 0;
    int64_t cross = 0;
    for (int32_t b = 0; b < blocks; ++b) {
        const int64_t d = int64_t(blocks) * int64_t(a[b]) - int64_t(total);
        squares += uint64_t(d * d);
        cross += d * e[b];
    }
    // X = Q - P+^2 / T2, the quotient rounded up (X down).
    uint64_t fit = 0;
    if (cross > 0 && t2 != 0) fit = wide_divided(wide_times(uint64_t(cross), uint64_t(cross)), t2, true);
    if (fit >= squares) return false;
    const uint64_t covered = uint64_t(kx * bw) * uint64_t(ky * bh);
    // n X 2^32 > (2^32 - theta) K n_sub aa.
    const Wide lhs = wide_times(squares - fit, n << 32);
    const Wide rhs = wide_times(((uint64_t(1) << 32) - theta) * uint64_t(blocks) * covered, aa);
    return wide_below(rhs, lhs);
}

}  // namespace

bool ZeroMeanBound::below(int level, int32_t x, int32_t y, uint64_t aa, uint64_t theta) const {
    const int32_t kx = kx_[level], ky = ky_[level], bw = bw_[level], bh = bh_[level];
    const int64_t *e = e_;
    for (int l = 0; l < level; ++l) e += kx_[l] * ky_[l];
    const uint32_t *base = sum_ + size_t(y - y0_) * stride_ + size_t(x - x0_);
    const uint64_t n = uint64_t(fw_) * uint64_t(fh_), t2 = t2_[level];
    if (kx == 2 && ky == 2) return level_below<2, 2>(base, stride_, kx, ky, bw, bh, e, t2, n, aa, theta);
    if (kx == 4 && ky == 4) return level_below<4, 4>(base, stride_, kx, ky, bw, bh, e, t2, n, aa, theta);
    if (kx == 8 && ky == 8) return level_below<8, 8>(base, stride_, kx, ky, bw, bh, e, t2, n, aa, theta);
    return level_below<0, 0>(base, stride_, kx, ky, bw, bh, e, t2, n, aa, theta);
}

}  // namespace evoreg
