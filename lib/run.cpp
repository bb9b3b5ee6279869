#include "optimiser.h"

namespace evoreg {

Run::Run(const Problem &problem, uint32_t budget, uint64_t seed)
    : problem_(problem), budget_(budget), rng_(seed) {}

void Run::clamp(real *x) const {
    for (int d = 0; d < problem_.dim; ++d) {
        // NaN compares false everywhere and lands on the lower bound.
        if (!(x[d] >= problem_.lower[d])) x[d] = problem_.lower[d];
        if (x[d] > problem_.upper[d]) x[d] = problem_.upper[d];
    }
}

void Run::snap(const real *x, real *out) {
    for (int d = 0; d < problem_.dim; ++d) {
        if (real_saturated(x[d])) saturated_ = true;
        out[d] = x[d];
    }
    // Clamp first, so rounding sees a bounded value. Discrete bounds are
    // integers, so the rounded value stays inside.
    clamp(out);
    for (int d = 0; d < problem_.dim; ++d)
        if (problem_.discrete[d]) out[d] = real_from_int(real_round(out[d]));
}

void axis_tolerances(const Problem &p, real on_discrete, real on_continuous, real *out) {
    for (int d = 0; d < p.dim; ++d) out[d] = p.discrete[d] ? on_discrete : on_continuous;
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
