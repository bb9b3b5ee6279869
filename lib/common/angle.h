// An angle's cosine and sine in integers (issue 20's rotation): from the
// angle in degrees in Q16.16 (a pose's angle, either build; the float
// build rounds its degrees to 2^-16 first), in Q30, by integer operations
// alone, so that a turned footprint is the same in every build and on every
// CPU. Exact at multiples of 90 degrees (a quarter turn moves no pixel
// off the grid); elsewhere within 2 units of 2^-30 (test_turn.cpp).
#ifndef EVOREG_ANGLE_H
#define EVOREG_ANGLE_H

#include <stdint.h>

namespace evoreg {

constexpr int32_t kTurnOne = int32_t(1) << 30;     // 1 in Q30
constexpr int64_t kQuarterQ16 = int64_t(90) << 16;  // 90 degrees in Q16.16
constexpr int64_t kFullTurnQ16 = 4 * kQuarterQ16;   // 360 degrees

struct Turn {
    int32_t cos, sin;  // Q30
};

namespace angle_detail {

// a * b in Q30, rounded half up.
constexpr int64_t q30_times(int64_t a, int64_t b) { return (a * b + (int64_t(1) << 29)) >> 30; }

// sin and cos of r in [0, 45] degrees (Q16.16), by their Taylor series to
// x^11 / 11! and x^12 / 12! in Horner's form (x <= pi / 4: the first term
// left out is below 2^-29; each step rounds by at most 2^-31).
constexpr Turn first_octant(int64_t r) {
    // x in Q30: r pi / 180 / 2^16 * 2^30 = r * (pi / 180 * 2^46) / 2^32.
    constexpr uint64_t kRadiansQ46 = 1228166276394ull;  // round(pi / 180 * 2^46)
    const int64_t x = int64_t((uint64_t(r) * kRadiansQ46 + (uint64_t(1) << 31)) >> 32);
    const int64_t x2 = q30_times(x, x);
    int64_t s = kTurnOne, c = kTurnOne;
    constexpr int64_t kSinDivisors[] = {10 * 11, 8 * 9, 6 * 7, 4 * 5, 2 * 3};
    constexpr int64_t kCosDivisors[] = {11 * 12, 9 * 10, 7 * 8, 5 * 6, 3 * 4, 1 * 2};
    for (const int64_t d : kSinDivisors) s = kTurnOne - q30_times(x2, s) / d;
    for (const int64_t d : kCosDivisors) c = kTurnOne - q30_times(x2, c) / d;
    return Turn{int32_t(c), int32_t(q30_times(x, s))};
}

}  // namespace angle_detail

// The cosine and sine of `degrees_q16` (any value: taken modulo 360).
constexpr Turn turn_of(int64_t degrees_q16) {
    int64_t a = degrees_q16 % kFullTurnQ16;
    if (a < 0) a += kFullTurnQ16;
    const int64_t quadrant = a / kQuarterQ16, r = a - quadrant * kQuarterQ16;
    Turn t = angle_detail::first_octant(r <= kQuarterQ16 / 2 ? r : kQuarterQ16 - r);
    if (r > kQuarterQ16 / 2) t = Turn{t.sin, t.cos};
    switch (quadrant) {
    case 1: return Turn{-t.sin, t.cos};
    case 2: return Turn{-t.cos, -t.sin};
    case 3: return Turn{t.sin, -t.cos};
    default: return t;
    }
}

// An angle moved into [lo, hi]: wrapped round a full turn (`full`, in the
// angle's units) where the range is one, else held at the range's ends.
// One rule for the turned search's Q16.16 angles and the polish's reals.
template <typename T>
inline T angle_within(T a, T lo, T hi, T full) {
    if (!(hi - lo < full)) {
        while (a > hi) a = a - full;
        while (a < lo) a = a + full;
    }
    return a < lo ? lo : a > hi ? hi : a;
}

}  // namespace evoreg

#endif
