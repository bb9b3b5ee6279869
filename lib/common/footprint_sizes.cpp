#include "footprint_sizes.h"

namespace evoreg {

namespace {

real max_real(real a, real b) { return a < b ? b : a; }
real min_real(real a, real b) { return a < b ? a : b; }

// The scale at which round(len * s) becomes n, (n - 1/2) / len; 0 for n = 1
// (every smaller scale gives 1 too).
real enters(int32_t n, int32_t len) {
    return n <= 1 ? real(0) : real_ratio(uint64_t(2 * int64_t(n) - 1), uint64_t(2 * int64_t(len)));
}

}  // namespace

FootprintSizes::FootprintSizes(int32_t tmpl_w, int32_t tmpl_h, real s_min, real s_max)
    : w_(tmpl_w), h_(tmpl_h), s_min_(s_min), s_max_(s_max) {
    const Footprint first = footprint_of(w_, h_, s_min_);
    last_ = footprint_of(w_, h_, s_max_);
    a_ = first.w;
    b_ = first.h;
}

real FootprintSizes::lower_bound() const {
    return max_real(s_min_, max_real(enters(a_, w_), enters(b_, h_)));
}

real FootprintSizes::upper_bound() const {
    return min_real(s_max_, min_real(enters(a_ + 1, w_), enters(b_ + 1, h_)));
}

bool FootprintSizes::next(Footprint *size, real *scale) {
    while (!done_) {
        const Footprint here{a_, b_};
        const real s = real_lerp(lower_bound(), upper_bound(), real(0.5));
        // Step to the size whose breakpoint comes first: (a + 1/2) / W
        // against (b + 1/2) / H, compared exactly.
        if (a_ >= last_.w && b_ >= last_.h) {
            done_ = true;
        } else {
            // At a limit, only the other side can still grow.
            const int64_t wa = (2 * int64_t(a_) + 1) * h_, hb = (2 * int64_t(b_) + 1) * w_;
            const bool grow_a = a_ < last_.w && (wa <= hb || b_ >= last_.h);
            const bool grow_b = b_ < last_.h && (hb <= wa || a_ >= last_.w);
            a_ += grow_a ? 1 : 0;
            b_ += grow_b ? 1 : 0;
        }
        if (footprint_of(w_, h_, s) == here) {
            *size = here;
            *scale = s;
            return true;
        }
    }
    return false;
}

}  // namespace evoreg
