// prove_turned() (lib/methods/turned_proof.h) through the library's
// internals, in both builds, on a Run of its own (no pre-processing): from
// no incumbent, and from a poor one, the walk finds the least (error, walk
// index: size, angle, y, x) of a plain scan of the same grid (every size,
// the angles lo + k step and hi, step = max(1, floor(3754936 / diagonal)),
// every position) through turned_error(), and the run's best is that pose;
// with SSD its bound skips most poses, with ZNCC none; every pose is walked.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <vector>

extern "C" {
#include <cmocka.h>

#include "support.h"
}

#include "../lib/common/footprint_sizes.h"
#include "../lib/common/workspace.h"
#include "../lib/methods/turned_proof.h"
#include "../lib/objective/error.h"
#include "../lib/objective/turned_objective.h"
#include "../lib/optim/optimiser.h"

using namespace evoreg;

namespace {

// A scene of smoothed noise (gray levels 0..range) and a template cut from
// it, a little changed (its best pose on the grid is the scan's to say); a
// low range makes many poses' errors close, where a bound that passed the
// SSD would skip the least.
struct Images {
    uint8_t scene[36 * 28];
    uint8_t tmpl[7 * 6];
    ImageView s, t;
};

// w x h noise of levels 0..range, each pixel the mean of its (2 radius +
// 1)^2 neighbours inside.
void smoothed_noise(uint8_t *out, int32_t w, int32_t h, int32_t radius, int32_t range, uint64_t *rng) {
    uint8_t *noise = static_cast<uint8_t *>(malloc(size_t(w) * size_t(h)));
    for (int32_t k = 0; k < w * h; ++k) noise[k] = uint8_t(test_rand_range(rng, 0, range));
    for (int32_t y = 0; y < h; ++y)
        for (int32_t x = 0; x < w; ++x) {
            int sum = 0, n = 0;
            for (int32_t dy = -radius; dy <= radius; ++dy)
                for (int32_t dx = -radius; dx <= radius; ++dx) {
                    const int32_t u = x + dx, v = y + dy;
                    if (u < 0 || v < 0 || u >= w || v >= h) continue;
                    sum += noise[v * w + u], ++n;
                }
            out[y * w + x] = uint8_t(sum / n);
        }
    free(noise);
}

void make_images(Images *im, uint64_t seed, int32_t range) {
    uint64_t rng = seed;
    smoothed_noise(im->scene, 36, 28, 1, range, &rng);
    const int32_t x0 = test_rand_range(&rng, 4, 24), y0 = test_rand_range(&rng, 4, 18);
    for (int32_t j = 0; j < 6; ++j)
        for (int32_t i = 0; i < 7; ++i)
            im->tmpl[j * 7 + i] = uint8_t(im->scene[(y0 + j) * 36 + x0 + i] ^ (test_rand_range(&rng, 0, 3)));
    im->s = ImageView{im->scene, 36, 28, 36};
    im->t = ImageView{im->tmpl, 7, 6, 7};
}

// The error of pose x (x, y, s, angle) of template t in scene s: the
// problems' objective.
value turned_error_at(const ImageView &s, const ImageView &t, const ErrorTerms &terms, TurnedRoom &room,
                      const real *x) {
    const Footprint fp = footprint_of(t.width, t.height, x[2]);
    return turned_error(s, t, nullptr, fp.w, fp.h, real_round(x[0]), real_round(x[1]), angle_q16(x[kAngle]),
                        terms, room)
        .error;
}

struct Harness {
    Images im;
    ErrorTerms terms;
    ImageProblem images;
    Problem p;
    TurnedRoom room;
    TurnedRoom::Slot slot;
    alignas(16) uint8_t room_bytes[1 << 14];

