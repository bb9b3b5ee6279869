// The objective's error from a footprint's sums (kernels/sums.h): one
// struct an objective kind, and what the searches may assume of it. The
// objective (objective.cpp), the pyramid search's levels and the
// exhaustive's proof all call Error::error() on the kernels' sums, with the
// run's ErrorTerms (common/objective_set.h): the penalty, and which
// objective.
#ifndef EVOREG_ERROR_H
#define EVOREG_ERROR_H

#include <stdint.h>

#include "../common/image_view.h"
#include "../common/numeric.h"
#include "../common/objective_set.h"
#include "../kernels/sums.h"

namespace evoreg {

// The paper's objective, EVOREG_OBJECTIVE_SSD of evoreg.h:
//     error = SSD / n_in + c * n_out
// (c the penalty, c * n_out alone when no pixel is inside). Both objectives
// give a footprint with no pixel at all (a mask that counts none of its
// pixels) value_unmatched(), worse than any error of pixels: it shows
// nothing to match.
struct SsdError {
    // Inlined always (-Os would not): a sweep's caller, n_out = 0, keeps
    // the ratio alone in its loop.
    __attribute__((always_inline)) static value error(const FootprintSums &s, real penalty) {
        // Wholly inside: c * 0 is +0 for a finite c >= 0 (validated), and
        // adding it changes no bit, in either build: the ratio alone, as
        // the sweeps' inner loops always had it.
        if (s.n_out == 0) return s.n_in == 0 ? value_unmatched() : value_ratio(s.ssd, s.n_in);
        const value outside = value_penalty(penalty, s.n_out);
        return s.n_in == 0 ? outside : value_ratio(s.ssd, s.n_in) + outside;
    }
    // The same from an SSD and the counts alone (the proofs' bounds).
    static value of_counts(uint64_t ssd, uint64_t n_in, uint64_t n_out, real penalty) {
        FootprintSums s;
        s.n_in = n_in, s.n_out = n_out, s.ssd = ssd;
        return error(s, penalty);
    }
};

// The zero-mean objective, EVOREG_OBJECTIVE_ZNCC:
//     error = scale * (1 - r) + c * n_out,   scale = 2 v_T
// r the correlation of the footprint's pixels inside the scene (0 when
// either side is flat there), from the sums in integers: n times the
// centred sums, exact (centred()), then value_mismatch() in the build's
// numbers.
struct ZeroMeanError {
    // n sum a^2 - (sum a)^2, n sum t^2 - (sum t)^2 and n sum a t - sum a
    // sum t, each scaled down by the same power of two to below 2^62 (the
    // correlation is their ratio, so unchanged).
    struct Centred {
        uint64_t aa, tt;
        int64_t at;
    };
    static Centred centred(const FootprintSums &s);
    // centred() where n <= 2^24 (every footprint of the pyramid's levels),
    // inline for a scan's loop; centred() itself takes this case first.
    __attribute__((always_inline)) static Centred centred_small(const FootprintSums &s) {
        // n sum a^2 <= n^2 255^2 < 2^64, (sum a)^2 <= (255 n)^2 < 2^64, and
        // each centred sum is below n^2 255^2 / 4 < 2^62: exact in 64 bits
        // (the cross term's difference modulo 2^64, then signed).
        const uint64_t n = s.n_in;
        const uint64_t sat = (s.saa + s.stt - s.ssd) / 2;  // exact: the sum of a t
        Centred c;
        c.aa = n * s.saa - s.sa * s.sa;
        c.tt = n * s.stt - s.st * s.st;
        c.at = static_cast<int64_t>(n * sat - s.sa * s.st);
        return c;
    }
    static value error(const FootprintSums &s, const ErrorTerms &terms);
    // For the exhaustive's bound (zero_mean_bound.h): theta, a Q32
    // fraction, such that a footprint wholly inside the scene whose
    // correlation has max(r, 0)^2 < theta / 2^32 has an error above
    // `threshold` as error() computes it, in either build; 0 if no
    // correlation >= 0 gives that. error() is within scale 2^-20 + 2^-16
    // of scale (1 - r) (float: nine roundings of 2^-24; fixed: a root and
    // a ratio to 2^-27, and the Q16 rounding): the margin taken is four
    // times that.
    static uint64_t correlation_limit(value threshold, const ErrorTerms &terms);
    // error() of a footprint wholly inside the scene (n_out 0) of 1 to
    // 2^24 pixels, inline: a scan's loop over its positions.
    __attribute__((always_inline)) static value small_inside_error(const FootprintSums &s,
                                                                   const ErrorTerms &terms) {
        const Centred c = centred_small(s);
        return value_mismatch(terms.scale, c.at, c.aa, c.tt);
    }
};

// The objective every path evaluates: the run's, from its terms.
struct Error {
    __attribute__((always_inline)) static value error(const FootprintSums &s, const ErrorTerms &terms) {
        if (terms.zero_mean()) return ZeroMeanError::error(s, terms);
        return SsdError::error(s, terms.penalty);
    }
    // Whether the exhaustive's lower bounds (block_bound.h, of the SSD over
    // the pixels inside) hold: for SSD the error is non-decreasing in the
    // SSD for fixed n_in, n_out in both builds, so an integer lower bound L
    // of the SSD gives error(L) <= the error. The zero-mean objective has
    // its own (zero_mean_bound_holds()); without either the proof
    // evaluates every pose the penalty does not exclude.
    // A mask's bounds would be over the pixels that count: none are built.
    static bool ssd_bound_holds(const ErrorTerms &terms) { return !terms.zero_mean() && !terms.masked(); }
    // Whether the zero-mean bound (zero_mean_bound.h) holds: the
    // zero-mean objective's, over every pixel inside (no mask).
    static bool zero_mean_bound_holds(const ErrorTerms &terms) { return terms.zero_mean() && !terms.masked(); }
    // Whether the kernels must deliver the moments (FootprintSums).
    static bool moments(const ErrorTerms &terms) { return terms.zero_mean(); }
    // The least error of any footprint with n_out pixels outside (both
    // objectives' terms inside are >= 0); non-increasing in n_in, so also
    // over footprints with at most n_in inside. With a mask the clip's
    // n_out bounds nothing (its pixels outside may all be ones that do not
    // count): 0.
    static value least_error(uint64_t n_out, const ErrorTerms &terms) {
        return value_penalty(terms.penalty, terms.masked() ? 0 : n_out);
    }
};

// A run's terms for `objective` (an evoreg_objective built: validated)
// and the penalty: the zero-mean scale from the template's own pixels,
// 2 sum (t - m)^2 / n with m the rounded mean (two passes in integers,
// below n 255^2; rounding the mean adds at most 1/4 to the variance).
// With a mask (nullptr: none), over the pixels it counts, and the terms
// say the run is masked.
value template_scale(const ImageView &tmpl, const ImageView *mask = nullptr);
inline ErrorTerms error_terms(const ImageView &tmpl, int32_t objective, real penalty,
                              const ImageView *mask = nullptr) {
    ErrorTerms terms = ssd_terms(penalty);
    if (kZeroMeanBuilt && objective == EVOREG_OBJECTIVE_ZNCC) terms.set_zero_mean(template_scale(tmpl, mask));
    terms.mask_flag = mask != nullptr;
    return terms;
}

// The error for a search instantiated for its objective (kMoments: the
// zero-mean one), so that an SSD loop holds SSD's formula alone. A pyramid
// level's footprint takes the same formula over the level's 2x2 means, with
// the level's own counts (and, for ZNCC, the template's own scale).
template <bool kMoments>
__attribute__((always_inline)) inline value known_error(const FootprintSums &s, const ErrorTerms &terms) {
    if constexpr (kMoments)
        return ZeroMeanError::error(s, terms);
    else
        return SsdError::error(s, terms.penalty);
}

}  // namespace evoreg

#endif
