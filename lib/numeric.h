// The numeric layer: every non-integer quantity of the library goes through
// these few names, so that the number type can be switched at build time
// (a Q16.16 build will define the same functions over int32_t) without
// touching the algorithms. The objective's pixel arithmetic is integer and
// does not depend on this layer.
#ifndef EVOREG_NUMERIC_H
#define EVOREG_NUMERIC_H

#include <stdint.h>

#include "../include/evoreg.h"

namespace evoreg {

typedef evoreg_real real;

inline real real_from_int(int64_t v) { return static_cast<real>(v); }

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

// num / den for the normalised SSD, den > 0. The integer quotient is exact;
// only the remainder's fraction is rounded, so large sums keep precision.
inline real real_ratio(uint64_t num, uint64_t den) {
    return static_cast<real>(num / den) +
           static_cast<real>(num % den) / static_cast<real>(den);
}

inline real real_mul_int(real a, uint64_t n) { return a * static_cast<real>(n); }

// Natural logarithm of v > 0 and e^v: annealing's fluctuations and its
// geometric cooling. libm's, in the float build.
inline real real_log(real v) { return __builtin_logf(v); }
inline real real_exp(real v) { return __builtin_expf(v); }

inline real real_abs(real v) { return v < real(0) ? -v : v; }

// Uniform in [0, 1) from the top 24 bits of a random word: exact in float.
inline real real_unit(uint32_t bits) { return static_cast<real>(bits >> 8) * real(1.0 / 16777216.0); }

// Square root of v >= 0. The build passes -fno-math-errno, so this is an
// instruction, not a libm call.
inline real real_sqrt(real v) { return __builtin_sqrtf(v); }

// round(len * s) with halves up, at least 1; s > 0. Saturates at INT32_MAX
// so that callers can reject oversized footprints.
inline int32_t real_scaled_len(int32_t len, real s) {
    const real v = static_cast<real>(len) * s;
    if (!(v < real(2147483520.0))) return INT32_MAX;
    const int32_t n = real_round(v);
    return n < 1 ? 1 : n;
}

}  // namespace evoreg

#endif
