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
#include "../common/rng.h"
#include "../common/workspace.h"

namespace evoreg {

constexpr int kMaxDim = 3;

// The images behind a registration Problem, for the methods that search
// them directly (the exact exhaustive's lower bound, the pyramid search).
// Coordinates are the Problem's: x, y, s.
struct ImageProblem {
    ImageView scene, tmpl;
    real penalty;
    // The template resampled to fw x fh by the objective's rule (rows fw
    // apart), valid until the next call; fw x fh within the footprint at
    // the upper scale bound.
    const uint8_t *(*resampled)(void *ctx, int32_t fw, int32_t fh);
    void *ctx;
    // When a pyramid search ran: a scale for every footprint size between
    // the scale limits, ascending (NULL otherwise).
    const real *scales;
    uint32_t scale_count;
};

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
    // Optional: the pixel comparisons f costs at a snapped point, charged
    // against the run's pixel budget (NULL: f costs none).
    uint64_t (*cost)(void *ctx, const real *x) = nullptr;
    // Optional: the images, for a registration (NULL otherwise).
    const ImageProblem *images = nullptr;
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

evoreg_status exhaustive(Run &run, const MethodSettings &settings, Arena &scratch);
evoreg_status simplex(Run &run, const MethodSettings &settings, Arena &scratch);
evoreg_status annealing(Run &run, const MethodSettings &settings, Arena &scratch);
evoreg_status genetic(Run &run, const MethodSettings &settings, Arena &scratch);
evoreg_status swarm(Run &run, const MethodSettings &settings, Arena &scratch);
// The auto method: the pyramid search and the polish are all its work.
evoreg_status automatic(Run &run, const MethodSettings &settings, Arena &scratch);

// Polishes the first few of `count` starts (already evaluated, values[i]
// their errors, best first) into local minima over positions and footprint
// sizes, in place, and sorts them best first again; needs problem().images
// with its scales (else it does nothing). False if the run stopped.
bool polish_starts(Run &run, real *starts, value *values, uint32_t count);

// The image sizes that a method's settings are checked and sized against.
struct ImageSizes {
    int32_t scene_w, scene_h, tmpl_w, tmpl_h;
    int32_t fw_max, fh_max;  // the footprint at s_max
};

// How a method uses the pyramid search: never, when cfg.preprocess asks
// for it, or always.
enum class PyramidUse : uint8_t { kNever, kWhenAsked, kAlways };

// One method in one place: its file defines its run function, the check of
// its own settings (EVOREG_OK or EVOREG_ERR_CONFIG), the scratch it takes
// from the arena besides the pre-processing's, and the defaults of its
// settings, side by side, and says all that the rest of the library asks
// of a method: no file but the registry (method_spec()) names one. Each
// reads only its own part of the config (and the budget, where the
// method's sizes follow it). The ranges of its numbers are the header's
// table (EVOREG_CONFIG_LIMITS), checked before `check`, which keeps what
// the table cannot say. The optional parts are functions, NULL when the
// method has none, so that what only one method needs is referenced by its
// spec alone and leaves a firmware without it (method_built()).
struct MethodSpec {
    Optimiser run;
    evoreg_status (*check)(const evoreg_config &cfg, const ImageSizes &sizes);
    size_t (*scratch_bytes)(const evoreg_config &cfg, const ImageSizes &sizes);
    void (*defaults)(evoreg_config *cfg, const ImageSizes &sizes);
    // The pre-processings it accepts, bit 1 << EVOREG_PREPROCESS_*; none
    // (0): it does not read cfg.preprocess, and any value is ignored.
    uint8_t preprocessings = 0;
    PyramidUse pyramid = PyramidUse::kNever;
    // Whether its workspace may shrink under cfg.workspace_limit, streaming
    // footprints and pyramid levels (workspace_plan.h); else it takes its
    // whole size or nothing.
    bool streams = false;
    // Whether it draws random numbers (run.rng()), so that the seed changes
    // its run: the library asks nothing of it, evoreg_method_info() tells.
    bool random = false;
    // After the pre-processing's starts: shrinks the run's box to the
    // region it searches around the best (NULL: the whole box).
    void (*near_starts)(Run &run, int32_t tmpl_w, int32_t tmpl_h) = nullptr;
    // Problem::value_scale for a registration's template (NULL: 1).
    value (*value_scale)(const ImageView &tmpl) = nullptr;
    // Whether its own run proved its answer the exact minimum (NULL: it
    // proves nothing, and cfg.certify asks the prover for the proof).
    bool (*certified)(const Run &run, const evoreg_config &cfg) = nullptr;
    // The prover (the exhaustive's walk): proves the run's best the exact
    // minimum of run.problem().images, or finds the minimum; its scratch
    // is scratch_bytes(). False if the proof stopped (the run's stop).
    bool (*prove)(Run &run, Arena &scratch) = nullptr;
    // The simplex's grid images: scene and template box-filtered by
    // `factor`, taken from the arena (NULL: no grid; then preprocessings
    // lacks EVOREG_PREPROCESS_GRID). False if they do not fit.
    bool (*grid_images)(Arena &arena, const ImageView &scene, const ImageView &tmpl,
                        int32_t factor, ImageView *scene_out, ImageView *tmpl_out) = nullptr;

