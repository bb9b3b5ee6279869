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

// The blocks [first, last) of side `side` from `origin` that lie wholly in
// [0, limit).
void span_along(int32_t origin, int32_t side, int32_t count, int32_t limit, int32_t *first,
                int32_t *last) {
    const int32_t lo = origin < 0 ? (side - 1 - origin) / side : 0;
    const int32_t hi = limit - origin < 0 ? 0 : min32(count, (limit - origin) / side);
    *first = lo;
    *last = max32(lo, hi);
}

}  // namespace

size_t BlockBound::bytes(int32_t scene_w, int32_t scene_h) {
    const size_t integral = checked_area(size_t(scene_w + 1) * sizeof(uint32_t), size_t(scene_h + 1));
    const size_t sums = round_up(kBoundTemplateSums * sizeof(uint32_t));
    return integral > SIZE_MAX - sums ? SIZE_MAX : integral + sums;
}

bool BlockBound::carve(Arena &arena, const ImageView &scene) {
    const size_t total = bytes(scene.width, scene.height);
    if (total == SIZE_MAX || arena.remaining() < total) return false;
    stride_ = size_t(scene.width) + 1;
    uint32_t *integral = arena.take_array<uint32_t>(stride_ * (size_t(scene.height) + 1));
    sums_ = arena.take_array<uint32_t>(kBoundTemplateSums);
    width_ = scene.width;
    height_ = scene.height;
    // Row 0 and column 0 are zero; unsigned arithmetic wraps by definition,
    // and only differences of blocks whose sum is below 2^32 are used.
    for (size_t i = 0; i < stride_; ++i) integral[i] = 0;
    for (int32_t j = 0; j < height_; ++j) {
        const uint8_t *a = scene.row(j);
        const uint32_t *above = integral + size_t(j) * stride_;
        uint32_t *here = integral + size_t(j + 1) * stride_;
        uint32_t run = 0;
        here[0] = 0;
        for (int32_t i = 0; i < width_; ++i) {
            run += a[i];
            here[i + 1] = above[i + 1] + run;
        }
    }
    integral_ = integral;
    return true;
}

uint64_t BlockBound::lay(int32_t fw, int32_t fh) {
    uint32_t *sums = sums_;
    uint64_t read = 0;
    fw_ = fw;
    for (int l = 0; l < kBoundLevelCount; ++l) {
        BlockGrid &g = grids_[l];
        g.kx = blocks_along(fw, kBoundLevels[l]);
        g.ky = blocks_along(fh, kBoundLevels[l]);
        g.bw = fw / g.kx;
        g.bh = fh / g.ky;
        g.area = uint64_t(g.bw) * uint64_t(g.bh);
        g.tmpl = sums;
        // A level equal to the one before adds nothing; one whose block sums
        // could reach 2^32 cannot be read from the 32-bit integral image.
        const bool repeat = l > 0 && g.kx == grids_[l - 1].kx && g.ky == grids_[l - 1].ky;
        if (repeat || g.area > UINT32_MAX / 255u) {
            g.kx = g.ky = 0;
            continue;
        }
        sums += size_t(g.kx) * size_t(g.ky);
        read += g.area * uint64_t(g.kx) * uint64_t(g.ky);
    }
    return read;
}

void BlockBound::sum_template(const uint8_t *t) {
    for (const BlockGrid &g : grids_)
        for (int32_t q = 0; q < g.ky; ++q)
            for (int32_t p = 0; p < g.kx; ++p) {
                uint32_t s = 0;  // below 2^32: the level is used only then
                for (int32_t j = q * g.bh; j < (q + 1) * g.bh; ++j) {
                    const uint8_t *row = t + size_t(j) * size_t(fw_) + size_t(p * g.bw);
                    for (int32_t i = 0; i < g.bw; ++i) s += row[i];
                }
                g.tmpl[q * g.kx + p] = s;
            }
}

BlockSpan BlockBound::inside(int level, int32_t x, int32_t y) const {
    const BlockGrid &g = grids_[level];
    BlockSpan s;
    span_along(x, g.bw, g.kx, width_, &s.p0, &s.p1);
    span_along(y, g.bh, g.ky, height_, &s.q0, &s.q1);
    return s;
}

void BlockBound::begin(int level, int32_t x, int32_t y, const BlockSpan &span, Rows *r) const {
    const BlockGrid &g = grids_[level];
    r->n = span.p1 - span.p0;
    r->bw = g.bw;
    r->bh = g.bh;
    r->kx = g.kx;
    r->corners = integral_ + size_t(y + span.q0 * g.bh) * stride_ + size_t(x + span.p0 * g.bw);
    r->tmpl = g.tmpl + size_t(span.q0) * size_t(g.kx) + size_t(span.p0);
    // Strip sums from the scene's top to this corner row, one per block column.
    const size_t step = size_t(g.bw);
    for (int32_t p = 0; p < r->n; ++p)
        r->above[p] = r->corners[size_t(p + 1) * step] - r->corners[size_t(p) * step];
}

uint64_t BlockBound::next_row(Rows *r) const {
    const size_t step = size_t(r->bw);
    const uint32_t *row = r->corners + size_t(r->bh) * stride_;
    const uint32_t *t = r->tmpl;
    uint64_t acc = 0;
    uint32_t left = row[0];
    for (int32_t p = 0; p < r->n; ++p) {
        const uint32_t right = row[size_t(p + 1) * step];
        const uint32_t strip = right - left;
        left = right;
        const uint32_t block = strip - r->above[p];  // exact: the sum is below 2^32
        r->above[p] = strip;
        const uint32_t d = block > t[p] ? block - t[p] : t[p] - block;
        // Each term is below 2^64 but their sum need not be: saturate, which
        // keeps it a lower bound.
        const uint64_t d2 = uint64_t(d) * uint64_t(d);
        acc = acc > UINT64_MAX - d2 ? UINT64_MAX : acc + d2;
    }
    r->corners = row;
    r->tmpl = t + r->kx;
    return acc;
}

}  // namespace evoreg
