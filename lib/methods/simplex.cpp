// The simplex method: a pre-processing stage picks starting points, then
// Nelder-Mead (nelder_mead.h, at temperature 0) refines each in turn.
//
// Pre-processing: the problem's coarse approximation (for registration: the
// objective on scene and template box-filtered by preprocess_factor) over a
// grid with discrete axes every preprocess_factor units and continuous axes
// at preprocess_scales even steps. The best `starts` grid points are kept,
// no two within 2 grid steps of each other on every axis (a new point near
// kept ones replaces them only if it beats them all). Without a coarse
// approximation the grid evaluates the objective itself, within the budget.
//
// Refinement: from each start, best first, an initial simplex of one grid
// step per axis (at least 1 px on discrete axes), iterated until its
// vertices span less than 1 on discrete axes and tolerance_s on continuous
// ones, or their values agree (NelderMead::converged), or the budget is
// spent.
#include "../kernels/box_filter.h"
#include "../optim/grid.h"
#include "../optim/nelder_mead.h"
#include "../optim/method_spec.h"
#include "../optim/settings.h"

namespace evoreg {

namespace {

struct Start {
    real x[kMaxDim];
    value f;
};

class StartList {
public:
    StartList(int dim, uint32_t capacity, const real *separation)
        : dim_(dim), capacity_(capacity), separation_(separation) {}

    void offer(const real *x, value f) {
        // Kept points near x: x replaces them only if it beats every one.
        bool near_any = false;
        for (uint32_t i = 0; i < count_; ++i) {
            if (!near(items_[i].x, x)) continue;
            if (!(f < items_[i].f)) return;
            near_any = true;
        }
        if (near_any) {
            uint32_t kept = 0;
            for (uint32_t i = 0; i < count_; ++i)
                if (!near(items_[i].x, x)) items_[kept++] = items_[i];
            count_ = kept;
        }
        if (count_ == capacity_) {
            if (!(f < items_[count_ - 1].f)) return;
            --count_;
        }
        // Insert keeping the list sorted by f; equal values keep grid order.
        uint32_t at = count_;
        while (at > 0 && f < items_[at - 1].f) {
            items_[at] = items_[at - 1];
            --at;
        }
        for (int d = 0; d < dim_; ++d) items_[at].x[d] = x[d];
        items_[at].f = f;
        ++count_;
    }

    uint32_t size() const { return count_; }
    const Start &operator[](uint32_t i) const { return items_[i]; }

private:
    bool near(const real *a, const real *b) const {
        for (int d = 0; d < dim_; ++d)
            if (real_abs(a[d] - b[d]) > separation_[d]) return false;
        return true;
    }

