// The run's random numbers: PCG32 (O'Neill 2014, "PCG: A Family of Simple
// Fast Space-Efficient Statistically Good Algorithms for Random Number
// Generation", pcg32_random_r with the XSH-RR output). 64-bit state in the
// run, no global generator; the same seed gives the same stream everywhere.
#ifndef EVOREG_RNG_H
#define EVOREG_RNG_H

#include <stdint.h>

#include "numeric.h"

namespace evoreg {

class Rng {
public:
    // pcg32_srandom_r(seed, stream); every run uses the default stream.
    explicit Rng(uint64_t seed, uint64_t stream = kDefaultStream)
        : state_(0), increment_((stream << 1u) | 1u) {
        next();
        state_ += seed;
        next();
    }

    uint32_t next() {
        const uint64_t old = state_;
        state_ = old * 6364136223846793005ull + increment_;
        const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        const uint32_t rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }

    // Uniform in [0, 1).
    real unit() { return real_unit(next()); }
    // Uniform in (0, 1]: safe to take the logarithm of.
    real unit_open0() { return real(1) - unit(); }
    // -ln u for u uniform in (0, 1]: the same number in both builds.
    real neg_log_unit() { return real_neg_log_unit(next()); }
    // Uniform in [lo, hi].
    real between(real lo, real hi) { return real_lerp(lo, hi, unit()); }
    // Uniform integer in [0, n), n >= 1 (multiply-shift; the bias is below
    // n / 2^32 and the same on every CPU).
    uint32_t below(uint32_t n) { return static_cast<uint32_t>((uint64_t(next()) * n) >> 32); }

private:
    // The stream of pcg32's static initialiser (PCG32_INITIALIZER).
    static constexpr uint64_t kDefaultStream = 0xda3e39cb94b95bdbull;
    uint64_t state_;
    uint64_t increment_;
};

}  // namespace evoreg

#endif