    static value f(void *ctx, const real *x) {
        Harness *h = static_cast<Harness *>(ctx);
        return turned_error_at(h->im.s, h->im.t, h->terms, h->room, x);
    }
    static uint64_t cost(void *ctx, const real *x) {
        (void)ctx;
        const Footprint fp = footprint_of(7, 6, x[2]);
        return uint64_t(fp.w) * uint64_t(fp.h);
    }
};

void setup(Harness *h, uint64_t seed, int32_t objective, real s_min, real s_max, int32_t a_min,
           int32_t a_max, int32_t range = 255, real penalty = real(1000)) {
    make_images(&h->im, seed, range);
    h->terms = error_terms(h->im.t, objective, penalty);
    h->images = ImageProblem{h->im.s, h->im.t, &h->terms, nullptr, h, nullptr, 0, nullptr};
    h->room.set(&h->slot, h->room_bytes, sizeof h->room_bytes, 0, 1);
    h->p = Problem{};
    h->p.dim = kAngle + 1;
    h->p.lower[0] = real_from_int(-3), h->p.upper[0] = real_from_int(32);
    h->p.lower[1] = real_from_int(-3), h->p.upper[1] = real_from_int(24);
    h->p.lower[2] = s_min, h->p.upper[2] = s_max;
    h->p.lower[kAngle] = angle_to_real(a_min), h->p.upper[kAngle] = angle_to_real(a_max);
    h->p.discrete[0] = h->p.discrete[1] = true;
    h->p.f = Harness::f;
    h->p.ctx = h;
    h->p.value_scale = value(1);
    h->p.cost = Harness::cost;
    h->p.images = &h->images;
}

int32_t diagonal(int32_t w, int32_t h) {
    int64_t d = 0;
    while (d * d < int64_t(w) * w + int64_t(h) * h) ++d;
    return int32_t(d);
}

struct Best {
    value error;
    int32_t x, y, fw, fh, angle;
    uint64_t poses;
};

// The plain scan, its grid written out here.
Best scan(Harness *h, real s_min, real s_max, int32_t lo, int32_t hi) {
    Best b = {value(0), 0, 0, 0, 0, 0, 0};
    bool have = false;
    FootprintSizes sizes(7, 6, s_min, s_max);
    Footprint f;
    real s;
    while (sizes.next(&f, &s)) {
        const int32_t step = 3754936 / diagonal(f.w, f.h) < 1 ? 1 : 3754936 / diagonal(f.w, f.h);
        const bool full = int64_t(hi) - lo == 360 * 65536;
        int32_t angles[2048];
        uint32_t n = 0;
        for (int64_t a = lo; a <= hi && !(full && a == hi); a += step) angles[n++] = int32_t(a);
        if (!full && angles[n - 1] != hi) angles[n++] = hi;
        for (uint32_t k = 0; k < n; ++k)
            for (int32_t y = -3; y <= 24; ++y)
                for (int32_t x = -3; x <= 32; ++x) {
                    const value e = turned_error(h->im.s, h->im.t, nullptr, f.w, f.h, x, y,
                                                 angles[k], h->terms, h->room)
                                        .error;
                    ++b.poses;
                    if (!have || e < b.error) b = Best{e, x, y, f.w, f.h, angles[k], b.poses}, have = true;
                }
    }
    return b;
}

// prove_turned() in a fresh run, from `from` (evaluated through the run
// first) unless nullptr; the run's best against the scan.
void walk_and_check(Harness *h, real s_min, real s_max, int32_t lo, int32_t hi, const real *from,
                    TurnedProofCount *count) {
    const Best b = scan(h, s_min, s_max, lo, hi);
    const size_t bytes = turned_proof_bytes(36, 28, footprint_of(7, 6, s_max).w,
                                            footprint_of(7, 6, s_max).h) + 64;
    uint8_t *scratch = static_cast<uint8_t *>(malloc(bytes));
    Arena arena(scratch, bytes);
    Run run(h->p, UINT32_MAX, 1, 0);
    if (from != nullptr) {
        value v;
        assert_true(run.evaluate(from, &v));
        assert_true(v > b.error);  // a poor incumbent
    }
    assert_true(prove_turned(run, h->images, arena, 1, count));
    assert_true(run.best_f() == b.error);
    const real *x = run.best_x();
    assert_int_equal(real_round(x[0]), b.x);
    assert_int_equal(real_round(x[1]), b.y);
    assert_int_equal(footprint_of(7, 6, x[2]).w, b.fw);
    assert_int_equal(footprint_of(7, 6, x[2]).h, b.fh);
    assert_int_equal(angle_q16(x[kAngle]), b.angle);
    assert_true(count->poses == b.poses);
    assert_true(count->pruned + count->evaluated == count->poses);
    free(scratch);
}

constexpr int32_t kDeg = 65536;

void ssd_walk_finds_the_scans_least(void **) {
    const int32_t ranges[3][2] = {{-30 * kDeg, 30 * kDeg}, {-180 * kDeg, 180 * kDeg}, {5 * kDeg, 5 * kDeg}};
    uint64_t pruned = 0, poses = 0;
    for (uint64_t seed = 1; seed <= 6; ++seed)
        for (const auto &r : ranges) {
            Harness *h = new Harness;
            setup(h, seed, EVOREG_OBJECTIVE_SSD, real(0.9), real(1.15), r[0], r[1], seed <= 3 ? 255 : 12);
            TurnedProofCount c;
            walk_and_check(h, real(0.9), real(1.15), r[0], r[1], nullptr, &c);
            pruned += c.pruned, poses += c.poses;
            // From a poor incumbent (the far corner, the range's first angle).
            const real poor[kAngle + 1] = {real_from_int(32), real_from_int(24), real(1), angle_to_real(r[0])};
            walk_and_check(h, real(0.9), real(1.15), r[0], r[1], poor, &c);
            pruned += c.pruned, poses += c.poses;
            delete h;
        }
    // The bound skipped most of them.
    assert_true(pruned * 2 > poses);
}

// Footprints about the scene's size (28x24 to 32x27 in 36x28, turned
// boxes past it at most angles) and penalties from none to heavy: the
// poses whose penalty alone passes the best's are skipped (the footprint
// not even made where that is every pose), the rest bounded by the counts
// of their rows and columns inside, and the walk still finds the scan's
// least. Without a penalty no pose is skipped that way.
void ssd_walk_skips_what_the_penalty_rules_out(void **) {
    const real penalties[] = {real(0), real(0.5), real(4), real(1000)};
    for (uint64_t seed = 8; seed <= 9; ++seed)
        for (real c : penalties) {
            Harness *h = new Harness;
            setup(h, seed, EVOREG_OBJECTIVE_SSD, real(4), real(4.55), -25 * kDeg, 25 * kDeg, 255, c);
            TurnedProofCount n;
            walk_and_check(h, real(4), real(4.55), -25 * kDeg, 25 * kDeg, nullptr, &n);
            const real poor[kAngle + 1] = {real_from_int(20), real_from_int(-3), real(4), angle_to_real(0)};
            TurnedProofCount p;
            walk_and_check(h, real(4), real(4.55), -25 * kDeg, 25 * kDeg, poor, &p);
            if (c == real(0)) assert_true(n.unmade == 0 && p.unmade == 0);
            if (c == real(1000)) assert_true(n.unmade > 0 && p.unmade > 0 && p.pruned * 4 > p.poses * 3);
            delete h;
        }
}

// A case of any size: its images, penalty, bounds, stride, scales and
// angles; the plain scan of its grid and the walk against it.
struct Case {
    std::vector<uint8_t> scene, tmpl;
    int32_t sw = 0, sh = 0, tw = 0, th = 0;
    real penalty = real(1000);
    int32_t x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0, stride = 1;
    real s_min = real(1), s_max = real(1);
    int32_t a_lo = 0, a_hi = 0;
    ImageView s, t;
    ErrorTerms terms;
    ImageProblem images;
    Problem p;
    TurnedRoom room;
    TurnedRoom::Slot slot;
    alignas(16) uint8_t room_bytes[1 << 14];
    static value f(void *ctx, const real *x) {
        Case *h = static_cast<Case *>(ctx);
        return turned_error_at(h->s, h->t, h->terms, h->room, x);
    }
    void prepare() {
        s = ImageView{scene.data(), sw, sh, size_t(sw)};
        t = ImageView{tmpl.data(), tw, th, size_t(tw)};
        terms = error_terms(t, EVOREG_OBJECTIVE_SSD, penalty);
        images = ImageProblem{s, t, &terms, nullptr, this, nullptr, 0, nullptr};
        room.set(&slot, room_bytes, sizeof room_bytes, 0, 1);
        p = Problem{};
        p.dim = kAngle + 1;
        p.lower[0] = real_from_int(x_lo), p.upper[0] = real_from_int(x_hi);
        p.lower[1] = real_from_int(y_lo), p.upper[1] = real_from_int(y_hi);
        p.lower[2] = s_min, p.upper[2] = s_max;
        p.lower[kAngle] = angle_to_real(a_lo), p.upper[kAngle] = angle_to_real(a_hi);
        p.discrete[0] = p.discrete[1] = true;
        p.f = Case::f;
        p.ctx = this;
        p.value_scale = value(1);
        p.cost = Harness::cost;
        p.images = &images;
    }
    // The least (error, walk order) of the grid: every stride-th position
    // from the lower bounds.
    Best scan() {
        Best b = {value(0), 0, 0, 0, 0, 0, 0};
        bool have = false;
        FootprintSizes sizes(tw, th, s_min, s_max);
        Footprint fp;
        real sc;
        while (sizes.next(&fp, &sc)) {
            const AngleGrid g = angle_grid(a_lo, a_hi, fp);
            for (uint32_t k = 0; k < g.count; ++k)
                for (int32_t y = y_lo; y <= y_hi; y += stride)
                    for (int32_t x = x_lo; x <= x_hi; x += stride) {
                        const value e = turned_error(s, t, nullptr, fp.w, fp.h, x, y, g.at(k), terms, room).error;
                        ++b.poses;
                        if (!have || e < b.error) b = Best{e, x, y, fp.w, fp.h, g.at(k), b.poses}, have = true;
                    }
        }
        return b;
    }
    // The walk from `from` (nullptr: no incumbent) finds the scan's least.
    void walk_and_check(const Best &b, const real *from, TurnedProofCount *c) {
        const Footprint most = footprint_of(tw, th, s_max);
        const size_t bytes = turned_proof_bytes(sw, sh, most.w, most.h) + 64;
        uint8_t *scratch = static_cast<uint8_t *>(malloc(bytes));
        Arena arena(scratch, bytes);
        Run run(p, UINT32_MAX, 1, 0);
        if (from != nullptr) {
            value v;
            assert_true(run.evaluate(from, &v));
        }
        assert_true(prove_turned(run, images, arena, stride, c));
        assert_true(run.best_f() == b.error);
        assert_int_equal(real_round(run.best_x()[0]), b.x);
        assert_int_equal(real_round(run.best_x()[1]), b.y);
        assert_int_equal(footprint_of(tw, th, run.best_x()[2]).w, b.fw);
        assert_int_equal(angle_q16(run.best_x()[kAngle]), b.angle);
        assert_true(c->poses == b.poses && c->pruned + c->evaluated == c->poses);
        free(scratch);
    }
};

// A larger footprint, so that the walk's gates use the footprint's
// centred square beside the first block: a 24x20 crop of a 96x80 scene
// of smoothed noise, exact or brightened by 9 levels (the best pose's
// residual then as much in the square as anywhere, where the square's
// bound is most of the SSD: a gate that pruned at 3/4 of its reach would
// skip the truth), from no incumbent and from the truth's neighbour; the
// scan's least each time.
void ssd_walk_with_a_centred_square(void **) {
    for (int trial = 0; trial < 3; ++trial) {
        // Exact and brightened within 3 degrees; brightened within 30 (a
        // group of angles whose Q sums differ).
        const int brighten = trial > 0 ? 1 : 0;
        const int32_t range = trial == 2 ? 30 * kDeg : 3 * kDeg;
        Case *h = new Case;
        h->sw = 96, h->sh = 80, h->tw = 24, h->th = 20;
        h->scene.resize(96 * 80), h->tmpl.resize(24 * 20);
        uint64_t rng = 31 + uint64_t(trial);
        smoothed_noise(h->scene.data(), 96, 80, 2, 255, &rng);
        for (int32_t j = 0; j < 20; ++j)
            for (int32_t i = 0; i < 24; ++i) {
                int v = h->scene[size_t((37 + j) * 96 + 41 + i)];
                if (brighten != 0) v = v + 9 > 255 ? 255 : v + 9;
                h->tmpl[size_t(j * 24 + i)] = uint8_t(v);
            }
        h->x_hi = 72, h->y_hi = 60, h->s_min = real(0.97), h->s_max = real(1.03), h->a_lo = -range, h->a_hi = range;
        h->prepare();
        const Best b = h->scan();
        for (int from = 0; from <= 1; ++from) {
            const real near[kAngle + 1] = {real_from_int(b.x + 1), real_from_int(b.y), real(1), angle_to_real(0)};
            TurnedProofCount c;
            h->walk_and_check(b, from != 0 ? near : nullptr, &c);
            assert_true(c.pruned * 10 > c.poses * 9);
        }
        delete h;
    }
}

// Bounds that are not the scene's and strides past 1 (a review's cases):
// - a window whose right bound stops short of where the box meets the
//   scene's right side (the walk once bounded poses past it): a 6x6 copy
//   at (3, 12) of a crop elsewhere, bounds x 0..10, y 0..14;
// - stride 3 with the upper bound off the grid (x 0..8: 0, 3, 6), where
//   the best is the last grid column (the walk once trimmed from 8 and
//   never tried 6), and likewise along y;
// - random windows inside, across and past a scene of smoothed noise,
//   strides 1..3, penalties light to heavy, from no incumbent and a poor
//   one.
void ssd_walk_in_windows_and_strides(void **) {
    {
        Case *h = new Case;
        h->sw = 30, h->sh = 20, h->tw = 6, h->th = 6;
        h->scene.resize(30 * 20), h->tmpl.resize(36);
        uint64_t rng = 5;
        for (uint8_t &v : h->scene) v = uint8_t(test_rand_range(&rng, 0, 255));
        for (int32_t j = 0; j < 6; ++j)
            for (int32_t i = 0; i < 6; ++i) {
                h->tmpl[size_t(j * 6 + i)] = uint8_t(h->scene[size_t((5 + j) * 30 + 20 + i)] ^ 1);
                h->scene[size_t((12 + j) * 30 + 3 + i)] = uint8_t(h->tmpl[size_t(j * 6 + i)] ^ 2);
            }
        h->x_hi = 10, h->y_hi = 14;
        h->prepare();
        const Best b = h->scan();
        assert_int_equal(b.x, 3);
        assert_int_equal(b.y, 12);
        TurnedProofCount c;
        h->walk_and_check(b, nullptr, &c);
        delete h;
    }
    for (int axis = 0; axis < 2; ++axis) {
        Case *h = new Case;
        h->sw = axis == 0 ? 9 : 4, h->sh = axis == 0 ? 4 : 9, h->tw = 4, h->th = 4;
        h->scene.resize(36), h->tmpl.assign(16, 100);
        for (int32_t y = 0; y < h->sh; ++y)
            for (int32_t x = 0; x < h->sw; ++x) h->scene[size_t(y * h->sw + x)] = (axis == 0 ? x : y) < 6 ? 106 : 100;
        h->penalty = real(5), h->stride = 3;
        h->x_hi = axis == 0 ? 8 : 0, h->y_hi = axis == 0 ? 0 : 8;
        h->prepare();
        const Best b = h->scan();
        assert_int_equal(axis == 0 ? b.x : b.y, 6);
        const real poor[kAngle + 1] = {real_from_int(0), real_from_int(0), real(1), angle_to_real(0)};
        TurnedProofCount c;
        h->walk_and_check(b, poor, &c);
        delete h;
    }
    const real penalties[] = {real(0.3), real(5), real(1000)};
    uint64_t rng = 77;
    for (int k = 0; k < 24; ++k) {
        Case *h = new Case;
        h->sw = 40, h->sh = 30, h->tw = 8, h->th = 6;
        h->scene.resize(40 * 30), h->tmpl.resize(48);
        smoothed_noise(h->scene.data(), 40, 30, 1, 255, &rng);
        const int32_t cx = test_rand_range(&rng, 0, 30), cy = test_rand_range(&rng, 0, 22);
        for (int32_t j = 0; j < 6; ++j)
            for (int32_t i = 0; i < 8; ++i) h->tmpl[size_t(j * 8 + i)] = h->scene[size_t((cy + j) * 40 + cx + i)];
        h->penalty = penalties[k % 3];
        h->stride = 1 + k % 3;
        h->x_lo = test_rand_range(&rng, -6, 20), h->x_hi = h->x_lo + test_rand_range(&rng, 0, 28);
        h->y_lo = test_rand_range(&rng, -6, 14), h->y_hi = h->y_lo + test_rand_range(&rng, 0, 22);
        h->s_min = real(0.9), h->s_max = real(1.4), h->a_lo = -20 * kDeg, h->a_hi = 20 * kDeg;
        h->prepare();
        const Best b = h->scan();
        TurnedProofCount c;
        h->walk_and_check(b, nullptr, &c);
        const real poor[kAngle + 1] = {real_from_int(h->x_lo), real_from_int(h->y_lo), real(1), angle_to_real(0)};
        h->walk_and_check(b, poor, &c);
        delete h;
    }
}

void zero_mean_walk_evaluates_every_pose(void **) {
    Harness *h = new Harness;
    setup(h, 7, EVOREG_OBJECTIVE_ZNCC, real(1), real(1), -20 * kDeg, 20 * kDeg);
    TurnedProofCount c;
    walk_and_check(h, real(1), real(1), -20 * kDeg, 20 * kDeg, nullptr, &c);
    assert_true(c.pruned == 0 && c.evaluated == c.poses);
    delete h;
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ssd_walk_finds_the_scans_least),
        cmocka_unit_test(ssd_walk_skips_what_the_penalty_rules_out),
        cmocka_unit_test(ssd_walk_with_a_centred_square),
        cmocka_unit_test(ssd_walk_in_windows_and_strides),
        cmocka_unit_test(zero_mean_walk_evaluates_every_pose),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
