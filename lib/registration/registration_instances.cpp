// Every instance (evoreg_register_all() in evoreg.h): the registration's
// result, then further matches from the pyramid search's final candidates,
// each polished and judged in a run of its own, so that the first result
// is evoreg_register()'s whatever follows. A file of its own: a firmware
// that calls evoreg_register() alone drops all of it.
#include "registration.h"

#include "../methods/polish.h"

namespace evoreg {

namespace {

// A polished candidate's footprint, as the suppression compares it.
struct Placed {
    int32_t x, y;
    Footprint f;
};

// Whether p is the same match as one of matches[0 .. count).
bool among(const evoreg_result *matches, uint32_t count, const Placed &p) {
    for (uint32_t k = 0; k < count; ++k)
        if (same_match(p.f, p.x, p.y, {matches[k].fw, matches[k].fh}, matches[k].pose.x,
                       matches[k].pose.y))
            return true;
    return false;
}

}  // namespace

// Candidate i evaluated and polished (polish_starts(): wide steps until no
// neighbour is better) in `run`, the run's best (the polished pose) in
// r's pose, error and footprint. False if the run stopped first.
bool Registration::polish_candidate(Run &run, uint32_t i, evoreg_result *r) {
    const Candidate &c = pyramid_.candidate(i);
    real x[kMaxDim] = {real_from_int(c.x), real_from_int(c.y), pyramid_.scale_of(c.size)};
    value v;
    if (!run.evaluate(x, &v) || !polish_starts(run, x, &v, 1)) return false;
    r->pose = pose_of(run.best_x());
    r->error = value_to_api(run.best_f());
    const Footprint f = footprint_of(tmpl_.width, tmpl_.height, run.best_x()[2]);
    r->fw = f.w;
    r->fh = f.h;
    return true;
}

evoreg_status Registration::run_all(evoreg_result *results, uint32_t capacity, uint32_t *count) {
    evoreg_result first = {};
    const evoreg_status st = run(&first);
    if (st != EVOREG_OK) return st;
    const real min_score = real_from_api(cfg_.min_score);
    *count = 0;
    if (real_from_api(first.score) < min_score) return EVOREG_OK;
    results[0] = first;
    *count = 1;
    if (capacity == 1 || !use_pyramid_ || first.evaluations == 0 ||
        first.stop == EVOREG_STOP_CALLBACK)
        return EVOREG_OK;
    // A candidate polished in a run of its own (the config's budgets, the
    // callback); with `judge`, the match it makes, judged in that run.
    enum class Done { kPolished, kStopped, kCancelled };
    const auto attempt = [&](uint32_t i, evoreg_result *r, bool judge) {
        Run run(problem_, cfg_.budget, cfg_.seed, cfg_.pixel_budget);
        if (cfg_.progress != nullptr) run.set_progress(progress, this);
        if (!polish_candidate(run, i, r)) return run.cancelled() ? Done::kCancelled : Done::kStopped;
        if (!judge) return Done::kPolished;
        r->evaluations = run.used();
        r->preprocess_evaluations = run.coarse_used();
        r->preprocess_pixel_comparisons = run.coarse_pixels();
        r->restarts = 0;
        r->stop = run.stop;
        verdict_among(run, r, results, *count);
        r->saturated = run.saturated();
        r->certified = 0;
        return Done::kPolished;
    };
    // Every candidate that is not results[0]'s match polished, for the
    // order of their polished errors.
    uint32_t order[EVOREG_MAX_CANDIDATES];
    evoreg_error errors[EVOREG_MAX_CANDIDATES];
    Placed placed[EVOREG_MAX_CANDIDATES];
    uint32_t n = 0;
    for (uint32_t i = 0; i < pyramid_.count(); ++i) {
        const Candidate &c = pyramid_.candidate(i);
        const Footprint f = pyramid_.footprint_of_size(c.size);
        if (same_match(f, c.x, c.y, {first.fw, first.fh}, first.pose.x, first.pose.y)) continue;
        evoreg_result r;
        const Done done = attempt(i, &r, false);
        if (done == Done::kCancelled) return EVOREG_OK;
        if (done == Done::kStopped) continue;
        errors[i] = r.error;
        placed[i] = Placed{r.pose.x, r.pose.y, {r.fw, r.fh}};
        // Best error first, the candidates' order among equal errors.
        uint32_t at = n++;
        while (at > 0 && errors[i] < errors[order[at - 1]]) {
            order[at] = order[at - 1];
            --at;
        }
        order[at] = i;
    }
    // Taken in that order unless the same match as one taken before; each
    // polished again in the run that judges it (the memo answers its
    // poses), so that its verdict has its search's work to draw on, as
    // evoreg_register()'s has.
    for (uint32_t k = 0; k < n && *count < capacity; ++k) {
        const uint32_t i = order[k];
        if (among(results, *count, placed[i])) continue;
        evoreg_result r = {};
        if (attempt(i, &r, true) != Done::kPolished) return EVOREG_OK;
        if (real_from_api(r.score) < min_score) return EVOREG_OK;
        results[(*count)++] = r;
    }
    return EVOREG_OK;
}

}  // namespace evoreg