    int dim_;
    uint32_t capacity_;
    const real *separation_;
    uint32_t count_ = 0;
    Start items_[EVOREG_MAX_STARTS];
};

}  // namespace

namespace {

// Nelder-Mead from each pre-processing start in turn, best first, with a
// simplex of 2 px, 2% of the scale (and two of the angle's units: the rim
// two pixels): the starts are already close.
void refine_starts(Run &run, const evoreg_simplex_config &cfg) {
    const Problem &p = run.problem();
    real tolerance[kMaxDim];
    axis_tolerances(p, real(1), real_from_api(cfg.tolerance_s), tolerance);
    NelderMead nm(run);
    const uint32_t n = p.start_count < cfg.starts ? p.start_count : cfg.starts;
    for (uint32_t s = 0; s < n; ++s) {
        const real *x = p.starts + s * kMaxDim;
        real step[kMaxDim];
        for (int d = 0; d < p.dim; ++d)
            step[d] = p.discrete[d]                            ? real(2)
                      : kRotationBuilt && p.unit[d] != real(0) ? real(2) * p.unit[d]
                                                               : x[d] * real(0.02);
        if (s > 0) ++run.restarts;
        if (!nm.start(x, step)) return;
        while (!nm.converged(tolerance))
            if (!nm.iterate(value(0))) return;
    }
    run.finish(EVOREG_STOP_CONVERGED);
}

}  // namespace

static evoreg_status simplex(Run &run, const MethodSettings &settings, Arena &) {
    const Problem &p = run.problem();
    const evoreg_simplex_config &cfg = settings.simplex;
    if (p.start_count > 0) {
        refine_starts(run, cfg);
        return EVOREG_OK;
    }

    Grid grid(p.dim);
    for (int d = 0; d < p.dim; ++d) {
        if (p.discrete[d])
            grid.set_by_step(d, p.lower[d], real_from_int(cfg.preprocess_factor), p.upper[d]);
        else
            grid.set_by_count(d, p.lower[d], p.upper[d], cfg.preprocess_scales);
    }
    real step[kMaxDim], separation[kMaxDim], tolerance[kMaxDim];
    for (int d = 0; d < p.dim; ++d) {
        const bool single = grid.count(d) == 1;
        step[d] = single ? (p.upper[d] - p.lower[d]) * real(0.1) : grid.step(d);
        if (p.discrete[d] && step[d] < real(1)) step[d] = real(1);
        separation[d] = real(2) * grid.step(d);
    }
    axis_tolerances(p, real(1), real_from_api(cfg.tolerance_s), tolerance);

    StartList starts(p.dim, cfg.starts, separation);
    real x[kMaxDim];
    value fx;
    for (int moved = 0; moved < p.dim; moved = grid.advance()) {
        grid.point(x);
        const bool ok = p.coarse != nullptr ? run.evaluate_coarse(x, &fx) : run.evaluate(x, &fx);
        if (!ok) {
            run.stopped();  // sets stop
            return EVOREG_OK;
        }
        starts.offer(x, fx);
    }

    NelderMead nm(run);
    for (uint32_t s = 0; s < starts.size(); ++s) {
        if (s > 0) ++run.restarts;
        if (!nm.start(starts[s].x, step)) return EVOREG_OK;
        while (!nm.converged(tolerance))
            if (!nm.iterate(value(0))) return EVOREG_OK;
    }
    run.finish(EVOREG_STOP_CONVERGED);
    return EVOREG_OK;
}

namespace {

evoreg_status check_simplex(const evoreg_config &c, const ImageSizes &z) {
    const evoreg_simplex_config &sx = c.simplex;
    // The grid's settings whatever the pre-processing: without the coarse
    // images (NONE, or a pyramid stopped before its starts) the simplex
    // walks the same grid on the objective itself. Their numbers are the
    // table's (EVOREG_CONFIG_LIMITS); its bound of preprocess_factor by the
    // images' sides, with the grid, is not.
    if (!uses_grid(c)) return EVOREG_OK;
    const int32_t f = int32_t(sx.preprocess_factor);
    // Every reduced image keeps at least one pixel.
    if (z.tmpl_w < f || z.tmpl_h < f || z.scene_w < f || z.scene_h < f) return EVOREG_ERR_CONFIG;
    return EVOREG_OK;
}

// The grid's images are the pre-processing's (Geometry::preprocess_bytes).
size_t simplex_scratch(const evoreg_config &, const ImageSizes &) { return 0; }

void simplex_defaults(evoreg_config *c, const ImageSizes &z) {
    const int32_t factor = (z.tmpl_w < z.tmpl_h ? z.tmpl_w : z.tmpl_h) / 16;
    c->simplex.preprocess_factor = uint32_t(factor < 1 ? 1 : (factor > 4 ? 4 : factor));
    c->simplex.preprocess_scales = 14;
    c->simplex.starts = 4;
    c->simplex.tolerance_s = real_to_api(real(0.002));
}

// The grid's reduced images: scene and template box-filtered by `factor`.
bool simplex_grid_images(Arena &arena, const ImageView &scene, const ImageView &tmpl, int32_t f,
                         ImageView *scene_out, ImageView *tmpl_out) {
    const ImageView s{nullptr, scene.width / f, scene.height / f, size_t(scene.width / f)};
    const ImageView t{nullptr, tmpl.width / f, tmpl.height / f, size_t(tmpl.width / f)};
    uint8_t *sp = arena.take_array<uint8_t>(size_t(s.width) * size_t(s.height));
    uint8_t *tp = arena.take_array<uint8_t>(size_t(t.width) * size_t(t.height));
    if (sp == nullptr || tp == nullptr) return false;
    box_filter(scene, f, sp);
    box_filter(tmpl, f, tp);
    *scene_out = ImageView{sp, s.width, s.height, s.stride};
    *tmpl_out = ImageView{tp, t.width, t.height, t.stride};
    return true;
}

}  // namespace

// The one method with the grid pre-processing.
const MethodSpec kSimplexSpec = {
    .run = simplex,
    .check = check_simplex,
    .scratch_bytes = simplex_scratch,
    .defaults = simplex_defaults,
    .preprocessings = kNoneOrPyramid | preprocessing_bit(EVOREG_PREPROCESS_GRID),
    .pyramid = PyramidUse::kWhenAsked,
    .streams = true,
    .turns = true,
    .grid_images = simplex_grid_images,
};

}  // namespace evoreg
