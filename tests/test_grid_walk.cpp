// The exhaustive method on a problem without images (lib/optim/optimiser.h),
// in both builds: its grid walk evaluates every point of the box once, the
// scale outermost, keeps the first least value, skips a slice whose first
// point the problem calls equivalent to the previous slice's, stops at the
// budget, and walks only the box a run was narrowed to. (test_optimisers holds the other methods to their minima in
// the float build; these values are exact in both.)
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>

extern "C" {
#include <cmocka.h>
}

#include "../lib/optim/method_spec.h"
#include "../lib/common/workspace.h"

using namespace evoreg;

namespace {

constexpr int kMaxPoints = 512;

// Every point evaluated, in order, and every call of equivalent().
struct Walk {
    const Problem *problem;
    real seen[kMaxPoints][kMaxDim];
    int count;
    int asked;
    bool slice_starts_ok;  // equivalent() was asked of slices' first points only
};

// x, y on the lattice, s in quarters: exact in Q16.16. Least (0) at
// (3, -2, 1.5).
value bowl(void *ctx, const real *x) {
    Walk &w = *static_cast<Walk *>(ctx);
    assert_true(w.count < kMaxPoints);
    for (int d = 0; d < kMaxDim; ++d) w.seen[w.count][d] = x[d];
    ++w.count;
    const real a = x[0] - real_from_int(3), b = x[1] + real_from_int(2), c = x[2] - real(1.5);
    return value_from_real(a * a + b * b + real_from_int(16) * c * c);
}

// Scales below 1.5 alike, and those from 1.5 up.
bool halves_alike(void *ctx, const real *a, const real *b) {
    Walk &w = *static_cast<Walk *>(ctx);
    ++w.asked;
    const real *const points[2] = {a, b};
    for (const real *p : points)
        if (p[0] != w.problem->lower[0] || p[1] != w.problem->lower[1]) w.slice_starts_ok = false;
    return (a[2] < real(1.5)) == (b[2] < real(1.5));
}

struct Outcome {
    real best[kMaxDim];
    value best_f;
    uint32_t used;
    evoreg_stop stop;
};

// The exhaustive over x in [-2, 4], y in [-3, 1], s in [1, 2] by 0.25,
// the run's box first narrowed to [lo, hi] when they are given.
Outcome walk(Walk *w, int32_t stride, uint32_t budget, bool equivalent,
             const real *lo = nullptr, const real *hi = nullptr) {
    memset(w, 0, sizeof *w);
    w->slice_starts_ok = true;
    Problem p = Problem();
    p.dim = 3;
    p.lower[0] = real_from_int(-2), p.upper[0] = real_from_int(4);
    p.lower[1] = real_from_int(-3), p.upper[1] = real_from_int(1);
    p.lower[2] = real_from_int(1), p.upper[2] = real_from_int(2);
    p.discrete[0] = p.discrete[1] = true;
    p.f = bowl;
    p.equivalent = equivalent ? halves_alike : nullptr;
    p.ctx = w;
    p.value_scale = value(1);
    w->problem = &p;
    evoreg_config c;
    evoreg_config_init(&c, 64, 64, 16, 16);
    c.method = EVOREG_METHOD_EXHAUSTIVE;
    c.grid_stride = stride;
    c.scale_step = EVOREG_REAL(0.25);
    Run run(p, budget, 1);
    if (lo != nullptr) run.narrow(lo, hi);
    alignas(16) static unsigned char room[1024];
    Arena scratch(room, sizeof room);
    assert_int_equal(optimiser_for(c.method)(run, c, scratch), EVOREG_OK);
    Outcome o;
    for (int d = 0; d < kMaxDim; ++d) o.best[d] = run.best_x()[d];
    o.best_f = run.best_f();
    o.used = run.used();
    o.stop = run.stop;
    w->problem = nullptr;
    return o;
}

// The k-th point of the walk at stride 1 or 2: x fastest, then y, then s.
void point_of(int k, int32_t stride, real *x) {
    const int nx = 6 / stride + 1, ny = 4 / stride + 1;
    x[0] = real_from_int(-2 + stride * (k % nx));
    x[1] = real_from_int(-3 + stride * (k / nx % ny));
    x[2] = real_from_int(1) + real(0.25) * real_from_int(k / (nx * ny));
}

// The walk's three coordinates (a build with rotation has a fourth, unused).
void assert_point(const real *got, const real *want) {
    for (int d = 0; d < 3; ++d) assert_true(got[d] == want[d]);
}

void walks_every_point_once(void **) {
    for (int32_t stride = 1; stride <= 2; ++stride) {
        Walk w;
        const Outcome o = walk(&w, stride, 100000, false);
        const int n = (6 / stride + 1) * (4 / stride + 1) * 5;
        assert_int_equal(w.count, n);
        assert_int_equal(o.used, n);
        assert_int_equal(o.stop, EVOREG_STOP_COMPLETE);
        for (int k = 0; k < n; ++k) {
            real want[kMaxDim];
            point_of(k, stride, want);
            assert_point(w.seen[k], want);
        }
        // Stride 1 reaches the least; stride 2 the first of its four least
        // points in walk order, (2, -3, 1.5), at 1 + 1.
        const real at1[kMaxDim] = {real_from_int(3), real_from_int(-2), real(1.5)};
        const real at2[kMaxDim] = {real_from_int(2), real_from_int(-3), real(1.5)};
        assert_point(o.best, stride == 1 ? at1 : at2);
        assert_true(o.best_f == value_from_real(real_from_int(stride == 1 ? 0 : 2)));
    }
}

void skips_equivalent_slices(void **) {
    // Slices 1 and 1.5 are walked; 1.25 is like 1, and 1.75 and 2 like 1.5.
    Walk w;
    const Outcome o = walk(&w, 1, 100000, true);
    assert_int_equal(w.count, 2 * 35);
    assert_int_equal(o.used, 2 * 35);
    assert_int_equal(w.asked, 4);
    assert_true(w.slice_starts_ok);
    assert_int_equal(o.stop, EVOREG_STOP_COMPLETE);
    for (int k = 0; k < w.count; ++k) {
        real want[kMaxDim];
        point_of(k % 35 + (k < 35 ? 0 : 2 * 35), 1, want);
        assert_point(w.seen[k], want);
    }
    const real least[kMaxDim] = {real_from_int(3), real_from_int(-2), real(1.5)};
    assert_point(o.best, least);
    assert_true(o.best_f == value(0));
}

void stops_at_the_budget(void **) {
    // 40 points: the first slice (35, least (3, -2, 1) at 4) and the
    // second's (s = 1.25) first five, of its row y = -3: (2, -3, 1.25) at 3.
    Walk w;
    const Outcome o = walk(&w, 1, 40, false);
    assert_int_equal(w.count, 40);
    assert_int_equal(o.used, 40);
    assert_int_equal(o.stop, EVOREG_STOP_BUDGET);
    const real least[kMaxDim] = {real_from_int(2), real_from_int(-3), real(1.25)};
    assert_point(o.best, least);
    assert_true(o.best_f == value_from_real(real_from_int(3)));
}

// Run::narrow(): the box becomes its intersection with the region given,
// discrete bounds rounded inwards, and the walk covers only that; an empty
// intersection (no integer in x) leaves the box as it was.
void narrowed_box_is_walked(void **) {
    const real lo[kMaxDim] = {real(-1.5), real(-2.4), real(1.25)};
    const real hi[kMaxDim] = {real(2.5), real(0.6), real(1.75)};
    Walk w;
    Outcome o = walk(&w, 1, 100000, false, lo, hi);
    assert_int_equal(o.used, 4 * 3 * 3);  // x -1..2, y -2..0, s 1.25..1.75
    for (int k = 0; k < w.count; ++k) {
        const real want[kMaxDim] = {real_from_int(-1 + k % 4), real_from_int(-2 + k / 4 % 3),
                                    real(1.25) + real(0.25) * real_from_int(k / 12)};
        assert_point(w.seen[k], want);
    }
    const real least[kMaxDim] = {real_from_int(2), real_from_int(-2), real(1.5)};
    assert_point(o.best, least);
    assert_true(o.best_f == value_from_real(real_from_int(1)));
    const real empty_lo[kMaxDim] = {real(0.25), real(-3), real(1)};
    const real empty_hi[kMaxDim] = {real(0.75), real(1), real(2)};
    o = walk(&w, 1, 100000, false, empty_lo, empty_hi);
    assert_int_equal(o.used, 7 * 5 * 5);
}

real just_below(real v) {
#ifdef EVOREG_FIXED_POINT
    return real::from_raw(v.raw - 1);
#else
    return nextafterf(v, 0.0f);
#endif
}

// real_grid_count(): how many k >= 0 have lower + step * k <= upper in this
// build's arithmetic, whichever way the division's estimate rounds (thirds
// and their multiples, upper on the last point's sum or just below it),
// counted here one k at a time; in the float build capped at kMaxGridCount
// for a span of more steps. And value_abs().
void grid_count_is_exact(void **) {
    int32_t checked = 0;
    for (int32_t den = 3; den <= 30; den += 3)
        for (int32_t a = 1; a <= 12; ++a)
            for (int32_t b = 1; b <= 7; ++b)
                for (int32_t m = 0; m <= 9; ++m) {
                    const real lower = real_from_int(a) / real_from_int(den);
                    const real step = real_from_int(b) / real_from_int(den);
                    const real on = lower + real_times_count(step, uint32_t(m));
                    // The last point's sum itself, and the number just below it.
                    const real uppers[2] = {on, just_below(on)};
                    for (const real upper : uppers) {
                        if (upper < lower) continue;
                        uint32_t want = 0;
                        while (lower + real_times_count(step, want) <= upper) ++want;
                        assert_int_equal(real_grid_count(lower, step, upper), want);
                        assert_true(want >= 1 && want <= uint32_t(m) + 1);
                        ++checked;
                    }
                }
    assert_true(checked > 10 * 12 * 7 * 10);
#ifndef EVOREG_FIXED_POINT /* the cap; Q16.16's steps of 2^-16 stay within it by validation */
    assert_int_equal(real_grid_count(real(0), real(1e-5), real(30000)), kMaxGridCount);
#endif
    assert_true(value_abs(value(-7)) == value(7));
    assert_true(value_abs(value(7)) == value(7));
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(walks_every_point_once),
        cmocka_unit_test(skips_equivalent_slices),
        cmocka_unit_test(stops_at_the_budget),
        cmocka_unit_test(narrowed_box_is_walked),
        cmocka_unit_test(grid_count_is_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
