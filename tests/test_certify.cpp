// certify() (lib/methods/exhaustive.h), through the library's internals, in both
// builds, against a plain scan of every footprint size at every position:
// on small synthetic scenes (noise, flat regions, periodic patterns, smooth
// ramps) it certifies the true minimum, finds it from any other pose of the
// walk (the first in walk order among equal errors, the run's best then
// that pose), reports the best rival exactly when asked, and stops when its
// unit limit is reached. And the one error function (lib/objective/error.h)
// is what every path computes: its formula on hand-made sums, and the
// objective (cached and streamed), the pyramid search's level-0 candidates
// (stored and streamed levels) and certify() agreeing with it bit for bit,
// on sums taken pixel by pixel here.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

extern "C" {
#include <cmocka.h>

#include "support.h"
}

#include "../lib/methods/certify.h"
#include "../lib/methods/exhaustive.h"
#include "../lib/methods/pyramid_search.h"
#include "../lib/objective/error.h"
#include "../lib/objective/zero_mean_bound.h"
#include "../lib/objective/footprint_cache.h"
#include "../lib/common/footprint_sizes.h"
#include "../lib/objective/objective.h"
#include "../lib/optim/optimiser.h"
#include "../lib/kernels/resample.h"
#include "../lib/common/workspace.h"

using namespace evoreg;

namespace {

enum Kind { kNoise, kFlat, kPeriodic, kSmooth, kKinds };
const char *const kKindNames[kKinds] = {"noise", "flat", "periodic", "smooth"};

struct Image {
    uint8_t *px;
    ImageView view;
};

Image make_image(int32_t w, int32_t h) {
    Image im;
    im.px = static_cast<uint8_t *>(malloc(size_t(w) * size_t(h)));
    assert_non_null(im.px);
    im.view = ImageView{im.px, w, h, size_t(w)};
    return im;
}

// A scene of the kind: every pixel from the seed.
Image make_scene(Kind kind, int32_t w, int32_t h, uint64_t *rng) {
    Image im = make_image(w, h);
    switch (kind) {
    case kNoise:
        for (int32_t i = 0; i < w * h; ++i) im.px[i] = uint8_t(test_rand(rng));
        break;
    case kFlat: {
        // A few constant rectangles of three grey levels on a constant
        // background: flat stretches where every bound is blind, and ties.
        memset(im.px, 120, size_t(w) * size_t(h));
        const uint8_t levels[3] = {40, 120, 200};
        const int32_t n = test_rand_range(rng, 2, 5);
        for (int32_t r = 0; r < n; ++r) {
            const int32_t x0 = test_rand_range(rng, 0, w - 2), y0 = test_rand_range(rng, 0, h - 2);
            const int32_t x1 = test_rand_range(rng, x0 + 1, w), y1 = test_rand_range(rng, y0 + 1, h);
            const uint8_t v = levels[test_rand_range(rng, 0, 2)];
            for (int32_t y = y0; y < y1; ++y)
                for (int32_t x = x0; x < x1; ++x) im.px[y * w + x] = v;
        }
        break;
    }
    case kPeriodic: {
        // Stripes or a checkerboard: many poses alike, one period apart.
        const int32_t px = test_rand_range(rng, 2, 6), py = test_rand_range(rng, 2, 6);
        const bool checker = test_rand_range(rng, 0, 1) == 1;
        for (int32_t y = 0; y < h; ++y)
            for (int32_t x = 0; x < w; ++x) {
                const int32_t on = checker ? ((x / px) + (y / py)) & 1 : (x % px) < px / 2 + 1;
                im.px[y * w + x] = uint8_t(on ? 210 : 45);
            }
        break;
    }
    case kSmooth:
    default: {
        // A ramp with a little noise.
        const int32_t gx = test_rand_range(rng, -6, 6), gy = test_rand_range(rng, -6, 6);
        for (int32_t y = 0; y < h; ++y)
            for (int32_t x = 0; x < w; ++x) {
                int32_t v = 128 + gx * (x - w / 2) + gy * (y - h / 2) + test_rand_range(rng, -3, 3);
                im.px[y * w + x] = uint8_t(v < 0 ? 0 : (v > 255 ? 255 : v));
            }
        break;
    }
    }
    return im;
}

// The registration's pieces for one scene and template: a footprint cache,
// the ImageProblem, the Problem over the objective.
struct Harness {
    ImageView scene, tmpl;
    real penalty;
    ErrorTerms terms;  // the problem's (ImageProblem points at them)
    FootprintCache cache;
    uint8_t *cache_room;
    ImageProblem im;
    Problem p;

