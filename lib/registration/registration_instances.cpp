// Every instance (evoreg_register_all() in evoreg.h): the registration's
// result, then further matches from the search for every instance's final
// candidates (PyramidSearch::search_every()) and the registration's, each
// polished (and grown into the instance it may lie inside: rescan())
// and judged in a run of its own, so that the first result is
// evoreg_register()'s whatever follows. A file of its own: a firmware that
// calls evoreg_register() alone drops all of it.
#include "registration.h"

#include "../kernels/mask.h"
#include "../kernels/resample.h"
#include "../methods/polish.h"
#include "../optim/descent.h"

namespace evoreg {

namespace {

// At most this many template pixels a sampled comparison reads, as the
// verdict's rival scan (kRivalSamples).
constexpr int32_t kSamples = kRivalSamples;

// A footprint's template on a sparse grid (every `every` px, from an
// eighth of the short side up, as the rival scan's), and the mismatch of
// a scene position with it over the samples that count: the mean squared
// difference for SSD, 1 - r for the zero-mean objective (r their
// zero-mean normalised correlation). It ranks positions and sizes for
// the objective to judge.
struct Sampled {
    int32_t every, gx, gy, ox, oy;
    uint8_t t[kSamples];
    uint8_t counts[kSamples];
    uint64_t n, st, stt;

