// The fixed build's numeric layer (lib/common/numeric.h under EVOREG_FIXED_POINT):
// Q16.16 and Q47.16 helpers against a table of edge values and against
// double, and saturation reported by the Run.
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

extern "C" {
#include <cmocka.h>
}

#include "../lib/common/numeric.h"
#include "../lib/optim/optimiser.h"

#ifndef EVOREG_FIXED_POINT
#error "test_numeric tests the fixed-point build"
#endif

using namespace evoreg;

namespace {

constexpr int32_t kOne = 65536, kHalf = 32768;

real q(int32_t raw) { return Q16::from_raw(raw); }

// round(x * 2^16) to nearest, halves up: what multiplication promises.
int64_t round_half_up(double x) { return static_cast<int64_t>(floor(x * 65536.0 + 0.5)); }

struct Case {
    int32_t a, b, sum, difference, product, quotient;
};

const Case edge_cases[] = {
    // a, b, a + b, a - b, a * b, a / b (raw Q16.16)
    {0, kOne, kOne, -kOne, 0, 0},
    {kOne, kOne, 2 * kOne, 0, kOne, kOne},
    {-kOne, kOne, 0, -2 * kOne, -kOne, -kOne},
    {kHalf, kHalf, kOne, 0, kOne / 4, kOne},
    {-kHalf, kHalf, 0, -kOne, -kOne / 4, -kOne},
    {kOne, 3 * kOne, 4 * kOne, -2 * kOne, 3 * kOne, 21845},  // 1/3 rounds down
    {2 * kOne, 3 * kOne, 5 * kOne, -kOne, 6 * kOne, 43691},  // 2/3 rounds up
    {-kOne, 3 * kOne, 2 * kOne, -4 * kOne, -3 * kOne, -21845},
    {0xFFFF, 1, kOne, 0xFFFE, 1, INT32_MAX},               // carry; 1/2^-16 saturates
    {1, 1, 2, 0, 0, kOne},                                 // 2^-32 rounds to 0
    {kHalf + 1, 1, kHalf + 2, kHalf, 1, INT32_MAX},        // (0.5 + e) * e rounds up
    {INT32_MAX, 1, INT32_MAX, INT32_MAX - 1, 32768, INT32_MAX},
    {INT32_MAX, kOne, INT32_MAX, INT32_MAX - kOne, INT32_MAX, INT32_MAX},
    {INT32_MIN, kOne, INT32_MIN + kOne, INT32_MIN, INT32_MIN, INT32_MIN},
    {INT32_MIN, -kOne, INT32_MIN, INT32_MIN + kOne, INT32_MAX, INT32_MAX},  // -min saturates
    {INT32_MAX, 2 * kOne, INT32_MAX, INT32_MAX - 2 * kOne, INT32_MAX, 1073741824},
    {5 * kOne, 0, 5 * kOne, 5 * kOne, 0, INT32_MAX},   // x / 0 saturates by sign
    {-5 * kOne, 0, -5 * kOne, -5 * kOne, 0, INT32_MIN},
};

void q16_edge_table(void **) {
    for (const Case &c : edge_cases) {
        const real a = q(c.a), b = q(c.b);
        assert_int_equal((a + b).raw, c.sum);
        assert_int_equal((a - b).raw, c.difference);
        assert_int_equal((a * b).raw, c.product);
        assert_int_equal((a / b).raw, c.quotient);
    }
    assert_int_equal((-q(INT32_MIN)).raw, INT32_MAX);
    assert_true(real_saturated(q(INT32_MAX) + q(1)));
    assert_true(real_saturated(q(INT32_MIN) - q(1)));
    assert_int_equal((q(INT32_MAX) - q(-kOne)).raw, INT32_MAX);  // a difference past the top
    assert_false(real_saturated(q(INT32_MAX - 1)));
}

void q16_literals_and_conversions(void **) {
    static_assert(real(0.5).raw == kHalf, "literals are folded by the compiler");
    static_assert(real(-1.5).raw == -3 * kHalf, "negative literals round to nearest");
    static_assert(real(1e9).raw == INT32_MAX, "out-of-range literals saturate");
    assert_int_equal(real_from_int(-5).raw, -5 * kOne);
    assert_int_equal(real_from_int(40000).raw, 32767 * kOne);  // saturates at the range
    const int32_t rounds[][2] = {{kHalf, 1},  {-kHalf, -1},       {kHalf - 1, 0}, {-kHalf + 1, 0},
                                 {3 * kHalf, 2}, {-3 * kHalf, -2}, {INT32_MAX, 32768},
                                 {INT32_MIN, -32768}};
    for (const auto &r : rounds) assert_int_equal(real_round(q(r[0])), r[1]);
    assert_int_equal(real_scaled_len(170, real(0.5)), 85);
    assert_int_equal(real_scaled_len(3, real(0.5)), 2);  // 1.5 rounds up
    assert_int_equal(real_scaled_len(10, q(1)), 1);      // at least 1
}

// Products and quotients are exactly rounded: equal to the double result
// rounded to the nearest Q16.16 step (within 1 LSB for the quotient, whose
// halves round away from zero).
void q16_against_double(void **) {
    uint64_t state = 12345;
    for (int k = 0; k < 100000; ++k) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        const int32_t ra = static_cast<int32_t>(state >> 32) >> ((state >> 8) % 16);
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        const int32_t rb = static_cast<int32_t>(state >> 32) >> ((state >> 8) % 20);
        const double a = ra / 65536.0, b = rb / 65536.0;
        const int64_t p = round_half_up(a * b);
        if (p > INT32_MIN && p < INT32_MAX) assert_int_equal((q(ra) * q(rb)).raw, p);
        if (rb != 0) {
            const double exact = a / b * 65536.0;
            if (fabs(exact) < 2147483000.0 && !(fabs((q(ra) / q(rb)).raw - exact) <= 0.5 + 1e-6)) fail_msg("%d / %d = %d, exact %f", ra, rb, (q(ra) / q(rb)).raw, exact);
        }
    }
}

