// The numeric layer: every non-integer quantity of the library goes through
// these names, so that one algorithm text builds in two number systems:
//
//   type    float build   fixed build (EVOREG_FIXED_POINT)
//   real    float         Q16 : Q16.16 in int32_t, range +-32768, step 2^-16
//   value   float         Q47 : Q47.16 in int64_t, range +-2^47, step 2^-16
//
// `real` holds coordinates, scales, coefficients and random numbers; `value`
// holds objective values (errors), whose range, normalised SSD up to 65025
// plus c * n_out with n_out up to 2^30, needs 47 integer bits. Fixed-point
// products go through 64 bits with rounding; results saturate instead of
// wrapping, and real_saturated() / value_saturated() tell a saturated
// result, which the Run reports. Literals are written real(0.5): in the
// fixed build that constructor is consteval, so no float reaches the code.
// The objective's pixel arithmetic is integer and lives elsewhere.
#ifndef EVOREG_NUMERIC_H
#define EVOREG_NUMERIC_H

#include <stdint.h>
// The library sees the whole header, its static-linking section too.
#ifndef EVOREG_STATIC_LINKING_ONLY
#define EVOREG_STATIC_LINKING_ONLY
#endif

#include "../../include/evoreg.h"

namespace evoreg {

// ln of a Q16.16 raw value v > 0, as Q16.16 raw: v = m * 2^k with m in
// [1, 2), ln v = k ln 2 + ln m, and ln m = 2 atanh(t), t = (m - 1) / (m + 1)
// in [0, 1/3], by its series to t^9 (truncation below 2e-6); within 2^-15 of
// ln over (0, 32768). Integer arithmetic: both builds use it for annealing's
// noise, so that equal values are fluctuated identically in both.
inline int32_t log_q16(int32_t v) {
    int32_t k = 0;
    uint32_t m = static_cast<uint32_t>(v);
    while (m >= (2u << 16)) m >>= 1, ++k;
    while (m < (1u << 16)) m <<= 1, --k;
    // Q30 arithmetic for the series keeps it well inside 64 bits.
    const int64_t t = ((int64_t(m) - 65536) * (int64_t(1) << 30)) / (int64_t(m) + 65536);
    const int64_t t2 = (t * t) >> 30;
    int64_t term = t, sum = t;
    for (int n = 3; n <= 9; n += 2) {
        term = (term * t2) >> 30;
        sum += term / n;
    }
    const int64_t ln2_q30 = 744261118;  // ln 2 * 2^30
    const int64_t q30 = 2 * sum + k * ln2_q30;
    return static_cast<int32_t>((q30 + (int64_t(1) << 13)) >> 14);
}

// floor(sqrt(n)), the same integer in both builds. The fixed build's bit
// by bit, in integers, without branches in the loop (a digit taken or not
// by a mask: the rank's spreads, turned_search.cpp, take a root at every
// ring and position, where a branch a digit was mispredicted about half
// the time), from 2^30 down below 2^32 (where most of the library's
// arguments lie; a digit above n's highest is not taken). The float
// build's from the FPU's root (an instruction: -fno-math-errno, as
// real_hypot3()), 8 times faster: n in double and its correctly rounded
// root are within 2^-52 of sqrt(n) relatively, less than 10^-6 for n <
// 2^64, so its floor is the integer's or one either side, which one
// product each way tells.
inline uint64_t isqrt64(uint64_t n) {
#ifdef EVOREG_FIXED_POINT
    uint64_t root = 0;
    for (uint64_t bit = (n >> 32) != 0 ? uint64_t(1) << 62 : uint64_t(1) << 30; bit != 0;
         bit >>= 2) {
        const uint64_t trial = root + bit;
        const uint64_t take = uint64_t(0) - uint64_t(n >= trial);
        n -= trial & take;
        root = (root >> 1) + (bit & take);
    }
    return root;
#else
    constexpr uint64_t kMaxRoot = 0xFFFFFFFFu;  // floor(sqrt(2^64 - 1))
    uint64_t root = static_cast<uint64_t>(__builtin_sqrt(static_cast<double>(n)));
    if (root > kMaxRoot) root = kMaxRoot;
    if (root * root > n)
        --root;
    else if (root < kMaxRoot && (root + 1) * (root + 1) <= n)
        ++root;
    return root;
#endif
}

// The bits of v (0 for 0), by halving: no count-leading-zeros, which
// Cortex-M0 lacks (a library call there).
inline int bit_length64(uint64_t v) {
    int n = 0;
    for (int shift = 32; shift > 0; shift >>= 1)
        if (v >> shift) v >>= shift, n += shift;
    return n + int(v);
}

// Most points of a grid axis (validated; the fixed build's Q16.16 holds fewer).
constexpr uint32_t kMaxGridCount = 1u << 24;

#ifndef EVOREG_FIXED_POINT

typedef float real;
typedef float value;

inline real real_from_int(int64_t v) { return static_cast<real>(v); }
inline real real_from_api(evoreg_real v) { return v; }
inline evoreg_real real_to_api(real v) { return v; }
inline evoreg_error value_to_api(value v) { return v; }

// Nearest integer, halves away from zero. Written without libm: v - trunc(v)
// is exact in binary floating point, so the comparison with 0.5 is too.
// The caller keeps |v| < 2^31.
inline int32_t real_round(real v) {
    int32_t t = static_cast<int32_t>(v);
    const real frac = v - static_cast<real>(t);
    if (frac >= real(0.5)) ++t;
    if (frac <= real(-0.5)) --t;
    return t;
}

// True unless v is NaN or infinite.
inline bool real_is_finite(real v) { return v == v && v - v == real(0); }
inline bool real_saturated(real v) { return !real_is_finite(v); }
inline bool value_saturated(value v) { return !real_is_finite(v); }
// Worse than any error the objective can return (at most 65025 + 30000 * 2^30).
inline value value_worst() { return value(1e30); }
// The error of a footprint with no pixel to compare (a mask that counts none
// of its pixels): worse than any error of pixels, better than value_worst()
// (no pose), and not saturated.
inline value value_unmatched() { return value(1e29); }

// num / den, den > 0. The integer quotient is exact; only the remainder's
// fraction is rounded, so large sums keep precision.
inline real real_ratio(uint64_t num, uint64_t den) {
    return static_cast<real>(num / den) + static_cast<real>(num % den) / static_cast<real>(den);
}
inline value value_ratio(uint64_t num, uint64_t den) { return real_ratio(num, den); }

inline value value_from_real(real v) { return v; }
inline real real_from_value(value v) { return v; }
inline value value_times(value v, real r) { return v * r; }
// The mean of n values, n >= 1: in the fixed build the sum is taken in 64
// bits, so coordinates near the range's end cannot overflow it.
inline real real_mean(const real *v, int n) {
    real sum = real(0);
    for (int i = 0; i < n; ++i) sum += v[i];
    return sum / static_cast<real>(n);
}
// lo + (hi - lo) * t without forming hi - lo in the format (fixed build).
inline real real_lerp(real lo, real hi, real t) { return lo + (hi - lo) * t; }
// n / 2 for an integer n, e.g. a difference of doubled centres.
inline real real_half_of(int64_t n) { return static_cast<real>(n) * real(0.5); }
inline value value_penalty(real c, uint64_t n) { return c * static_cast<real>(n); }
// scale * (1 - r), r = at / sqrt(aa * tt) a correlation from its centred
// sums (aa, tt < 2^62, |at| <= sqrt(aa * tt)); r = 0 if either side is
// flat (aa or tt 0). The zero-mean objective's error (objective/error.h).
inline value value_mismatch(value scale, int64_t at, uint64_t aa, uint64_t tt) {
    if (aa == 0 || tt == 0) return scale;
    // Through int64_t (both below 2^62): a signed conversion is one instruction.
    const real a = static_cast<real>(static_cast<int64_t>(aa)), t = static_cast<real>(static_cast<int64_t>(tt));
    real r = static_cast<real>(at) / __builtin_sqrtf(a * t);
    if (r > real(1)) r = real(1);
    if (r < real(-1)) r = real(-1);
    return scale * (real(1) - r);
}
// v in units of 2^-16, rounded up or down, clamped to +-2^46 (the
// zero-mean bound's thresholds, objective/zero_mean_bound.h).
inline int64_t value_q16(value v, bool up) {
    const float x = v * 65536.0f;  // exact: a power of two
    if (!(x < 7.0e13f)) return int64_t(1) << 46;
    if (x < -7.0e13f) return -(int64_t(1) << 46);
    // Exact as a float: below 2^24 an integer is, above it x is one.
    int64_t t = static_cast<int64_t>(x);
    if (up && static_cast<float>(t) < x) ++t;
    if (!up && static_cast<float>(t) > x) --t;
    return t;
}
// step * k, the k-th grid offset.
inline real real_times_count(real step, uint32_t k) { return step * static_cast<real>(k); }

// How many k >= 0 have lower + real_times_count(step, k) <= upper (step > 0,
// lower <= upper, at most kMaxGridCount by validation): an estimate, then
// corrected by the very sums the grid will compute.
inline uint32_t real_grid_count(real lower, real step, real upper) {
    // One scale whatever the step: a step below lower's float spacing would
    // otherwise count lower itself again and again.
    if (!(upper > lower)) return 1;
    const real span = (upper - lower) / step;
    uint32_t n = span < real(kMaxGridCount) ? static_cast<uint32_t>(span) + 1u : kMaxGridCount;
    while (n > 1 && lower + real_times_count(step, n - 1) > upper) --n;
    while (n < kMaxGridCount && lower + real_times_count(step, n) <= upper) ++n;
    return n;
}

// Natural logarithm of v > 0 and e^v: annealing's geometric cooling. Our
// own, in float arithmetic (within 2.2 ulp of the exact value on
// annealing's range, measured against double precision), so that the float library needs no libm and gives the same
// result on every libm.
inline real real_log(real v) {
    if (!(v > real(0))) return -__builtin_inff();
    uint32_t bits;
    __builtin_memcpy(&bits, &v, sizeof bits);
    // v = m 2^e with m in [sqrt(1/2), sqrt(2)): log v = e ln 2 + log m, and
    // log m = 2 atanh(t), t = (m - 1) / (m + 1), |t| < 0.172.
    int32_t e = int32_t((bits >> 23) & 0xFF) - 127;
    bits = (bits & 0x007FFFFFu) | 0x3F800000u;
    real m;
    __builtin_memcpy(&m, &bits, sizeof m);
    if (m > real(1.41421356)) m *= real(0.5), ++e;
    const real t = (m - real(1)) / (m + real(1)), t2 = t * t;
    const real series =
        t * (real(1) + t2 * (real(1.0 / 3) + t2 * (real(1.0 / 5) + t2 * (real(1.0 / 7) + t2 * real(1.0 / 9)))));
    return (real(2) * series + static_cast<real>(e) * real(1.42860677e-6)) +
           static_cast<real>(e) * real(0.693145752);
}
inline real real_exp(real v) {
    if (v > real(88)) return __builtin_inff();
    if (v < real(-87)) return real(0);
    // e^v = 2^k e^r, k = round(v / ln 2), |r| <= ln 2 / 2: its Taylor
    // series to r^7 (truncation below 3e-9).
    const real x = v * real(1.44269504);
    const int32_t k = static_cast<int32_t>(x < real(0) ? x - real(0.5) : x + real(0.5));
    // ln 2 split (Cody and Waite): k * hi is exact, so r keeps its bits.
    const real r = (v - static_cast<real>(k) * real(0.693145752)) - static_cast<real>(k) * real(1.42860677e-6);
    const real p = real(1) + r * (real(1) + r * (real(1.0 / 2) + r * (real(1.0 / 6) + r * (real(1.0 / 24) +
                   r * (real(1.0 / 120) + r * (real(1.0 / 720) + r * real(1.0 / 5040)))))));
    const uint32_t scale_bits = uint32_t(k + 127) << 23;
    real scale;
    __builtin_memcpy(&scale, &scale_bits, sizeof scale);
    return p * scale;
}

inline real real_abs(real v) { return v < real(0) ? -v : v; }
inline value value_abs(value v) { return v < value(0) ? -v : v; }

// Uniform in [0, 1) from the top 16 bits of a random word: the fixed
// build's resolution, so that both builds draw the same numbers.
inline real real_unit(uint32_t bits) { return static_cast<real>(bits >> 16) * real(1.0 / 65536.0); }

// -ln u for u = 1 - (bits >> 16) / 2^16 in (0, 1], by log_q16: exactly the
// fixed build's number (a Q16.16 value is exact in float).
inline real real_neg_log_unit(uint32_t bits) {
    return static_cast<real>(-log_q16(static_cast<int32_t>(65536 - (bits >> 16)))) * real(1.0 / 65536.0);
}

// sqrt(a^2 + b^2 + c^2). The build passes -fno-math-errno, so the square
// root is an instruction, not a libm call.
inline real real_hypot3(real a, real b, real c) { return __builtin_sqrtf(a * a + b * b + c * c); }

// Numerical Recipes' rtol test, 2 |a - b| / (|a| + |b| + tiny) < 1e-5:
// two objective values that agree to float precision.
inline bool values_agree(value a, value b) {
    return real(2) * value_abs(a - b) < real(1e-5) * (value_abs(a) + value_abs(b)) + real(1e-10);
}

#else  // EVOREG_FIXED_POINT

// v clamped to int32_t: v fits when its low word, sign-extended, is v.
constexpr int32_t saturate32(int64_t v) {
    const int32_t lo = static_cast<int32_t>(v);
    return v == lo ? lo : (v < 0 ? INT32_MIN : INT32_MAX);
}

// Q16.16. Trivially constructible (the firmware startup runs no
// constructors); real(literal) is evaluated by the compiler.
struct Q16 {
    int32_t raw;

