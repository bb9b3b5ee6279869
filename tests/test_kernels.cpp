// The SSD and resampling kernels (lib/kernels/ssd.h, resample.h) at the
// edges the registrations never give them, in both builds: an empty
// rectangle sums to 0 and reads nothing, a sweep of an empty one-row
// template gives 0 at every position, a row of no pixels writes nothing;
// and isqrt64(), which the kernels' callers share, is floor(sqrt(n)).
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

extern "C" {
#include <cmocka.h>

#include "support.h"
}

#include "../lib/common/numeric.h"
#include "../lib/kernels/resample.h"
#include "../lib/kernels/ssd.h"

using namespace evoreg;

namespace {

void empty_rectangles(void **) {
    uint8_t a[64], b[64];
    uint64_t seed = 3;
    for (int i = 0; i < 64; ++i) a[i] = uint8_t(test_rand(&seed)), b[i] = uint8_t(255 - a[i]);
    assert_true(ssd(a, 8, b, 8, 8, 8) > 0);
    assert_int_equal(ssd(a, 8, b, 8, 0, 8), 0);
    assert_int_equal(ssd(a, 8, b, 8, 8, 0), 0);
    assert_int_equal(ssd(a, 8, b, 8, -1, 8), 0);
    // No pixel read: null rows are never touched.
    assert_int_equal(ssd(nullptr, 8, nullptr, 8, 0, 0), 0);
    // A sweep of a one-row template of no pixels, at fewer than 8
    // positions: 0 at each, nothing past them written.
    uint32_t acc[6];
    for (auto &v : acc) v = 0xA5A5A5A5u;
    ssd_sweep(a, 8, b, 0, 1, 5, acc);
    for (int k = 0; k < 5; ++k) assert_int_equal(acc[k], 0);
    assert_int_equal(acc[5], 0xA5A5A5A5u);
    // The same sweep of one pixel: the row kernel's squares.
    ssd_sweep(a, 8, b, 1, 1, 5, acc);
    for (int k = 0; k < 5; ++k) {
        const int32_t d = int32_t(a[k]) - int32_t(b[0]);
        assert_int_equal(acc[k], uint32_t(d * d));
    }
}

void empty_resampled_row(void **) {
    const uint8_t r0[4] = {10, 20, 30, 40}, r1[4] = {50, 60, 70, 80};
    const Tap taps[4] = {{0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {3, 0, 0}};
    uint8_t out[4];
    memset(out, 0xA5, sizeof out);
    resample_taps(r0, r1, Tap{0, 1, 128}, taps, 0, out);
    for (const uint8_t v : out) assert_int_equal(v, 0xA5);
    // With pixels: each tap's source pixel, rows weighted by the row tap
    // (half of each row here, exact: their means).
    resample_taps(r0, r1, Tap{0, 1, 128}, taps, 4, out);
    for (int k = 0; k < 4; ++k) assert_int_equal(out[k], (r0[k] + r1[k]) / 2);
    // The last row (step 0): the first row alone, whatever the weight.
    resample_taps(r0, r1, Tap{0, 0, 128}, taps, 4, out);
    for (int k = 0; k < 4; ++k) assert_int_equal(out[k], r0[k]);
}

// isqrt64() (the same integer in both builds, the float build's from the
// FPU's root; the rank's spreads and the zero-mean objective's roots):
// floor(sqrt(n)) at either side of every root's edges (k^2 - 1, k^2,
// k^2 + 2k), about every power of two, and at random values of every bit
// length.
void isqrt64_is_floor(void **) {
    const auto check = [](uint64_t n) {
        const uint64_t r = isqrt64(n);
        const unsigned __int128 lo = (unsigned __int128)r * r,
                                hi = (unsigned __int128)(r + 1) * (r + 1);
        if (!(lo <= n && n < hi))
            fail_msg("isqrt64(%llu) = %llu", (unsigned long long)n, (unsigned long long)r);
    };
    const uint64_t roots[] = {0, 1, 2, 3, 15, 16, 255, 256, 65535, 65536, 46340, 46341,
                              2147483647u, 2147483648u, 4294967295u};
    for (const uint64_t k : roots) {
        check(k * k), check(k * k + 2 * k);
        if (k > 0) check(k * k - 1);
    }
    for (int b = 0; b < 64; ++b) {
        const uint64_t p = uint64_t(1) << b;
        check(p), check(p - 1), check(p + 1);
    }
    check(UINT64_MAX);
    uint64_t x = 0x9E3779B97F4A7C15u;
    for (int k = 0; k < 200000; ++k) {
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        check(x >> (k % 64));
    }
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(empty_rectangles),
        cmocka_unit_test(empty_resampled_row),
        cmocka_unit_test(isqrt64_is_floor),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