void log_exp_sqrt(void **) {
    for (double x = 1.0 / 65536; x < 32000; x *= 1.37) {
        const real v = q(static_cast<int32_t>(x * 65536));
        const double exact = log(v.raw / 65536.0);
        assert_true(fabs(real_log(v).raw / 65536.0 - exact) <= 2.0 / 65536);
    }
    assert_int_equal(real_log(real(1)).raw, 0);
    assert_int_equal(real_log(q(0)).raw, INT32_MIN);  // log 0: saturated
    for (double x = -11; x < 10.3; x += 0.173) {
        const real v = q(static_cast<int32_t>(x * 65536));
        const double exact = exp(v.raw / 65536.0);
        assert_true(fabs(real_exp(v).raw / 65536.0 - exact) <= 2.0 / 65536 + 2e-5 * exact);
    }
    assert_int_equal(real_exp(real(0)).raw, kOne);
    assert_int_equal(real_exp(real(11)).raw, INT32_MAX);
    assert_int_equal(real_exp(real(-18)).raw, 0);  // below 2^-16.4: 0
    // The last two raw values below the saturation take 2^15 (the series
    // shifted left); ln 2 as 45426 / 2^16 is 1.4e-6 short, so 2^k e^r is
    // that much too large per power of two: 2.1e-5 here, and the result
    // saturates.
    for (int32_t raw = 681390; raw <= 681391; ++raw) {
        const double exact = exp(raw / 65536.0);
        assert_true(fabs(real_exp(q(raw)).raw / 65536.0 - exact) <= 2.2e-5 * exact);
    }
    assert_int_equal(real_hypot3(real(3), real(4), real(0)).raw, 5 * kOne);
    assert_int_equal(real_hypot3(real(0), real(0), real(0)).raw, 0);
    assert_true(fabs(real_hypot3(real(1), real(1), real(1)).raw / 65536.0 - sqrt(3.0)) <= 2.0 / 65536);
    assert_int_equal(real_hypot3(real(30000), real(30000), real(0)).raw, INT32_MAX);
    assert_int_equal(isqrt64(UINT64_MAX), 4294967295u);
}

