// The interface every optimiser implements, independent of images.
//
// An optimiser minimises Problem::f over a box, through a Run: the Run snaps
// each point into the box (discrete coordinates rounded), enforces the
// evaluation budget, and keeps the best point ever evaluated. Optimisers
// never call f themselves, so no path can exceed the budget or miss a best
// point. The image registration is one Problem (x, y discrete, s
// continuous); the tests run the same optimisers on analytic functions.
#ifndef EVOREG_OPTIMISER_H
#define EVOREG_OPTIMISER_H

#include <stdint.h>

#include "../include/evoreg.h"
#include "numeric.h"
#include "workspace.h"

namespace evoreg {

constexpr int kMaxDim = 3;

struct Problem {
    int dim;                      // 1..kMaxDim
    real lower[kMaxDim];          // inclusive box; integers where discrete
    real upper[kMaxDim];
    bool discrete[kMaxDim];       // rounded to the nearest integer
    real (*f)(void *ctx, const real *x);
    // Optional: true if f is known to be equal at two snapped points, so
    // that a method may skip the second (NULL: never).
    bool (*equivalent)(void *ctx, const real *a, const real *b);
    void *ctx;
};

class Run {
public:
    Run(const Problem &problem, uint32_t budget);

    // Snap x into the problem's box and evaluate it there. Returns false,
    // evaluating nothing, once the budget is spent; then stop is BUDGET.
    bool evaluate(const real *x, real *fx);

    // x moved into the box, discrete coordinates rounded: the point that
    // evaluate() would evaluate.
    void snap(const real *x, real *out) const;

    bool spent() const { return used_ >= budget_; }
    uint32_t used() const { return used_; }
    uint32_t budget() const { return budget_; }
    const Problem &problem() const { return problem_; }

    bool has_best() const { return used_ > 0; }
    const real *best_x() const { return best_x_; }
    real best_f() const { return best_f_; }

    evoreg_stop stop = EVOREG_STOP_COMPLETE;

private:
    const Problem &problem_;
    uint32_t budget_;
    uint32_t used_ = 0;
    real best_x_[kMaxDim] = {};
    real best_f_ = real(0);
};

// Settings every method reads from; method-specific fields live in the
// public config so that callers set them in one place.
typedef evoreg_config MethodSettings;

// An optimiser: runs until it is done or run.spent(), and sets run.stop.
// Scratch memory, if any, comes from the arena.
typedef void (*Optimiser)(Run &run, const MethodSettings &settings, Arena &scratch);

void exhaustive(Run &run, const MethodSettings &settings, Arena &scratch);

// The optimiser of a method, or NULL if the method is unknown.
Optimiser optimiser_for(evoreg_method method);

}  // namespace evoreg

#endif
