// 128-bit unsigned integers in two 64-bit halves: products, differences,
// comparisons and a division by a 64-bit divisor, exact and the same on
// every build (the zero-mean objective's sums above 2^24 pixels, and its
// exhaustive bound). Where the compiler has a 128-bit type the same
// results come from it.
#ifndef EVOREG_WIDE_H
#define EVOREG_WIDE_H

#include <stdint.h>

#include "numeric.h"

namespace evoreg {

struct Wide {
    uint64_t hi, lo;
};

inline Wide wide_times(uint64_t a, uint64_t b) {
#ifdef __SIZEOF_INT128__
    const unsigned __int128 p = static_cast<unsigned __int128>(a) * b;
    return Wide{uint64_t(p >> 64), uint64_t(p)};
#else
    const uint64_t a0 = a & 0xFFFFFFFFu, a1 = a >> 32, b0 = b & 0xFFFFFFFFu, b1 = b >> 32;
    const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFu) + (p10 & 0xFFFFFFFFu);
    return Wide{p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32), (mid << 32) | (p00 & 0xFFFFFFFFu)};
#endif
}

inline bool wide_below(Wide a, Wide b) { return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo); }

inline Wide wide_minus(Wide a, Wide b) { return Wide{a.hi - b.hi - (a.lo < b.lo ? 1u : 0u), a.lo - b.lo}; }

inline int wide_bit_length(Wide v) { return v.hi != 0 ? 64 + bit_length64(v.hi) : bit_length64(v.lo); }

// v >> k, for a result below 2^64.
inline uint64_t wide_shifted(Wide v, int k) {
    if (k == 0) return v.lo;
    if (k >= 64) return v.hi >> (k - 64);
    return (v.lo >> k) | (v.hi << (64 - k));
}

// ceil(n / d) (up) or floor(n / d), d > 0 and the quotient below 2^64
// (n.hi < d).
inline uint64_t wide_divided(Wide n, uint64_t d, bool up) {
#ifdef __SIZEOF_INT128__
    const unsigned __int128 v = (static_cast<unsigned __int128>(n.hi) << 64) | n.lo;
    const uint64_t q = uint64_t(v / d);
    return up && v % d != 0 ? q + 1 : q;
#else
    // Long division a bit at a time: the remainder stays below d, so its
    // doubling is tracked by the bit it shifts out.
    uint64_t r = n.hi, q = 0;
    for (int i = 63; i >= 0; --i) {
        const bool carry = (r >> 63) != 0;
        r = (r << 1) | ((n.lo >> i) & 1u);
        q <<= 1;
        if (carry || r >= d) {
            r -= d;
            q |= 1u;
        }
    }
    return up && r != 0 ? q + 1 : q;
#endif
}

}  // namespace evoreg

#endif