    Q16() = default;
    consteval Q16(double d)
        : raw(saturate32(static_cast<int64_t>(d * 65536.0 + (d < 0 ? -0.5 : 0.5)))) {}
    static constexpr Q16 from_raw(int32_t r) {
        Q16 q{};
        q.raw = r;
        return q;
    }
};

// Saturating: an overflow goes the way of a's sign (for a + b both signs
// agree; for a - b they differ). The same as saturating the 64-bit sum, in
// 32-bit arithmetic.
constexpr Q16 operator+(Q16 a, Q16 b) {
    int32_t r;
    if (__builtin_add_overflow(a.raw, b.raw, &r)) r = a.raw < 0 ? INT32_MIN : INT32_MAX;
    return Q16::from_raw(r);
}
constexpr Q16 operator-(Q16 a, Q16 b) {
    int32_t r;
    if (__builtin_sub_overflow(a.raw, b.raw, &r)) r = a.raw < 0 ? INT32_MIN : INT32_MAX;
    return Q16::from_raw(r);
}
constexpr Q16 operator-(Q16 a) { return Q16::from_raw(a.raw == INT32_MIN ? INT32_MAX : -a.raw); }
// The 64-bit product, rounded to nearest (halves up). Not inlined, nor
// Q47's sum and difference, value_times() or value_penalty(): none is in a
// pixel loop, and their inlined copies cost firmware about 330 bytes (auto
// alone, M4).
__attribute__((noinline)) constexpr Q16 operator*(Q16 a, Q16 b) {
    return Q16::from_raw(saturate32((int64_t(a.raw) * b.raw + 0x8000) >> 16));
}
// a / b rounded to nearest (halves away from zero); b = 0 saturates. Not
// inlined: its 64-bit division dwarfs a call.
__attribute__((noinline)) constexpr Q16 operator/(Q16 a, Q16 b) {
    if (b.raw == 0) return Q16::from_raw(a.raw < 0 ? INT32_MIN : INT32_MAX);
    const int64_t num = int64_t(a.raw) * 65536;
    const int64_t den = b.raw;
    const int64_t half = (den < 0 ? -den : den) / 2;
    // Truncation of (|num| + |den| / 2) / |den|, with the sign: halves away from zero.
    const int64_t q = (num < 0 ? num - half : num + half) / den;
    return Q16::from_raw(saturate32(q));
}
constexpr Q16 &operator+=(Q16 &a, Q16 b) { return a = a + b; }
constexpr Q16 &operator-=(Q16 &a, Q16 b) { return a = a - b; }
constexpr Q16 &operator*=(Q16 &a, Q16 b) { return a = a * b; }

// Q47.16 for objective values.
struct Q47 {
    int64_t raw;

