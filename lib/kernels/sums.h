// What the kernels deliver to an objective: a footprint's pixel counts and
// its sums over the pixels inside the scene (lib/objective/error.h turns
// them into the error).
#ifndef EVOREG_SUMS_H
#define EVOREG_SUMS_H

#include <stddef.h>
#include <stdint.h>

#include "../common/objective_set.h"
#include "moments.h"
#include "ssd.h"

namespace evoreg {

// A footprint's pixels inside (n_in) and outside (n_out) the scene, and the
// sums over those inside, a the scene's pixel and t the template's. Every
// sum is exact, in integers: the same on every build. The SSD objective
// reads n_in, n_out and ssd; the zero-mean one sa, saa, st, stt besides
// (sum a, a^2, t, t^2; sum a t = (saa + stt - ssd) / 2), which the kernels
// fill only when asked (add_sums()'s moments), else leave 0.
struct FootprintSums {
    uint64_t n_in = 0, n_out = 0;
    uint64_t ssd = 0;  // sum (a - t)^2
    uint64_t sa = 0, saa = 0, st = 0, stt = 0;
};

// The sums of a w x h rectangle of the scene at a (rows a_stride apart)
// against the template's at t (t_stride apart), added to s (the counts are
// the caller's: the clip's); the moments too if asked.
__attribute__((always_inline)) inline void add_sums(FootprintSums &s, const uint8_t *a, size_t a_stride, const uint8_t *t,
                     size_t t_stride, int32_t w, int32_t h, bool moments) {
    // A build without the zero-mean objective has no moments to deliver.
    if (!kZeroMeanBuilt || !moments) {
        s.ssd += ssd(a, a_stride, t, t_stride, w, h);
        return;
    }
    PatchMoments m = {s.sa, s.saa, s.st, s.stt, s.ssd};
    add_moments(a, a_stride, t, t_stride, w, h, &m);
    s.sa = m.sa, s.saa = m.saa, s.st = m.st, s.stt = m.stt, s.ssd = m.ssd;
}

// The sums of a footprint wholly inside the scene (n pixels) whose SSD a
// position-wise kernel (ssd_sweep()) gave.
__attribute__((always_inline)) inline FootprintSums inside_sums(uint64_t n, uint64_t ssd_sum) {
    FootprintSums s;
    s.n_in = n;
    s.ssd = ssd_sum;
    return s;
}

// A footprint template's own sums (st, stt) over its n pixels.
FootprintSums template_sums(const uint8_t *t, size_t n);

}  // namespace evoreg

#endif