    bool reads_preprocess() const { return preprocessings != 0; }
};

constexpr uint8_t preprocessing_bit(int32_t p) { return uint8_t(1u << p); }
// What the methods that read cfg.preprocess accept but the simplex: none,
// or the pyramid.
constexpr uint8_t kNoneOrPyramid =
    preprocessing_bit(EVOREG_PREPROCESS_NONE) | preprocessing_bit(EVOREG_PREPROCESS_PYRAMID);

extern const MethodSpec kExhaustiveSpec, kSimplexSpec, kAnnealingSpec, kGeneticSpec, kSwarmSpec,
    kAutoSpec;

// The methods this build of the library holds (evoreg.h, "Link what you
// use"): EVOREG_METHODS, a comma-separated list of evoreg_method constants
// given when the library is compiled, or every method. Only method_spec()
// names a method's spec, so a method outside the set, and all it alone
// calls, is left out of a firmware linked with --gc-sections. The port's
// build (port/port.mk) recompiles, per method set, the library sources that
// name EVOREG_METHODS, method_built or default_method.
#ifdef EVOREG_METHODS
inline constexpr evoreg_method kBuiltMethods[] = {EVOREG_METHODS};
#else
#define EVOREG_METHOD_BUILT_(name, number, text) name,
inline constexpr evoreg_method kBuiltMethods[] = {EVOREG_METHOD_LIST(EVOREG_METHOD_BUILT_)};
#undef EVOREG_METHOD_BUILT_
#endif

consteval bool method_built(int32_t method) {
    for (const evoreg_method m : kBuiltMethods)
        if (int32_t(m) == method) return true;
    return false;
}

// Every method built runs the pyramid search (auto alone): a registration
// then always has the pyramid's size table.
consteval bool only_pyramid_methods() {
    for (const evoreg_method m : kBuiltMethods)
        if (m != EVOREG_METHOD_AUTO) return false;
    return true;
}

// Whether a method that reads the grid pre-processing is built (the
// simplex alone): without one, a firmware leaves out the grid's images and
// the coarse twin of the problem.
consteval bool grid_method_built() { return method_built(EVOREG_METHOD_SIMPLEX); }

consteval bool built_methods_known() {
    for (const evoreg_method m : kBuiltMethods)
        if (int32_t(m) < 0 || int32_t(m) >= EVOREG_METHOD_COUNT_) return false;
    return true;
}
static_assert(built_methods_known(), "EVOREG_METHODS lists evoreg_method constants only");

// evoreg_config_init()'s method: auto if built, else the lowest-numbered
// method built.
consteval evoreg_method default_method() {
    if (method_built(EVOREG_METHOD_AUTO)) return EVOREG_METHOD_AUTO;
    for (int32_t m = 0;; ++m)
        if (method_built(m)) return static_cast<evoreg_method>(m);
}

// The method's spec, or NULL if the method is unknown or not in this
// build's set (any int is read safely).
const MethodSpec *method_spec(const evoreg_method &method);

// The optimiser of a method, or NULL if the method is unknown.
Optimiser optimiser_for(const evoreg_method &method);

// The spec of a built method that proves another's result (MethodSpec::
// prove), or NULL if the build has none.
const MethodSpec *prover_spec();

// The region the stochastic methods search around the pre-processing's
// best start (their MethodSpec::near_starts): +-max(3, short side / 8) px
// and scales within 8%.
void narrow_near_best_start(Run &run, int32_t tmpl_w, int32_t tmpl_h);

// Sets a swarm preset's coefficients; false if the preset is unknown.
bool swarm_apply_preset(evoreg_swarm_config *swarm, evoreg_swarm_preset preset);

// The genetic algorithm's population size P for these settings.
uint32_t genetic_population(const MethodSettings &settings);

// Per-axis tolerances: `on_discrete` on discrete axes, `on_continuous` on
// the others.
void axis_tolerances(const Problem &p, real on_discrete, real on_continuous, real *out);

}  // namespace evoreg

#endif
