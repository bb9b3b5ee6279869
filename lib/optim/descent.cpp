#include "descent.h"

namespace evoreg {

void window_from_table(const real *scales, uint32_t count, real s, SizeWindow *w) {
    w->shifted = kSizeSteps;
    uint32_t lo = 0, hi = count - 1;
    while (lo < hi) {
        const uint32_t mid = lo + (hi - lo) / 2;
        if (scales[mid] < s) lo = mid + 1;
        else hi = mid;
    }
    if (lo > 0 && s - scales[lo - 1] < scales[lo] - s) --lo;
    for (int32_t k = 0; k <= 2 * kSizeSteps; ++k) {
        const int64_t i = int64_t(lo) + k - kSizeSteps;
        w->valid[k] = i >= 0 && i < int64_t(count);
        w->scale[k] = w->valid[k] ? scales[i] : s;
    }
}

void window_from_limits(int32_t tmpl_w, int32_t tmpl_h, real s_min, real s_max, real s,
                        SizeWindow *w) {
    const Footprint here = footprint_of(tmpl_w, tmpl_h, s);
    w->shifted = kSizeSteps;
    for (int32_t k = 0; k <= 2 * kSizeSteps; ++k) w->valid[k] = false, w->scale[k] = s;
    // A ring of the last kSizeSteps sizes before `here`, then the ones after.
    real before[kSizeSteps];
    int32_t seen = 0;
    FootprintSizes sizes(tmpl_w, tmpl_h, s_min, s_max);
    Footprint f;
    real t;
    while (sizes.next(&f, &t)) {
        if (!(f == here)) {
            before[seen % kSizeSteps] = t;
            ++seen;
            continue;
        }
        w->valid[kSizeSteps] = true;
        w->scale[kSizeSteps] = s;
        for (int32_t b = 1; b <= kSizeSteps && b <= seen; ++b) {
            w->valid[kSizeSteps - b] = true;
            w->scale[kSizeSteps - b] = before[(seen - b) % kSizeSteps];
        }
        for (int32_t a = 1; a <= kSizeSteps && sizes.next(&f, &t); ++a) {
            w->valid[kSizeSteps + a] = true;
            w->scale[kSizeSteps + a] = t;
        }
        return;
    }
}

Step descent_step(int32_t tmpl_w, int32_t tmpl_h, const int32_t bounds[4], const SizeWindow &w,
                  int32_t *x, int32_t *y, real *s, value *fx, DescentEval eval, const void *ctx) {
    int32_t bx = *x, by = *y;
    real bs = *s;
    bool moved = false;
    const bool done = for_each_neighbour(tmpl_w, tmpl_h, bounds, w, *x, *y, *s,
                                         [&](int32_t qx, int32_t qy, real qs) {
                                             value v;
                                             if (!eval(ctx, qx, qy, qs, &v)) return false;
                                             if (v < *fx) *fx = v, bx = qx, by = qy, bs = qs, moved = true;
                                             return true;
                                         });
    if (!done) return Step::kStopped;
    *x = bx, *y = by, *s = bs;
    return moved ? Step::kMoved : Step::kStayed;
}

}  // namespace evoreg
