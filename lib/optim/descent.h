// A discrete descent over positions and footprint sizes: the neighbours of
// a pose are the next kSizeSteps footprint sizes either way, each at every
// corner +-1 px around the one that keeps the footprint's centre (a
// silhouette's sharp edges make the right size score well only at the
// right corner, so a size tried at the centred corner alone is missed); in
// a narrow step, only the nearest kShiftedSteps sizes at every corner, the
// others at the centred one. The pre-processing's polish walks it through the run's
// budgeted evaluations; the verdict walks it to see whether a result is
// settled. The objective is a step function of the scale, so the
// continuous simplex cannot promise such a local minimum.
#ifndef EVOREG_DESCENT_H
#define EVOREG_DESCENT_H

#include <stdint.h>

#include "../common/footprint_sizes.h"
#include "../common/numeric.h"

namespace evoreg {

constexpr int32_t kSizeSteps = 6;
constexpr int32_t kShiftedSteps = 3;

// The scales of the sizes around one: scale[k] is the size k - kSizeSteps
// away, where valid[k]; the nearest `shifted` sizes either way are tried at
// every corner +-1 px: kSizeSteps as the window_from_*() make it (a wide
// step), kShiftedSteps in a narrow one.
struct SizeWindow {
    real scale[2 * kSizeSteps + 1];
    bool valid[2 * kSizeSteps + 1];
    int32_t shifted;
};

// From an ascending table of every size's scale, around the size whose
// scale is nearest s.
void window_from_table(const real *scales, uint32_t count, real s, SizeWindow *w);
// By enumerating the sizes of a tmpl_w x tmpl_h template between the scale
// limits (FootprintSizes), around s's footprint.
void window_from_limits(int32_t tmpl_w, int32_t tmpl_h, real s_min, real s_max, real s,
                        SizeWindow *w);

enum class Step { kStayed, kMoved, kStopped };

// Calls visit(qx, qy, scale) for every neighbour of (x, y, s) inside the
// bounds {x_min, y_min, x_max, y_max}, in the descent's order, until visit
// returns false; false then.
template <typename Visit>
bool for_each_neighbour(int32_t tmpl_w, int32_t tmpl_h, const int32_t bounds[4],
                        const SizeWindow &w, int32_t x, int32_t y, real s, Visit visit) {
    const Footprint f = footprint_of(tmpl_w, tmpl_h, s);
    for (int32_t k = 0; k <= 2 * kSizeSteps; ++k) {
        if (!w.valid[k]) continue;
        const int32_t away = k - kSizeSteps;
        const Footprint g = footprint_of(tmpl_w, tmpl_h, w.scale[k]);
        const int32_t cx = x + ((f.w - g.w) >> 1), cy = y + ((f.h - g.h) >> 1);
        const int32_t r = away <= w.shifted && -away <= w.shifted ? 1 : 0;
        for (int32_t qy = cy - r; qy <= cy + r; ++qy)
            for (int32_t qx = cx - r; qx <= cx + r; ++qx) {
                if (away == 0 && qx == x && qy == y) continue;
                if (qx < bounds[0] || qy < bounds[1] || qx > bounds[2] || qy > bounds[3]) continue;
                if (!visit(qx, qy, w.scale[k])) return false;
            }
    }
    return true;
}

// One step from (x, y, s), whose value is *fx: every neighbour is given to
// eval(ctx, x, y, s, &value), which returns false to stop; moves to the best
// one better than *fx. One function for every caller (the polish, the
// verdict): firmware carries the walk once.
typedef bool (*DescentEval)(const void *ctx, int32_t x, int32_t y, real s, value *v);
Step descent_step(int32_t tmpl_w, int32_t tmpl_h, const int32_t bounds[4], const SizeWindow &w,
                  int32_t *x, int32_t *y, real *s, value *fx, DescentEval eval, const void *ctx);

// The same with eval(x, y, s, &value) a callable.
template <typename Eval>
Step descent_step(int32_t tmpl_w, int32_t tmpl_h, const int32_t bounds[4], const SizeWindow &w,
                  int32_t *x, int32_t *y, real *s, value *fx, const Eval &eval) {
    return descent_step(
        tmpl_w, tmpl_h, bounds, w, x, y, s, fx,
        [](const void *ctx, int32_t qx, int32_t qy, real qs, value *v) {
            return (*static_cast<const Eval *>(ctx))(qx, qy, qs, v);
        },
        &eval);
}

}  // namespace evoreg

#endif
