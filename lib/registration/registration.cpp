#include "registration.h"

#include "../kernels/box_filter.h"
#include "../optim/descent.h"
#include "../objective/verdict.h"
#include "../methods/polish.h"

namespace evoreg {

namespace {

ImageView view_of(const evoreg_image &image) {
    return ImageView{image.pixels, image.width, image.height, image.stride};
}

}  // namespace

static_assert(sizeof(Registration) <= EVOREG_STATE_BYTES &&
                  EVOREG_STATE_BYTES - sizeof(Registration) < 64,
              "EVOREG_STATE_BYTES (evoreg.h) no longer bounds the Registration tightly");
static_assert(__has_trivial_destructor(Registration), "placed, never destroyed");

evoreg_status Registration::place(const evoreg_image &scene, const evoreg_image &tmpl,
                                  const evoreg_config &cfg, const Geometry &g, void *workspace,
                                  size_t workspace_size, bool for_run, Registration **out) {
    if (workspace == nullptr) return EVOREG_ERR_NULL;
    // A workspace the run writes while it reads the images would change
    // them under it: refused by address range (its whole size), before
    // anything is written.
    const ImageView s = view_of(scene), t = view_of(tmpl);
    if (bytes_overlap(workspace, workspace_size, s.pixels, s.span()) ||
        bytes_overlap(workspace, workspace_size, t.pixels, t.span()))
        return EVOREG_ERR_OVERLAP;
    // The same size is required whether or not the method's part is used.
    if (workspace_size < g.workspace_bytes) return EVOREG_ERR_WORKSPACE;
    Arena arena(workspace, workspace_size);
    void *room = arena.take(EVOREG_STATE_BYTES);
    if (room == nullptr) return EVOREG_ERR_INTERNAL;
    Registration *reg = new (room, Placement{}) Registration(scene, tmpl, cfg, arena);
    const evoreg_status st = reg->carve(g, for_run);
    if (st == EVOREG_OK) *out = reg;
    return st;
}

Registration::Registration(const evoreg_image &scene, const evoreg_image &tmpl,
                           const evoreg_config &cfg, const Arena &arena)
    : scene_(view_of(scene)),
      tmpl_(view_of(tmpl)),
      arena_(arena),
      objective_(scene_, tmpl_, 0, real_from_api(cfg.penalty), cache_),
      coarse_objective_(scene_, tmpl_, 1, real_from_api(cfg.penalty), cache_),
      cfg_(cfg) {
    problem_.dim = 3;
    problem_.lower[0] = real_from_int(cfg.x_min);
    problem_.upper[0] = real_from_int(cfg.x_max);
    problem_.lower[1] = real_from_int(cfg.y_min);
    problem_.upper[1] = real_from_int(cfg.y_max);
    problem_.lower[2] = real_from_api(cfg.s_min);
    problem_.upper[2] = real_from_api(cfg.s_max);
    problem_.discrete[0] = problem_.discrete[1] = true;
    problem_.discrete[2] = false;
    problem_.f = problem_f;
    problem_.equivalent = problem_equivalent;
    problem_.ctx = this;
    problem_.value_scale = value(1);
    problem_.coarse = nullptr;
    problem_.cost = problem_cost;
    images_ = ImageProblem{scene_, tmpl_, real_from_api(cfg.penalty), resampled, this, nullptr, 0};
    problem_.images = &images_;
}

evoreg_status Registration::carve(const Geometry &g, bool for_run) {
    if (!cache_.carve(arena_, cfg_.cache_slots, g.cache_area, g.cache_pool))
        return EVOREG_ERR_WORKSPACE;
    streams_ = g.streams;
    full_area_ = size_t(g.fw_max) * size_t(g.fh_max);
    if (g.streams) {
        // Footprints the cache cannot hold are resampled a row at a time.
        uint8_t *row = arena_.take_array<uint8_t>(size_t(g.fw_max));
        Tap *taps = arena_.take_array<Tap>(size_t(g.fw_max));
        if (row == nullptr || taps == nullptr) return EVOREG_ERR_WORKSPACE;
        taps_.set_room(taps);
        objective_.set_row_room(row, &taps_);
        coarse_objective_.set_row_room(row, &taps_);
    }
    if (!for_run) return EVOREG_OK;
    if (uses_pyramid(cfg_)) {
        PyramidStorage storage;
        storage.scene_from = g.scene_from;
        storage.tmpl_from = g.tmpl_from;
        storage.streams = g.streams;
        if (!pyramid_.carve(arena_, images_, cache_, &taps_, cfg_.pyramid, storage,
                            real_from_api(cfg_.s_min), real_from_api(cfg_.s_max), cfg_.x_min,
                            cfg_.x_max, cfg_.y_min, cfg_.y_max))
            return EVOREG_ERR_WORKSPACE;
        use_pyramid_ = true;
        images_.scales = pyramid_.scales();
        images_.scale_count = pyramid_.size_count();
    }
    const MethodSpec &spec = *method_spec(cfg_.method);
    if (grid_method_built() && uses_grid(cfg_)) {
        const int32_t f = int32_t(cfg_.simplex.preprocess_factor);
        ImageView s, t;
        if (!spec.grid_images(arena_, scene_, tmpl_, f, &s, &t)) return EVOREG_ERR_WORKSPACE;
        coarse_objective_.set_images(s, t);
        coarse_factor_ = f;
        coarse_tmpl_w_ = t.width;
        coarse_tmpl_h_ = t.height;
        // The coarse twin of the problem, for the grid.
        coarse_problem_ = problem_;
        coarse_problem_.f = coarse_f;
        coarse_problem_.cost = coarse_cost;
        coarse_problem_.equivalent = nullptr;
        coarse_problem_.images = nullptr;
        problem_.coarse = &coarse_problem_;
    }
    if (arena_.remaining() < g.optimiser_bytes) return EVOREG_ERR_WORKSPACE;
    if (spec.value_scale != nullptr) problem_.value_scale = spec.value_scale(tmpl_);
    return EVOREG_OK;
}

// Whether the descent of descent.h from the result (at most kSettleSteps
// steps) ends within 1 px and 1 footprint px of it, and the objective
// rises beyond that tolerance (rises_beyond()): a pose short of its
// minimum by more, or in a valley so shallow that a pose outside the
// tolerance is nearly as good, is not a converged match. Charged with
// charge_extra(); false if it does not fit, without starting when its
// first step alone would not (a run of a few evaluations cannot afford a
// verdict).
bool Registration::settled(Run &run, const evoreg_result &r) {
    int32_t x = r.pose.x, y = r.pose.y;
    real s = real_from_api(r.pose.s);
    value fx = run.best_f();  // the result's error
    const int32_t bounds[4] = {cfg_.x_min, cfg_.y_min, cfg_.x_max, cfg_.y_max};
    const auto cost = [&](real qs) {
        const Footprint f = footprint_of(tmpl_.width, tmpl_.height, qs);
        return uint64_t(f.w) * uint64_t(f.h);
    };
    const auto eval = [&](int32_t qx, int32_t qy, real qs, value *v) {
        return extra_error(run, qx, qy, qs, v);
    };
    const auto window = [&](real at, SizeWindow *w) {
        // With auto alone built, every registration has the pyramid (a test
        // of method_built()'s set: port.mk rebuilds this file per set).
        if (only_pyramid_methods() || use_pyramid_)
            window_from_table(pyramid_.scales(), pyramid_.size_count(), at, w);
        else
            window_from_limits(tmpl_.width, tmpl_.height, real_from_api(cfg_.s_min),
                               real_from_api(cfg_.s_max), at, w);
    };
    SizeWindow w;
    window(s, &w);
    // The first step's pixels: a step that only counts its neighbours'
    // (each found no better, so it stays), the walk the descent's own.
    uint64_t first_step = 0;
    int32_t qx = x, qy = y;
    real qs = s;
    value none = value_worst();
    descent_step(tmpl_.width, tmpl_.height, bounds, w, &qx, &qy, &qs, &none,
                 [&](int32_t, int32_t, real at, value *v) {
                     first_step += cost(at);
                     *v = value_worst();
                     return true;
                 });
    if (first_step > run.extra_room()) return false;
    for (int step = 0; step < kSettleSteps; ++step) {
        if (step > 0) window(s, &w);
        const Step st = descent_step(tmpl_.width, tmpl_.height, bounds, w, &x, &y, &s, &fx, eval);
        if (st == Step::kStopped) return false;
        if (st == Step::kStayed) break;
    }
    const Footprint f = footprint_of(tmpl_.width, tmpl_.height, s);
    const auto off = [](int32_t a, int32_t b) { return a > b + 1 || b > a + 1; };
    if (off(x, r.pose.x) || off(y, r.pose.y) || off(f.w, r.fw) || off(f.h, r.fh)) return false;
    window(s, &w);
    return rises_beyond(x, y, f, fx, bounds, w, eval);
}

// Whether every pose just beyond the tolerance of a right answer around
// the minimum the descent settled on (corner and footprint sides within
// 2 px of its own, not all within 1) has an error at least
// EVOREG_SETTLED_RISE times the minimum's. A near pose the objective rates
// almost as well may be the right one: the minimum does not place the
// match within the tolerance. The rise is asked of the objective, not of
// the score, so that the evaluations are the run's own (the memo answers
// those the descent made).
template <typename Eval>
bool Registration::rises_beyond(int32_t x, int32_t y, Footprint f, value error,
                                const int32_t bounds[4], const SizeWindow &w, const Eval &eval) {
    const value limit = value_times(error, real(EVOREG_SETTLED_RISE));
    const auto abs32 = [](int32_t v) { return v < 0 ? -v : v; };
    for (int32_t k = 0; k <= 2 * kSizeSteps; ++k) {
        if (!w.valid[k]) continue;
        const Footprint g = footprint_of(tmpl_.width, tmpl_.height, w.scale[k]);
        const int32_t dw = abs32(g.w - f.w), dh = abs32(g.h - f.h);
        if (dw > 2 || dh > 2) continue;
        const bool inner_size = dw <= 1 && dh <= 1;
        for (int32_t qy = y - 2; qy <= y + 2; ++qy)
            for (int32_t qx = x - 2; qx <= x + 2; ++qx) {
                if (inner_size && abs32(qx - x) <= 1 && abs32(qy - y) <= 1) continue;
                if (qx < bounds[0] || qy < bounds[1] || qx > bounds[2] || qy > bounds[3]) continue;
                value v;
                if (!eval(qx, qy, w.scale[k], &v) || v < limit) return false;
            }
    }
    return true;
}

// The score at the result and at the best candidate well separated from
// it, and whether the result is settled.
void Registration::verdict(Run &run, evoreg_result *r) {
    r->score = real_to_api(real(0));
    r->rival_score = real_to_api(real(-1));
    r->settled = 0;
    r->reliable = 0;
    if (run.used() == 0) {
        // Nothing fitted the budget: no pose was evaluated.
        r->error = value_to_api(value_worst());
        return;
    }
    const real score = score_at(r->pose.x, r->pose.y, r->fw, r->fh);
    real rival = real(-1);
    value rival_error = value_worst();
    if (use_pyramid_) {
        // The rival: the best start well separated from the result, after
        // the polish (a repeated pattern's copies are then as well aligned
        // as the result), else the best pyramid candidate.
        const Footprint here = {r->fw, r->fh};
        int32_t rx = 0, ry = 0;
        Footprint rf = {0, 0};
        value rv = value_worst();
        const auto consider = [&](int32_t x, int32_t y, Footprint f, value v) {
            if (same_match(f, x, y, here, r->pose.x, r->pose.y)) return;
            if (!(v < rv)) return;
            rx = x, ry = y, rf = f, rv = v;
        };
        for (uint32_t i = 0; i < start_count_; ++i) {
            const real *x = starts_ + i * kMaxDim;
            consider(real_round(x[0]), real_round(x[1]), footprint_of(tmpl_.width, tmpl_.height, x[2]),
                     start_values_[i]);
        }
        for (uint32_t i = 0; i < pyramid_.count(); ++i) {
            const Candidate &c = pyramid_.candidate(i);
            consider(c.x, c.y, pyramid_.footprint_of_size(c.size), c.error);
        }
        if (rf.w > 0) {
            rival = score_at(rx, ry, rf.w, rf.h);
            rival_error = rv;
        }
    }
    // A run the callback stopped gets no more work.
    const bool is_settled = !run.cancelled() && settled(run, *r);
    // The rival's mismatch, 1 - rival, against the result's: a result no
    // clearer than a rival elsewhere is ambiguous (correlations of smooth
    // images crowd near 1, so a ratio separates them where a difference
    // would not).
    // A rival the objective rates almost as well as the result (within the
    // rise settled() asks of the near poses; an exact copy of an exact
    // match, error 0, ties it) is as good a minimum, whatever the scores
    // say: a repeated pattern's copies score alike near 1, where their
    // ratio is noise.
    const value rival_limit = value_times(run.best_f(), real(EVOREG_SETTLED_RISE));
    const auto clear_of = [&](real other, value other_error) {
        return real(1) - other >= real(EVOREG_RELIABLE_RIVAL_RATIO) * (real(1) - score) &&
               rival_limit < other_error;
    };
    bool reliable = is_settled && score >= real(EVOREG_RELIABLE_SCORE) && clear_of(rival, rival_error);
    // Rivals the run's candidates cannot show, asked only where they could
    // change the verdict, each by a sampled scan (sampled_minima()) at the
    // result's size: without candidates, the best match well separated from
    // the result (same_match(): centres more than half the short side
    // apart); and a repeated pattern's copies nearer than that, more than
    // 2 px away; each at the template's rival_scan_step() (at most a
    // quarter of the half side).
    const int32_t half = (r->fw < r->fh ? r->fw : r->fh) / 2;
    int32_t step = 1;
    if (reliable) {
        FootprintRows t = objective_.rows(r->fw, r->fh);
        step = rival_scan_step(t, r->fw, r->fh, half / 4 > 1 ? half / 4 : 1);
    }
    RivalScan scans[2];
    int32_t n = 0;
    if (!use_pyramid_) scans[n++] = RivalScan{{cfg_.x_min, cfg_.y_min, cfg_.x_max, cfg_.y_max}, step,
                                              r->pose.x, r->pose.y, half};
    // Near, at most 33 corners a side: its cost stays below a few
    // evaluations' (a template that decorrelates within the coarser step
    // has copies only as exact as its valley is wide).
    const int32_t near_step = (2 * half + 31) / 32 > step ? (2 * half + 31) / 32 : step;
    if (half > 2)
        scans[n++] = RivalScan{{r->pose.x - half, r->pose.y - half, r->pose.x + half, r->pose.y + half},
                               near_step, r->pose.x, r->pose.y, 2};
    for (int32_t k = 0; k < n && reliable; ++k) {
        value other_error = value_worst();
        const real other = scanned_rival(run, *r, scans[k], &other_error);
        if (other > rival) rival = other;
        reliable = clear_of(other, other_error);
    }
    r->pixel_comparisons = run.pixels();
    r->score = real_to_api(score);
    r->rival_score = real_to_api(rival);
    r->settled = is_settled;
    r->reliable = reliable;
}

// The score at the best rival a sampled scan finds (sampled_minima()),
// each of its minima settled by a descent over positions at the result's
// size, and its error in *error; -1 if there is none, if each descent
// walks back into the scan's excluded box around the result, or if the
// work does not fit (charge_extra()).
real Registration::scanned_rival(Run &run, const evoreg_result &r, const RivalScan &scan,
                                 value *error) {
    SampledMinima minima;
    {
        FootprintRows rows = objective_.rows(r.fw, r.fh);
        if (!run.charge_extra(rival_scan_cost(r.fw, r.fh, scan))) return real(-1);
        sampled_minima(scene_, rows, r.fw, r.fh, scan, &minima);
    }
    const int32_t bounds[4] = {cfg_.x_min, cfg_.y_min, cfg_.x_max, cfg_.y_max};
    // Positions alone: a copy has the result's size.
    const real s = real_from_api(r.pose.s);
    SizeWindow w;
    for (int32_t k = 0; k <= 2 * kSizeSteps; ++k) w.valid[k] = false, w.scale[k] = s;
    w.valid[kSizeSteps] = true;
    w.shifted = 0;
    const auto eval = [&](int32_t qx, int32_t qy, real qs, value *e) {
        return extra_error(run, qx, qy, qs, e);
    };
    int32_t bx = 0, by = 0;
    *error = value_worst();
    for (int32_t c = 0; c < minima.count; ++c) {
        int32_t x = minima.x[c], y = minima.y[c];
        real qs = s;
        value fx;
        if (!extra_error(run, x, y, s, &fx)) break;
        // The grid's corners are step px apart: a minimum lies within
        // step / 2 of one, a few steps more than that away only on a slope.
        bool back = false;
        Step st = Step::kMoved;
        for (int32_t k = 0; k < scan.step + 2 && st == Step::kMoved && !back; ++k) {
            st = descent_step(tmpl_.width, tmpl_.height, bounds, w, &x, &y, &qs, &fx, eval);
            back = scan.excludes(x, y);
        }
        if (st == Step::kStopped) break;
        if (!back && fx < *error) *error = fx, bx = x, by = y;
    }
    if (!(*error < value_worst())) return real(-1);
    return score_at(bx, by, r.fw, r.fh);
}

real Registration::score_at(int32_t x, int32_t y, int32_t fw, int32_t fh) {
    FootprintRows rows = objective_.rows(fw, fh);
    return match_score(scene_, rows, fw, fh, x, y);
}

// The objective at a pose, charged as work outside the budget
// (charge_extra()): the verdict's evaluations.
bool Registration::extra_error(Run &run, int32_t x, int32_t y, real s, value *error) {
    const Footprint f = footprint_of(tmpl_.width, tmpl_.height, s);
    if (!run.charge_extra(uint64_t(f.w) * uint64_t(f.h))) return false;
    *error = objective_.at(x, y, f.w, f.h).error;
    return true;
}

Evaluation Registration::evaluate(int32_t x, int32_t y, real s) {
    const Footprint f = footprint_of(tmpl_.width, tmpl_.height, s);
    return objective_.at(x, y, f.w, f.h);
}

value Registration::problem_f(void *ctx, const real *x) {
    // Run::evaluate() has snapped x: x[0], x[1] are integers in the bounds.
    return static_cast<Registration *>(ctx)->evaluate(real_round(x[0]), real_round(x[1]), x[2]).error;
}

uint64_t Registration::problem_cost(void *ctx, const real *x) {
    const ImageView &t = static_cast<Registration *>(ctx)->tmpl_;
    const Footprint f = footprint_of(t.width, t.height, x[2]);
    return uint64_t(f.w) * uint64_t(f.h);
}

uint64_t Registration::coarse_cost(void *ctx, const real *x) {
    const Registration &r = *static_cast<Registration *>(ctx);
    const Footprint f = footprint_of(r.coarse_tmpl_w_, r.coarse_tmpl_h_, x[2]);
    return uint64_t(f.w) * uint64_t(f.h);
}

const uint8_t *Registration::resampled(void *ctx, int32_t fw, int32_t fh) {
    Registration &r = *static_cast<Registration *>(ctx);
    return r.cache_.get(r.tmpl_, 0, fw, fh);
}

value Registration::coarse_f(void *ctx, const real *x) {
    Registration &r = *static_cast<Registration *>(ctx);
    const real f = real_from_int(r.coarse_factor_);
    const Footprint fp = footprint_of(r.coarse_tmpl_w_, r.coarse_tmpl_h_, x[2]);
    return r.coarse_objective_.at(real_round(x[0] / f), real_round(x[1] / f), fp.w, fp.h).error;
}

bool Registration::problem_equivalent(void *ctx, const real *a, const real *b) {
    const ImageView &t = static_cast<Registration *>(ctx)->tmpl_;
    return a[0] == b[0] && a[1] == b[1] &&
           footprint_of(t.width, t.height, a[2]) == footprint_of(t.width, t.height, b[2]);
}

evoreg_pose Registration::pose_of(const real *x) const {
    evoreg_pose pose;
    pose.x = real_round(x[0]);
    pose.y = real_round(x[1]);
    pose.s = real_to_api(x[2]);
    return pose;
}

bool Registration::progress(void *ctx, uint32_t used, value best_f, const real *best_x) {
    const Registration &r = *static_cast<Registration *>(ctx);
    evoreg_progress p;
    p.evaluations = used;
    p.best_error = value_to_api(best_f);
    p.best_pose = r.pose_of(best_x);
    return r.cfg_.progress(r.cfg_.progress_user, &p) != 0;
}

void Registration::preprocess(Run &run) {
    if (!pyramid_.search(run)) return;
    // A best candidate the verdict would not call reliable, from a search
    // that found a band crowded: search those bands one level finer.
    if (pyramid_.count() > 0 && pyramid_.crowded()) {
        const Candidate &c = pyramid_.candidate(0);
        const Footprint f = pyramid_.footprint_of_size(c.size);
        if (score_at(c.x, c.y, f.w, f.h) < real(EVOREG_RELIABLE_SCORE) &&
            !pyramid_.search(run, true))
            return;
    }
    // The search's levels and rows, free now, serve what follows: the
    // polish, the method and the verdict ask for the same poses again
    // (evaluation_memo.h), and under a workspace limit evaluate a few
    // footprint sizes many times (cache). The memo takes its part first,
    // under a limit a quarter (callgrind, host fixed, the paper case: 3-11%
    // fewer instructions than without a memo from 24 KB up, the same at
    // 16 KB, where half would cost 43% more).
    size_t bytes = 0;
    uint8_t *region = static_cast<uint8_t *>(pyramid_.reusable(arena_, &bytes));
    memo_.attach(region, streams_ ? bytes / 4 : bytes);
    objective_.set_memo(&memo_);
    // A table is a power of two of at least kMinEntries entries: what
    // follows it stays 16-byte aligned, a multiple of 16 long.
    static_assert(EvaluationMemo::kMinEntries * sizeof(MemoEntry) % kAlign == 0,
                  "the cache's pool follows the memo");
    const size_t memo_bytes = size_t(memo_.capacity()) * sizeof(MemoEntry);
    region += memo_bytes;
    bytes -= memo_bytes;
    if (streams_ && bytes > cache_.pool_bytes())
        cache_.rebase(region, bytes, bytes < full_area_ ? bytes : full_area_);
    // The candidates' exact errors are known; evaluating them through the
    // run makes them budgeted evaluations and candidates for the best.
    start_count_ = 0;
    for (uint32_t i = 0; i < pyramid_.count(); ++i) {
        const Candidate &c = pyramid_.candidate(i);
        real *x = starts_ + start_count_ * kMaxDim;
        x[0] = real_from_int(c.x);
        x[1] = real_from_int(c.y);
        x[2] = pyramid_.scale_of(c.size);
        if (!run.evaluate(x, &start_values_[start_count_])) break;
        ++start_count_;
    }
    if (start_count_ == 0 || !polish_starts(run, starts_, start_values_, start_count_)) return;
    run.set_starts(starts_, start_count_);
    // A method may search a region around the best start only.
    const MethodSpec &spec = *method_spec(cfg_.method);
    if (spec.near_starts != nullptr) spec.near_starts(run, tmpl_.width, tmpl_.height);
}

evoreg_status Registration::run(evoreg_result *result) {
    Run run(problem_, cfg_.budget, cfg_.seed, cfg_.pixel_budget);
    // With a pixel budget the evaluation budget bounds the work outside
    // evaluations too: 2^24 comparisons (a few milliseconds, enough for
    // the pyramid on a 256^2 scene) and two scene-sized passes per budgeted
    // evaluation (the paper's grid takes 1.1 per). Without one, as in the
    // paper, it counts evaluations only.
    if (cfg_.pixel_budget != 0)
        run.set_coarse_allowance((uint64_t(1) << 24) + uint64_t(cfg_.budget) * 2u *
                                                           uint64_t(scene_.width) *
                                                           uint64_t(scene_.height));
    if (cfg_.progress != nullptr) run.set_progress(progress, this);
    if (use_pyramid_) preprocess(run);
    if (!run.stopped()) {
        const evoreg_status st = optimiser_for(cfg_.method)(run, cfg_, arena_);
        if (st != EVOREG_OK) return st;
    }
    // A method's own proof (the exhaustive's complete walk at stride 1), or
    // the prover's.
    const MethodSpec &spec = *method_spec(cfg_.method);
    bool certified = spec.certified != nullptr && spec.certified(run, cfg_);
    if (wants_proof(cfg_) && run.used() > 0 && !run.cancelled())
        certified = prover_spec()->prove(run, arena_);

    evoreg_result r;
    r.pose = pose_of(run.best_x());
    r.error = value_to_api(run.best_f());
    const Footprint f = footprint_of(tmpl_.width, tmpl_.height, run.best_x()[2]);
    r.fw = f.w;
    r.fh = f.h;
    r.evaluations = run.used();
    r.preprocess_evaluations = run.coarse_used();
    r.preprocess_pixel_comparisons = run.coarse_pixels();
    r.pixel_comparisons = run.pixels();
    r.restarts = run.restarts;
    r.stop = run.stop;
    r.saturated = run.saturated();
    verdict(run, &r);
    r.certified = certified;
    // A caller built against a header without `certify` has a result that
    // ends before `certified`.
    if (cfg_.size >= offsetof(evoreg_config, certify) + sizeof cfg_.certify)
        *result = r;
    else
        __builtin_memcpy(result, &r, offsetof(evoreg_result, certified));
    return EVOREG_OK;
}

}  // namespace evoreg
