#include "optimiser.h"

namespace evoreg {

Run::Run(const Problem &problem, uint32_t budget, uint64_t seed)
    : problem_(problem), budget_(budget), rng_(seed) {}

void Run::snap(const real *x, real *out) {
    for (int d = 0; d < problem_.dim; ++d) {
        real v = x[d];
        if (real_saturated(v)) saturated_ = true;
        // Clamp first, so rounding sees a bounded value; NaN compares false
        // everywhere and lands on the lower bound. Discrete bounds are
        // integers, so the rounded value stays inside.
        if (!(v >= problem_.lower[d])) v = problem_.lower[d];
        if (v > problem_.upper[d]) v = problem_.upper[d];
        if (problem_.discrete[d]) v = real_from_int(real_round(v));
        out[d] = v;
    }
}

bool Run::refuse() {
    if (cancelled_) {
        stop = EVOREG_STOP_CALLBACK;
        return true;
    }
    if (used_ >= budget_) {
        stop = EVOREG_STOP_BUDGET;
        return true;
    }
    return false;
}

bool Run::evaluate(const real *x, value *fx) {
    if (refuse()) return false;
    real p[kMaxDim];
    snap(x, p);
    const value f = problem_.f(problem_.ctx, p);
    if (value_saturated(f)) saturated_ = true;
    // Strictly better only: the first of equal points stays best.
    if (used_ == 0 || f < best_f_) {
        best_f_ = f;
        for (int d = 0; d < problem_.dim; ++d) best_x_[d] = p[d];
    }
    ++used_;
    *fx = f;
    if (progress_ != nullptr && progress_(progress_ctx_, used_, best_f_, best_x_)) {
        cancelled_ = true;
        stop = EVOREG_STOP_CALLBACK;
    }
    return true;
}

bool Run::evaluate_coarse(const real *x, value *fx) {
    if (cancelled_ || problem_.coarse == nullptr) return false;
    real p[kMaxDim];
    snap(x, p);
    *fx = problem_.coarse->f(problem_.coarse->ctx, p);
    ++coarse_used_;
    return true;
}

Optimiser optimiser_for(evoreg_method method) {
    switch (method) {
    case EVOREG_METHOD_EXHAUSTIVE: return exhaustive;
    case EVOREG_METHOD_SIMPLEX: return simplex;
    case EVOREG_METHOD_ANNEALING: return annealing;
    case EVOREG_METHOD_GENETIC: return genetic;
    case EVOREG_METHOD_SWARM: return swarm;
    default: return nullptr;
    }
}

}  // namespace evoreg
