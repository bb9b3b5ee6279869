#include "registration.h"

#include "../common/invariant.h"
#include "../kernels/box_filter.h"
#include "../kernels/mask.h"
#include "../methods/polish.h"
#include "../optim/nelder_mead.h"
#include "../common/footprint_sizes.h"

namespace evoreg {

namespace {

ImageView view_of(const evoreg_image &image) {
    return ImageView{image.pixels, image.width, image.height, image.stride};
}

// The config's mask, or none (pixels nullptr) if it has none or counts
// every pixel (validated: the template's size, counting some).
ImageView mask_of(const evoreg_config &cfg) {
    return masks_pixels(cfg) ? view_of(cfg.mask) : ImageView{nullptr, 0, 0, 0};
}

// The centre of a footprint's side from its corner, as the API gives it
// (out of line: one copy for both axes).
__attribute__((noinline)) evoreg_real centre_of(int32_t corner, int32_t side) {
    return real_to_api(real_half_of(2 * int64_t(corner) + side));
}

}  // namespace

// Tight for a build with every objective; a build without the zero-mean
// one holds less (the objectives' template sums).
static_assert(sizeof(Registration) <= EVOREG_STATE_BYTES &&
                  (!kZeroMeanBuilt || EVOREG_STATE_BYTES - sizeof(Registration) < 64),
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
    const ImageView m = view_of(cfg.mask);
    if (bytes_overlap(workspace, workspace_size, s.pixels, s.span()) ||
        bytes_overlap(workspace, workspace_size, t.pixels, t.span()) ||
        (m.pixels != nullptr && bytes_overlap(workspace, workspace_size, m.pixels, m.span())))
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
      mask_(mask_of(cfg)),
      coarse_mask_{nullptr, 0, 0, 0},
      arena_(arena),
      terms_(error_terms(tmpl_, cfg.objective, real_from_api(cfg.penalty), mask())),
      objective_(scene_, tmpl_, 0, terms_, cache_),
      coarse_objective_(scene_, tmpl_, 1, terms_, cache_),
      cfg_(cfg) {
    if constexpr (kRotationBuilt) {
        new (&turned_, Placement{}) TurnedRoom();
        new (&turned_search_, Placement{}) TurnedSearch();
    }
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
    if (turns(cfg)) {
        // The angle, continuous; its unit the turn that moves the rim of the
        // largest footprint a pixel: 360 / pi over its diagonal, degrees.
        const Footprint f = footprint_of(tmpl_.width, tmpl_.height, real_from_api(cfg.s_max));
        problem_.dim = kAngle + 1;
        problem_.lower[kAngle] = real_from_api(cfg.angle_min);
        problem_.upper[kAngle] = real_from_api(cfg.angle_max);
        problem_.discrete[kAngle] = false;
        problem_.unit[kAngle] = rim_turn(f);
        // The nine corners at once where they have a kernel (kNineAtOnce).
        if constexpr (kNineAtOnce) problem_.around.fn = problem_around;
        turns_ = true;
    }
    images_ = ImageProblem{scene_, tmpl_, &terms_, resampled, this, nullptr, 0, mask()};
    problem_.images = &images_;
    objective_.set_mask(mask());
}

evoreg_status Registration::carve(const Geometry &g, bool for_run) {
    // A masked run's every footprint keeps its mask beside it (and streams
    // nothing: the plan refuses a limit that would).
    EVOREG_ASSERT(mask() == nullptr || !g.streams);
    cache_.set_planes(mask() != nullptr ? 2 : 1);
    if (!cache_.carve(arena_, cfg_.cache_slots, g.cache_area, g.cache_pool))
        return EVOREG_ERR_WORKSPACE;
    streams_ = g.streams;
    full_area_ = size_t(g.fw_max) * size_t(g.fh_max);
    if (turning()) {
        // A slot for the last turned template; the turned search's descents
        // keep kRooms - 1 more, each as large as a footprint of half the
        // size (the levels below the scene, where most of its work is;
        // validate.cpp's turned_bytes()).
        const uint32_t slots = uses_pyramid(cfg_) ? TurnedSearch::kRooms : 1;
        const size_t first = turned_room_bytes(g.fw_max, g.fh_max) - kTurnedRecordBytes;
        const size_t other = TurnedSearch::room_bytes(g.fw_max, g.fh_max) - kTurnedRecordBytes;
        TurnedRoom::Slot *records = arena_.take_array<TurnedRoom::Slot>(slots);
        uint8_t *bytes = arena_.take_array<uint8_t>(first + size_t(slots - 1) * other);
        if (records == nullptr || bytes == nullptr) return EVOREG_ERR_WORKSPACE;
        turned_.set(records, bytes, first, other, slots);
    }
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
        storage.zero_mean = terms_.zero_mean();
        storage.masked = terms_.masked();
        if (!pyramid_.carve(arena_, images_, cache_, &taps_, cfg_.pyramid, storage,
                            real_from_api(cfg_.s_min), real_from_api(cfg_.s_max), cfg_.x_min,
                            cfg_.x_max, cfg_.y_min, cfg_.y_max))
            return EVOREG_ERR_WORKSPACE;
        use_pyramid_ = true;
        images_.scales = pyramid_.scales();
        images_.scale_count = pyramid_.size_count();
        if (turning() && !turned_search_.carve(arena_, pyramid_, images_, turned_,
                                            real_from_api(cfg_.angle_min),
                                            real_from_api(cfg_.angle_max), cfg_.pyramid.candidates))
            return EVOREG_ERR_WORKSPACE;
    }
    const MethodSpec &spec = *method_spec(cfg_.method);
    if (grid_method_built() && uses_grid(cfg_)) {
        const int32_t f = int32_t(cfg_.simplex.preprocess_factor);
        ImageView s, t;
        if (!spec.grid_images(arena_, scene_, tmpl_, f, &s, &t)) return EVOREG_ERR_WORKSPACE;
        coarse_objective_.set_images(s, t);
        if (kMaskBuilt && mask() != nullptr) {
            // Its mask: the blocks whose every pixel counts.
            uint8_t *m = arena_.take_array<uint8_t>(size_t(t.width) * size_t(t.height));
            if (m == nullptr) return EVOREG_ERR_WORKSPACE;
            mask_shrink(mask_, f, m);
            coarse_mask_ = ImageView{m, t.width, t.height, size_t(t.width)};
            coarse_objective_.set_mask(&coarse_mask_);
        }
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
    if (spec.value_scale != nullptr) problem_.value_scale = spec.value_scale(tmpl_, mask());
    return EVOREG_OK;
}

Evaluation Registration::evaluate(int32_t x, int32_t y, real s, int32_t angle) {
    const Footprint f = footprint_of(tmpl_.width, tmpl_.height, s);
    if (kRotationBuilt && angle != 0)
        return turned_error(scene_, tmpl_, mask(), f.w, f.h, x, y, angle, terms_, turned_);
    return objective_.at(x, y, f.w, f.h);
}

int32_t Registration::angle_of(const real *x) const {
    return turning() ? angle_q16(x[kAngle]) : 0;
}

value Registration::problem_f(void *ctx, const real *x) {
    // Run::evaluate() has snapped x: x[0], x[1] are integers in the bounds.
    Registration &r = *static_cast<Registration *>(ctx);
    return r.evaluate(real_round(x[0]), real_round(x[1]), x[2], r.angle_of(x)).error;
}

bool Registration::problem_around(void *ctx, const real *x, value *out) {
    // A turned footprint's nine corners (turned_sums_around()); at angle 0
    // evaluate() takes the unturned objective, which this is not.
    Registration &r = *static_cast<Registration *>(ctx);
    const int32_t angle = r.angle_of(x);
    if (angle == 0) return false;
    const Footprint f = footprint_of(r.tmpl_.width, r.tmpl_.height, x[2]);
    return turned_errors_around(r.scene_, r.tmpl_, r.mask(), f.w, f.h, real_round(x[0]),
                                real_round(x[1]), angle, r.terms_, r.turned_, out);
}

uint64_t Registration::problem_cost(void *ctx, const real *x) {
    // The footprint's area, turned or not (a turned one counts about as
    // many pixels, over a box of up to twice as many).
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
    return r.cache_.get(r.tmpl_, 0, fw, fh, r.mask());
}

value Registration::coarse_f(void *ctx, const real *x) {
    Registration &r = *static_cast<Registration *>(ctx);
    const real f = real_from_int(r.coarse_factor_);
    const Footprint fp = footprint_of(r.coarse_tmpl_w_, r.coarse_tmpl_h_, x[2]);
    return r.coarse_objective_.at(real_round(x[0] / f), real_round(x[1] / f), fp.w, fp.h).error;
}

bool Registration::problem_equivalent(void *ctx, const real *a, const real *b) {
    const Registration &r = *static_cast<Registration *>(ctx);
    const ImageView &t = r.tmpl_;
    return a[0] == b[0] && a[1] == b[1] && r.angle_of(a) == r.angle_of(b) &&
           footprint_of(t.width, t.height, a[2]) == footprint_of(t.width, t.height, b[2]);
}

evoreg_pose Registration::pose_of(const real *x) const {
    evoreg_pose pose;
    pose.x = real_round(x[0]);
    pose.y = real_round(x[1]);
    pose.s = real_to_api(x[2]);
    return pose;
}

evoreg_real Registration::api_angle_of(const real *x) const {
    return real_to_api(turning() && x != nullptr ? x[kAngle] : real(0));
}

void Registration::set_turn(const real *x, evoreg_result *r) const {
    // x nullptr: a further match of evoreg_register_all(), unturned.
    r->angle = api_angle_of(x);
    r->centre_x = centre_of(r->pose.x, r->fw);
    r->centre_y = centre_of(r->pose.y, r->fh);
}

size_t Registration::result_bytes() const {
    // A caller built against a header without `certify` has a result that
    // ends before `certified`, one without the angle range before `angle`.
    if (cfg_.size >= offsetof(evoreg_config, angle_max) + sizeof cfg_.angle_max) return sizeof(evoreg_result);
    if (cfg_.size >= offsetof(evoreg_config, certify) + sizeof cfg_.certify)
        return offsetof(evoreg_result, angle);
    return offsetof(evoreg_result, certified);
}

void Registration::write_result(const evoreg_result &r, evoreg_result *out) const {
    __builtin_memcpy(out, &r, result_bytes());
}

bool Registration::progress(void *ctx, uint32_t used, value best_f, const real *best_x) {
    const Registration &r = *static_cast<Registration *>(ctx);
    evoreg_progress p;
    p.evaluations = used;
    p.best_error = value_to_api(best_f);
    p.best_pose = r.pose_of(best_x);
    p.best_angle = r.api_angle_of(best_x);
    return r.cfg_.progress(r.cfg_.progress_user, &p) != 0;
}

real Registration::table_scale(real s) const {
    SizeWindow w;
    window_from_table(pyramid_.scales(), pyramid_.size_count(), s, &w);
    const real t = w.scale[kSizeSteps];
    return footprint_of(tmpl_.width, tmpl_.height, t) == footprint_of(tmpl_.width, tmpl_.height, s) ? t : s;
}

bool Registration::small_turns() const {
    // Within kSmallTurn of 0 both ways, a home-level footprint's rim
    // (radius about 8 px at a short side under 2 min_side) moves at most two
    // of its pixels: the unturned search still finds the place.
    const real limit = real(kSmallTurn);
    return real_from_api(cfg_.angle_min) >= -limit && real_from_api(cfg_.angle_max) <= limit;
}

real *Registration::start_at(int32_t x, int32_t y, int32_t size) {
    real *p = starts_ + start_count_ * kMaxDim;
    p[0] = real_from_int(x);
    p[1] = real_from_int(y);
    p[2] = pyramid_.scale_of(size);
    return p;
}

bool Registration::unturned_starts(Run &run) {
    // The unturned pyramid's candidates, each at its best angle of the range
    // a rim's pixel apart.
    if (!pyramid_.search(run)) return false;
    const real lo = real_from_api(cfg_.angle_min), hi = real_from_api(cfg_.angle_max);
    for (uint32_t i = 0; i < pyramid_.count() && start_count_ < EVOREG_MAX_CANDIDATES; ++i) {
        const Candidate &c = pyramid_.candidate(i);
        real *x = start_at(c.x, c.y, c.size);
        const real unit = rim_turn(pyramid_.footprint_of_size(c.size));
        value best = value_worst();
        real best_angle = lo;
        for (real a = lo;; a = a + unit) {
            if (a > hi) a = hi;
            x[kAngle] = a;
            value v;
            if (!run.evaluate(x, &v)) return false;
            if (v < best) best = v, best_angle = a;
            if (!(a < hi)) break;
        }
        x[kAngle] = best_angle;
        start_values_[start_count_++] = best;
    }
    return true;
}

bool Registration::turned_starts(Run &run) {
    if (!turned_search_.search(run)) return false;
    for (uint32_t i = 0; i < turned_search_.count() && start_count_ < EVOREG_MAX_CANDIDATES; ++i) {
        const TurnedCandidate &c = turned_search_.candidate(i);
        real *x = start_at(c.x, c.y, c.size);
        x[kAngle] = real_from_api(angle_to_api(c.angle));
        // The search's descents below its home level do not hold corners
        // to the bounds: the start is the pose evaluated, in the box.
        run.clamp(x);
        if (!run.evaluate(x, &start_values_[start_count_])) return false;
        ++start_count_;
    }
    return true;
}

bool Registration::polish_turned(Run &run, bool coupled, bool *best_stays) {
    // Best first, polished; then a Nelder-Mead simplex from the best (its
    // five vertices follow a valley the polish's moves, an axis or a turn
    // at a time, would stall in), polished again where it gained.
    sort_starts(starts_, start_values_, start_count_);
    *best_stays = false;
    if (start_count_ == 0 || !polish_lent(run, start_count_, coupled, best_stays)) return false;
    const Problem &p = run.problem();
    const Footprint f = footprint_of(tmpl_.width, tmpl_.height, starts_[2]);
    real step[kMaxDim], tolerance[kMaxDim];
    step[0] = step[1] = real(2);
    step[2] = starts_[2] * real(0.02);
    step[kAngle] = real(2) * rim_turn(f);
    axis_tolerances(p, real(1), real_from_api(cfg_.simplex.tolerance_s), tolerance);
    NelderMead nm(run);
    if (!nm.start(starts_, step)) return false;
    while (!nm.converged(tolerance))
        if (!nm.iterate(value(0))) return false;
    if (!(run.best_f() < start_values_[0])) return true;
    for (int d = 0; d < p.dim; ++d) starts_[d] = run.best_x()[d];
    start_values_[0] = run.best_f();
    *best_stays = false;
    return polish_lent(run, 1, coupled, best_stays);
}

template <class Walk>
bool Registration::with_lent_room(const Walk &walk) {
    // The turned search's scratch, free between its runs, as more slots
    // for the turned templates the polish asks for (TurnedRoom::lend()).
    size_t bytes = 0;
    uint8_t *scratch = use_pyramid_ ? turned_search_.scratch(&bytes) : nullptr;
    if (scratch != nullptr) turned_.lend(scratch, bytes);
    const bool ok = walk();
    turned_.give_back();
    return ok;
}

bool Registration::polish_lent(Run &run, uint32_t count, bool coupled, bool *best_stays) {
    return with_lent_room([&] { return polish_starts(run, starts_, start_values_, count, coupled, best_stays); });
}

bool Registration::clear_best() {
    // The verdict's score and rival rules (evoreg.h) on the polished starts.
    const Footprint here = footprint_of(tmpl_.width, tmpl_.height, starts_[2]);
    const int32_t x = real_round(starts_[0]), y = real_round(starts_[1]);
    const real score = turned_score(x, y, here, angle_of(starts_));
    if (score < real(EVOREG_RELIABLE_SCORE)) return false;
    for (uint32_t i = 1; i < start_count_; ++i) {
        const real *q = starts_ + i * kMaxDim;
        const Footprint f = footprint_of(tmpl_.width, tmpl_.height, q[2]);
        if (same_match(f, real_round(q[0]), real_round(q[1]), here, x, y)) continue;
        const real rival = turned_score(real_round(q[0]), real_round(q[1]), f, angle_of(q));
        return real(1) - rival >= real(EVOREG_RELIABLE_RIVAL_RATIO) * (real(1) - score);
    }
    return true;
}

void Registration::preprocess_turned(Run &run) {
    // Small turns: the unturned search's places turned, and where the best
    // is not clear of its rivals by the verdict's rules, the turned search
    // as for any range, its candidates beside them. The polish's coupled
    // moves (polish.h) on the turned search's starts, and on the unturned
    // ones only after clear_best() has judged them.
    start_count_ = 0;
    bool stays = false;  // the best start stays under the polish's moves
    bool ok = small_turns() ? unturned_starts(run) && polish_turned(run, false, &stays) : true;
    if (ok && (!small_turns() || !clear_best())) {
        ok = turned_starts(run);
        // No place for the turned search (it ranks the corners that keep the
        // unturned footprint inside the scene, and the bounds allow none):
        // the unturned search's places, each at its best angle.
        if (ok && start_count_ == 0) ok = unturned_starts(run);
        ok = ok && polish_turned(run, true, &stays);
    } else if (ok)
        ok = polish_lent(run, 1, true, &stays);
    if (ok && start_count_ > 0) ok = with_lent_room([&] { return fine_turns(run, starts_, &start_values_[0]); });
    if (!ok || start_count_ == 0) return;
    run.set_starts(starts_, start_count_);
    const MethodSpec &spec = *method_spec(cfg_.method);
    if (spec.near_starts != nullptr) spec.near_starts(run, tmpl_.width, tmpl_.height);
}

void Registration::preprocess(Run &run) {
    if (turning()) {
        preprocess_turned(run);
        return;
    }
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
        real *x = start_at(c.x, c.y, c.size);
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
    budget_run(run);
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
    // A turned run's simplex moves the scale within a footprint's interval:
    // the result names the footprint by the size table's scale for it (the
    // same footprint, so the same error), as an unturned run's polish does.
    if (turning() && use_pyramid_) r.pose.s = real_to_api(table_scale(run.best_x()[2]));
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
    set_turn(run.best_x(), &r);
    write_result(r, result);
    return EVOREG_OK;
}

}  // namespace evoreg
