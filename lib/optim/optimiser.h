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

#include "../../include/evoreg.h"
#include "../common/image_view.h"
#include "../common/numeric.h"
#include "../common/objective_set.h"
#include "../common/rng.h"
#include "../common/workspace.h"

namespace evoreg {

// x, y, s and the angle, in every build: a library built without rotation
// (EVOREG_ROTATION 0) lays out its structs as the one with it, so that the
// objects compiled either way link together (port/port.mk's one-method
// firmware), and only leaves the angle's code out.
constexpr int kMaxDim = 4;
constexpr int kAngle = 3;

// Problem::unit, an axis's own step for each axis. Only the angle has one:
// a build without rotation reads none (kRotationBuilt guards each reader)
// and leaves them unset, so that the problems it makes carry no stores of
// them; with rotation they start at 0.
struct AxisUnits {
    real of[kMaxDim];
    AxisUnits() {
        if constexpr (kRotationBuilt)
            for (real &u : of) u = real(0);
    }
    real &operator[](int d) { return of[d]; }
    const real &operator[](int d) const { return of[d]; }
};

// The images behind a registration Problem, for the methods that search
// them directly (the exact exhaustive's lower bound, the pyramid search).
// Coordinates are the Problem's: x, y, s.
struct ImageProblem {
    ImageView scene, tmpl;
    const ErrorTerms *terms;  // the objective's (penalty, which objective)
    // The template resampled to fw x fh by the objective's rule (rows fw
    // apart), valid until the next call; fw x fh within the footprint at
    // the upper scale bound.
    const uint8_t *(*resampled)(void *ctx, int32_t fw, int32_t fh);
    void *ctx;
    // When a pyramid search ran: a scale for every footprint size between
    // the scale limits, ascending (NULL otherwise).
    const real *scales;
    uint32_t scale_count;
    // The template's mask when terms->masked() (nullptr else): resampled()
    // gives each footprint's mask after its pixels.
    const ImageView *mask;
};

// Problem::around, unset and unread without rotation (as AxisUnits): a
// build without it makes problems that carry no store of it.
struct NineFn {
    bool (*fn)(void *ctx, const real *x, value *out);
    NineFn() {
        if constexpr (kRotationBuilt) fn = nullptr;
    }
};

struct Problem {
    int dim;                      // 1..kMaxDim
    real lower[kMaxDim];          // inclusive box; integers where discrete
    real upper[kMaxDim];
    bool discrete[kMaxDim];       // rounded to the nearest integer
    // A continuous axis's own step (the angle's: the turn that moves the
    // footprint's rim a pixel), which the methods scale their steps and
    // tolerances by; 0 (the scale's): steps in proportion to the
    // coordinate, tolerances as the method's settings give them (unset and
    // unread without rotation: AxisUnits).
    AxisUnits unit;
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
    // Optional: the pixel comparisons f costs at a snapped point, charged
    // against the run's pixel budget (NULL: f costs none).
    uint64_t (*cost)(void *ctx, const real *x) = nullptr;
    // Optional: the images, for a registration (NULL otherwise).
    const ImageProblem *images = nullptr;
    // Optional (with rotation): f at the nine points around x a unit apart
    // on the first two (discrete) axes, in rows (x[0] - 1 .. x[0] + 1, then
    // x[1] - 1 .. x[1] + 1), the other coordinates x's, into out[9]: the
    // values f gives, at less than nine times its cost; false where it
    // cannot (then f at each). Run::evaluate_around() reads it.
    NineFn around;
    // Optional: starting points found by a pre-processing stage, best
    // first, point i at starts[i * kMaxDim]; already evaluated.
    const real *starts = nullptr;
    uint32_t start_count = 0;
};

// Called after each budgeted evaluation, and before work that would take
// the run more than 2^16 pixel comparisons past the previous call; true
// asks the run to stop.
typedef bool (*ProgressFn)(void *ctx, uint32_t used, value best_f, const real *best_x);

class Run {
public:
    // pixel_budget: most pixel comparisons over the whole run (0: no limit).
    Run(const Problem &problem, uint32_t budget, uint64_t seed, uint64_t pixel_budget = 0);

    void set_progress(ProgressFn fn, void *ctx) {
        progress_ = fn;
        progress_ctx_ = ctx;
    }

    // Snap x into the problem's box and evaluate it there. Returns false,
    // evaluating nothing, once the budget is spent (stop = BUDGET) or the
    // progress callback has asked to stop (stop = CALLBACK).
    bool evaluate(const real *x, value *fx);
    // evaluate(), except that x also becomes the best point when its value
    // equals the best's: for a method that has proved x first among equal
    // values in its own order (the exact exhaustive's walk order).
    bool evaluate_preferred(const real *x, value *fx) { return evaluate(x, fx, true); }
    // evaluate() at the nine points around x (Problem::around's, in its
    // order) but those whose bit is set in skip (bit k: point k), into
    // out[k] (out holds nine; a skipped one's may be written too): the
    // same values, bests and counts as those calls of
    // evaluate() in that order, and false where one of them would be
    // (those before it made). At once, through Problem::around, where it
    // is set, all nine lie in the box, x's first two coordinates are
    // integers, the budgets hold them all and no progress callback is to
    // be called between them; else one by one.
    bool evaluate_around(const real *x, uint32_t skip, value *out);

