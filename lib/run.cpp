#include "optimiser.h"

namespace evoreg {

Run::Run(const Problem &problem, uint32_t budget) : problem_(problem), budget_(budget) {}

void Run::snap(const real *x, real *out) const {
    for (int d = 0; d < problem_.dim; ++d) {
        real v = x[d];
        // Clamp first, so rounding sees a bounded value; NaN compares false
        // everywhere and lands on the lower bound. Discrete bounds are
        // integers, so the rounded value stays inside.
        if (!(v >= problem_.lower[d])) v = problem_.lower[d];
        if (v > problem_.upper[d]) v = problem_.upper[d];
        if (problem_.discrete[d]) v = real_from_int(real_round(v));
        out[d] = v;
    }
}

bool Run::evaluate(const real *x, real *fx) {
    if (spent()) {
        stop = EVOREG_STOP_BUDGET;
        return false;
    }
    real p[kMaxDim];
    snap(x, p);
    const real f = problem_.f(problem_.ctx, p);
    // Strictly better only: the first of equal points stays best.
    if (used_ == 0 || f < best_f_) {
        best_f_ = f;
        for (int d = 0; d < problem_.dim; ++d) best_x_[d] = p[d];
    }
    ++used_;
    *fx = f;
    return true;
}

Optimiser optimiser_for(evoreg_method method) {
    switch (method) {
    case EVOREG_METHOD_EXHAUSTIVE: return exhaustive;
    default: return nullptr;
    }
}

}  // namespace evoreg
