// The verdict of a registration (Registration::verdict): the score at the
// result and at its rivals, whether the result is settled, and the work
// they take, charged outside the budget (Run::charge_extra()).
#include "registration.h"

#include "../optim/descent.h"
#include "../objective/verdict.h"

namespace evoreg {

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
    // A footprint with nothing to compare (a mask that counts none of its
    // pixels) settles nothing.
    if (!(fx < value_unmatched())) return false;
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

// The verdict's fields at their "nothing known" values; false (and the
// error the worst) if no pose was evaluated, nothing fitting the budget.
// Inlined, as it was before the turned verdict shared it: a firmware
// without rotation has no call of it but judge()'s.
__attribute__((always_inline)) inline bool Registration::verdict_begins(const Run &run,
                                                                        evoreg_result *r) const {
    r->score = real_to_api(real(0));
    r->rival_score = real_to_api(real(-1));
    r->settled = 0;
    r->reliable = 0;
    if (run.used() != 0) return true;
    r->error = value_to_api(value_worst());
    return false;
}

// The score at the result and at the best candidate well separated from
// it (kAmong: and from each of the `before` matches), and whether the
// result is settled. Inlined in its two callers, so that verdict()'s code
// is what it was before the matches.
template <bool kAmong>
__attribute__((always_inline)) inline void Registration::judge(Run &run, evoreg_result *r,
                                                               const Placed *before,
                                                               uint32_t count) {
    if (!verdict_begins(run, r)) return;
    const real score = score_at(r->pose.x, r->pose.y, r->fw, r->fh);
    // Whether a match is well separated from the result (and kAmong: from
    // each of the `before` matches).
    const Footprint here = {r->fw, r->fh};
    const auto elsewhere = [&](int32_t x, int32_t y, Footprint f) {
        if (same_match(f, x, y, here, r->pose.x, r->pose.y)) return false;
        if constexpr (kAmong)
            for (uint32_t k = 0; k < count; ++k)
                if (same_match(f, x, y, before[k].f, before[k].x, before[k].y)) return false;
        return true;
    };
    real rival = real(-1);
    value rival_error = value_worst();
    if (use_pyramid_) {
        // The rival: the best start well separated from the result, after
        // the polish (a repeated pattern's copies are then as well aligned
        // as the result), else the best pyramid candidate.
        int32_t rx = 0, ry = 0;
        Footprint rf = {0, 0};
        value rv = value_worst();
        const auto consider = [&](int32_t x, int32_t y, Footprint f, value v) {
            if (!elsewhere(x, y, f) || !(v < rv)) return;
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
        const real other = scanned_rival<false>(run, *r, scans[k], &other_error);
        if (other > rival) rival = other;
        reliable = clear_of(other, other_error);
    }
    // A copy that the polished starts show only as a smaller match inside
    // it (the coarse levels blur a smooth copy's border into its
    // surround, and favour a footprint within it): from the corner that
    // centres the result's size on each smaller start well separated from
    // the result, a descent over positions at that size (a copy has the
    // result's size), out of the result's own valley (the box of half its
    // short side around its corner).
    for (uint32_t i = 0; i < start_count_ && reliable && half > 2; ++i) {
        const real *x = starts_ + i * kMaxDim;
        const Footprint f = footprint_of(tmpl_.width, tmpl_.height, x[2]);
        const int32_t sx = real_round(x[0]), sy = real_round(x[1]);
        if (!(f.w < r->fw && f.h < r->fh) || !elsewhere(sx, sy, f)) continue;
        int32_t cx = sx + (f.w - r->fw) / 2, cy = sy + (f.h - r->fh) / 2;
        // A start inside a copy lies within half the sides' difference of
        // the corner that centres it (and 2 px of polish).
        const int32_t dw = r->fw - f.w, dh = r->fh - f.h;
        const int32_t steps = (dw > dh ? dw : dh) / 2 + 2;
        const RivalScan valley{{0, 0, 0, 0}, 1, r->pose.x, r->pose.y, half};  // its box alone
        value other_error = value_worst();
        if (!descended_rival<false>(run, *r, valley, steps < half ? steps : half, &cx, &cy, &other_error)) {
            if (!(other_error < value_worst())) break;  // the work does not fit
            continue;
        }
        const real other = score_at(cx, cy, r->fw, r->fh);
        if (other > rival) rival = other;
        reliable = clear_of(other, other_error);
    }
    r->pixel_comparisons = run.pixels();
    r->score = real_to_api(score);
    r->rival_score = real_to_api(rival);
    r->settled = is_settled;
    r->reliable = reliable;
}

// A registration's verdict.
void Registration::verdict(Run &run, evoreg_result *r) {
    if (turning())
        verdict_turned(run, r);
    else
        judge<false>(run, r, nullptr, 0);
}

real Registration::turned_score(int32_t x, int32_t y, Footprint f, int32_t angle) {
    const TurnedFootprint *turned = turned_.get(tmpl_, mask(), f.w, f.h, angle);
    if (turned == nullptr) return real(0);
    const TurnedBox &box = turned->box;
    const uint8_t *t = turned->pixels;
    FootprintRows rows(t, tmpl_, box.w, box.h, nullptr, nullptr);
    rows.set_mask(t + size_t(box.w) * size_t(box.h));
    return match_score(scene_, rows, box.w, box.h, x + box.ox, y + box.oy);
}

// With rotation: the score over the turned footprint; settled if no pose a
// pixel away (or at the next angle step, the turn that moves the rim a
// pixel, or the next footprint size) is better and every pose two pixels
// away (two angle steps, two sizes) errs at least EVOREG_SETTLED_RISE
// times as much, charged as the
// verdict's work (charge_extra()); the rival, the best start or turned
// candidate well separated from the result; reliable as the unturned
// verdict's rule says.
void Registration::verdict_turned(Run &run, evoreg_result *r) {
    if (!verdict_begins(run, r)) return;
    const real *best = run.best_x();
    const int32_t angle = angle_of(best);
    const Footprint here = {r->fw, r->fh};
    const real score = turned_score(r->pose.x, r->pose.y, here, angle);
    // The rival.
    real rival = real(-1);
    value rival_error = value_worst();
    for (uint32_t i = 0; i < start_count_; ++i) {
        const real *x = starts_ + i * kMaxDim;
        const Footprint f = footprint_of(tmpl_.width, tmpl_.height, x[2]);
        if (same_match(f, real_round(x[0]), real_round(x[1]), here, r->pose.x, r->pose.y)) continue;
        if (!(start_values_[i] < rival_error)) continue;
        rival_error = start_values_[i];
        rival = turned_score(real_round(x[0]), real_round(x[1]), f, angle_of(x));
    }
    for (uint32_t i = 0; i < turned_search_.count(); ++i) {
        const TurnedCandidate &c = turned_search_.candidate(i);
        const Footprint f = pyramid_.footprint_of_size(c.size);
        // (The search's descents below its home level do not hold corners
        // to the bounds: one past them is no pose of this run.)
        if (c.x < cfg_.x_min || c.x > cfg_.x_max || c.y < cfg_.y_min || c.y > cfg_.y_max) continue;
        if (same_match(f, c.x, c.y, here, r->pose.x, r->pose.y) || !(c.error < rival_error)) continue;
        rival_error = c.error;
        rival = turned_score(c.x, c.y, f, c.angle);
    }
    // Settled.
    const value e = run.best_f();
    const value rise = value_times(e, real(EVOREG_SETTLED_RISE));
    const int32_t unit = angle_q16(rim_turn(here));
    const real lo = real_from_api(cfg_.angle_min), hi = real_from_api(cfg_.angle_max);
    bool is_settled = !run.cancelled();
    // A pose `away` steps off (1: none may be better; 2: none may come
    // within the rise): a corner, an angle step, or a size of the table at
    // the corner that keeps the centre.
    const auto check = [&](int32_t dx, int32_t dy, int32_t turns_away, Footprint f, int32_t away) {
        if (!is_settled) return;
        const int32_t a = angle + turns_away * unit;
        if (angle_to_real(a) < lo || angle_to_real(a) > hi) return;
        const int32_t qx = r->pose.x + dx + ((here.w - f.w) >> 1), qy = r->pose.y + dy + ((here.h - f.h) >> 1);
        if (qx < cfg_.x_min || qy < cfg_.y_min || qx > cfg_.x_max || qy > cfg_.y_max) return;
        if (!run.charge_extra(uint64_t(f.w) * uint64_t(f.h) * 2)) {
            is_settled = false;
            return;
        }
        const value v = turned_error(scene_, tmpl_, mask(), f.w, f.h, qx, qy, a, terms_, turned_).error;
        if (away > 1 ? v < rise : v < e) is_settled = false;
    };
    const auto apart = [](int32_t a, int32_t b) { return a * a > b * b ? a : b; };
    for (int32_t dy = -2; dy <= 2; ++dy)
        for (int32_t dx = -2; dx <= 2; ++dx)
            if (dx != 0 || dy != 0) check(dx, dy, 0, here, apart(dx < 0 ? -dx : dx, dy < 0 ? -dy : dy));
    for (int32_t t = -2; t <= 2; ++t)
        if (t != 0) check(0, 0, t, here, t < 0 ? -t : t);
    if (use_pyramid_) {
        SizeWindow w;
        window_from_table(pyramid_.scales(), pyramid_.size_count(), real_from_api(r->pose.s), &w);
        for (int32_t k = -2; k <= 2; ++k)
            if (k != 0 && w.valid[kSizeSteps + k])
                check(0, 0, 0, footprint_of(tmpl_.width, tmpl_.height, w.scale[kSizeSteps + k]),
                      k < 0 ? -k : k);
    }
    const value rival_limit = value_times(e, real(EVOREG_SETTLED_RISE));
    const auto clear_of = [&](real other, value other_error) {
        return real(1) - other >= real(EVOREG_RELIABLE_RIVAL_RATIO) * (real(1) - score) &&
               rival_limit < other_error;
    };
    bool reliable = is_settled && score >= real(EVOREG_RELIABLE_SCORE) && clear_of(rival, rival_error);
    // Rivals the candidates cannot show, asked only where they could change
    // the verdict, by the unturned verdict's sampled scans at the result's
    // size and angle (a repeated pattern's copies lie at it): where the
    // turned search gave the starts, the best match well separated from the
    // result anywhere, for its few candidates (its bands' descents meet at a
    // few places) hold no copy of it (the unturned search's, small turns'
    // starts, come from every position, as the unturned verdict trusts);
    // and copies nearer than that, more than 2 px away. (Not one function
    // with judge()'s: shared, the scans cost an auto-only firmware 8-46 B.)
    const TurnedFootprint *t = reliable ? turned_.get(tmpl_, mask(), r->fw, r->fh, angle) : nullptr;
    if (t != nullptr) {
        const int32_t half = (r->fw < r->fh ? r->fw : r->fh) / 2;
        FootprintRows rows(t->pixels, tmpl_, t->box.w, t->box.h, nullptr, nullptr);
        rows.set_mask(t->pixels + size_t(t->box.w) * size_t(t->box.h));
        const int32_t step = rival_scan_step(rows, t->box.w, t->box.h, half / 4 > 1 ? half / 4 : 1);
        RivalScan scans[2];
        int32_t n = 0;
        if (turned_search_.count() > 0)
            scans[n++] = RivalScan{{cfg_.x_min, cfg_.y_min, cfg_.x_max, cfg_.y_max}, step, r->pose.x, r->pose.y, half};
        const int32_t near_step = (2 * half + 31) / 32 > step ? (2 * half + 31) / 32 : step;
        if (half > 2)
            scans[n++] = RivalScan{{r->pose.x - half, r->pose.y - half, r->pose.x + half, r->pose.y + half},
                                   near_step, r->pose.x, r->pose.y, 2};
        for (int32_t k = 0; k < n && reliable; ++k) {
            value other_error = value_worst();
            const real other = scanned_rival<true>(run, *r, scans[k], &other_error);
            if (other > rival) rival = other;
            reliable = clear_of(other, other_error);
        }
    }
    r->pixel_comparisons = run.pixels();
    r->score = real_to_api(score);
    r->rival_score = real_to_api(rival);
    r->settled = is_settled;
    r->reliable = reliable;
}

// The same for a further match of evoreg_register_all(), its rival well
// separated from the matches before it too. Its own instance of judge(),
// which a firmware that never asks drops with it.
void Registration::verdict_among(Run &run, evoreg_result *r, const Placed *before,
                                 uint32_t count) {
    judge<true>(run, r, before, count);
}

namespace {

// a if kTurned, else b (two callables of different types).
template <bool kTurned, typename A, typename B>
const auto &either(const A &a, const B &b) {
    if constexpr (kTurned)
        return a;
    else
        return b;
}

}  // namespace

// The score at the best rival a sampled scan finds (sampled_minima()),
// each of its minima settled by descended_rival(), and its error in
// *error; -1 if there is none, if each descent walks back into the scan's
// excluded box around the result, or if the work does not fit
// (charge_extra()). kTurned: at the result's size and angle (the run's
// best), over the turned footprint's box (its pixels outside the turned
// rectangle weigh nothing); the scan's corners are the unturned
// footprint's, as the result's.
template <bool kTurned>
real Registration::scanned_rival(Run &run, const evoreg_result &r, const RivalScan &scan, value *error) {
    SampledMinima minima;
    int32_t ox = 0, oy = 0;  // the scanned box's corner from the footprint's
    if constexpr (kTurned) {
        const TurnedFootprint *t = turned_.get(tmpl_, mask(), r.fw, r.fh, angle_of(run.best_x()));
        if (t == nullptr) return real(-1);
        const TurnedBox &box = t->box;
        ox = box.ox, oy = box.oy;
        const RivalScan at_box{{scan.region[0] + ox, scan.region[1] + oy, scan.region[2] + ox, scan.region[3] + oy},
                               scan.step, scan.cx + ox, scan.cy + oy, scan.exclude};
        FootprintRows rows(t->pixels, tmpl_, box.w, box.h, nullptr, nullptr);
        rows.set_mask(t->pixels + size_t(box.w) * size_t(box.h));
        if (!run.charge_extra(rival_scan_cost(box.w, box.h, at_box))) return real(-1);
        sampled_minima(scene_, rows, box.w, box.h, at_box, &minima);
    } else {
        FootprintRows rows = objective_.rows(r.fw, r.fh);
        if (!run.charge_extra(rival_scan_cost(r.fw, r.fh, scan))) return real(-1);
        sampled_minima(scene_, rows, r.fw, r.fh, scan, &minima);
    }
    int32_t bx = 0, by = 0;
    *error = value_worst();
    for (int32_t c = 0; c < minima.count; ++c) {
        // The grid's corners are step px apart: a minimum lies within
        // step / 2 of one, a few steps more than that away only on a slope.
        int32_t x = minima.x[c] - ox, y = minima.y[c] - oy;
        value fx;
        if (!descended_rival<kTurned>(run, r, scan, scan.step + 2, &x, &y, &fx)) {
            if (!(fx < value_worst())) break;  // the work does not fit
            continue;
        }
        if (fx < *error) *error = fx, bx = x, by = y;
    }
    if (!(*error < value_worst())) return real(-1);
    if constexpr (kTurned) return turned_score(bx, by, Footprint{r.fw, r.fh}, angle_of(run.best_x()));
    return score_at(bx, by, r.fw, r.fh);
}

// From corner (*x, *y), a descent over positions alone at the result's
// size (kTurned: and angle), at most `steps` steps: where it ends in
// *x, *y, its error in *fx. False if it walks into the scan's excluded box
// around the result, or (*fx then value_worst()) if the work does not fit
// (charge_extra()).
template <bool kTurned>
bool Registration::descended_rival(Run &run, const evoreg_result &r, const RivalScan &scan, int32_t steps,
                                   int32_t *x, int32_t *y, value *fx) {
    const int32_t bounds[4] = {cfg_.x_min, cfg_.y_min, cfg_.x_max, cfg_.y_max};
    const real s = real_from_api(r.pose.s);
    SizeWindow w;
    for (int32_t k = 0; k <= 2 * kSizeSteps; ++k) w.valid[k] = false, w.scale[k] = s;
    w.valid[kSizeSteps] = true;
    w.shifted = 0;
    // The result's footprint (and angle) at every corner: qs is s, one size.
    const auto turned = [&](int32_t qx, int32_t qy, real, value *e) {
        if (!run.charge_extra(uint64_t(r.fw) * uint64_t(r.fh))) return false;
        *e = turned_error(scene_, tmpl_, mask(), r.fw, r.fh, qx, qy, angle_of(run.best_x()), terms_, turned_).error;
        return true;
    };
    const auto unturned = [&](int32_t qx, int32_t qy, real qs, value *e) { return extra_error(run, qx, qy, qs, e); };
    const auto &eval = either<kTurned>(turned, unturned);
    *fx = value_worst();
    if (!eval(*x, *y, s, fx)) return *fx = value_worst(), false;
    real qs = s;
    Step st = Step::kMoved;
    for (int32_t k = 0; k < steps && st == Step::kMoved; ++k) {
        st = descent_step(tmpl_.width, tmpl_.height, bounds, w, x, y, &qs, fx, eval);
        if (scan.excludes(*x, *y)) return false;
    }
    if (st == Step::kStopped) return *fx = value_worst(), false;
    return true;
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

}  // namespace evoreg
