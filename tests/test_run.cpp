// A Run's accounting (lib/optim/optimiser.h), in both builds, on a problem
// whose every point costs 10 pixel comparisons: the pixel budget and the
// coarse allowance stop it for good once passed (coarse evaluations too,
// and after the callback's stop), work after the search is
// held to twice the work before it, coarse evaluations are counted apart,
// only a preferred evaluation takes an equal value as the best; the
// swarm ends it CONVERGED, and it and the genetic method refuse scratch too
// small for their populations.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdint.h>

extern "C" {
#include <cmocka.h>
}

#include "../lib/optim/method_spec.h"
#include "../lib/common/workspace.h"

using namespace evoreg;

namespace {

// f = |x| on [-5, 5], discrete; 10 pixels a point.
value absolute(void *, const real *x) { return value_from_real(real_abs(x[0])); }
uint64_t ten(void *, const real *) { return 10; }

Problem line() {
    Problem p = Problem();
    p.dim = 1;
    p.lower[0] = real_from_int(-5), p.upper[0] = real_from_int(5);
    p.discrete[0] = true;
    p.f = absolute;
    p.value_scale = value(1);
    p.cost = ten;
    return p;
}

bool at(Run &run, int32_t x, value *f, bool preferred = false) {
    const real p[1] = {real_from_int(x)};
    return preferred ? run.evaluate_preferred(p, f) : run.evaluate(p, f);
}

void pixel_budget_stops_for_good(void **) {
    const Problem p = line();
    Run run(p, 1000, 1, 35);
    value f;
    for (int k = 0; k < 3; ++k) assert_true(at(run, k, &f));
    assert_int_equal(run.pixels(), 30);
    assert_false(at(run, 4, &f));  // 40 > 35
    assert_int_equal(run.stop, EVOREG_STOP_PIXEL_BUDGET);
    assert_int_equal(run.pixels(), 30);
    assert_false(run.charge(1));   // 31 would fit: the stop is final
    assert_false(at(run, 4, &f));
    assert_int_equal(run.used(), 3);
}

void coarse_allowance_stops_for_good(void **) {
    const Problem p = line();
    Run run(p, 1000, 1);
    run.set_coarse_allowance(1000);
    assert_true(run.charge(800));  // 800 + 128 units
    assert_false(run.charge(1));   // + 129 passes 1000
    assert_int_equal(run.stop, EVOREG_STOP_BUDGET);
    assert_int_equal(run.coarse_pixels(), 800);
    value f;
    assert_false(run.charge(0));
    assert_false(at(run, 0, &f));  // the evaluations stop with it
    assert_true(run.stopped());
    // A single charge past the allowance, and one whose units overflow.
    Run small(p, 1000, 1);
    small.set_coarse_allowance(100);
    assert_false(small.charge(0));  // its 128 units alone pass 100
    Run huge(p, 1000, 1);
    huge.set_coarse_allowance(1000);
    assert_false(huge.charge(UINT64_MAX));
    assert_int_equal(huge.coarse_pixels(), 0);
}

void extra_work_is_twice_the_search_at_most(void **) {
    const Problem p = line();
    Run run(p, 5, 1);
    value f;
    for (int k = -2; k <= 2; ++k) assert_true(at(run, k, &f));
    assert_false(at(run, 3, &f));  // the evaluation budget spent...
    assert_int_equal(run.extra_room(), 100);
    assert_true(run.charge_extra(60));  // ...the check of the result still runs
    assert_int_equal(run.extra_room(), 40);
    assert_false(run.charge_extra(41));
    assert_true(run.charge_extra(40));
    assert_int_equal(run.pixels(), 150);
    // Under a pixel budget, only what is left of it.
    Run tight(p, 5, 1, 70);
    for (int k = -2; k <= 2; ++k) assert_true(at(tight, k, &f));
    assert_int_equal(tight.extra_room(), 20);
    assert_false(tight.charge_extra(21));
    assert_true(tight.charge_extra(20));
    assert_int_equal(tight.pixels(), 70);
}

// The coarse twin: f + 100, costing 10 too.
value shifted(void *, const real *x) { return value_from_real(real_abs(x[0]) + real_from_int(100)); }

bool stop_asked(void *, uint32_t, value, const real *) { return true; }

void coarse_evaluations_are_counted_apart(void **) {
    Problem p = line();
    value f;
    {
        Run none(p, 10, 1);
        const real x[1] = {real_from_int(1)};
        assert_false(none.evaluate_coarse(x, &f));  // no coarse problem
        assert_int_equal(none.pixels(), 0);
    }
    Problem twin = line();
    twin.f = shifted;
    p.coarse = &twin;
    Run run(p, 10, 1, 45);
    const real x[1] = {real(-1.4)};
    assert_true(run.evaluate_coarse(x, &f));
    assert_true(f == value_from_real(real_from_int(101)));  // snapped to -1
    assert_int_equal(run.coarse_used(), 1);
    assert_int_equal(run.used(), 0);
    assert_int_equal(run.coarse_pixels(), 10);
    assert_true(at(run, 2, &f));
    assert_true(at(run, 3, &f));
    assert_true(at(run, 4, &f));
    assert_false(run.evaluate_coarse(x, &f));  // 50 > 45
    assert_int_equal(run.stop, EVOREG_STOP_PIXEL_BUDGET);
    assert_int_equal(run.coarse_used(), 1);
    // Each stop is final for coarse evaluations too: the pixel budget's
    // (a coarse point of 10 would still fit 45), the coarse allowance's,
    // the callback's. Nothing more is counted.
    const uint64_t spent = run.pixels();
    assert_false(run.evaluate_coarse(x, &f));
    assert_int_equal(run.pixels(), spent);
    assert_int_equal(run.coarse_used(), 1);
    Run allowance(p, 10, 1);
    allowance.set_coarse_allowance(200);
    assert_true(allowance.evaluate_coarse(x, &f));  // 10 + 128 units
    assert_false(allowance.evaluate_coarse(x, &f)); // + 138 passes 200
    assert_int_equal(allowance.stop, EVOREG_STOP_BUDGET);
    assert_false(allowance.evaluate_coarse(x, &f));
    assert_int_equal(allowance.coarse_used(), 1);
    assert_int_equal(allowance.coarse_pixels(), 10);
    Run cancelled(p, 10, 1);
    cancelled.set_progress(stop_asked, nullptr);
    assert_false(at(cancelled, 0, &f));  // asked before any work: stopped there
    assert_int_equal(cancelled.stop, EVOREG_STOP_CALLBACK);
    assert_int_equal(cancelled.used(), 0);
    assert_false(cancelled.evaluate_coarse(x, &f));
    assert_int_equal(cancelled.coarse_used(), 0);
    assert_int_equal(cancelled.coarse_pixels(), 0);
    // A coarse twin without a cost function costs no pixels.
    Problem free_twin = twin;
    free_twin.cost = nullptr;
    p.coarse = &free_twin;
    Run uncosted(p, 10, 1, 45);
    assert_true(uncosted.evaluate_coarse(x, &f));
    assert_true(f == value_from_real(real_from_int(101)));
    assert_int_equal(uncosted.coarse_used(), 1);
    assert_int_equal(uncosted.coarse_pixels(), 0);
}

value saturated_value(void *, const real *) {
#ifdef EVOREG_FIXED_POINT
    return Q47::from_raw(int64_t(1) << 62);
#else
    return value(HUGE_VAL);
#endif
}

// A saturated coordinate (infinite, or Q16.16's bound) is clamped into the
// box and evaluated there, and the run reports the saturation; a
// saturated value too.
void saturated_coordinates_are_reported(void **) {
    const Problem p = line();
    Run run(p, 10, 1);
    value f;
    assert_true(at(run, 3, &f));
    assert_false(run.saturated());
#ifdef EVOREG_FIXED_POINT
    const real big[1] = {real::from_raw(INT32_MAX)};
#else
    const real big[1] = {HUGE_VALF};
#endif
    assert_true(run.evaluate(big, &f));
    assert_true(f == value_from_real(real_from_int(5)));  // clamped to the upper bound
    assert_true(run.saturated());
    assert_int_equal(run.used(), 2);
    // So is a saturated value (infinite, or Q47's bound).
    Problem q = line();
    q.f = saturated_value;
    Run valued(q, 10, 1);
    assert_true(at(valued, 1, &f));
    assert_true(value_saturated(f));
    assert_true(valued.saturated());
}

void only_preferred_takes_ties(void **) {
    const Problem p = line();
    Run run(p, 10, 1);
    value f;
    assert_true(at(run, 2, &f));
    assert_true(at(run, -2, &f));  // equal: the first stays
    assert_true(run.best_x()[0] == real_from_int(2));
    assert_true(at(run, -2, &f, true));
    assert_true(run.best_x()[0] == real_from_int(-2));
    assert_true(at(run, 3, &f, true));  // worse: not taken, preferred or not
    assert_true(run.best_x()[0] == real_from_int(-2));
    assert_true(run.best_f() == value_from_real(real_from_int(2)));
}

// The swarm on |x| with the constriction preset: it stops CONVERGED once
// an iteration moves every particle by under half a pixel, well within its
// budget, at the minimum.
void swarm_converges(void **) {
    const Problem p = line();
    evoreg_config c;
    evoreg_config_init(&c, 64, 64, 16, 16);
    c.method = EVOREG_METHOD_SWARM;
    evoreg_swarm_set_preset(&c.swarm, EVOREG_SWARM_CONSTRICTION);
    Run run(p, 100000, 3);
    alignas(16) static unsigned char room[1 << 14];
    Arena scratch(room, sizeof room);
    assert_int_equal(optimiser_for(c.method)(run, c, scratch), EVOREG_OK);
    assert_int_equal(run.stop, EVOREG_STOP_CONVERGED);
    assert_true(run.used() < 100000);
    assert_true(run.best_x()[0] == real_from_int(0));
    assert_true(run.best_f() == value(0));
}

// The swarm and the genetic method given less scratch than their
// populations take (evoreg_workspace_size() never does): each refuses
// (EVOREG_ERR_INTERNAL) before any evaluation, at every size up to the
// first that holds them all; that one runs.
void too_little_scratch_is_refused(void **) {
    const Problem p = line();
    const evoreg_method methods[2] = {EVOREG_METHOD_SWARM, EVOREG_METHOD_GENETIC};
    alignas(16) static unsigned char room[1 << 16];
    for (const evoreg_method m : methods) {
        evoreg_config c;
        evoreg_config_init(&c, 64, 64, 16, 16);
        c.method = m;
        size_t size = 0;
        for (;; size += 16) {
            assert_true(size <= sizeof room);
            Run run(p, 200, 1);
            Arena scratch(room, size);
            const evoreg_status st = optimiser_for(c.method)(run, c, scratch);
            if (st == EVOREG_OK) {
                assert_true(run.used() > 0);
                break;
            }
            assert_int_equal(st, EVOREG_ERR_INTERNAL);
            assert_int_equal(run.used(), 0);
        }
        assert_true(size > 0);
    }
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pixel_budget_stops_for_good),
        cmocka_unit_test(coarse_allowance_stops_for_good),
        cmocka_unit_test(extra_work_is_twice_the_search_at_most),
        cmocka_unit_test(coarse_evaluations_are_counted_apart),
        cmocka_unit_test(only_preferred_takes_ties),
        cmocka_unit_test(saturated_coordinates_are_reported),
        cmocka_unit_test(swarm_converges),
        cmocka_unit_test(too_little_scratch_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
