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

// The same neighbours a size at a time: for each size of the window with a
// neighbour to try, visit(cx, cy, scale, skip) with the size's corner that
// keeps the footprint's centre (cx, cy) and, of the 3 x 3 corners around
// it in rows, bit k of skip set for each the step does not try; false
// once visit returns false.
template <typename Visit>
bool for_each_size(int32_t tmpl_w, int32_t tmpl_h, const int32_t bounds[4], const SizeWindow &w,
                   int32_t x, int32_t y, real s, Visit visit) {
    const Footprint f = footprint_of(tmpl_w, tmpl_h, s);
    int32_t cx = 0, cy = 0;
    real at = s;
    uint32_t skip = 0x1FFu;  // no size yet
    const bool done = for_each_neighbour(tmpl_w, tmpl_h, bounds, w, x, y, s, [&](int32_t qx, int32_t qy, real qs) {
        if (skip == 0x1FFu || !(qs == at)) {
            if (skip != 0x1FFu && !visit(cx, cy, at, skip)) return false;
            const Footprint g = footprint_of(tmpl_w, tmpl_h, qs);
            cx = x + ((f.w - g.w) >> 1), cy = y + ((f.h - g.h) >> 1), at = qs, skip = 0x1FFu;
        }
        skip &= ~(1u << ((qy - cy + 1) * 3 + (qx - cx + 1)));
        return true;
    });
    return done && (skip == 0x1FFu || visit(cx, cy, at, skip));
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

// descent_step() with each size's corners given at once to
// eval_around(cx, cy, scale, skip, values): those of for_each_size()'s
// visit, the values of the corners not skipped into values[9] (false to
// stop). The same poses in the same order, so the same step.
template <typename EvalAround>
Step descent_step_around(int32_t tmpl_w, int32_t tmpl_h, const int32_t bounds[4], const SizeWindow &w,
                         int32_t *x, int32_t *y, real *s, value *fx, const EvalAround &eval_around) {
    int32_t bx = *x, by = *y;
    real bs = *s;
    bool moved = false;
    const bool done = for_each_size(tmpl_w, tmpl_h, bounds, w, *x, *y, *s,
                                    [&](int32_t cx, int32_t cy, real qs, uint32_t skip) {
                                        if (skip == 0x1FFu) return true;
                                        value v[9];
                                        if (!eval_around(cx, cy, qs, skip, v)) return false;
                                        for (int32_t n = 0; n < 9; ++n)
                                            if ((skip >> n & 1u) == 0 && v[n] < *fx)
                                                *fx = v[n], bx = cx + n % 3 - 1, by = cy + n / 3 - 1, bs = qs,
                                                moved = true;
                                        return true;
                                    });
    if (!done) return Step::kStopped;
    *x = bx, *y = by, *s = bs;
    return moved ? Step::kMoved : Step::kStayed;
}

}  // namespace evoreg

#endif