    // Evaluate x on problem().coarse, outside the evaluation budget but
    // inside the pixel budget; false (nothing evaluated) once the run has
    // been stopped.
    bool evaluate_coarse(const real *x, value *fx);

    // Bounds the work outside evaluate() (charge(), evaluate_coarse()) to
    // `units`: its pixel comparisons and kChargeUnits a call, so that the
    // evaluation budget bounds it too (0: no bound; once passed, stop =
    // BUDGET).
    void set_coarse_allowance(uint64_t units) { coarse_allowance_ = units; }
    static constexpr uint64_t kChargeUnits = 128;

    // Work done outside evaluate(): `pixels` comparisons of a coarse search
    // or a bound. False, charging nothing, if they would pass the pixel
    // budget (stop = PIXEL_BUDGET) or the coarse allowance (stop = BUDGET),
    // or the run has been stopped; calls the progress callback at least
    // every 2^16 charged pixels.
    bool charge(uint64_t pixels);
    // Work outside evaluate() that compares no pixels (the pyramid search's
    // test of a size's template): `pixels` read and kChargeUnits, against
    // the coarse allowance alone (no pixel budget, no pixel counts, no
    // callback). False, charging nothing, if they would pass it (stop =
    // BUDGET) or the run has been stopped.
    bool charge_reads(uint64_t pixels);
    // Work after the search (the verdict's): against the pixel budget, and
    // at most twice the work the run did before it, so that a spent
    // evaluation budget still lets the result be checked but a short run
    // stays short. extra_room() is what is left of it.
    bool charge_extra(uint64_t pixels);
    uint64_t extra_room() const;
    // The callback asked to stop.
    bool cancelled() const { return cancelled_; }

    // x moved into the box, discrete coordinates rounded: the point that
    // evaluate() would evaluate.
    void snap(const real *x, real *out);
    // x moved into the box, in place (NaN lands on the lower bound).
    void clamp(real *x) const;

    // Shrinks the box to its intersection with [lower, upper] (discrete
    // bounds rounded inwards), so that a method searches a region found by
    // pre-processing; an empty intersection leaves the box unchanged.
    void narrow(const real *lower, const real *upper);
    // The pre-processing's starting points.
    void set_starts(const real *starts, uint32_t count) {
        problem_.starts = starts;
        problem_.start_count = count;
    }

    // A method's own end (CONVERGED, COMPLETE): the stop reason unless the
    // run was stopped first (the callback may ask after the last
    // evaluation a method makes; its stop stands).
    void finish(evoreg_stop reason) {
        if (!cancelled_) stop = reason;
    }

    // True once the budget is spent or the callback has asked to stop; then
    // stop says which.
    bool stopped() { return refuse(); }
    uint32_t used() const { return used_; }
    uint32_t budget() const { return budget_; }
    uint64_t coarse_used() const { return coarse_used_; }
    // Pixel comparisons so far: all of them, and those charged by charge()
    // or evaluate_coarse().
    uint64_t pixels() const { return pixels_; }
    uint64_t coarse_pixels() const { return coarse_pixels_; }
    // Counts coarse evaluations made through charge() (pyramid levels).
    void count_coarse(uint64_t n) { coarse_used_ += n; }
    const Problem &problem() const { return problem_; }
    Rng &rng() { return rng_; }

    const real *best_x() const { return best_x_; }
    value best_f() const { return best_f_; }
    // A snapped coordinate or a value reached its numeric limit (fixed build).
    bool saturated() const { return saturated_; }

    evoreg_stop stop = EVOREG_STOP_COMPLETE;
    uint32_t restarts = 0;

private:
    bool evaluate(const real *x, value *fx, bool take_ties);
    bool refuse();
    bool afford(uint64_t pixels);
    bool afford_coarse(uint64_t pixels);
    bool allowance_holds(uint64_t units);
    bool may_start(uint64_t pixels);
    void ask();
    static constexpr uint64_t kPollPixels = uint64_t(1) << 16;

    Problem problem_;  // a copy: narrow() may shrink its box
    uint32_t budget_;
    uint32_t used_ = 0;
    uint64_t coarse_used_ = 0;
    uint64_t pixel_budget_;
    uint64_t pixels_ = 0;
    uint64_t coarse_pixels_ = 0;
    uint64_t next_poll_ = 0;
    uint64_t coarse_allowance_ = 0;
    uint64_t coarse_units_ = 0;
    uint64_t extra_pixels_ = 0;
    bool cancelled_ = false;
    bool pixels_spent_ = false;
    bool coarse_spent_ = false;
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
// EVOREG_OK, or EVOREG_ERR_INTERNAL if an invariant failed (its scratch
// missing): never an OK with nothing done.
typedef evoreg_status (*Optimiser)(Run &run, const MethodSettings &settings, Arena &scratch);

// Per-axis tolerances: `on_discrete` on discrete axes, `on_continuous` on
// the others, and on an axis with a unit half the unit times on_discrete
// (the rim within half the discrete tolerance).
void axis_tolerances(const Problem &p, real on_discrete, real on_continuous, real *out);

}  // namespace evoreg

#endif