    static const uint8_t *resampled(void *ctx, int32_t fw, int32_t fh) {
        Harness *h = static_cast<Harness *>(ctx);
        return h->cache.get(h->tmpl, 0, fw, fh);
    }
    static value f(void *ctx, const real *x) {
        Harness *h = static_cast<Harness *>(ctx);
        const Footprint fp = footprint_of(h->tmpl.width, h->tmpl.height, x[2]);
        return footprint_error(h->scene, resampled(ctx, fp.w, fp.h), fp.w, fp.h, real_round(x[0]),
                               real_round(x[1]), h->terms)
            .error;
    }
    static uint64_t cost(void *ctx, const real *x) {
        Harness *h = static_cast<Harness *>(ctx);
        const Footprint fp = footprint_of(h->tmpl.width, h->tmpl.height, x[2]);
        return uint64_t(fp.w) * uint64_t(fp.h);
    }
};

struct Case {
    int32_t x_min, x_max, y_min, y_max, stride;
    real s_min, s_max;
};

// The objective: the paper's (SSD) or the zero-mean one.
void setup(Harness *h, const ImageView &scene, const ImageView &tmpl, real penalty, const Case &c,
           int32_t objective = EVOREG_OBJECTIVE_SSD) {
    h->scene = scene;
    h->tmpl = tmpl;
    h->penalty = penalty;
    const Footprint largest = footprint_of(tmpl.width, tmpl.height, c.s_max);
    const size_t area = size_t(largest.w) * size_t(largest.h);
    const uint32_t slots = 64;
    const size_t pool = FootprintCache::pool_for(slots, area);
    const size_t bytes = FootprintCache::bytes(slots, pool) + kAlign;
    h->cache_room = static_cast<uint8_t *>(malloc(bytes));
    assert_non_null(h->cache_room);
    Arena arena(h->cache_room, bytes);
    assert_true(h->cache.carve(arena, slots, area, pool));
    h->terms = error_terms(tmpl, objective, penalty);
    h->im = ImageProblem{scene, tmpl, &h->terms, Harness::resampled, h, nullptr, 0, nullptr};
    h->p = Problem{};
    h->p.dim = 3;
    h->p.lower[0] = real_from_int(c.x_min), h->p.upper[0] = real_from_int(c.x_max);
    h->p.lower[1] = real_from_int(c.y_min), h->p.upper[1] = real_from_int(c.y_max);
    h->p.lower[2] = c.s_min, h->p.upper[2] = c.s_max;
    h->p.discrete[0] = h->p.discrete[1] = true;
    h->p.discrete[2] = false;
    h->p.f = Harness::f;
    h->p.ctx = h;
    h->p.value_scale = value(1);
    h->p.cost = Harness::cost;
    h->p.images = &h->im;
}

// One pose of the walk and its error.
struct Pose {
    ExactPose pose;
    value error;
    uint32_t size;
};

bool near(const ExactPose &a, const ExactPose &b) {
    return abs(a.x - b.x) <= 1 && abs(a.y - b.y) <= 1 && abs(a.fw - b.fw) <= 1 &&
           abs(a.fh - b.fh) <= 1;
}

// The plain scan: every size (the walk's scale for each), every stride-th
// position; the first least error in walk order, the last pose with that
// error, the best rival (poses not near the first), and up to `room`
// poses of the walk sampled for incumbents.
struct Scan {
    Pose best, last_tie, rival;
    bool have_rival;
    Pose sample[16];
    uint32_t samples;
    uint64_t pairs;
};

Scan plain_scan(Harness *h, const Case &c, uint64_t *rng) {
    Scan s = {};
    bool have = false;
    FootprintSizes sizes(h->tmpl.width, h->tmpl.height, c.s_min, c.s_max);
    Footprint f;
    real sc;
    for (uint32_t k = 0; sizes.next(&f, &sc); ++k)
        for (int32_t y = c.y_min; y <= c.y_max; y += c.stride)
            for (int32_t x = c.x_min; x <= c.x_max; x += c.stride) {
                const uint8_t *t = Harness::resampled(h, f.w, f.h);
                const value e = footprint_error(h->scene, t, f.w, f.h, x, y, h->terms).error;
                const Pose here = {{x, y, f.w, f.h, sc}, e, k};
                ++s.pairs;
                if (!have || e < s.best.error) {
                    s.best = s.last_tie = here;
                    have = true;
                } else if (e == s.best.error) {
                    s.last_tie = here;
                }
                if (s.samples < 16 && test_rand_range(rng, 0, 400) == 0) s.sample[s.samples++] = here;
            }
    // The rival of the first minimum: a second pass, now that it is known.
    FootprintSizes again(h->tmpl.width, h->tmpl.height, c.s_min, c.s_max);
    for (uint32_t k = 0; again.next(&f, &sc); ++k)
        for (int32_t y = c.y_min; y <= c.y_max; y += c.stride)
            for (int32_t x = c.x_min; x <= c.x_max; x += c.stride) {
                const ExactPose q = {x, y, f.w, f.h, sc};
                if (near(q, s.best.pose)) continue;
                const uint8_t *t = Harness::resampled(h, f.w, f.h);
                const value e = footprint_error(h->scene, t, f.w, f.h, x, y, h->terms).error;
                if (!s.have_rival || e < s.rival.error) s.rival = Pose{q, e, k}, s.have_rival = true;
            }
    if (s.samples == 0) s.sample[s.samples++] = s.last_tie;
    return s;
}

bool same_pose(const ExactPose &a, const ExactPose &b) {
    return a.x == b.x && a.y == b.y && a.fw == b.fw && a.fh == b.fh;
}

size_t scratch_for(const Harness &h, const Case &c) {
    const Footprint largest = footprint_of(h.tmpl.width, h.tmpl.height, c.s_max);
    const Cover cover = exhaustive_cover(h.scene.width, h.scene.height, c.x_min, c.x_max, c.y_min,
                                         c.y_max, largest.w, largest.h);
    if (Error::zero_mean_bound_holds(h.terms)) return ZeroMeanBound::bytes(cover.w, cover.h);
    return exhaustive_scratch_bytes(cover.w, cover.h);
}

// certify() from `from` in a fresh run (pixel_budget 0: none) on the
// harness's images, or on `images` when given.
CertifyResult run_certify(Harness *h, const Case &c, const Pose &from, const CertifyOptions &o,
                          size_t scratch_bytes, Run **out_run, uint64_t pixel_budget = 0,
                          const ImageProblem *images = nullptr) {
    alignas(16) static uint8_t room[1 << 20];
    assert_true(scratch_bytes + kAlign <= sizeof room);
    Arena scratch(room, scratch_bytes + kAlign);
    Run *run = new Run(h->p, UINT32_MAX, 1, pixel_budget);
    CertifyOptions options = o;
    options.stride = c.stride;
    const CertifyResult r = certify(*run, images != nullptr ? *images : h->im, scratch, from.pose,
                                    from.error, options);
    *out_run = run;
    return r;
}

// Whether a pose is one of the walk's: in the box, on the stride, a size
// of the walk.
bool in_walk(const Harness &h, const Case &c, const ExactPose &q) {
    if (q.x < c.x_min || q.x > c.x_max || q.y < c.y_min || q.y > c.y_max ||
        (q.x - c.x_min) % c.stride != 0 || (q.y - c.y_min) % c.stride != 0)
        return false;
    FootprintSizes sizes(h.tmpl.width, h.tmpl.height, c.s_min, c.s_max);
    Footprint f;
    real sc;
    while (sizes.next(&f, &sc))
        if (f.w == q.fw && f.h == q.fh) return true;
    return false;
}

// A pose outside the walk is no incumbent, whatever error it is given: the
// proof finds the minimum from scratch (kImproved), and the run holds it.
void check_outside_incumbents(Harness *h, const Case &c, const Scan &s, size_t bytes) {
    const ExactPose m = s.best.pose;
    const ExactPose outside[] = {
        {c.x_min - 1, m.y, m.fw, m.fh, m.s}, {c.x_max + 1, m.y, m.fw, m.fh, m.s},
        {m.x, c.y_min - 1, m.fw, m.fh, m.s}, {m.x, c.y_max + 1, m.fw, m.fh, m.s},
        {m.x + 1, m.y, m.fw, m.fh, m.s},     {m.x, m.y + 1, m.fw, m.fh, m.s},
        {m.x, m.y, 0, 0, m.s},               {m.x, m.y, m.fw + 1000, m.fh + 1000, m.s},
    };
    int tried = 0;
    for (const ExactPose &q : outside) {
        if (in_walk(*h, c, q)) continue;
        Run *run = nullptr;
        const CertifyResult r = run_certify(h, c, Pose{q, value(0), 0}, CertifyOptions(), bytes, &run);
        assert_int_equal(int(r.outcome), int(Certificate::kImproved));
        assert_true(same_pose(r.best, s.best.pose));
        assert_true(r.error == s.best.error);
        assert_true(run->best_f() == s.best.error);
        delete run;
        ++tried;
    }
    assert_true(tried >= 6);
    // Stopped before it met any pose: the result is the pose and error it
    // was given.
    const ExactPose q = outside[0];
    CertifyOptions o;
    o.unit_limit = 1;
    Run *run = nullptr;
    const CertifyResult r = run_certify(h, c, Pose{q, value(3), 0}, o, bytes, &run);
    assert_int_equal(int(r.outcome), int(Certificate::kStopped));
    assert_true(same_pose(r.best, q));
    assert_true(r.error == value(3));
    assert_int_equal(run->used(), 0);
    delete run;
}

// A template the registration's cache cannot hold (a workspace limit
// streams it): the positions the bounds keep are evaluated through the
// run, to the same answers.
const uint8_t *no_template(void *, int32_t, int32_t) { return nullptr; }

void check_refused_template(Harness *h, const Case &c, const Scan &s, size_t bytes) {
    ImageProblem refusing = h->im;
    refusing.resampled = no_template;
    Run *run = nullptr;
    CertifyResult r = run_certify(h, c, s.best, CertifyOptions(), bytes, &run, 0, &refusing);
    assert_int_equal(int(r.outcome), int(Certificate::kCertified));
    assert_true(same_pose(r.best, s.best.pose));
    delete run;
    r = run_certify(h, c, s.sample[0], CertifyOptions(), bytes, &run, 0, &refusing);
    const bool is_best = same_pose(s.sample[0].pose, s.best.pose);
    assert_int_equal(int(r.outcome), int(is_best ? Certificate::kCertified : Certificate::kImproved));
    assert_true(same_pose(r.best, s.best.pose));
    assert_true(r.error == s.best.error);
    if (!is_best) assert_true(run->best_f() == s.best.error);
    delete run;
}

// Every unit limit short of the units the proof bought stops it (kStopped,
// the run left running, no more bought than the limit), and those units
// suffice; a pixel budget short of the run's stops the run itself.
void check_stops(Harness *h, const Case &c, const Scan &s, size_t bytes) {
    Run *run = nullptr;
    const CertifyResult full = run_certify(h, c, s.sample[0], CertifyOptions(), bytes, &run);
    const uint64_t pixels = run->pixels();
    delete run;
    CertifyOptions o;
    for (o.unit_limit = kMeterChunk; o.unit_limit < full.units; o.unit_limit += kMeterChunk) {
        const CertifyResult r = run_certify(h, c, s.sample[0], o, bytes, &run);
        assert_int_equal(int(r.outcome), int(Certificate::kStopped));
        assert_true(r.units <= o.unit_limit);
        assert_false(run->stopped());
        delete run;
    }
    o.unit_limit = full.units;
    CertifyResult r = run_certify(h, c, s.sample[0], o, bytes, &run);
    assert_int_equal(int(r.outcome), int(full.outcome));
    assert_true(same_pose(r.best, full.best));
    delete run;
    for (uint64_t budget = 1; budget < pixels; budget += budget / 4 + 1) {
        r = run_certify(h, c, s.sample[0], CertifyOptions(), bytes, &run, budget);
        assert_int_equal(int(r.outcome), int(Certificate::kStopped));
        assert_true(run->stopped());
        assert_true(run->pixels() <= budget);
        delete run;
    }
}

void check_case(Harness *h, const Case &c, uint64_t *rng, const char *what) {
    const Scan s = plain_scan(h, c, rng);
    const size_t bytes = scratch_for(*h, c);
    Run *run = nullptr;
    // From the minimum: certified, nothing evaluated through the run.
    CertifyResult r = run_certify(h, c, s.best, CertifyOptions(), bytes, &run);
    if (r.outcome != Certificate::kCertified || !same_pose(r.best, s.best.pose))
        fail_msg("%s: the minimum (%d, %d) %dx%d not certified (outcome %d, best (%d, %d) %dx%d)",
                 what, s.best.pose.x, s.best.pose.y, s.best.pose.fw, s.best.pose.fh,
                 int(r.outcome), r.best.x, r.best.y, r.best.fw, r.best.fh);
    assert_true(r.error == s.best.error);
    assert_int_equal(run->used(), 0);
    delete run;
    // Without scratch: the same, every position evaluated.
    r = run_certify(h, c, s.best, CertifyOptions(), 0, &run);
    assert_int_equal(int(r.outcome), int(Certificate::kCertified));
    delete run;
    // From the last pose that ties it, and from sampled poses: the first
    // minimum, which the run then holds.
    for (uint32_t i = 0; i <= s.samples; ++i) {
        const Pose &from = i == s.samples ? s.last_tie : s.sample[i];
        r = run_certify(h, c, from, CertifyOptions(), bytes, &run);
        const bool is_best = same_pose(from.pose, s.best.pose);
        if (int(r.outcome) != int(is_best ? Certificate::kCertified : Certificate::kImproved) ||
            !same_pose(r.best, s.best.pose) || !(r.error == s.best.error))
            fail_msg("%s: from (%d, %d) %dx%d: outcome %d, best (%d, %d) %dx%d; the scan's "
                     "(%d, %d) %dx%d",
                     what, from.pose.x, from.pose.y, from.pose.fw, from.pose.fh, int(r.outcome),
                     r.best.x, r.best.y, r.best.fw, r.best.fh, s.best.pose.x, s.best.pose.y,
                     s.best.pose.fw, s.best.pose.fh);
        if (!is_best) {
            const Footprint f = footprint_of(h->tmpl.width, h->tmpl.height, run->best_x()[2]);
            assert_int_equal(real_round(run->best_x()[0]), s.best.pose.x);
            assert_int_equal(real_round(run->best_x()[1]), s.best.pose.y);
            assert_int_equal(f.w, s.best.pose.fw);
            assert_int_equal(f.h, s.best.pose.fh);
            assert_true(run->best_f() == s.best.error);
        }
        delete run;
    }
    // The best rival, exactly, below a floor above it; none below a floor
    // at or under it.
    if (s.have_rival) {
        CertifyOptions o;
        o.rival_floor = s.rival.error + value(1);
        r = run_certify(h, c, s.best, o, bytes, &run);
        assert_int_equal(int(r.outcome), int(Certificate::kCertified));
        assert_true(r.rival_checked);
        assert_true(r.rival_below_floor);
        assert_true(r.rival_error == s.rival.error);
        assert_false(near(r.rival, s.best.pose));
        delete run;
        if (s.rival.error > s.best.error) {
            o.rival_floor = s.rival.error;
            r = run_certify(h, c, s.best, o, bytes, &run);
            assert_true(r.rival_checked);
            assert_false(r.rival_below_floor);
            delete run;
        }
    }
    // A unit limit far below the work: stopped, the run still running.
    CertifyOptions o;
    o.unit_limit = 1;
    r = run_certify(h, c, s.sample[0], o, bytes, &run);
    assert_int_equal(int(r.outcome), int(Certificate::kStopped));
    assert_false(run->stopped());
    delete run;
    check_outside_incumbents(h, c, s, bytes);
    check_refused_template(h, c, s, bytes);
    check_stops(h, c, s, bytes);
}

// check_case() on `per_kind` cases of each kind from the seed, each with
// one of the penalties, for the objective; returns how many were run.
int check_cases(uint64_t seed, int per_kind, const double *penalties, int penalty_count,
                int32_t objective = EVOREG_OBJECTIVE_SSD) {
    uint64_t rng = seed;
    int cases = 0;
    for (int kind = 0; kind < kKinds; ++kind)
        for (int k = 0; k < per_kind; ++k) {
            const int32_t sw = test_rand_range(&rng, 16, 34), sh = test_rand_range(&rng, 16, 34);
            Image scene = make_scene(Kind(kind), sw, sh, &rng);
            // The template: a region of the scene resampled (an exact match at
            // some size), brightened at times, or noise.
            const int32_t tw = test_rand_range(&rng, 3, 10), th = test_rand_range(&rng, 3, 10);
            const int32_t rw = test_rand_range(&rng, 4, sw / 2), rh = test_rand_range(&rng, 4, sh / 2);
            Image tmpl = make_image(tw, th);
            const bool noise = k % 4 == 3;
            if (noise) {
                for (int32_t i = 0; i < tw * th; ++i) tmpl.px[i] = uint8_t(test_rand(&rng));
            } else {
                const int32_t rx = test_rand_range(&rng, 0, sw - rw), ry = test_rand_range(&rng, 0, sh - rh);
                const ImageView region{scene.px + ry * sw + rx, rw, rh, size_t(sw)};
                resample(region, tmpl.px, tw, th, size_t(tw));
                const int32_t shift = k % 4 == 2 ? test_rand_range(&rng, 1, 20) : 0;
                for (int32_t i = 0; i < tw * th; ++i)
                    tmpl.px[i] = uint8_t(tmpl.px[i] + shift > 255 ? 255 : tmpl.px[i] + shift);
            }
            const double ratio = double(rw) / tw;
            Case c;
            c.s_min = real_from_api(EVOREG_REAL(ratio * 0.75));
            c.s_max = real_from_api(EVOREG_REAL(ratio * 1.3));
            const Footprint small = footprint_of(tw, th, c.s_min);
            if (small.w > sw || small.h > sh) {
                free(scene.px), free(tmpl.px);
                continue;
            }
            c.x_min = -test_rand_range(&rng, 0, 3), c.x_max = sw - small.w + test_rand_range(&rng, 0, 3);
            c.y_min = -test_rand_range(&rng, 0, 3), c.y_max = sh - small.h + test_rand_range(&rng, 0, 3);
            c.stride = k % 5 == 4 ? 2 : 1;
            const real penalty = real_from_api(EVOREG_REAL(penalties[test_rand_range(&rng, 0, penalty_count - 1)]));
            Harness h;
            setup(&h, scene.view, tmpl.view, penalty, c, objective);
            char what[96];
            snprintf(what, sizeof what, "%s case %d (%dx%d scene, %dx%d template)", kKindNames[kind],
                     k, sw, sh, tw, th);
            check_case(&h, c, &rng, what);
            ++cases;
            free(h.cache_room);
            free(scene.px);
            free(tmpl.px);
        }
    return cases;
}

void certify_matches_plain_scan(void **) {
    const double penalties[] = {0.0, 0.5, 4.0, 1000.0};
    assert_true(check_cases(1717, 12, penalties, 4) >= 40);
}

// The same on the zero-mean objective, whose proof prunes by its own
// bound (zero_mean_bound.h) where no mask is set.
void certify_zero_mean_matches_plain_scan(void **) {
    const double penalties[] = {0.0, 0.5, 4.0, 1000.0};
    assert_true(check_cases(1818, 12, penalties, 4, EVOREG_OBJECTIVE_ZNCC) >= 40);
}

// The zero-mean bound against the error itself, on crops of a photo and on
// synthetic scenes of every kind, at every size between the scale limits
// and every position wholly inside: its aa and tt are the footprint's
// centred sums exactly; with the threshold at a pose's own error, no level
// claims that error is above it (so a valid bound); and with the threshold
// at the size's least error, the levels skip most of a photo's positions
// (a bound with teeth: without it the proof evaluates every pose).
void zero_mean_bound_never_above_the_error(void **) {
    test_image camera = image_load("camera.png");
    uint64_t rng = 515;
    uint64_t tested = 0, photo_positions = 0, photo_skipped = 0;
    for (int k = 0; k < 2 + kKinds; ++k) {
        const bool photo = k < 2;
        const int32_t sw = test_rand_range(&rng, 40, 64), sh = test_rand_range(&rng, 40, 64);
        Image scene = make_image(sw, sh);
        if (photo) {
            const int32_t x0 = 40 + 60 * k, y0 = 50 + 30 * k;
            for (int32_t y = 0; y < sh; ++y)
                memcpy(scene.px + y * sw, camera.view.pixels + size_t(y0 + y) * camera.view.stride + x0, size_t(sw));
        } else {
            free(scene.px);
            scene = make_scene(Kind(k - 2), sw, sh, &rng);
        }
        const int32_t rw = test_rand_range(&rng, 12, sw / 2), rh = test_rand_range(&rng, 12, sh / 2);
        const int32_t rx = test_rand_range(&rng, 0, sw - rw), ry = test_rand_range(&rng, 0, sh - rh);
        const int32_t tw = test_rand_range(&rng, 8, 20), th = test_rand_range(&rng, 8, 20);
        Image tmpl = make_image(tw, th);
        resample(ImageView{scene.px + ry * sw + rx, rw, rh, size_t(sw)}, tmpl.px, tw, th, size_t(tw));
        for (int32_t i = 0; i < tw * th; ++i) tmpl.px[i] = uint8_t(tmpl.px[i] * 3 / 4 + 20);
        const ErrorTerms terms = error_terms(tmpl.view, EVOREG_OBJECTIVE_ZNCC, real(1000));
        const size_t bytes = ZeroMeanBound::bytes(sw, sh) + kAlign;
        uint8_t *room = static_cast<uint8_t *>(malloc(bytes));
        Arena arena(room, bytes);
        ZeroMeanBound b;
        assert_true(b.carve(arena, 0, 0, sw, sh));
        for (int32_t j = 0; j < sh; ++j) b.build_row(scene.view, j);
        const double ratio = double(rw) / tw;
        FootprintSizes sizes(tw, th, real_from_api(EVOREG_REAL(ratio * 0.8)),
                             real_from_api(EVOREG_REAL(ratio * 1.25)));
        Footprint f;
        real sc;
        uint8_t t[64 * 64];
        while (sizes.next(&f, &sc)) {
            if (f.w > sw || f.h > sh || !b.lay(f.w, f.h)) continue;
            resample(tmpl.view, t, f.w, f.h, size_t(f.w));
            assert_int_equal(b.set_template(t), b.template_work());
            value least = value_worst();
            for (int32_t y = 0; y + f.h <= sh; ++y)
                for (int32_t x = 0; x + f.w <= sw; ++x) {
                    const value e = footprint_error(scene.view, t, f.w, f.h, x, y, terms).error;
                    const ZeroMeanError::Centred c =
                        ZeroMeanError::centred(footprint_sums(scene.view, t, f.w, f.h, x, y, true));
                    assert_true(b.centred_scene(x, y) == c.aa);
                    assert_true(b.tt() == c.tt);
                    if (e < least) least = e;
                    if (c.aa == 0 || c.tt == 0) continue;
                    const uint64_t theta = ZeroMeanError::correlation_limit(e, terms);
                    for (int l = 0; l < kZeroMeanLevels; ++l) {
                        if (b.blocks(l) == 0) continue;
                        if (b.below(l, x, y, c.aa, theta))
                            fail_msg("case %d, %dx%d at (%d, %d): level %d claims an error above its own %g",
                                     k, f.w, f.h, x, y, l, double(value_q16(e, false)) / 65536.0);
                        ++tested;
                    }
                }
            if (!photo) continue;
            const uint64_t theta = ZeroMeanError::correlation_limit(least, terms);
            for (int32_t y = 0; y + f.h <= sh; ++y)
                for (int32_t x = 0; x + f.w <= sw; ++x) {
                    const uint64_t aa = b.centred_scene(x, y);
                    bool skipped = false;
                    for (int l = 0; l < kZeroMeanLevels && !skipped && aa != 0; ++l)
                        skipped = b.blocks(l) != 0 && b.below(l, x, y, aa, theta);
                    ++photo_positions;
                    photo_skipped += skipped;
                }
        }
        free(room);
        free(scene.px);
        free(tmpl.px);
    }
    image_free(&camera);
    print_message("zero-mean bound: %llu level tests; %llu of %llu photo positions skipped\n",
                  (unsigned long long)tested, (unsigned long long)photo_skipped,
                  (unsigned long long)photo_positions);
    assert_true(tested > 20000);
    assert_true(photo_skipped * 2 > photo_positions);
}

// A footprint of 421 x 421: its first level's blocks of two widths (210 and
// 211 px) put its terms' bound past 2^64, so its sums saturate
// (block_bound.h); the proof is still exact.
void certify_large_footprints(void **) {
    uint64_t rng = 4242;
    Image scene = make_scene(kSmooth, 444, 444, &rng);
    for (int32_t i = 0; i < 444 * 444; ++i) scene.px[i] = uint8_t(scene.px[i] ^ (test_rand(&rng) & 15));
    Image tmpl = make_image(105, 105);
    const ImageView region{scene.px + 10 * 444 + 10, 421, 421, 444};
    resample(region, tmpl.px, 105, 105, 105);
    Case c;
    c.x_min = 0, c.x_max = 20, c.y_min = 0, c.y_max = 20, c.stride = 1;
    c.s_min = c.s_max = real(4.01);
    Harness h;
    setup(&h, scene.view, tmpl.view, real(4), c);
    const Scan s = plain_scan(&h, c, &rng);
    assert_int_equal(s.best.pose.fw, 421);
    assert_int_equal(s.best.pose.fh, 421);
    Run *run = nullptr;
    CertifyResult r = run_certify(&h, c, s.best, CertifyOptions(), scratch_for(h, c), &run);
    assert_int_equal(int(r.outcome), int(Certificate::kCertified));
    assert_true(r.error == s.best.error);
    delete run;
    const Pose from = s.sample[0];
    r = run_certify(&h, c, from, CertifyOptions(), scratch_for(h, c), &run);
    assert_true(same_pose(r.best, s.best.pose));
    assert_true(r.error == s.best.error);
    delete run;
    free(h.cache_room);
    free(scene.px);
    free(tmpl.px);
}

// The largest penalty: from no incumbent, the walk's first poses (partly
// outside) have errors above any pose wholly inside, so the first inside
// rows are walked with no bound that prunes.
void certify_at_the_largest_penalty(void **) {
    const double penalty = 30000.0;
    assert_true(check_cases(2026, 5, &penalty, 1) >= 12);
}

// The error from sums as evoreg.h writes it: SSD / n_in + c * n_out.
value formula(const FootprintSums &s, real penalty) {
    const value outside = value_penalty(penalty, s.n_out);
    return s.n_in == 0 ? outside : value_ratio(s.ssd, s.n_in) + outside;
}

FootprintSums sums(uint64_t n_in, uint64_t n_out, uint64_t ssd) {
    FootprintSums s;
    s.n_in = n_in, s.n_out = n_out, s.ssd = ssd;
    return s;
}

void error_formula_on_hand_sums(void **) {
    // Exact in both builds: quarters and halves.
    assert_true(Error::error(sums(4, 0, 10), ssd_terms(real(3))) == value_from_real(real(2.5)));
    assert_true(Error::error(sums(4, 2, 10), ssd_terms(real(3))) == value_from_real(real(8.5)));
    assert_true(Error::error(sums(0, 9, 0), ssd_terms(real(0.5))) == value_from_real(real(4.5)));
    assert_true(Error::error(sums(1, 0, 0), ssd_terms(real(7))) == value(0));
    assert_true(Error::error(sums(8, 8, 16), ssd_terms(real(0))) == value_from_real(real(2)));
    assert_true(Error::least_error(6, ssd_terms(real(0.5))) == value_from_real(real(3)));
    // The formula, bit for bit, on random sums; the coarse levels' and the
    // least error's relation to it.
    uint64_t rng = 99;
    const double penalties[] = {0.0, 0.25, 4.0, 1000.0, 30000.0};
    for (int i = 0; i < 20000; ++i) {
        const uint64_t n = uint64_t(test_rand_range(&rng, 1, 1 << 20));
        const uint64_t n_in = i % 7 == 0 ? 0 : uint64_t(test_rand_range(&rng, 0, int32_t(n)));
        const uint64_t n_out = i % 5 == 0 ? 0 : n - n_in;
        if (n_in == 0 && n_out == 0) continue;
        const uint64_t ssd = n_in == 0 ? 0 : (uint64_t(test_rand(&rng)) * 2654435761u) % (65025 * n_in + 1);
        const real c = real_from_api(EVOREG_REAL(penalties[i % 5]));
        const FootprintSums s = sums(n_in, n_out, ssd);
        const value e = Error::error(s, ssd_terms(c));
        assert_true(e == formula(s, c));
        // The pyramid's levels: the same formula (its SSD loops' instance).
        assert_true(known_error<false>(s, ssd_terms(c)) == e);
        assert_true(!(e < Error::least_error(n_out, ssd_terms(c))));
    }
    assert_true(Error::ssd_bound_holds(ssd_terms(real(0))));  // the exhaustive's bounds are of the SSD
}

// A pose's sums taken pixel by pixel, against the resampled template.
FootprintSums sums_by_hand(const ImageView &scene, const uint8_t *t, int32_t fw, int32_t fh,
                           int32_t x, int32_t y) {
    FootprintSums s;
    for (int32_t j = 0; j < fh; ++j)
        for (int32_t i = 0; i < fw; ++i) {
            const int32_t sx = x + i, sy = y + j;
            if (sx < 0 || sy < 0 || sx >= scene.width || sy >= scene.height) {
                ++s.n_out;
                continue;
            }
            ++s.n_in;
            const int32_t d = int32_t(scene.row(sy)[sx]) - int32_t(t[j * fw + i]);
            s.ssd += uint64_t(d * d);
        }
    return s;
}

value error_by_hand(Harness *h, int32_t x, int32_t y, int32_t fw, int32_t fh) {
    const uint8_t *t = Harness::resampled(h, fw, fh);
    assert_non_null(t);
    return Error::error(sums_by_hand(h->scene, t, fw, fh, x, y), ssd_terms(h->penalty));
}

void every_path_uses_the_error(void **) {
    uint64_t rng = 4242;
    const double penalties[] = {0.0, 0.5, 4.0, 1000.0};
    for (int k = 0; k < 8; ++k) {
        const int32_t sw = test_rand_range(&rng, 40, 56), sh = test_rand_range(&rng, 40, 56);
        Image scene = make_scene(Kind(k % kKinds), sw, sh, &rng);
        const int32_t tw = test_rand_range(&rng, 12, 20), th = test_rand_range(&rng, 12, 20);
        Image tmpl = make_image(tw, th);
        const int32_t rx = test_rand_range(&rng, 0, sw - 24), ry = test_rand_range(&rng, 0, sh - 24);
        resample(ImageView{scene.px + ry * sw + rx, 24, 24, size_t(sw)}, tmpl.px, tw, th, size_t(tw));
        Case c;
        c.s_min = real_from_api(EVOREG_REAL(24.0 / tw * 0.8));
        c.s_max = real_from_api(EVOREG_REAL(24.0 / tw * 1.25));
        c.x_min = -6, c.x_max = sw - 10, c.y_min = -6, c.y_max = sh - 10, c.stride = 1;
        const real penalty = real_from_api(EVOREG_REAL(penalties[k % 4]));
        Harness h;
        setup(&h, scene.view, tmpl.view, penalty, c);

        // The objective, cached and streamed a row at a time, at poses
        // inside, partly and wholly outside.
        Objective obj(h.scene, h.tmpl, 0, h.terms, h.cache);
        uint8_t row_room[256];
        Tap tap_room[256];
        ColumnTaps taps;
        taps.set_room(tap_room);
        obj.set_row_room(row_room, &taps);
        for (int i = 0; i < 400; ++i) {
            const Footprint f = footprint_of(tw, th, real_lerp(c.s_min, c.s_max, real_from_api(EVOREG_REAL(test_rand_range(&rng, 0, 100) / 100.0))));
            const int32_t x = test_rand_range(&rng, -f.w - 2, sw + 2), y = test_rand_range(&rng, -f.h - 2, sh + 2);
            const value e = error_by_hand(&h, x, y, f.w, f.h);
            assert_true(obj.at(x, y, f.w, f.h).error == e);
            FootprintRows rows(nullptr, h.tmpl, f.w, f.h, row_room, &taps);
            assert_true(footprint_error_rows(h.scene, rows, f.w, f.h, x, y, ssd_terms(penalty)).error == e);
        }

        // The pyramid search's final candidates (level 0, exact errors),
        // with its levels stored and streamed.
        for (int streamed = 0; streamed < 2; ++streamed) {
            const evoreg_pyramid_config cfg = {4, 6};
            PyramidStorage storage;
            if (streamed) storage.scene_from = storage.tmpl_from = kMaxLevels + 1, storage.streams = true;
            const PyramidNeeds needs = PyramidSearch::needs(sw, sh, tw, th, c.s_min, c.s_max, cfg,
                                                            c.x_min, c.x_max, c.y_min, c.y_max);
            assert_true(needs.plan.levels > 0);
            const size_t bytes = needs.bytes(storage) + kAlign;
            uint8_t *room = static_cast<uint8_t *>(malloc(bytes));
            assert_non_null(room);
            Arena arena(room, bytes);
            PyramidSearch search;
            assert_true(search.carve(arena, h.im, h.cache, &taps, cfg, storage, c.s_min, c.s_max,
                                     c.x_min, c.x_max, c.y_min, c.y_max));
            Run run(h.p, UINT32_MAX, 1, 0);
            assert_true(search.search(run));
            assert_true(search.count() > 0);
            for (uint32_t i = 0; i < search.count(); ++i) {
                const Candidate &cand = search.candidate(i);
                const Footprint f = search.footprint_of_size(cand.size);
                assert_true(cand.error == error_by_hand(&h, cand.x, cand.y, f.w, f.h));
            }
            free(room);
        }

        // certify() from a poor pose: its best, with the error by hand.
        const Footprint f0 = footprint_of(tw, th, c.s_min);
        const Pose from = {{c.x_min, c.y_min, f0.w, f0.h, c.s_min},
                           error_by_hand(&h, c.x_min, c.y_min, f0.w, f0.h), 0};
        Run *run = nullptr;
        const CertifyResult r = run_certify(&h, c, from, CertifyOptions(), scratch_for(h, c), &run);
        assert_int_equal(int(r.outcome), int(Certificate::kImproved));
        assert_true(r.error == error_by_hand(&h, r.best.x, r.best.y, r.best.fw, r.best.fh));
        assert_true(run->best_f() == r.error);
        delete run;
        free(h.cache_room);
        free(scene.px);
        free(tmpl.px);
    }
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(error_formula_on_hand_sums),
        cmocka_unit_test(every_path_uses_the_error),
        cmocka_unit_test(certify_matches_plain_scan),
        cmocka_unit_test(certify_zero_mean_matches_plain_scan),
        cmocka_unit_test(zero_mean_bound_never_above_the_error),
        cmocka_unit_test(certify_at_the_largest_penalty),
        cmocka_unit_test(certify_large_footprints),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
