// The optimisers on analytic functions, through the library's internal
// interface (lib/optim/optimiser.h), without images: each reaches the known
// minimum within a stated tolerance, never exceeds its budget, tracks the
// best of every point it evaluated, and is deterministic.
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

extern "C" {
#include <cmocka.h>
}

#include "../lib/optim/method_spec.h"
#include "../lib/common/workspace.h"

using namespace evoreg;

namespace {

// Every call the optimiser makes, seen from inside the objective.
struct Tally {
    real (*g)(const real *x);
    const Problem *problem;
    uint32_t calls;
    real min_f;
    real first[8][kMaxDim];  // the first points evaluated, to compare trajectories
    bool integers_ok;        // discrete coordinates arrived as in-bounds integers
};

real tally_f(void *ctx, const real *x) {
    Tally &t = *static_cast<Tally *>(ctx);
    for (int d = 0; d < t.problem->dim; ++d) {
        if (t.problem->discrete[d] && x[d] != real_from_int(real_round(x[d]))) t.integers_ok = false;
        if (x[d] < t.problem->lower[d] || x[d] > t.problem->upper[d]) t.integers_ok = false;
        if (t.calls < 8) t.first[t.calls][d] = x[d];
    }
    const real f = t.g(x);
    if (t.calls == 0 || f < t.min_f) t.min_f = f;
    ++t.calls;
    return f;
}

// x, y discrete, z continuous; minimum 0.
real sphere(const real *x) {
    const real a = x[0] - 3, b = x[1] + 2, c = x[2] - real(0.7);
    return a * a + b * b + c * c;
}
real rosenbrock(const real *x) {
    const real a = x[1] - x[0] * x[0], b = 1 - x[0], c = x[2] - x[1] * x[1], d = 1 - x[1];
    return 100 * a * a + b * b + 100 * c * c + d * d;
}
real rastrigin(const real *x) {
    real f = 30;
    for (int d = 0; d < 3; ++d) f += x[d] * x[d] - 10 * cosf(real(6.2831853) * x[d]);
    return f;
}

struct Function {
    const char *name;
    real (*g)(const real *x);
    real lower[3], upper[3];
    real minimum[3];
};

const Function functions[] = {
    {"sphere", sphere, {-10, -10, -5}, {10, 10, 5}, {3, -2, real(0.7)}},
    {"rosenbrock", rosenbrock, {-4, -4, -3}, {4, 4, 3}, {1, 1, 1}},
    {"rastrigin", rastrigin, {-5, -5, real(-5.12)}, {5, 5, real(5.12)}, {0, 0, 0}},
};

evoreg_config settings_for(evoreg_method method, uint32_t budget) {
    evoreg_config c;
    evoreg_config_init(&c, 64, 64, 16, 16);
    c.method = method;
    c.budget = budget;
    c.grid_stride = 1;
    c.scale_step = real(0.25);
    // Without a coarse problem the simplex's grid spends the budget: keep
    // it to 6 x 6 x 8 = 288 points on the sphere's box.
    c.simplex.preprocess_factor = 4;
    c.simplex.preprocess_scales = 8;
    c.simplex.tolerance_s = real(1e-3);
    c.swarm.tolerance_s = real(1e-4);
    return c;
}

struct Outcome {
    real best_x[kMaxDim];
    real best_f;
    uint32_t used;
    uint32_t coarse_used;
    evoreg_stop stop;
    Tally tally;
};

alignas(16) unsigned char scratch_memory[1 << 16];

// coarse: give the problem a coarse twin (the same function, counted
// apart), as registration does for the simplex's pre-processing.
Outcome optimise(const Function &fn, const evoreg_config &settings, bool coarse = false) {
    Outcome out;
    memset(&out, 0, sizeof out);
    Problem p, twin;
    Tally twin_tally;
    p = Problem();
    memset(&twin_tally, 0, sizeof twin_tally);
    p.dim = 3;
    for (int d = 0; d < 3; ++d) {
        p.lower[d] = fn.lower[d];
        p.upper[d] = fn.upper[d];
        p.discrete[d] = d < 2;
    }
    p.f = tally_f;
    p.ctx = &out.tally;
    p.value_scale = 10;
    out.tally.g = fn.g;
    out.tally.problem = &p;
    out.tally.integers_ok = true;
    if (coarse) {
        twin = p;
        twin.ctx = &twin_tally;
        twin_tally.g = fn.g;
        twin_tally.problem = &p;
        twin_tally.integers_ok = true;
        p.coarse = &twin;
    }
    Run run(p, settings.budget, settings.seed);
    Arena scratch(scratch_memory, sizeof scratch_memory);
    assert_int_equal(optimiser_for(settings.method)(run, settings, scratch), EVOREG_OK);
    for (int d = 0; d < 3; ++d) out.best_x[d] = run.best_x()[d];
    out.best_f = run.best_f();
    out.used = run.used();
    out.stop = run.stop;
    out.coarse_used = run.coarse_used();
    assert_int_equal(out.coarse_used, twin_tally.calls);
    assert_true(twin_tally.calls == 0 || twin_tally.integers_ok);
    out.tally.problem = nullptr;
    return out;
}

void check_bookkeeping(const Outcome &o, uint32_t budget) {
    assert_int_equal(o.used, o.tally.calls);      // the run's count is the true count
    assert_true(o.tally.calls <= budget);         // never over budget
    assert_true(o.tally.integers_ok);             // x, y rounded and in bounds
    assert_true(o.best_f == o.tally.min_f);       // the best of every evaluated point
}

// Stated tolerances: x, y exact, |z - z*| <= z_tolerance and f <= f_tolerance
// at the best point, on at least `required` of seeds 1..10 (the stochastic
// methods are not certain to find a global minimum in 1000 evaluations; the
// counts guard what was measured). The simplex pre-processes on a coarse
// twin of the function: every lattice point in x, y and 41 values of z.
struct Expectation {
    evoreg_method method;
    bool constriction;
    int function;
    real z_tolerance, f_tolerance;
    int required;
};

const Expectation expectations[] = {
    {EVOREG_METHOD_SIMPLEX, false, 0, real(0.01), real(1e-4), 10},
    {EVOREG_METHOD_SIMPLEX, false, 1, real(0.01), real(1e-2), 10},
    {EVOREG_METHOD_SIMPLEX, false, 2, real(0.01), real(0.02), 10},
    {EVOREG_METHOD_ANNEALING, false, 0, real(0.01), real(1e-4), 10},
    {EVOREG_METHOD_ANNEALING, false, 1, real(0.01), real(1e-2), 6},
    {EVOREG_METHOD_ANNEALING, false, 2, real(0.01), real(0.02), 1},
    {EVOREG_METHOD_ANNEALING, false, 2, real(1.01), real(1.01), 6},  // a neighbour basin in z
    {EVOREG_METHOD_GENETIC, false, 0, real(0.05), real(3e-3), 10},
    {EVOREG_METHOD_GENETIC, false, 1, real(0.05), real(0.3), 5},
    {EVOREG_METHOD_GENETIC, false, 2, real(0.05), real(0.5), 10},
    {EVOREG_METHOD_SWARM, true, 0, real(0.01), real(1e-4), 10},
    {EVOREG_METHOD_SWARM, true, 1, real(0.01), real(1e-2), 8},
    {EVOREG_METHOD_SWARM, true, 2, real(0.01), real(0.02), 10},
    {EVOREG_METHOD_EXHAUSTIVE, false, 0, real(0.125), real(0.02), 10},
    {EVOREG_METHOD_EXHAUSTIVE, false, 1, real(0.125), real(1e-6), 10},
};

void reaches_minima(void **) {
    int failures = 0;
    for (const Expectation &e : expectations) {
        const Function &fn = functions[e.function];
        int successes = 0;
        for (uint64_t seed = 1; seed <= 10; ++seed) {
            evoreg_config s = settings_for(e.method, e.method == EVOREG_METHOD_EXHAUSTIVE ? 100000 : 1000);
            s.seed = seed;
            if (e.constriction) evoreg_swarm_set_preset(&s.swarm, EVOREG_SWARM_CONSTRICTION);
            const bool simplex = e.method == EVOREG_METHOD_SIMPLEX;
            if (simplex) s.simplex.preprocess_factor = 1, s.simplex.preprocess_scales = 41;
            const Outcome o = optimise(fn, s, simplex);
            check_bookkeeping(o, s.budget);
            successes += o.best_x[0] == fn.minimum[0] && o.best_x[1] == fn.minimum[1] &&
                         fabsf(o.best_x[2] - fn.minimum[2]) <= e.z_tolerance &&
                         o.best_f <= e.f_tolerance;
        }
        print_message("%-10s %-12s %-10s %2d of 10 within z %g, f %g (required %d)\n",
                      evoreg_method_name(e.method), e.constriction ? "constriction" : "", fn.name,
                      successes, (double)e.z_tolerance, (double)e.f_tolerance, e.required);
        failures += successes < e.required;
    }
    assert_int_equal(failures, 0);
}

const evoreg_method all_methods[] = {EVOREG_METHOD_EXHAUSTIVE, EVOREG_METHOD_SIMPLEX,
                                     EVOREG_METHOD_ANNEALING, EVOREG_METHOD_GENETIC,
                                     EVOREG_METHOD_SWARM};

void budget_never_exceeded(void **) {
    const uint32_t budgets[] = {1, 2, 3, 10, 999, 1000, 1001};
    for (evoreg_method m : all_methods)
        for (uint32_t b : budgets)
            for (const Function &fn : functions)
                for (int coarse = 0; coarse < 2; ++coarse) {
                    const evoreg_config s = settings_for(m, b);
                    const Outcome o = optimise(fn, s, coarse != 0);
                    check_bookkeeping(o, b);
                    if (o.used == b) assert_int_equal(o.stop, EVOREG_STOP_BUDGET);
                    if (o.used < b) assert_int_not_equal(o.stop, EVOREG_STOP_BUDGET);
                }
}

void same_seed_same_result(void **) {
    for (evoreg_method m : all_methods)
        for (const Function &fn : functions) {
            evoreg_config s = settings_for(m, 500);
            s.seed = 77;
            const Outcome a = optimise(fn, s), b = optimise(fn, s);
            assert_memory_equal(a.best_x, b.best_x, sizeof a.best_x);
            assert_memory_equal(&a.best_f, &b.best_f, sizeof a.best_f);
            assert_int_equal(a.used, b.used);
            assert_memory_equal(a.tally.first, b.tally.first, sizeof a.tally.first);
        }
}

// The stochastic methods follow the seed. (The exhaustive grid and the
// simplex's pre-processing grid and Nelder-Mead use no random numbers.)
void different_seed_different_trajectory(void **) {
    const evoreg_method stochastic[] = {EVOREG_METHOD_ANNEALING, EVOREG_METHOD_GENETIC,
                                        EVOREG_METHOD_SWARM};
    for (evoreg_method m : stochastic) {
        evoreg_config s = settings_for(m, 200);
        s.seed = 1;
        const Outcome a = optimise(functions[0], s);
        s.seed = 2;
        const Outcome b = optimise(functions[0], s);
        assert_memory_not_equal(a.tally.first, b.tally.first, sizeof a.tally.first);
    }
}

// Stop from the progress callback: after exactly 37 evaluations.
bool stop_at_37(void *, uint32_t used, real, const real *) { return used >= 37; }

// The sphere on the first function's box, counted by t.
void sphere_problem(Problem *p, Tally *t) {
    *p = Problem();
    p->dim = 3;
    for (int d = 0; d < 3; ++d) {
        p->lower[d] = functions[0].lower[d];
        p->upper[d] = functions[0].upper[d];
        p->discrete[d] = d < 2;
    }
    memset(t, 0, sizeof *t);
    t->g = sphere;
    t->problem = p;
    p->f = tally_f;
    p->ctx = t;
    p->value_scale = 10;
}

void progress_can_stop(void **) {
    for (evoreg_method m : all_methods) {
        const evoreg_config s = settings_for(m, 1000);
        Problem p;
        Tally t;
        sphere_problem(&p, &t);
        Run run(p, s.budget, s.seed);
        run.set_progress(stop_at_37, nullptr);
        Arena scratch(scratch_memory, sizeof scratch_memory);
        assert_int_equal(optimiser_for(m)(run, s, scratch), EVOREG_OK);
        assert_int_equal(run.used(), 37);
        assert_int_equal(t.calls, 37);
        assert_int_equal(run.stop, EVOREG_STOP_CALLBACK);
    }
}

// The swarm stops once a whole iteration moved every particle by less than
// its tolerances (0.5 px in x, y; tolerance_s in s): CONVERGED, within the
// budget, at the sphere's minimum.
void swarm_stops_converged(void **) {
    evoreg_config s = settings_for(EVOREG_METHOD_SWARM, 100000);
    evoreg_swarm_set_preset(&s.swarm, EVOREG_SWARM_CONSTRICTION);
    s.swarm.tolerance_s = real(0.05);
    const Outcome o = optimise(functions[0], s);
    check_bookkeeping(o, s.budget);
    assert_int_equal(o.stop, EVOREG_STOP_CONVERGED);
    assert_true(o.used < s.budget);
    assert_true(o.best_x[0] == 3 && o.best_x[1] == -2);
    assert_true(fabsf(o.best_x[2] - real(0.7)) <= real(0.05));
}

// A method whose scratch is missing says so: an internal failure is a
// status, never an OK with nothing evaluated.
void missing_scratch_is_an_error(void **) {
    const evoreg_method methods[] = {EVOREG_METHOD_GENETIC, EVOREG_METHOD_SWARM};
    for (evoreg_method m : methods) {
        const evoreg_config s = settings_for(m, 1000);
        Problem p;
        Tally t;
        sphere_problem(&p, &t);
        Run run(p, s.budget, s.seed);
        Arena none(scratch_memory, 8);
        assert_int_equal(optimiser_for(m)(run, s, none), EVOREG_ERR_INTERNAL);
        assert_int_equal(run.used(), 0);
    }
}

// The generator is PCG32: pcg32_srandom_r(42, 54) gives the reference
// implementation's published first outputs (pcg32-demo.c).
void rng_is_pcg32(void **) {
    Rng reference(42, 54);
    const uint32_t expected[] = {0xa15c02b7, 0x7b47f409, 0xba1d3330, 0x83d2f293, 0xbfa4784b, 0xcbed606e};
    for (uint32_t e : expected) assert_int_equal(reference.next(), e);
    Rng u(7);
    for (int k = 0; k < 10000; ++k) {
        const real v = u.unit(), w = u.unit_open0();
        assert_true(v >= real(0) && v < real(1));
        assert_true(w > real(0) && w <= real(1));
        assert_true(u.below(7) < 7u);
    }
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reaches_minima),
        cmocka_unit_test(budget_never_exceeded),
        cmocka_unit_test(same_seed_same_result),
        cmocka_unit_test(different_seed_different_trajectory),
        cmocka_unit_test(progress_can_stop),
        cmocka_unit_test(swarm_stops_converged),
        cmocka_unit_test(missing_scratch_is_an_error),
        cmocka_unit_test(rng_is_pcg32),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
