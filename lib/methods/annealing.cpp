// Simulated annealing: the simplex engine (nelder_mead.h) with amebsa's
// thermal fluctuations, geometric cooling and restarts.
//
// Temperature: T = t_start * V * t_end^(used / budget), V the problem's
// value scale (for registration, twice the template's pixel variance: a
// scale free of the outside-pixel penalty, whose 1000 per pixel would make
// the spread of raw values useless as a unit).
// Restart: when the simplex has converged (as the simplex method defines
// it) or its rounded vertices and values have not changed for
// stall_iterations iterations, a new random simplex: its base is uniform in
// the box (FRESH) or the best point so far (KEEP_BEST), its steps uniform in
// [0.5, 1] x initial_step of each axis' range (at least 1 on discrete axes),
// each in a random direction.
#include "../optim/nelder_mead.h"
#include "../optim/method_spec.h"
#include "../optim/settings.h"

namespace evoreg {

namespace {

bool random_start(Run &run, NelderMead &nm, const evoreg_annealing_config &cfg, bool keep_best) {
    const Problem &p = run.problem();
    real base[kMaxDim], step[kMaxDim];
    for (int d = 0; d < p.dim; ++d) {
        base[d] = keep_best ? run.best_x()[d] : run.rng().between(p.lower[d], p.upper[d]);
        real s = (p.upper[d] - p.lower[d]) * real_from_api(cfg.initial_step) *
                 run.rng().between(real(0.5), real(1));
        if (p.discrete[d] && s < real(1)) s = real(1);
        step[d] = run.rng().below(2) ? s : -s;
    }
    return nm.start(base, step);
}

}  // namespace

static evoreg_status annealing(Run &run, const MethodSettings &settings, Arena &) {
    const Problem &p = run.problem();
    const evoreg_annealing_config &cfg = settings.annealing;
    real tolerance[kMaxDim];
    axis_tolerances(p, real(1), real_from_api(settings.simplex.tolerance_s), tolerance);
    const value t0 = value_times(p.value_scale, real_from_api(cfg.t_start));
    const real log_end = real_log(real_from_api(cfg.t_end));

    NelderMead nm(run);
    if (!random_start(run, nm, cfg, false)) return EVOREG_OK;
    for (;;) {
        const value t = value_times(t0, real_exp(log_end * real_ratio(run.used(), run.budget())));
        if (!nm.iterate(t)) return EVOREG_OK;  // stop: BUDGET or CALLBACK
        if (nm.converged(tolerance) || nm.unchanged_iterations() >= cfg.stall_iterations) {
            ++run.restarts;
            if (!random_start(run, nm, cfg, cfg.restart == EVOREG_RESTART_KEEP_BEST)) return EVOREG_OK;
        }
    }
}


namespace {

evoreg_status check_annealing(const evoreg_config &c, const ImageSizes &) {
    const evoreg_annealing_config &a = c.annealing;
    const int32_t restart = enum_value(a.restart);
    // Its numbers are the table's (EVOREG_CONFIG_LIMITS). It converges as
    // the simplex does: the simplex's tolerance_s, whose row is the
    // simplex's.
    if (!api_positive_to(c.simplex.tolerance_s, real(30000)) ||
        (restart != EVOREG_RESTART_FRESH && restart != EVOREG_RESTART_KEEP_BEST))
        return EVOREG_ERR_CONFIG;
    return EVOREG_OK;
}

size_t annealing_scratch(const evoreg_config &, const ImageSizes &) { return 0; }

void annealing_defaults(evoreg_config *c, const ImageSizes &) {
    c->annealing.t_start = real_to_api(real(1.0 / 2048));  // exact in Q16.16 too
    c->annealing.t_end = real_to_api(real(1.0 / 1024));
    c->annealing.stall_iterations = 10;
    c->annealing.restart = EVOREG_RESTART_FRESH;
    c->annealing.initial_step = real_to_api(real(0.2));
    // The one setting it reads from another method's: the simplex's
    // tolerance_s, at the simplex's default (simplex.cpp), for a set with
    // annealing but not the simplex.
    c->simplex.tolerance_s = real_to_api(real(0.002));
}

// Twice the variance of the template's pixels (those its mask counts): the
// expected SSD between two unrelated patches of its contrast, annealing's
// unit of temperature. A mask counts some pixel (validated).
value twice_variance(const ImageView &t, const ImageView *mask) {
    uint64_t sum = 0, squares = 0, n = 0;
    for (int32_t j = 0; j < t.height; ++j)
        for (int32_t i = 0; i < t.width; ++i) {
            if (kMaskBuilt && mask != nullptr && mask->row(j)[i] == 0) continue;
            const uint32_t v = t.row(j)[i];
            sum += v;
            squares += v * v;
            ++n;
        }
    const real mean = real_ratio(sum, n);  // <= 255
    const value v = value_ratio(squares, n) - value_times(value_from_real(mean), mean);
    return v > value(0) ? v + v : value(1);  // a flat template: any unit
}

}  // namespace

const MethodSpec kAnnealingSpec = {
    .run = annealing,
    .check = check_annealing,
    .scratch_bytes = annealing_scratch,
    .defaults = annealing_defaults,
    .preprocessings = kNoneOrPyramid,
    .pyramid = PyramidUse::kWhenAsked,
    .streams = true,
    .turns = true,
    .random = true,
    .near_starts = narrow_near_best_start,
    .value_scale = twice_variance,
};

}  // namespace evoreg
