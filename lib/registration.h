// The registration as an optimisation problem: the objective over the
// caller's images, its footprint cache carved from the workspace, and the
// Problem (x, y discrete; s continuous) that the optimisers minimise.
#ifndef EVOREG_REGISTRATION_H
#define EVOREG_REGISTRATION_H

#include "../include/evoreg.h"
#include "footprint_cache.h"
#include "objective.h"
#include "optimiser.h"
#include "validate.h"

namespace evoreg {

class Registration {
public:
    // Inputs have passed check_image() and check_config().
    Registration(const evoreg_image &scene, const evoreg_image &tmpl, const evoreg_config &cfg);

    // Carves the workspace; EVOREG_ERR_WORKSPACE if it is too small.
    evoreg_status carve(const Geometry &geometry, void *workspace, size_t workspace_size);

    // The objective at a pose with s inside the config's scale limits.
    Evaluation evaluate(int32_t x, int32_t y, real s);

    Objective &objective() { return objective_; }
    // What is left of the workspace after carve(), for the optimiser.
    Arena &scratch() { return arena_; }
    const Problem &problem() const { return problem_; }

private:
    static real problem_f(void *ctx, const real *x);
    static bool problem_equivalent(void *ctx, const real *a, const real *b);

    ImageView scene_;
    ImageView tmpl_;
    uint32_t cache_slots_;
    Arena arena_;
    FootprintCache cache_;
    Objective objective_;
    Problem problem_;
};

}  // namespace evoreg

#endif
