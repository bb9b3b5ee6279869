// Every footprint size between two scale limits, smallest first.
//
// The footprint (round(W s), round(H s)) is a step function of s: the width
// is a for s in [(a - 1/2) / W, (a + 1/2) / W), the height b for s in
// [(b - 1/2) / H, (b + 1/2) / H). The distinct sizes are the intersections
// of those intervals, found by comparing the breakpoints as exact integer
// fractions, (2a + 1) H against (2b + 1) W: no scale step can skip a size.
// Each size comes with the middle of its scale interval (clipped to the
// limits), checked to give that size in this build's arithmetic; a size no
// representable scale reaches (an interval narrower than the number
// format's step, possible in Q16.16 for large templates) is skipped.
#ifndef EVOREG_FOOTPRINT_SIZES_H
#define EVOREG_FOOTPRINT_SIZES_H

#include <stdint.h>

#include "numeric.h"

namespace evoreg {

class FootprintSizes {
public:
    // A tmpl_w x tmpl_h template, scales in [s_min, s_max], 0 < s_min <= s_max.
    FootprintSizes(int32_t tmpl_w, int32_t tmpl_h, real s_min, real s_max);

    // The next size and a scale that gives it; false when none is left.
    bool next(Footprint *size, real *scale);

private:
    // The scale at which the width leaves a (or the height leaves b), as the
    // fraction num / den.
    real lower_bound() const;
    real upper_bound() const;

    int32_t w_, h_;
    real s_min_, s_max_;
    Footprint last_;
    int32_t a_, b_;
    bool done_ = false;
};

// Whether footprint a at corner (xa, ya) and b at (xb, yb) are the same
// match (evoreg.h's "well separated", negated): sides within a quarter of
// each other and centres within half the smaller short side.
inline bool same_match(Footprint a, int32_t xa, int32_t ya, Footprint b, int32_t xb, int32_t yb) {
    const auto abs32 = [](int32_t v) { return v < 0 ? -v : v; };
    const auto max32 = [](int32_t p, int32_t q) { return p > q ? p : q; };
    const auto min32 = [](int32_t p, int32_t q) { return p < q ? p : q; };
    // Twice the centres, to stay in integers.
    const int32_t dx = abs32((2 * xa + a.w) - (2 * xb + b.w));
    const int32_t dy = abs32((2 * ya + a.h) - (2 * yb + b.h));
    const int32_t short_side = min32(min32(a.w, a.h), min32(b.w, b.h));
    const bool same_size = 4 * abs32(a.w - b.w) <= max32(a.w, b.w) &&
                           4 * abs32(a.h - b.h) <= max32(a.h, b.h);
    return same_size && dx <= short_side && dy <= short_side;
}

}  // namespace evoreg

#endif
