// The interface every optimiser implements, independent of images.
//
// An optimiser minimises Problem::f over a box, through a Run: the Run snaps
// each point into the box (discrete coordinates rounded), enforces the
// evaluation budget, keeps the best point ever evaluated, reports progress
// and owns the random numbers. Optimisers never call f themselves, so no
// path can exceed the budget or miss a best point. The image registration is
// one Problem (x, y discrete; s continuous); the tests run the same
// optimisers on analytic functions.
#ifndef EVOREG_OPTIMISER_H
#define EVOREG_OPTIMISER_H

#include <stdint.h>

#include "../include/evoreg.h"
#include "numeric.h"
#include "rng.h"
#include "workspace.h"

namespace evoreg {

constexpr int kMaxDim = 3;

struct Problem {
    int dim;                      // 1..kMaxDim
    real lower[kMaxDim];          // inclusive box; integers where discrete
    real upper[kMaxDim];
    bool discrete[kMaxDim];       // rounded to the nearest integer
    value (*f)(void *ctx, const real *x);
    // Optional: true if f is known to be equal at two snapped points, so
    // that a method may skip the second (NULL: never).
    bool (*equivalent)(void *ctx, const real *a, const real *b);
    void *ctx;
    // The typical spread of f between unrelated points, penalties aside:
    // the unit of annealing's temperature. > 0.
    value value_scale;
    // Optional: a cheaper approximation of f on the same coordinates, for
    // the simplex's pre-processing grid (NULL: the grid evaluates f itself,
    // within the budget). Its evaluations are counted apart.
    const Problem *coarse;
};

// Called after each budgeted evaluation; true asks the run to stop.
typedef bool (*ProgressFn)(void *ctx, uint32_t used, value best_f, const real *best_x);

class Run {
public:
    Run(const Problem &problem, uint32_t budget, uint64_t seed);

    void set_progress(ProgressFn fn, void *ctx) {
        progress_ = fn;
        progress_ctx_ = ctx;
    }

    // Snap x into the problem's box and evaluate it there. Returns false,
    // evaluating nothing, once the budget is spent (stop = BUDGET) or the
    // progress callback has asked to stop (stop = CALLBACK).
    bool evaluate(const real *x, value *fx);

    // Evaluate x on problem().coarse, outside the budget; false (nothing
    // evaluated) once the run has been stopped.
    bool evaluate_coarse(const real *x, value *fx);

    // x moved into the box, discrete coordinates rounded: the point that
    // evaluate() would evaluate.
    void snap(const real *x, real *out);
    // x moved into the box, in place (NaN lands on the lower bound).
    void clamp(real *x) const;

    // True once the budget is spent or the callback has asked to stop; then
    // stop says which.
    bool stopped() { return refuse(); }
    uint32_t used() const { return used_; }
    uint32_t budget() const { return budget_; }
    uint64_t coarse_used() const { return coarse_used_; }
    const Problem &problem() const { return problem_; }
    Rng &rng() { return rng_; }

    const real *best_x() const { return best_x_; }
    value best_f() const { return best_f_; }
    // A snapped coordinate or a value reached its numeric limit (fixed build).
    bool saturated() const { return saturated_; }

    evoreg_stop stop = EVOREG_STOP_COMPLETE;
    uint32_t restarts = 0;

private:
    bool refuse();

    const Problem &problem_;
    uint32_t budget_;
    uint32_t used_ = 0;
    uint64_t coarse_used_ = 0;
    bool cancelled_ = false;
    real best_x_[kMaxDim] = {};
    value best_f_ = value(0);
    bool saturated_ = false;
    ProgressFn progress_ = nullptr;
    void *progress_ctx_ = nullptr;
    Rng rng_;
};

// Settings every method reads from: the public config, so that callers set
// each parameter in one place.
typedef evoreg_config MethodSettings;

// An optimiser runs until it is done or run.stopped(), and sets run.stop.
// Scratch memory, if any, comes from the arena, sized by scratch_bytes().
typedef void (*Optimiser)(Run &run, const MethodSettings &settings, Arena &scratch);

void exhaustive(Run &run, const MethodSettings &settings, Arena &scratch);
void simplex(Run &run, const MethodSettings &settings, Arena &scratch);
void annealing(Run &run, const MethodSettings &settings, Arena &scratch);
void genetic(Run &run, const MethodSettings &settings, Arena &scratch);
void swarm(Run &run, const MethodSettings &settings, Arena &scratch);

// The optimiser of a method, or NULL if the method is unknown.
Optimiser optimiser_for(evoreg_method method);

// The genetic algorithm's population size P for these settings.
uint32_t genetic_population(const MethodSettings &settings);

// Per-axis tolerances: `on_discrete` on discrete axes, `on_continuous` on
// the others.
void axis_tolerances(const Problem &p, real on_discrete, real on_continuous, real *out);

}  // namespace evoreg

#endif