void q47_values(void **) {
    // The error's range: 65025 plus c * n_out, c = 1000, n_out up to 2^30.
    const value big = value_penalty(real(1000), uint64_t(1) << 30) + value_ratio(65025, 1);
    assert_true(big.raw == (int64_t(1000) << 46) + (int64_t(65025) << 16));
    assert_false(value_saturated(big));
    assert_int_equal(value_ratio(1, 3).raw, 21845);
    assert_int_equal(value_ratio(2, 3).raw, 43691);
    assert_int_equal(value_ratio(UINT64_MAX / 2, 1).raw, int64_t(1) << 62);  // saturates
    assert_true(value_saturated(value_ratio(UINT64_MAX / 2, 1)));
    assert_int_equal(value_times(value(1000), real(0.5)).raw, 500 * int64_t(kOne));
    assert_int_equal(value_times(value(-3), real(2)).raw, -6 * int64_t(kOne));
    assert_true(value_saturated(value_times(Q47::from_raw(int64_t(1) << 61), real(30000))));
    assert_true(values_agree(value(1000), value(1000)));
    assert_false(values_agree(value(1000), value(1001)));
    // Negative values, and differences past 2^44 (never "agreeing").
    assert_true(values_agree(value(-1000), value(-1000)));
    assert_false(values_agree(value(-1000), value(1000)));
    assert_false(values_agree(Q47::from_raw(int64_t(1) << 60), Q47::from_raw(int64_t(1) << 59)));
    assert_true(value_abs(value(-7)) == value(7));
    assert_true(-value(5) == value(-5));
    // Sums saturate at +-2^62 either way; so do products whose high part
    // overflows, by the product's sign. Two saturated values too, whose
    // exact sum (2^63) int64_t cannot hold (make sanitize checks that no
    // sum wraps), and their agreement.
    const value most = Q47::from_raw(int64_t(1) << 62);
    assert_true((most + value(1)).raw == int64_t(1) << 62);
    assert_true((-most - value(1)).raw == -(int64_t(1) << 62));
    assert_true((most + most).raw == int64_t(1) << 62);
    assert_true((most - (-most)).raw == int64_t(1) << 62);
    assert_true((-most - most).raw == -(int64_t(1) << 62));
    assert_true(((-most) - most + (-most)).raw == -(int64_t(1) << 62));
    assert_true(value_saturated(most) && value_saturated(-most));
    assert_false(value_saturated(most - value(1)));
    assert_true(values_agree(value_worst(), value_worst()));
    assert_true(values_agree(most, most - value(1)));
    assert_false(values_agree(most, -most));
    assert_true(value_times(most, real(-30000)).raw == -(int64_t(1) << 62));
    // Ratios past Q16.16's range saturate; a footprint side past int32 too.
    assert_int_equal(real_ratio(uint64_t(1) << 40, 1).raw, INT32_MAX);
    assert_int_equal(real_scaled_len(100000, real(30000)), INT32_MAX);
}

// A value that reaches its limit is reported by the Run.
value saturating_f(void *, const real *) { return Q47::from_raw(int64_t(1) << 62); }
value plain_f(void *, const real *x) { return value_from_real(x[0]); }

void run_reports_saturation(void **) {
    Problem p;
    p = Problem();
    p.dim = 1;
    p.lower[0] = real(0);
    p.upper[0] = real(10);
    p.f = plain_f;
    Run ok(p, 10, 1);
    value f;
    const real x[1] = {real(3)};
    assert_true(ok.evaluate(x, &f));
    assert_false(ok.saturated());
    p.f = saturating_f;
    Run bad(p, 10, 1);
    assert_true(bad.evaluate(x, &f));
    assert_true(bad.saturated());
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(q16_edge_table),        cmocka_unit_test(q16_literals_and_conversions),
        cmocka_unit_test(q16_against_double),    cmocka_unit_test(log_exp_sqrt),
        cmocka_unit_test(q47_values),            cmocka_unit_test(run_reports_saturation),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
