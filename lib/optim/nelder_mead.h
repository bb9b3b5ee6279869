// The simplex engine shared by the simplex and annealing methods: Nelder and
// Mead's simplex in the form of Numerical Recipes in C (2nd ed., 10.4
// amoeba, 10.9 amebsa), with amebsa's thermal fluctuations. Coefficients:
// reflection 1, expansion 2, contraction 0.5, shrink 0.5. At temperature 0
// it is the plain Nelder-Mead simplex: one engine, not two.
//
// Vertices are kept continuous and inside the box; the Run rounds discrete
// coordinates when it evaluates, and tracks the best point ever evaluated
// (the initial vertices and shrink steps included, which amebsa's own pb/yb
// bookkeeping misses).
#ifndef EVOREG_NELDER_MEAD_H
#define EVOREG_NELDER_MEAD_H

#include "optimiser.h"

namespace evoreg {

class NelderMead {
public:
    explicit NelderMead(Run &run) : run_(run), n_(run.problem().dim) {}

    // A new simplex: base and base + step[d] * e_d for each axis (a step that
    // would leave the box goes the other way). Evaluates the vertices; false
    // if the run stopped first.
    bool start(const real *base, const real *step);

    // One Nelder-Mead move at temperature T >= 0. False once the run has
    // stopped.
    bool iterate(value temperature);

    // The vertices span less than tolerance[d] on every axis, or their
    // values agree to a relative kValueTolerance (Numerical Recipes' rtol
    // test: for registration, vertices on one pixel and footprint).
    bool converged(const real *tolerance) const;

    // Consecutive iterations after which no vertex's rounded position or
    // value had changed.
    uint32_t unchanged_iterations() const { return unchanged_; }

private:
    // Move vertex `hi` through the centroid of the others by `factor`
    // (amotsa); returns the trial's fluctuated value. *yhi is the fluctuated
    // value of vertex hi, updated if the trial replaces it.
    bool try_move(int hi, real factor, value temperature, value *yhi, value *yflu);
    bool shrink_towards(int lo);
    // -T ln u: amebsa's thermal noise, >= 0, 0 at T = 0 (no random draw).
    value noise(value temperature);

    Run &run_;
    int n_;
    real p_[kMaxDim + 1][kMaxDim];
    value y_[kMaxDim + 1];
    uint32_t unchanged_ = 0;
};

}  // namespace evoreg

#endif
