// The turned polish's pieces through the library's internals, in both
// builds, on analytic problems over (x, y, s, angle): Run::evaluate_around()
// gives what nine calls of evaluate() give (values, bests, counts, the
// budgets' stops), at once where it may and one by one where it may not;
// descent_step_around() tries descent_step()'s poses in its order and takes
// its step; fine_turns() reaches an exact match's narrow minimum in angle
// that the polish's own turns step over; the polish's turns stay in the
// run's angle range, wrapped round a full turn.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

extern "C" {
#include <cmocka.h>

#include "support.h"
}

#include "../lib/common/footprint_sizes.h"
#include "../lib/methods/polish.h"
#include "../lib/objective/turned_objective.h"
#include "../lib/optim/descent.h"
#include "../lib/optim/optimiser.h"

using namespace evoreg;

namespace {

// f over x, y in [0, 20], s in [0.5, 2], the angle in [-180, 180]: small
// integers, so that many points tie (the first of equal ones stays best).
value ties(void *, const real *x) {
    const int32_t v = (real_round(x[0]) * 7 + real_round(x[1]) * 13 + real_round(x[2] * real(8))) % 6;
    return value_from_real(real_from_int(v));
}
uint64_t ten(void *, const real *) { return 10; }

uint32_t g_around_calls = 0;
bool nine_ties(void *ctx, const real *x, value *out) {
    ++g_around_calls;
    for (int32_t k = 0; k < 9; ++k) {
        real q[kMaxDim] = {x[0] + real_from_int(k % 3 - 1), x[1] + real_from_int(k / 3 - 1), x[2], x[3]};
        out[k] = ties(ctx, q);
    }
    return true;
}
bool nine_refused(void *, const real *, value *) {
    ++g_around_calls;
    return false;
}

Problem square(bool (*around)(void *, const real *, value *)) {
    Problem p = Problem();
    p.dim = 4;
    p.lower[0] = p.lower[1] = real_from_int(0);
    p.upper[0] = p.upper[1] = real_from_int(20);
    p.lower[2] = real(0.5), p.upper[2] = real(2);
    p.lower[kAngle] = real_from_int(-180), p.upper[kAngle] = real_from_int(180);
    p.discrete[0] = p.discrete[1] = true;
    p.f = ties;
    p.value_scale = value(1);
    p.cost = ten;
    p.around.fn = around;
    return p;
}

void assert_same_run(const Run &a, const Run &b) {
    assert_int_equal(a.used(), b.used());
    assert_true(a.pixels() == b.pixels());
    assert_int_equal(a.stop, b.stop);
    assert_true(a.best_f() == b.best_f());
    for (int d = 0; d < kMaxDim; ++d) assert_true(a.best_x()[d] == b.best_x()[d]);
}

// The nine around c but those in skip, one by one; false where evaluate()
// is.
bool one_by_one(Run &run, const real *c, uint32_t skip, value *out) {
    for (int32_t k = 0; k < 9; ++k) {
        if (skip >> k & 1u) continue;
        const real q[kMaxDim] = {c[0] + real_from_int(k % 3 - 1), c[1] + real_from_int(k / 3 - 1), c[2], c[3]};
        if (!run.evaluate(q, &out[k])) return false;
    }
    return true;
}

bool no_stop(void *, uint32_t, value, const real *) { return false; }

// Centres inside, at the box's edges and outside it, with random skips:
// the same values and run as evaluate() one by one; Problem::around asked
// only where all nine lie in the box (and never with a progress callback,
// nor to any avail where it refuses). Then the budgets: a run whose
// evaluation or pixel budget ends inside a block stops where evaluate()
// would.
void nine_at_once_as_one_by_one(void **) {
    uint64_t rng = 5;
    const int32_t centres[][2] = {{5, 5}, {1, 1}, {19, 19}, {0, 7}, {20, 3}, {7, 0}, {-1, 4}, {10, 21}};
    for (int mode = 0; mode < 3; ++mode) {
        const Problem p = square(mode == 2 ? nine_refused : nine_ties);
        Run at_once(p, 100000, 1), singles(p, 100000, 1);
        if (mode == 1) at_once.set_progress(no_stop, nullptr);
        g_around_calls = 0;
        uint32_t inside = 0;
        for (int round = 0; round < 40; ++round) {
            const int32_t *c = centres[round % 8];
            const real x[kMaxDim] = {real_from_int(c[0]), real_from_int(c[1]),
                                     real(0.5) + real_from_int(round % 7) * real(0.25),
                                     real_from_int(int32_t(test_rand_range(&rng, -180, 180)))};
            const uint32_t skip = uint32_t(test_rand_range(&rng, 0, 0x1FF)) & (round < 8 ? 0u : 0x1FFu);
            value a[9], b[9];
            assert_true(at_once.evaluate_around(x, skip, a));
            assert_true(one_by_one(singles, x, skip, b));
            for (int32_t k = 0; k < 9; ++k)
                if ((skip >> k & 1u) == 0) assert_true(a[k] == b[k]);
            assert_same_run(at_once, singles);
            inside += c[0] >= 1 && c[0] <= 19 && c[1] >= 1 && c[1] <= 19 && skip != 0x1FFu;
        }
        assert_true(inside > 0);
        assert_int_equal(g_around_calls, mode == 0 ? inside : mode == 2 ? inside : 0);
    }
    // The evaluation budget, then the pixel budget, ending inside a block.
    for (int budget = 0; budget < 2; ++budget) {
        const Problem p = square(nine_ties);
        Run at_once(p, budget == 0 ? 23 : 1000, 1, budget == 0 ? 0 : 235);
        Run singles(p, budget == 0 ? 23 : 1000, 1, budget == 0 ? 0 : 235);
        const real x[kMaxDim] = {real_from_int(6), real_from_int(9), real(1), real_from_int(30)};
        value a[9], b[9];
        bool more_a = true, more_b = true;
        for (int round = 0; round < 4; ++round) {
            more_a = at_once.evaluate_around(x, 1u << 4, a);
            more_b = one_by_one(singles, x, 1u << 4, b);
            assert_int_equal(more_a, more_b);
            assert_same_run(at_once, singles);
        }
        assert_false(more_a);
        assert_int_equal(at_once.stop, budget == 0 ? EVOREG_STOP_BUDGET : EVOREG_STOP_PIXEL_BUDGET);
    }
}

// A template's sizes between two scales, ascending, into scales[]: their
// count.
uint32_t size_table(int32_t w, int32_t h, real lo, real hi, real *scales, uint32_t capacity) {
    FootprintSizes sizes(w, h, lo, hi);
    Footprint f;
    real s;
    uint32_t n = 0;
    while (n < capacity && sizes.next(&f, &s)) scales[n++] = s;
    return n;
}

// From several poses, with the wide window and the narrow one and bounds
// that cut some corners: descent_step_around() is given the poses
// descent_step() evaluates, in its order (the step's own and those outside
// the bounds skipped), and takes the same step.
void around_takes_the_descents_step(void **) {
    real scales[128];
    const uint32_t n = size_table(23, 11, real(0.5), real(2), scales, 128);
    assert_true(n > 20);
    const int32_t bounds[4] = {2, 3, 30, 25};
    struct Pose {
        int32_t x, y;
    } visited_a[256], visited_b[256];
    uint64_t rng = 9;
    for (int round = 0; round < 24; ++round) {
        const int32_t x0 = int32_t(test_rand_range(&rng, 2, 30)), y0 = int32_t(test_rand_range(&rng, 3, 25));
        const real s0 = scales[test_rand_range(&rng, 0, n - 1)];
        SizeWindow w;
        window_from_table(scales, n, s0, &w);
        if (round % 2) w.shifted = kShiftedSteps;
        const auto f = [&](int32_t qx, int32_t qy, real qs) {
            return value_from_real(real_from_int((qx * 5 + qy * 3 + real_round(qs * real(16))) % 11));
        };
        uint32_t na = 0, nb = 0;
        int32_t xa = x0, ya = y0, xb = x0, yb = y0;
        real sa = s0, sb = s0;
        value fa = value_from_real(real_from_int(4)), fb = fa;
        const Step a = descent_step(23, 11, bounds, w, &xa, &ya, &sa, &fa, [&](int32_t qx, int32_t qy, real qs, value *v) {
            assert_true(na < 256);
            visited_a[na++] = Pose{qx, qy};
            *v = f(qx, qy, qs);
            return true;
        });
        const Step b = descent_step_around(23, 11, bounds, w, &xb, &yb, &sb, &fb,
                                           [&](int32_t cx, int32_t cy, real qs, uint32_t skip, value *v) {
                                               for (int32_t k = 0; k < 9; ++k) {
                                                   if (skip >> k & 1u) continue;
                                                   assert_true(nb < 256);
                                                   visited_b[nb++] = Pose{cx + k % 3 - 1, cy + k / 3 - 1};
                                                   v[k] = f(cx + k % 3 - 1, cy + k / 3 - 1, qs);
                                               }
                                               return true;
                                           });
        assert_true(na > 9);
        assert_int_equal(na, nb);
        for (uint32_t k = 0; k < na; ++k) {
            assert_int_equal(visited_a[k].x, visited_b[k].x);
            assert_int_equal(visited_a[k].y, visited_b[k].y);
        }
        assert_int_equal(int(a), int(b));
        assert_int_equal(xa, xb);
        assert_int_equal(ya, yb);
        assert_true(sa == sb && fa == fb);
    }
}

// An exact match's minimum: error 0 only at one corner and size, and there
// only within a thirty-second of the rim's pixel turn of one angle; 1/2 at
// the start's pose at any angle; 1 elsewhere. The truth lies two sizes up
// and an eighth of that turn from the start: the polish (its cheap moves'
// turns a quarter and more, the coupled moves' too) stays at the start, and
// fine_turns() takes it to the truth.
struct Spike {
    int32_t tw = 40, th = 20;
    int32_t sx = 30, sy = 25, tx = 0, ty = 0;
    Footprint start, truth;
    real sa = real_from_int(17), ta = real(0), half_width = real(0);
};
Spike g_spike;

value spiked(void *, const real *x) {
    const Spike &k = g_spike;
    const int32_t qx = real_round(x[0]), qy = real_round(x[1]);
    const Footprint f = footprint_of(k.tw, k.th, x[2]);
    if (qx == k.tx && qy == k.ty && f == k.truth) {
        const real d = x[kAngle] - k.ta;
        if (d < k.half_width && -d < k.half_width) return value(0);
    }
    if (qx == k.sx && qy == k.sy && f == k.start) return value_from_real(real(0.5));
    return value(1);
}

void fine_turns_reach_a_narrow_minimum(void **) {
    real scales[256];
    const uint32_t n = size_table(g_spike.tw, g_spike.th, real(0.5), real(2), scales, 256);
    const uint32_t at = n / 2;
    const real s0 = scales[at], s1 = scales[at + 2];
    g_spike.start = footprint_of(g_spike.tw, g_spike.th, s0);
    g_spike.truth = footprint_of(g_spike.tw, g_spike.th, s1);
    // The truth's corner: the one that keeps the start's centre, a pixel off.
    g_spike.tx = g_spike.sx + ((g_spike.start.w - g_spike.truth.w) >> 1) + 1;
    g_spike.ty = g_spike.sy + ((g_spike.start.h - g_spike.truth.h) >> 1);
    const real unit = rim_turn(g_spike.start);
    g_spike.ta = g_spike.sa + unit * real(0.125);
    g_spike.half_width = unit * real(0.03125);

    uint8_t pixels[1] = {0};
    ImageProblem im = ImageProblem();
    im.scene = ImageView{pixels, 100, 100, 100};
    im.tmpl = ImageView{pixels, g_spike.tw, g_spike.th, size_t(g_spike.tw)};
    im.scales = scales;
    im.scale_count = n;
    Problem p = square(nullptr);
    p.upper[0] = p.upper[1] = real_from_int(60);
    p.f = spiked;
    p.cost = nullptr;
    p.unit[kAngle] = unit;
    p.images = &im;
    Run run(p, 1000000, 1);
    real start[kMaxDim] = {real_from_int(g_spike.sx), real_from_int(g_spike.sy), s0, g_spike.sa};
    value fx;
    assert_true(run.evaluate(start, &fx));
    assert_true(fx == value_from_real(real(0.5)));
    // The polish with its coupled moves stays.
    bool stays = false;
    assert_true(polish_starts(run, start, &fx, 1, true, &stays));
    assert_true(stays);
    assert_true(fx == value_from_real(real(0.5)));
    assert_int_equal(real_round(start[0]), g_spike.sx);
    assert_true(start[kAngle] == g_spike.sa);
    // The fine moves reach the truth.
    assert_true(fine_turns(run, start, &fx));
    assert_true(fx == value(0));
    assert_int_equal(real_round(start[0]), g_spike.tx);
    assert_int_equal(real_round(start[1]), g_spike.ty);
    assert_true(footprint_of(g_spike.tw, g_spike.th, start[2]) == g_spike.truth);
    assert_true(run.best_f() == value(0));
}

// f the angle's distance round the circle from g_aim (degrees), nothing
// else: the polish's turns are the only moves that gain.
real g_aim;
value aimed(void *, const real *x) {
    real d = x[kAngle] - g_aim;
    if (d > real(180)) d = d - real(360);
    if (d < real(-180)) d = d + real(360);
    return value_from_real(d < real(0) ? real(0) - d : d);
}

// The polish's turns stay in the run's range, and a start holds the angle
// its value was evaluated at: past the range's end the run evaluates the
// end, and the start kept the angle beyond it (a review's fuzzing: 185.95
// in [170, 180], 22.92 in [0, 10]), from which every further turn was held
// back at the end. Round a full turn, the turn wraps (the minimum past 180
// is reached at -179).
void turns_stay_in_the_range(void **) {
    real scales[256];
    const uint32_t n = size_table(20, 16, real(0.5), real(2), scales, 256);
    uint8_t pixels[1] = {0};
    ImageProblem im = ImageProblem();
    im.scene = ImageView{pixels, 100, 100, 100};
    im.tmpl = ImageView{pixels, 20, 16, 20};
    im.scales = scales;
    im.scale_count = n;
    const real ranges[][3] = {{real(170), real(180), real(200)}, {real(-180), real(180), real(-179)}};
    for (const auto &range : ranges) {
        Problem p = square(nullptr);
        p.f = aimed;
        p.cost = nullptr;
        p.lower[kAngle] = range[0], p.upper[kAngle] = range[1];
        p.unit[kAngle] = rim_turn(footprint_of(20, 16, scales[n / 2]));
        p.images = &im;
        g_aim = range[2];
        Run run(p, 1000000, 1);
        real start[kMaxDim] = {real_from_int(10), real_from_int(10), scales[n / 2], real(179.5)};
        value fx;
        assert_true(run.evaluate(start, &fx));
        bool stays = false;
        assert_true(polish_starts(run, start, &fx, 1, true, &stays));
        assert_true(fine_turns(run, start, &fx));
        assert_true(start[kAngle] >= range[0] && start[kAngle] <= range[1]);
        value again;
        assert_true(run.evaluate(start, &again));
        assert_true(again == fx);
        // At the end of [170, 180]; round the full turn, within a rim
        // pixel's turn of -179.
        if (range[1] - range[0] < real(360)) assert_true(start[kAngle] == range[1]);
        else assert_true(fx < value_from_real(p.unit[kAngle]));
    }
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(nine_at_once_as_one_by_one),
        cmocka_unit_test(around_takes_the_descents_step),
        cmocka_unit_test(fine_turns_reach_a_narrow_minimum),
        cmocka_unit_test(turns_stay_in_the_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
