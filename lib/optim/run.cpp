#include "method_spec.h"
#include "../common/invariant.h"
#include "settings.h"

namespace evoreg {

Run::Run(const Problem &problem, uint32_t budget, uint64_t seed, uint64_t pixel_budget)
    : problem_(problem), budget_(budget), pixel_budget_(pixel_budget), rng_(seed) {
    // Before any evaluation the "best" point is the box's lower corner.
    for (int d = 0; d < problem_.dim; ++d) best_x_[d] = problem_.lower[d];
}

void Run::clamp(real *x) const {
    for (int d = 0; d < problem_.dim; ++d) {
        // NaN compares false everywhere and lands on the lower bound.
        if (!(x[d] >= problem_.lower[d])) x[d] = problem_.lower[d];
        if (x[d] > problem_.upper[d]) x[d] = problem_.upper[d];
    }
}

void Run::narrow(const real *lower, const real *upper) {
    real lo[kMaxDim], hi[kMaxDim];
    for (int d = 0; d < problem_.dim; ++d) {
        lo[d] = lower[d] > problem_.lower[d] ? lower[d] : problem_.lower[d];
        hi[d] = upper[d] < problem_.upper[d] ? upper[d] : problem_.upper[d];
        if (problem_.discrete[d]) {
            const int32_t a = real_round(lo[d]), b = real_round(hi[d]);
            lo[d] = real_from_int(real_from_int(a) < lo[d] ? a + 1 : a);
            hi[d] = real_from_int(real_from_int(b) > hi[d] ? b - 1 : b);
        }
        if (hi[d] < lo[d]) return;
    }
    for (int d = 0; d < problem_.dim; ++d) problem_.lower[d] = lo[d], problem_.upper[d] = hi[d];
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
    // Only the angle has a unit: none is read in a build without rotation.
    for (int d = 0; d < p.dim; ++d)
        out[d] = p.discrete[d]                            ? on_discrete
                 : kRotationBuilt && p.unit[d] != real(0) ? p.unit[d] * on_discrete * real(0.5)
                                                          : on_continuous;
}

bool Run::refuse() {
    if (cancelled_) {
        stop = EVOREG_STOP_CALLBACK;
        return true;
    }
    if (pixels_spent_) {
        stop = EVOREG_STOP_PIXEL_BUDGET;
        return true;
    }
    if (used_ >= budget_ || coarse_spent_) {
        stop = EVOREG_STOP_BUDGET;
        return true;
    }
    return false;
}

// Once an evaluation would pass the pixel budget the run stops: later,
// smaller ones are refused too, so the stop is final.
bool Run::afford(uint64_t pixels) {
    if (pixel_budget_ != 0 && (pixels > pixel_budget_ || pixels_ > pixel_budget_ - pixels)) {
        pixels_spent_ = true;
        stop = EVOREG_STOP_PIXEL_BUDGET;
        return false;
    }
    pixels_ += pixels;
    return true;
}

// The coarse allowance, like the pixel budget, is final once passed. Each
// charge also counts kChargeUnits for its own cost: many tiny coarse
// evaluations (a grid at s_min, the exhaustive's seeds) cost more in calls
// than in pixels.
bool Run::afford_coarse(uint64_t pixels) {
    if (coarse_allowance_ != 0) {
        if (!allowance_holds(pixels)) return false;
        if (!afford(pixels)) return false;
        coarse_units_ += pixels + kChargeUnits;
        return true;
    }
    return afford(pixels);
}

// Whether `pixels` and a charge's kChargeUnits fit what is left of the
// coarse allowance (set); else it is spent, stop = BUDGET.
bool Run::allowance_holds(uint64_t pixels) {
    const uint64_t units = pixels + kChargeUnits;
    if (units < pixels || units > coarse_allowance_ || coarse_units_ > coarse_allowance_ - units) {
        coarse_spent_ = true;
        stop = EVOREG_STOP_BUDGET;
        return false;
    }
    return true;
}

uint64_t Run::extra_room() const {
    const uint64_t before = pixels_ - extra_pixels_;
    uint64_t room = (before > UINT64_MAX / 2 ? UINT64_MAX : 2 * before) - extra_pixels_;
    if (pixel_budget_ != 0 && pixel_budget_ - pixels_ < room) room = pixel_budget_ - pixels_;
    return room;
}

bool Run::charge_extra(uint64_t pixels) {
    if (pixels > extra_room() || !afford(pixels)) return false;
    extra_pixels_ += pixels;
    return true;
}

void Run::ask() {
    next_poll_ = pixels_ + kPollPixels;
    // Before the first evaluation there is no best point: report the worst.
    const value best = used_ == 0 ? value_worst() : best_f_;
    if (progress_(progress_ctx_, used_, best, best_x_)) {
        cancelled_ = true;
        stop = EVOREG_STOP_CALLBACK;
    }
}

// Work that would take the run past the next poll point asks first, so
// that a stop costs no more than kPollPixels (or one evaluation's) work.
bool Run::may_start(uint64_t pixels) {
    if (progress_ != nullptr && (pixels_ >= next_poll_ || pixels > next_poll_ - pixels_)) ask();
    return !cancelled_;
}

bool Run::charge(uint64_t pixels) {
    if (refuse() || !may_start(pixels) || !afford_coarse(pixels)) return false;
    coarse_pixels_ += pixels;
    return true;
}

bool Run::charge_reads(uint64_t pixels) {
    if (refuse()) return false;
    if (coarse_allowance_ == 0) return true;
    if (!allowance_holds(pixels)) return false;
    coarse_units_ += pixels + kChargeUnits;
    return true;
}

bool Run::evaluate(const real *x, value *fx) { return evaluate(x, fx, false); }

bool Run::evaluate(const real *x, value *fx, bool take_ties) {
    if (refuse()) return false;
    real p[kMaxDim];
    snap(x, p);
    const uint64_t cost = problem_.cost != nullptr ? problem_.cost(problem_.ctx, p) : 0;
    if (!may_start(cost) || !afford(cost)) return false;
    EVOREG_ASSERT(pixel_budget_ == 0 || pixels_ <= pixel_budget_);
    const value f = problem_.f(problem_.ctx, p);
    if (value_saturated(f)) saturated_ = true;
    // Strictly better only: the first of equal points stays best (unless
    // the caller has proved this one first).
    if (used_ == 0 || f < best_f_ || (take_ties && f == best_f_)) {
        best_f_ = f;
        for (int d = 0; d < problem_.dim; ++d) best_x_[d] = p[d];
    }
    ++used_;
    *fx = f;
    if (progress_ != nullptr) ask();
    return true;
}

bool Run::evaluate_around(const real *x, uint32_t skip, value *out) {
    uint32_t count = 0;
    for (int32_t k = 0; k < 9; ++k) count += (skip >> k & 1u) == 0;
    const auto inside = [&](int d) {
        return real_from_int(real_round(x[d])) == x[d] && x[d] - real(1) >= problem_.lower[d] &&
               x[d] + real(1) <= problem_.upper[d];
    };
    if (kRotationBuilt && problem_.around.fn != nullptr && progress_ == nullptr && count > 0 && !refuse() &&
        count <= budget_ - used_ && inside(0) && inside(1)) {
        real p[kMaxDim];
        snap(x, p);
        const uint64_t cost = problem_.cost != nullptr ? count * problem_.cost(problem_.ctx, p) : 0;
        // All nine into out (the skipped ones too: out holds nine).
        const bool fits = pixel_budget_ == 0 || (cost <= pixel_budget_ && pixels_ <= pixel_budget_ - cost);
        if (fits && problem_.around.fn(problem_.ctx, p, out)) {
            pixels_ += cost;
            for (int32_t k = 0; k < 9; ++k) {
                if (skip >> k & 1u) continue;
                const value f = out[k];
                if (value_saturated(f)) saturated_ = true;
                if (used_ == 0 || f < best_f_) {
                    best_f_ = f;
                    for (int d = 0; d < problem_.dim; ++d) best_x_[d] = p[d];
                    best_x_[0] = p[0] + real_from_int(k % 3 - 1), best_x_[1] = p[1] + real_from_int(k / 3 - 1);
                }
                ++used_;
            }
            return true;
        }
    }
    for (int32_t k = 0; k < 9; ++k) {
        if (skip >> k & 1u) continue;
        real q[kMaxDim];
        for (int d = 0; d < problem_.dim; ++d) q[d] = x[d];
        q[0] = x[0] + real_from_int(k % 3 - 1), q[1] = x[1] + real_from_int(k / 3 - 1);
        if (!evaluate(q, &out[k])) return false;
    }
    return true;
}

bool Run::evaluate_coarse(const real *x, value *fx) {
    if (cancelled_ || pixels_spent_ || coarse_spent_ || problem_.coarse == nullptr) return false;
    real p[kMaxDim];
    snap(x, p);
    const uint64_t c =
        problem_.coarse->cost != nullptr ? problem_.coarse->cost(problem_.coarse->ctx, p) : 0;
    if (!may_start(c) || !afford_coarse(c)) return false;
    coarse_pixels_ += c;
    *fx = problem_.coarse->f(problem_.coarse->ctx, p);
    ++coarse_used_;
    return true;
}

// The stochastic methods search a region around the best start: +-max(3,
// short side / 8) px and scales within 8%.
void narrow_near_best_start(Run &run, int32_t tmpl_w, int32_t tmpl_h) {
    const real *best = run.problem().starts;
    const Footprint f = footprint_of(tmpl_w, tmpl_h, best[2]);
    const int32_t short_side = f.w < f.h ? f.w : f.h;
    const real r = real_from_int(short_side / 8 > 3 ? short_side / 8 : 3);
    real lower[kMaxDim] = {best[0] - r, best[1] - r, best[2] * real(0.92)};
    real upper[kMaxDim] = {best[0] + r, best[1] + r, best[2] * real(1.08)};
    // With the angle: four of its units (the rim four pixels) either way.
    if (kRotationBuilt && run.problem().dim > kAngle) {
        const real a = run.problem().unit[kAngle] * real(4);
        lower[kAngle] = best[kAngle] - a, upper[kAngle] = best[kAngle] + a;
    }
    run.narrow(lower, upper);
}

// The one place that names every method: a method outside the build's set
// (EVOREG_METHODS) is not referenced, so --gc-sections drops it.
const MethodSpec *method_spec(const evoreg_method &method) {
#define EVOREG_SPEC_CASE_(m, spec)                      \
    case m:                                             \
        if constexpr (method_built(m)) return &(spec); \
        return nullptr;
    switch (enum_value(method)) {
        EVOREG_SPEC_CASE_(EVOREG_METHOD_EXHAUSTIVE, kExhaustiveSpec)
        EVOREG_SPEC_CASE_(EVOREG_METHOD_SIMPLEX, kSimplexSpec)
        EVOREG_SPEC_CASE_(EVOREG_METHOD_ANNEALING, kAnnealingSpec)
        EVOREG_SPEC_CASE_(EVOREG_METHOD_GENETIC, kGeneticSpec)
        EVOREG_SPEC_CASE_(EVOREG_METHOD_SWARM, kSwarmSpec)
        EVOREG_SPEC_CASE_(EVOREG_METHOD_AUTO, kAutoSpec)
    default: return nullptr;
    }
#undef EVOREG_SPEC_CASE_
}

Optimiser optimiser_for(const evoreg_method &method) {
    const MethodSpec *spec = method_spec(method);
    return spec == nullptr ? nullptr : spec->run;
}

const MethodSpec *prover_spec() {
    for (const evoreg_method m : kBuiltMethods) {
        const MethodSpec *spec = method_spec(m);
        if (spec != nullptr && spec->prove != nullptr) return spec;
    }
    return nullptr;
}

}  // namespace evoreg