    Q47() = default;
    consteval Q47(double d) : raw(static_cast<int64_t>(d * 65536.0 + (d < 0 ? -0.5 : 0.5))) {}
    static constexpr Q47 from_raw(int64_t r) {
        Q47 q{};
        q.raw = r;
        return q;
    }
};

constexpr int64_t kQ47Max = int64_t(1) << 62;  // saturation bound, well inside int64_t
constexpr int64_t saturate47(int64_t v) { return v > kQ47Max ? kQ47Max : (v < -kQ47Max ? -kQ47Max : v); }

// Operands are within +-2^62, so only two saturated ones can pass int64_t
// (2^62 + 2^62 = 2^63): that sum saturates by its sign, as saturate47()
// would the exact one.
__attribute__((noinline)) constexpr Q47 operator+(Q47 a, Q47 b) {
    int64_t sum = 0;
    if (__builtin_add_overflow(a.raw, b.raw, &sum)) sum = a.raw > 0 ? kQ47Max : -kQ47Max;
    return Q47::from_raw(saturate47(sum));
}
__attribute__((noinline)) constexpr Q47 operator-(Q47 a, Q47 b) {
    int64_t difference = 0;
    if (__builtin_sub_overflow(a.raw, b.raw, &difference))
        difference = a.raw > 0 ? kQ47Max : -kQ47Max;
    return Q47::from_raw(saturate47(difference));
}
constexpr Q47 operator-(Q47 a) { return Q47::from_raw(-a.raw); }

// Two numbers of one format compare as their raw integers (one set of
// operators for both formats; no <compare>, which freestanding lacks).
template <typename T>
concept FixedPoint = requires(T t) { t.raw; };
template <FixedPoint T> constexpr bool operator==(T a, T b) { return a.raw == b.raw; }
template <FixedPoint T> constexpr bool operator!=(T a, T b) { return a.raw != b.raw; }
template <FixedPoint T> constexpr bool operator<(T a, T b) { return a.raw < b.raw; }
template <FixedPoint T> constexpr bool operator<=(T a, T b) { return a.raw <= b.raw; }
template <FixedPoint T> constexpr bool operator>(T a, T b) { return a.raw > b.raw; }
template <FixedPoint T> constexpr bool operator>=(T a, T b) { return a.raw >= b.raw; }

typedef Q16 real;
typedef Q47 value;

// (uint32_t) shift: from_int of a negative stays defined. The clamp in the
// argument's own width when it has at most 32 bits (one SSAT on Cortex-M4),
// else in 64: the same result for every value. Not inlined: none of its
// some twenty callers is a pixel loop, and their copies cost firmware 150
// bytes (auto alone, M4).
template <typename Int>
__attribute__((noinline)) inline real real_from_int(Int v) {
    int32_t c;
    if constexpr (sizeof(Int) <= sizeof(int32_t) && Int(-1) < Int(0)) {
        const int32_t w = v;
        c = w > 32767 ? 32767 : (w < -32768 ? -32768 : w);
    } else if constexpr (sizeof(Int) <= sizeof(uint32_t)) {
        const uint32_t w = v;
        c = w > 32767u ? 32767 : static_cast<int32_t>(w);
    } else {
        const int64_t w = static_cast<int64_t>(v);
        c = static_cast<int32_t>(w > 32767 ? 32767 : (w < -32768 ? -32768 : w));
    }
    return Q16::from_raw(static_cast<int32_t>(static_cast<uint32_t>(c) << 16));
}
inline real real_from_api(evoreg_real v) { return Q16::from_raw(v); }
inline evoreg_real real_to_api(real v) { return v.raw; }
inline evoreg_error value_to_api(value v) { return v.raw; }

// Nearest integer, halves away from zero (the float build's rule).
inline int32_t real_round(real v) {
    const int64_t r = v.raw;  // 64 bits: no overflow next to INT32_MIN/MAX
    return static_cast<int32_t>(r >= 0 ? (r + 0x8000) >> 16 : -((0x8000 - r) >> 16));
}

inline bool real_is_finite(real) { return true; }
inline bool real_saturated(real v) { return v.raw == INT32_MAX || v.raw == INT32_MIN; }
inline bool value_saturated(value v) { return v.raw == kQ47Max || v.raw == -kQ47Max; }
inline value value_worst() { return Q47::from_raw(kQ47Max); }
inline value value_unmatched() { return Q47::from_raw(kQ47Max - 1); }

// num / den rounded to nearest, den > 0: 64-bit quotient and remainder, so
// no intermediate overflows. Not inlined: its two 64-bit divisions dwarf
// a call, and each inlined copy cost firmware about 100 bytes of flash.
__attribute__((noinline)) inline uint64_t ratio_q16(uint64_t num, uint64_t den) {
#if UINTPTR_MAX == 0xFFFFFFFFu
    // The common case in 32-bit divisions (UDIV on Cortex-M3/M4; a 64-bit
    // one is a library call): r < den <= 2^16 - 1 keeps (r << 16) + den / 2
    // below 2^32. The same integer.
    if ((num >> 32) == 0 && den <= 0xFFFFu) {
        const uint32_t n = static_cast<uint32_t>(num), d = static_cast<uint32_t>(den);
        const uint32_t q = n / d, r = n - q * d;
        return (uint64_t(q) << 16) + (((r << 16) + (d >> 1)) / d);
    }
#endif
    const uint64_t q = num / den, r = num % den;
    return (q << 16) + ((r << 16) + den / 2) / den;  // r < den < 2^47 keeps r << 16 in range;
                                                     // callers' den (n_in, a budget) is far smaller
}
inline real real_ratio(uint64_t num, uint64_t den) {
    const uint64_t q = ratio_q16(num, den);
    return Q16::from_raw(q > INT32_MAX ? INT32_MAX : static_cast<int32_t>(q));
}
inline value value_ratio(uint64_t num, uint64_t den) {
    const uint64_t q = ratio_q16(num, den);
    return Q47::from_raw(q > uint64_t(kQ47Max) ? kQ47Max : static_cast<int64_t>(q));
}

inline value value_from_real(real v) { return Q47::from_raw(v.raw); }
// v within Q16.16's range (else saturated).
inline real real_from_value(value v) { return Q16::from_raw(saturate32(v.raw)); }
inline real real_mean(const real *v, int n) {
    int64_t sum = 0;
    for (int i = 0; i < n; ++i) sum += v[i].raw;
    const int64_t half = n / 2;
    return Q16::from_raw(static_cast<int32_t>((sum < 0 ? sum - half : sum + half) / n));
}
inline real real_lerp(real lo, real hi, real t) {
    const int64_t span = int64_t(hi.raw) - lo.raw;  // up to 2^33: fits
    return Q16::from_raw(saturate32(lo.raw + ((span * t.raw + 0x8000) >> 16)));
}
inline real real_half_of(int64_t n) { return Q16::from_raw(saturate32(n * 32768)); }
// v * r through 64 bits: v = hi * 2^16 + lo, so hi * r and lo * r each fit.
__attribute__((noinline)) inline value value_times(value v, real r) {
    const int64_t hi = v.raw >> 16, lo = v.raw & 0xFFFF;
    int64_t high;
    if (__builtin_mul_overflow(hi, int64_t(r.raw), &high)) return Q47::from_raw((hi < 0) != (r.raw < 0) ? -kQ47Max : kQ47Max);
    return Q47::from_raw(saturate47(high + ((lo * r.raw + 0x8000) >> 16)));
}
__attribute__((noinline)) inline value value_penalty(real c, uint64_t n) {
    // c >= 0 is validated; n < 2^31 and c.raw < 2^31 keep the product in 62 bits.
    return Q47::from_raw(saturate47(int64_t(c.raw) * int64_t(n)));
}
// The float build's, in integers: each side brought to [2^60, 2^62) by an
// even shift and its top 31 bits kept, so that their product lies in
// [2^58, 2^62) and one root of it, in [2^29, 2^31), is sqrt(aa tt) to 29
// bits; r in Q30; scale * (1 - r) through 62 bits (scale <= 2 * 255^2 / 4
// < 2^15, 1 - r <= 2).
__attribute__((noinline)) inline value value_mismatch(value scale, int64_t at, uint64_t aa, uint64_t tt) {
    if (aa == 0 || tt == 0) return scale;
    const int ka = (62 - bit_length64(aa)) / 2, kt = (62 - bit_length64(tt)) / 2;
    const uint64_t den = isqrt64(((aa << (2 * ka)) >> 31) * ((tt << (2 * kt)) >> 31));
    // |at| 2^(ka + kt) <= sqrt(aa 2^2ka tt 2^2kt) < 2^62, so its top bits
    // below 2^31 (the root's scale) and the quotient's dividend below 2^61.
    const uint64_t magnitude = (uint64_t(at < 0 ? -at : at) << (ka + kt)) >> 31;
    uint64_t r = den == 0 ? 0 : (magnitude << 30) / den;
    if (r > (uint64_t(1) << 30)) r = uint64_t(1) << 30;
    const int64_t m = (int64_t(1) << 30) - (at < 0 ? -int64_t(r) : int64_t(r));
    return Q47::from_raw(saturate47((scale.raw * m + (int64_t(1) << 29)) >> 30));
}
// v in units of 2^-16: its own raw value, exact.
inline int64_t value_q16(value v, bool) { return v.raw; }
inline real real_times_count(real step, uint32_t k) {
    return Q16::from_raw(saturate32(int64_t(step.raw) * int64_t(k)));
}

// How many k >= 0 have lower + k * step <= upper: exact in integers.
inline uint32_t real_grid_count(real lower, real step, real upper) {
    return static_cast<uint32_t>((int64_t(upper.raw) - lower.raw) / step.raw) + 1u;
}

inline real real_log(real v) {
    return Q16::from_raw(v.raw <= 0 ? INT32_MIN : log_q16(v.raw));
}

// e^v: v = k ln 2 + r with r in [0, ln 2), e^v = 2^k e^r, e^r by its Taylor
// series to r^7 (truncation below 2e-6). Saturates above ln 32768.
inline real real_exp(real v) {
    if (v.raw > 681391) return Q16::from_raw(INT32_MAX);  // 10.397 = ln 32768
    if (v.raw < -1135773) return Q16::from_raw(0);        // below 2^-16.4
    const int64_t ln2_q16 = 45426;                         // ln 2 * 2^16
    int64_t k = v.raw / ln2_q16;
    int64_t r = v.raw - k * ln2_q16;
    if (r < 0) r += ln2_q16, --k;
    const int64_t r30 = r << 14;  // Q30
    int64_t term = int64_t(1) << 30, sum = term;
    for (int n = 1; n <= 7; ++n) {
        term = (term * r30) >> 30;
        term /= n;
        sum += term;
    }
    // sum is e^r in Q30, in [1, 2); scale by 2^k into Q16.
    const int64_t shift = 14 - k;
    const int64_t q16 = shift >= 0 ? (sum + (int64_t(1) << shift >> 1)) >> shift : sum << -shift;
    return Q16::from_raw(saturate32(q16));
}

inline real real_abs(real v) { return v < real(0) ? -v : v; }
inline value value_abs(value v) { return v < value(0) ? -v : v; }

// Uniform in [0, 1) from the top 16 bits of a random word.
inline real real_unit(uint32_t bits) { return Q16::from_raw(static_cast<int32_t>(bits >> 16)); }
inline real real_neg_log_unit(uint32_t bits) {
    return Q16::from_raw(-log_q16(static_cast<int32_t>(65536 - (bits >> 16))));
}

// Integer square root: floor(sqrt(n)), bit by bit.

// sqrt(a^2 + b^2 + c^2), saturating. Each square is Q32.32 below 2^62; a
// quarter of each keeps their sum inside 64 bits, and sqrt(x / 4) * 2 brings
// the root back to Q16.16 (losing its lowest bit).
inline real real_hypot3(real a, real b, real c) {
    const uint64_t sa = uint64_t(int64_t(a.raw) * a.raw) >> 2;
    const uint64_t sb = uint64_t(int64_t(b.raw) * b.raw) >> 2;
    const uint64_t sc = uint64_t(int64_t(c.raw) * c.raw) >> 2;
    const uint64_t root = isqrt64(sa + sb + sc) * 2;  // sqrt(4 x) = 2 sqrt(x)
    return Q16::from_raw(root > INT32_MAX ? INT32_MAX : static_cast<int32_t>(root));
}

// 2 |a - b| * 10^5 < |a| + |b|: the float build's test, in integers.
inline bool values_agree(value a, value b) {
    const int64_t d = (a - b).raw < 0 ? -(a - b).raw : (a - b).raw;
    // Saturated at 2^62 (two values at their bound would pass int64_t),
    // which d * 200000 <= 2^44 * 200000 stays below: the same answer.
    const int64_t s = (value_abs(a) + value_abs(b)).raw;
    return d == 0 || (d <= (int64_t(1) << 44) && d * 200000 < s);
}

#endif  // EVOREG_FIXED_POINT

// round(len * s) with halves up, at least 1; s > 0. Saturates at INT32_MAX
// so that callers can reject oversized footprints.
inline int32_t real_scaled_len(int32_t len, real s) {
#ifndef EVOREG_FIXED_POINT
    const real v = static_cast<real>(len) * s;
    if (!(v < real(2147483520.0))) return INT32_MAX;
    const int32_t n = real_round(v);
#else
    const int64_t n64 = (int64_t(len) * s.raw + 0x8000) >> 16;  // exact product
    const int32_t n = n64 > INT32_MAX ? INT32_MAX : static_cast<int32_t>(n64);
#endif
    return n < 1 ? 1 : n;
}

// The footprint of a w x h template at scale s (evoreg.h: max(1, round(W s))
// by max(1, round(H s)), halves up).
struct Footprint {
    int32_t w, h;
    bool operator==(const Footprint &o) const { return w == o.w && h == o.h; }
};
// Not inlined: called a few times an evaluation, never a pixel, from some
// thirty places; each inlined copy cost firmware about 20 bytes.
__attribute__((noinline)) inline Footprint footprint_of(int32_t w, int32_t h, real s) {
    return Footprint{real_scaled_len(w, s), real_scaled_len(h, s)};
}

}  // namespace evoreg

#endif
