// The pre-processing's last stage: the pyramid search (pyramid_search.h)
// has evaluated its candidates at full resolution, each within a pixel or
// two and a few footprint sizes of a minimum; the best few are polished by a
// discrete descent over its neighbours (the next six
// footprint sizes either way, each at the corner that keeps the footprint's
// centre, and for the nearest sizes every corner +-1 px from it) until none
// is better: a local minimum of
// the objective over positions and footprint sizes, which the continuous
// simplex cannot promise on a step function of the scale.
#include "optimiser.h"

namespace evoreg {

namespace {

constexpr uint32_t kPolished = 3;
// Footprint sizes tried either side of the current one at each step, at
// the corner that keeps the centre; the nearest kShiftedSteps also +-1 px
// around that corner.
constexpr int32_t kSizeSteps = 6;
constexpr int32_t kShiftedSteps = 3;

// The index of the footprint size whose scale is nearest s.
uint32_t size_index(const ImageProblem &im, real s) {
    uint32_t lo = 0, hi = im.scale_count - 1;
    while (lo < hi) {
        const uint32_t mid = lo + (hi - lo) / 2;
        if (im.scales[mid] < s) lo = mid + 1;
        else hi = mid;
    }
    if (lo > 0 && s - im.scales[lo - 1] < im.scales[lo] - s) --lo;
    return lo;
}

}  // namespace

bool polish_starts(Run &run, real *starts, value *values, uint32_t start_count) {
    const Problem &p = run.problem();
    if (p.images == nullptr || p.images->scales == nullptr || p.images->scale_count == 0)
        return true;
    const ImageProblem &im = *p.images;
    const int32_t count = int32_t(im.scale_count);
    const uint32_t n = start_count < kPolished ? start_count : kPolished;
    for (uint32_t k = 0; k < n; ++k) {
        real *start = starts + k * kMaxDim;
        int32_t x = real_round(start[0]), y = real_round(start[1]);
        int32_t i = int32_t(size_index(im, start[2]));
        value fx = values[k];
        for (bool moved = true; moved;) {
            moved = false;
            int32_t bx = x, by = y, bi = i;
            const Footprint f = footprint_of(im.tmpl.width, im.tmpl.height, im.scales[i]);
            for (int32_t j = i - kSizeSteps; j <= i + kSizeSteps; ++j) {
                if (j < 0 || j >= count) continue;
                // The corner that keeps the centre, then +-1 px around it.
                const Footprint g = footprint_of(im.tmpl.width, im.tmpl.height, im.scales[j]);
                const int32_t cx = x + ((f.w - g.w) >> 1), cy = y + ((f.h - g.h) >> 1);
                const int32_t r = j - i <= kShiftedSteps && i - j <= kShiftedSteps ? 1 : 0;
                for (int32_t qy = cy - r; qy <= cy + r; ++qy)
                    for (int32_t qx = cx - r; qx <= cx + r; ++qx) {
                        if (j == i && qx == x && qy == y) continue;
                        if (real_from_int(qx) < p.lower[0] || real_from_int(qx) > p.upper[0] ||
                            real_from_int(qy) < p.lower[1] || real_from_int(qy) > p.upper[1])
                            continue;
                        const real q[kMaxDim] = {real_from_int(qx), real_from_int(qy), im.scales[j]};
                        value fq;
                        if (!run.evaluate(q, &fq)) return false;
                        if (fq < fx) fx = fq, bx = qx, by = qy, bi = j, moved = true;
                    }
            }
            x = bx, y = by, i = bi;
        }
        start[0] = real_from_int(x);
        start[1] = real_from_int(y);
        start[2] = im.scales[i];
        values[k] = fx;
    }
    // Best first again: a polished start may have overtaken another.
    for (uint32_t k = 1; k < n; ++k)
        for (uint32_t j = k; j > 0 && values[j] < values[j - 1]; --j) {
            for (int d = 0; d < kMaxDim; ++d) {
                const real t = starts[j * kMaxDim + d];
                starts[j * kMaxDim + d] = starts[(j - 1) * kMaxDim + d];
                starts[(j - 1) * kMaxDim + d] = t;
            }
            const value t = values[j];
            values[j] = values[j - 1];
            values[j - 1] = t;
        }
    return true;
}

void automatic(Run &run, const MethodSettings &, Arena &) {
    // The pre-processing has found and polished the candidates: what is
    // left of the budget is not needed.
    run.stop = EVOREG_STOP_CONVERGED;
}

}  // namespace evoreg