    // The template resampled at the grid's pixels alone by the resampler's
    // rule (resample.h), so the cached footprint's values, without
    // resampling the footprint; with a mask, a sample counts when every
    // template pixel its bilinear weights reach counts (evoreg.h, cfg.mask).
    Sampled(const ImageView &tmpl, const ImageView *mask, int32_t fw, int32_t fh) {
        const int32_t short_side = fw < fh ? fw : fh;
        every = short_side / 8 > 1 ? short_side / 8 : 1;
        for (;;) {
            gx = (fw + every - 1) / every, gy = (fh + every - 1) / every;
            if (gx * gy <= kSamples) break;
            ++every;
        }
        ox = (fw - 1 - (gx - 1) * every) / 2, oy = (fh - 1 - (gy - 1) * every) / 2;
        n = st = stt = 0;
        for (int32_t j = 0; j < gy; ++j) {
            const Tap ty = AxisTaps(tmpl.height, fh, oy + j * every).next();
            for (int32_t i = 0; i < gx; ++i) {
                const Tap tx = AxisTaps(tmpl.width, fw, ox + i * every).next();
                const int32_t k = j * gx + i;
                t[k] = bilinear_sample(tmpl, tx, ty);
                counts[k] = !kMaskBuilt || mask == nullptr || sample_counts(*mask, tx, ty);
                n += counts[k], st += counts[k] * t[k], stt += counts[k] * uint64_t(t[k]) * t[k];
            }
        }
    }
    uint64_t samples() const { return uint64_t(gx) * uint64_t(gy); }
    // At corner (x, y) of a footprint inside the scene.
    template <bool kZeroMean>
    real mismatch(const ImageView &scene, int32_t x, int32_t y) const {
        if (n == 0) return real(2);
        uint64_t sa = 0, saa = 0, sat = 0, d2 = 0;
        for (int32_t j = 0; j < gy; ++j) {
            const uint8_t *a = scene.row(y + oy + j * every) + x + ox;
            const uint8_t *tj = t + j * gx, *cj = counts + j * gx;
            for (int32_t i = 0; i < gx; ++i) {
                const uint32_t p = uint32_t(a[i * every]) * cj[i], q = tj[i];
                if constexpr (kZeroMean) {
                    sa += p, saa += p * p, sat += p * q;
                } else {
                    const int32_t d = cj[i] != 0 ? int32_t(p) - int32_t(q) : 0;
                    d2 += uint32_t(d * d);
                }
            }
        }
        if constexpr (!kZeroMean) return real_ratio(d2, n * 65025u);
        // n <= 256 samples: each below 2^32, their roots' product below 2^32.
        const uint64_t va = n * saa - sa * sa, vt = n * stt - st * st;
        const int64_t cov = int64_t(n * sat) - int64_t(sa * st);
        const uint64_t den = isqrt64(va) * isqrt64(vt);
        if (den == 0) return real(1);
        const uint64_t num = uint64_t(cov < 0 ? -cov : cov);
        const real r = real_ratio(num > den ? den : num, den);
        return cov < 0 ? real(1) + r : real(1) - r;
    }
};

// Whether p is the same match as one of matches[0 .. count).
bool among(const Placed *matches, uint32_t count, const Placed &p) {
    for (uint32_t k = 0; k < count; ++k)
        if (same_match(p.f, p.x, p.y, matches[k].f, matches[k].x, matches[k].y)) return true;
    return false;
}

Placed placed_of(const evoreg_result &r) {
    return Placed{r.pose.x, r.pose.y, {r.fw, r.fh}, real_from_api(r.pose.s)};
}

}  // namespace

// Candidate i evaluated and polished (polish_starts(): wide steps until no
// neighbour is better) in `run`, then, if the instance that contains it
// (rescan()) errs less, that pose polished in turn; the run's best (the
// better of the two) in r's pose, error and footprint. With `known` (the
// pose an earlier call for the same candidate returned), that pose is
// polished in place of the rescan: the same result, without its work.
// False if the run stopped first.
bool Registration::polish_candidate(Run &run, const Candidate &c, const real *known, evoreg_result *r) {
    real x[kMaxDim] = {real_from_int(c.x), real_from_int(c.y), pyramid_.scale_of(c.size)};
    value v;
    if (!run.evaluate(x, &v) || !polish_starts(run, x, &v, 1)) return false;
    real grown[kMaxDim];
    value grown_v = value_worst();
    bool grow = false;
    if (known != nullptr) {
        for (int d = 0; d < kMaxDim; ++d) grown[d] = known[d];
        grow = !(grown[0] == x[0] && grown[1] == x[1] && grown[2] == x[2]);
    } else {
        if (!rescan(run, x, grown, &grown_v)) return false;
        grow = grown_v < v;
    }
    if (grow && (!run.evaluate(grown, &grown_v) || !polish_starts(run, grown, &grown_v, 1)))
        return false;
    r->pose = pose_of(run.best_x());
    r->error = value_to_api(run.best_f());
    const Footprint f = footprint_of(tmpl_.width, tmpl_.height, run.best_x()[2]);
    r->fw = f.w;
    r->fh = f.h;
    return true;
}

// A candidate the pyramid search places on an instance may lie inside it
// rather than cover it: the coarse levels blur the instance's border into
// what surrounds it, so that a smaller footprint within it errs less
// there, and the search settles on it level by level (bench_user --group
// instances: polished candidates 1.1-1.6 times smaller than the copy they
// lie in, most sharing one of its edges, their errors 10-30 times the
// copy's). The polish cannot grow one into the instance: its larger
// neighbours keep the footprint's centre, the instance's corner is off it.
// So the footprints that contain the polished one's (x), up to twice its
// sides (it covers a quarter of the instance or more), every other size of
// the table, are scanned at the corners of a grid over the positions that
// contain it, inside the scene, their mismatch sampled (Sampled); the
// grid's step is the template's correlation step (rival_scan_step(), as
// the rival scan's grid) scaled to each size, so that the instance lies in
// the valley of a corner. The best corner of each size competes; the best
// kRivals by the sampled mismatch are judged by the objective, and the
// best of them is descended over positions at its size (as the rival scan
// settles its minima): into *out, its error *out_v (value_worst(): none).
// Work outside the evaluation budget, as the pyramid's (charged to the
// pixel budget, counted as coarse evaluations). False if the run stopped.
bool Registration::rescan(Run &run, const real *x, real *out, value *out_v) {
    *out_v = value_worst();
    const Footprint f = footprint_of(tmpl_.width, tmpl_.height, x[2]);
    const int32_t px = real_round(x[0]), py = real_round(x[1]);
    const int32_t bounds[4] = {cfg_.x_min, cfg_.y_min, cfg_.x_max, cfg_.y_max};
    const bool zero_mean = terms_.zero_mean();
    const auto short_of = [](Footprint g) { return g.w < g.h ? g.w : g.h; };
    // The grid: the template's correlation step at its own size (the
    // table's nearest at most: the cache holds those), in px of f, at
    // least 1.
    int32_t step;
    {
        uint32_t own = 0;
        while (own + 1 < pyramid_.size_count() && !(real(1) < pyramid_.scale_of(int32_t(own + 1)))) ++own;
        const Footprint t = pyramid_.footprint_of_size(int32_t(own));
        FootprintRows rows = objective_.rows(t.w, t.h);
        step = rival_scan_step(rows, t.w, t.h, short_of(t) / 8 > 1 ? short_of(t) / 8 : 1);
        step = step * short_of(f) / short_of(t) > 1 ? step * short_of(f) / short_of(t) : 1;
    }
    struct Seed {
        int32_t x, y, size, grid;
        real m;
    };
    Seed seeds[kRivals];
    int32_t count = 0;
    uint32_t seen = 0;
    for (uint32_t k = 0; k < pyramid_.size_count(); ++k) {
        const Footprint g = pyramid_.footprint_of_size(int32_t(k));
        if (g.w > 2 * f.w || g.h > 2 * f.h) break;  // the table ascends in both sides
        if (g.w < f.w || g.h < f.h || g == f) continue;
        // Every other size: the one between differs by a pixel in a side,
        // its aligned corner within the polish's +-1 px of the scanned
        // size's.
        if (seen++ % 2 != 0) continue;
        int32_t x0 = px + f.w - g.w, y0 = py + f.h - g.h, x1 = px, y1 = py;
        x0 = x0 > bounds[0] ? x0 : bounds[0], y0 = y0 > bounds[1] ? y0 : bounds[1];
        x0 = x0 > 0 ? x0 : 0, y0 = y0 > 0 ? y0 : 0;
        x1 = x1 < bounds[2] ? x1 : bounds[2], y1 = y1 < bounds[3] ? y1 : bounds[3];
        x1 = x1 < scene_.width - g.w ? x1 : scene_.width - g.w;
        y1 = y1 < scene_.height - g.h ? y1 : scene_.height - g.h;
        if (x1 < x0 || y1 < y0) continue;
        const int32_t grid = step * short_of(g) / short_of(f) > 1 ? step * short_of(g) / short_of(f) : 1;
        const Sampled sampled(tmpl_, mask(), g.w, g.h);
        const uint64_t corners = uint64_t((x1 - x0) / grid + 1) * uint64_t((y1 - y0) / grid + 1);
        if (!run.charge(corners * sampled.samples())) return false;
        run.count_coarse(corners);
        Seed best = {x0, y0, int32_t(k), grid, real(3)};
        for (int32_t qy = y0; qy <= y1; qy += grid)
            for (int32_t qx = x0; qx <= x1; qx += grid) {
                const real m = zero_mean ? sampled.mismatch<true>(scene_, qx, qy)
                                         : sampled.mismatch<false>(scene_, qx, qy);
                if (m < best.m) best.m = m, best.x = qx, best.y = qy;
            }
        if (count == kRivals && !(best.m < seeds[kRivals - 1].m)) continue;
        int32_t at = count < kRivals ? count++ : kRivals - 1;
        for (; at > 0 && best.m < seeds[at - 1].m; --at) seeds[at] = seeds[at - 1];
        seeds[at] = best;
    }
    // The objective at a pose, charged as the pyramid's full-resolution work.
    const auto error_at = [&](int32_t qx, int32_t qy, Footprint g, value *e) {
        if (!run.charge(uint64_t(g.w) * uint64_t(g.h))) return false;
        run.count_coarse(1);
        *e = objective_.at(qx, qy, g.w, g.h).error;
        return true;
    };
    int32_t chosen = -1;
    value best = value_worst();
    for (int32_t i = 0; i < count; ++i) {
        value e;
        if (!error_at(seeds[i].x, seeds[i].y, pyramid_.footprint_of_size(seeds[i].size), &e)) return false;
        if (e < best) best = e, chosen = i;
    }
    if (chosen < 0) return true;
    const Seed &c = seeds[chosen];
    const Footprint g = pyramid_.footprint_of_size(c.size);
    real s = pyramid_.scale_of(c.size);
    // Positions alone, at most the grid and two steps (a corner lies within
    // half the grid of the minimum, a few steps more only on a slope).
    SizeWindow w;
    for (int32_t j = 0; j <= 2 * kSizeSteps; ++j) w.valid[j] = false, w.scale[j] = s;
    w.valid[kSizeSteps] = true;
    w.shifted = 0;
    const auto eval = [&](int32_t qx, int32_t qy, real, value *e) { return error_at(qx, qy, g, e); };
    int32_t bx = c.x, by = c.y;
    Step st = Step::kMoved;
    for (int32_t t = 0; t < c.grid + 2 && st == Step::kMoved; ++t)
        st = descent_step(tmpl_.width, tmpl_.height, bounds, w, &bx, &by, &s, &best, eval);
    if (st == Step::kStopped) return false;
    out[0] = real_from_int(bx), out[1] = real_from_int(by), out[2] = s;
    *out_v = best;
    return true;
}

evoreg_status Registration::run_all(evoreg_result *results, uint32_t capacity, uint32_t *count) {
    // The further matches' candidates: the search for every instance
    // (PyramidSearch::search_every()), in a run of its own (the config's
    // budgets, the callback) before the registration, whose memo then
    // takes the pyramid's levels over (the registration's results do not
    // depend on what the search left in the footprint cache). A search
    // that stops adds none (its final list is made at its end).
    Candidate found[EVOREG_MAX_CANDIDATES];
    uint32_t found_count = 0;
    if (capacity > 1 && use_pyramid_ && !turning()) {
        Run run(problem_, cfg_.budget, cfg_.seed, cfg_.pixel_budget);
        budget_run(run);
        if (pyramid_.search_every(run))
            for (uint32_t i = 0; i < pyramid_.count(); ++i) found[found_count++] = pyramid_.candidate(i);
    }
    evoreg_result first = {};
    const evoreg_status st = run(&first);
    if (st != EVOREG_OK) return st;
    const real min_score = real_from_api(cfg_.min_score);
    *count = 0;
    if (real_from_api(first.score) < min_score) return EVOREG_OK;
    // The caller's array holds results of the size its header gives them
    // (write_result()); the matches taken so far, as placed.
    uint8_t *out = reinterpret_cast<uint8_t *>(results);
    const size_t stride = result_bytes();
    Placed taken[EVOREG_MAX_CANDIDATES];
    __builtin_memcpy(out, &first, stride);
    taken[0] = placed_of(first);
    *count = 1;
    if (capacity == 1 || !use_pyramid_ || turning() || first.evaluations == 0 ||
        first.stop == EVOREG_STOP_CALLBACK)
        return EVOREG_OK;
    // A candidate polished in a run of its own (the config's budgets, the
    // callback); with `judge`, the match it makes, judged in that run.
    enum class Done { kPolished, kStopped, kCancelled };
    Placed placed[EVOREG_MAX_CANDIDATES];
    const auto attempt = [&](uint32_t i, evoreg_result *r, bool judge) {
        Run run(problem_, cfg_.budget, cfg_.seed, cfg_.pixel_budget);
        if (cfg_.progress != nullptr) run.set_progress(progress, this);
        real known[kMaxDim];
        if (judge)
            known[0] = real_from_int(placed[i].x), known[1] = real_from_int(placed[i].y),
            known[2] = placed[i].s;
        if (!polish_candidate(run, found[i], judge ? known : nullptr, r))
            return run.cancelled() ? Done::kCancelled : Done::kStopped;
        if (!judge) return Done::kPolished;
        r->evaluations = run.used();
        r->preprocess_evaluations = run.coarse_used();
        r->preprocess_pixel_comparisons = run.coarse_pixels();
        r->restarts = 0;
        r->stop = run.stop;
        verdict_among(run, r, taken, *count);
        r->saturated = run.saturated();
        r->certified = 0;
        return Done::kPolished;
    };
    // The registration's own final candidates merged in (where the search
    // for every instance stopped, or did not run, they are all there is).
    CandidateList merged = {found, found_count, EVOREG_MAX_CANDIDATES};
    for (uint32_t i = 0; i < pyramid_.count(); ++i) pyramid_.offer(merged, pyramid_.candidate(i), 0);
    found_count = merged.count;
    // Every candidate that is not results[0]'s match polished, for the
    // order of their polished errors.
    uint32_t order[EVOREG_MAX_CANDIDATES];
    evoreg_error errors[EVOREG_MAX_CANDIDATES];
    uint32_t n = 0;
    for (uint32_t i = 0; i < found_count; ++i) {
        const Candidate &c = found[i];
        const Footprint f = pyramid_.footprint_of_size(c.size);
        if (same_match(f, c.x, c.y, {first.fw, first.fh}, first.pose.x, first.pose.y)) continue;
        evoreg_result r;
        const Done done = attempt(i, &r, false);
        if (done == Done::kCancelled) return EVOREG_OK;
        if (done == Done::kStopped) continue;
        errors[i] = r.error;
        placed[i] = placed_of(r);
        // Best error first, the candidates' order among equal errors.
        uint32_t at = n++;
        while (at > 0 && errors[i] < errors[order[at - 1]]) {
            order[at] = order[at - 1];
            --at;
        }
        order[at] = i;
    }
    // Taken in that order unless the same match as one taken before; each
    // polished again in the run that judges it, from the candidate and from
    // the pose its first run found (the memo answers their poses; the
    // rescan is not repeated), so that its verdict has its search's work to
    // draw on, as evoreg_register()'s has.
    for (uint32_t k = 0; k < n && *count < capacity; ++k) {
        const uint32_t i = order[k];
        if (among(taken, *count, placed[i])) continue;
        evoreg_result r = {};
        if (attempt(i, &r, true) != Done::kPolished) return EVOREG_OK;
        if (real_from_api(r.score) < min_score) return EVOREG_OK;
        set_turn(nullptr, &r);
        __builtin_memcpy(out + size_t(*count) * stride, &r, stride);
        taken[(*count)++] = placed_of(r);
    }
    return EVOREG_OK;
}

}  // namespace evoreg
