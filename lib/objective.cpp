#include "objective.h"

#include "ssd.h"

namespace evoreg {

namespace {

int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }
int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }

}  // namespace

Evaluation footprint_error(const ImageView &scene, const uint8_t *t, int32_t fw, int32_t fh,
                           int32_t x, int32_t y, real penalty) {
    // The part of the footprint [x, x+fw) x [y, y+fh) inside the scene, in
    // footprint coordinates. Inputs are bounded, so no sum overflows.
    const int32_t i0 = max32(0, -x), i1 = min32(fw, scene.width - x);
    const int32_t j0 = max32(0, -y), j1 = min32(fh, scene.height - y);
    const uint64_t area = uint64_t(fw) * uint64_t(fh);

    Evaluation e;
    e.fw = fw;
    e.fh = fh;
    e.n_in = (i1 > i0 && j1 > j0) ? uint64_t(i1 - i0) * uint64_t(j1 - j0) : 0;
    e.n_out = area - e.n_in;
    e.error = value_penalty(penalty, e.n_out);
    if (e.n_in == 0) return e;
    const uint64_t sum =
        ssd(scene.row(y + j0) + (x + i0), scene.stride,
            t + static_cast<size_t>(j0) * size_t(fw) + i0, size_t(fw), i1 - i0, j1 - j0);
    e.error = value_ratio(sum, e.n_in) + e.error;
    return e;
}

Evaluation Objective::at(int32_t x, int32_t y, int32_t fw, int32_t fh) {
    const uint8_t *t = overlaps(scene_, fw, fh, x, y) ? cache_.get(tmpl_, tmpl_id_, fw, fh) : nullptr;
    return footprint_error(scene_, t, fw, fh, x, y, penalty_);
}

}  // namespace evoreg
