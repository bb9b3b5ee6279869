// The objective's error from a footprint's sums (kernels/sums.h): one
// function an objective kind, and what the searches may assume of it. The
// objective (objective.cpp), the pyramid search's levels and the
// exhaustive's proof all call Error::error() on the kernels' sums.
//
// Adding a kind (issue 19's zero-mean one): a struct like SsdError below
// (its error() and coarse_error() from the sums, its traits), the sums it
// reads added to FootprintSums and add_sums(), and Error naming it (or a
// choice between kinds where Error is used).
#ifndef EVOREG_ERROR_H
#define EVOREG_ERROR_H

#include <stdint.h>

#include "../common/numeric.h"
#include "../kernels/sums.h"

namespace evoreg {

// The registration objective of evoreg.h:
//     error = SSD / n_in + c * n_out
// (c the penalty, c * n_out alone when no pixel is inside).
struct SsdError {
    // The exhaustive's lower bounds (block_bound.h, of the SSD over the
    // pixels inside) hold for it: the error is non-decreasing in the SSD
    // for fixed n_in, n_out in both builds, so an integer lower bound L of
    // the SSD gives error(L) <= the error; and least_error() is never above
    // it. A kind without this flag is proved by evaluating every pose.
    static constexpr bool kSsdBoundHolds = true;
    // The pyramid's coarse levels rank by the same formula over the level's
    // 2x2 means, with the level's own n_in, n_out (coarse_error()).
    static constexpr bool kCoarseIsError = true;

    // Inlined always (-Os would not): a sweep's caller, n_out = 0, keeps
    // the ratio alone in its loop.
    __attribute__((always_inline)) static value error(const FootprintSums &s, real penalty) {
        // Wholly inside: c * 0 is +0 for a finite c >= 0 (validated), and
        // adding it changes no bit, in either build: the ratio alone, as
        // the sweeps' inner loops always had it.
        if (s.n_out == 0) return value_ratio(s.ssd, s.n_in);
        const value outside = value_penalty(penalty, s.n_out);
        return s.n_in == 0 ? outside : value_ratio(s.ssd, s.n_in) + outside;
    }
    // The error at a coarse level of the pyramid search.
    __attribute__((always_inline)) static value coarse_error(const FootprintSums &s, real penalty) { return error(s, penalty); }
    // The least error of any footprint with n_out pixels outside (its SSD
    // term >= 0); non-increasing in n_in, so also over footprints with at
    // most n_in inside.
    static value least_error(uint64_t n_out, real penalty) { return value_penalty(penalty, n_out); }
};

// The objective every path evaluates.
using Error = SsdError;

// The error of a pyramid level's footprint (level 0: the objective's).
__attribute__((always_inline)) inline value level_error(const FootprintSums &s, real penalty, int level) {
    if constexpr (Error::kCoarseIsError) {
        (void)level;
        return Error::error(s, penalty);
    } else {
        return level == 0 ? Error::error(s, penalty) : Error::coarse_error(s, penalty);
    }
}

}  // namespace evoreg

#endif
