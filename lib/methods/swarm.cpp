// Particle swarm optimisation (Kennedy and Eberhart 1995) with a ring
// ("social") neighbourhood: particle i is drawn to its own best point and to
// the best of particles i-K..i+K (indices modulo the swarm size). Updates are
// synchronous: the neighbourhood bests of an iteration are chosen before any
// particle moves. evoreg.h documents the initialisation, the walls and the
// convergence test; the presets are set by evoreg_swarm_set_preset().
#include "swarm.h"

#include "../optim/method_spec.h"
#include "../optim/settings.h"

namespace evoreg {

namespace {

struct Particle {
    real x[kMaxDim];
    real v[kMaxDim];
    real best_x[kMaxDim];
    value best_f;
    uint32_t guide;  // index of the neighbourhood's best, this iteration
};

}  // namespace

static evoreg_status swarm(Run &run, const MethodSettings &settings, Arena &scratch) {
    const Problem &p = run.problem();
    const evoreg_swarm_config &cfg = settings.swarm;
    const uint32_t n = cfg.size;
    Particle *s = scratch.take_array<Particle>(n);
    if (s == nullptr) return EVOREG_ERR_INTERNAL;  // evoreg_workspace_size counted it

    real range[kMaxDim], tolerance[kMaxDim];
    for (int d = 0; d < p.dim; ++d) range[d] = p.upper[d] - p.lower[d];
    axis_tolerances(p, real(0.5), real_from_api(cfg.tolerance_s), tolerance);
    for (uint32_t i = 0; i < n; ++i) {
        for (int d = 0; d < p.dim; ++d) {
            s[i].x[d] = run.rng().between(p.lower[d], p.upper[d]);
            const real vmax = real_from_api(cfg.initial_velocity) * range[d];
            s[i].v[d] = run.rng().between(-vmax, vmax);
            s[i].best_x[d] = s[i].x[d];
        }
        if (!run.evaluate(s[i].x, &s[i].best_f)) return EVOREG_OK;
    }

    const uint32_t k = cfg.neighbours;
    const real inertia = real_from_api(cfg.inertia);
    const real c_personal = real_from_api(cfg.c_personal);
    const real c_neighbour = real_from_api(cfg.c_neighbour);
    for (;;) {
        for (uint32_t i = 0; i < n; ++i) {
            // Scan i-K..i+K in order; the first of equal bests wins.
            uint32_t guide = (i + n - k % n) % n;
            for (uint32_t j = 1; j <= 2 * k; ++j) {
                const uint32_t c = (i + n - k % n + j) % n;
                if (s[c].best_f < s[guide].best_f) guide = c;
            }
            s[i].guide = guide;
        }
        bool moving = false;
        for (uint32_t i = 0; i < n; ++i) {
            Particle &q = s[i];
            const real *g = s[q.guide].best_x;
            for (int d = 0; d < p.dim; ++d) {
                const real r1 = cfg.random_factors ? run.rng().unit() : real(1);
                const real r2 = cfg.random_factors ? run.rng().unit() : real(1);
                real v = inertia * q.v[d] + c_personal * r1 * (q.best_x[d] - q.x[d]) +
                         c_neighbour * r2 * (g[d] - q.x[d]);
                if (v > range[d]) v = range[d];
                if (v < -range[d]) v = -range[d];
                real x = q.x[d] + v;
                if (x < p.lower[d]) x = p.lower[d], v = real(0);
                if (x > p.upper[d]) x = p.upper[d], v = real(0);
                q.x[d] = x;
                q.v[d] = v;
                moving = moving || real_abs(v) >= tolerance[d];
            }
            value f;
            if (!run.evaluate(q.x, &f)) return EVOREG_OK;  // stop: BUDGET or CALLBACK
            if (f < q.best_f) {
                q.best_f = f;
                for (int d = 0; d < p.dim; ++d) q.best_x[d] = q.x[d];
            }
        }
        if (!moving) {
            run.finish(EVOREG_STOP_CONVERGED);
            return EVOREG_OK;
        }
    }
}


bool swarm_apply_preset(evoreg_swarm_config *swarm, evoreg_swarm_preset preset) {
    switch (enum_value(preset)) {
    case EVOREG_SWARM_PAPER:
        swarm->inertia = real_to_api(real(0.99));
        swarm->c_personal = swarm->c_neighbour = real_to_api(real(0.01));
        swarm->random_factors = 0;
        return true;
    case EVOREG_SWARM_CONSTRICTION:
        swarm->inertia = real_to_api(real(0.7298));
        swarm->c_personal = swarm->c_neighbour = real_to_api(real(1.49618));
        swarm->random_factors = 1;
        return true;
    default: return false;
    }
}

namespace {

evoreg_status check_swarm(const evoreg_config &c, const ImageSizes &) {
    // Its numbers are all the table's (EVOREG_CONFIG_LIMITS).
    (void)c;
    return EVOREG_OK;
}

// The header's per-agent bytes cover a particle (one array, so the
// rounding is the macro's own).
static_assert(sizeof(Particle) <= EVOREG_AGENT_BYTES_, "EVOREG_AGENT_BYTES_ is too small for swarm");

size_t swarm_scratch(const evoreg_config &c, const ImageSizes &) {
    return EVOREG_POPULATION_BYTES(c.swarm.size);
}

void swarm_defaults(evoreg_config *c, const ImageSizes &) {
    c->swarm.size = 20;
    c->swarm.neighbours = 3;
    c->swarm.initial_velocity = real_to_api(real(0.1));
    c->swarm.tolerance_s = real_to_api(real(0.002));
    swarm_apply_preset(&c->swarm, EVOREG_SWARM_PAPER);
}

}  // namespace

const MethodSpec kSwarmSpec = {
    .run = swarm,
    .check = check_swarm,
    .scratch_bytes = swarm_scratch,
    .defaults = swarm_defaults,
    .preprocessings = kNoneOrPyramid,
    .pyramid = PyramidUse::kWhenAsked,
    .streams = true,
    .turns = true,
    .random = true,
    .near_starts = narrow_near_best_start,
};

}  // namespace evoreg
