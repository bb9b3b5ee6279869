#include "ssd.h"

#include "pixel_hook.h"

// Three versions of the rectangle SSD, one integer result:
//   Cortex-M4/M7/M33 (the DSP extension): the assembly kernel of
//     arm/ssd_dsp.inc, four pixels per aligned word with USUB8/SEL/UXTB16/SMLAD;
//   other Cortex-M cores (M0/M0+/M3, no DSP): an assembly byte loop, 16
//     pixels a pass, in Thumb-1 (arm/ssd_thumb.inc; the compiler's loop
//     spills on M0);
//   everything else (the host): a plain loop the compiler vectorises.
// Likewise the sweep: on Cortex-M an assembly kernel of several positions
// a pass (five with SSUB16/SMLAD on pairs of pixels with DSP, four by a
// window of scene bytes in Thumb-1), on the host a loop along the positions.
#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M' && defined(__ARM_FEATURE_SIMD32) && \
    defined(__ARM_FEATURE_DSP)
#define EVOREG_SSD_DSP_ 1
#elif defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M'
#define EVOREG_SSD_THUMB_ 1
#endif

namespace evoreg {

namespace {

#if defined(EVOREG_SSD_DSP_) || defined(EVOREG_SSD_THUMB_)

// Rows of a rectangle are summed in 32 bits as long as the sum cannot wrap:
// w * rows <= `most` pixels of at most 255^2 each; most >= w (w <=
// EVOREG_MAX_DIMENSION = 32767), so a chunk has a row at least. (No division
// in the common case: it is a library call on Cortex-M0.)
int32_t rows_per_sum(int32_t w, int32_t h, uint32_t most) {
    const uint32_t uw = static_cast<uint32_t>(w);
    return uint64_t(uw) * uint32_t(h) <= most ? h : static_cast<int32_t>(most / uw);
}

#endif

#if defined(EVOREG_SSD_DSP_)
#include "arm/ssd_dsp.inc"
#elif defined(EVOREG_SSD_THUMB_)
#include "arm/ssd_thumb.inc"
#else

// A 32-bit row sum keeps the loop narrow enough for the host compiler to
// vectorise.
uint32_t row_ssd(const uint8_t *a, const uint8_t *b, int32_t w) {
    uint32_t row = 0;
    for (int32_t i = 0; i < w; ++i) {
        const int32_t d = int32_t(a[i]) - int32_t(b[i]);
        row += static_cast<uint32_t>(d * d);
    }
    return row;
}

#endif

}  // namespace

uint64_t ssd(const uint8_t *a, size_t a_stride, const uint8_t *b, size_t b_stride,
             int32_t w, int32_t h) {
    EVOREG_COUNT_PIXELS_(uint64_t(w) * uint64_t(h));
    if (w <= 0 || h <= 0) return 0;
    uint64_t total = 0;
#if defined(EVOREG_SSD_DSP_)
    // Chunks of rows summed in 32 bits, the chunks in 64.
    const int32_t chunk = rows_per_sum(w, h, 33025);  // floor((2^31 - 1) / 255^2)
    // The plans of the phases the rows' starts go through: a_stride's
    // phase steps them (all one phase when it is a multiple of 4).
    PhasePlan plans[4];
    const uint32_t step = static_cast<uint32_t>(a_stride) & 3u;
    const uint32_t first = static_cast<uint32_t>(reinterpret_cast<uintptr_t>(a)) & 3u;
    uint32_t phase = first;
    do {
        const uint32_t next = (phase + step) & 3u;
        plan_phase(&plans[phase], phase, w);
        plans[phase].b_step = static_cast<uint32_t>(b_stride) - static_cast<uint32_t>(w);
        plans[phase].a_step = static_cast<uint32_t>(a_stride) - static_cast<uint32_t>(w);
        plans[phase].next = &plans[next];
        phase = next;
    } while (phase != first);
    for (int32_t j = 0; j < h; j += chunk) {
        const uint8_t *ra = a + size_t(j) * a_stride;
        const uint32_t p = static_cast<uint32_t>(reinterpret_cast<uintptr_t>(ra)) & 3u;
        total += rows_ssd_dsp(ra, b + size_t(j) * b_stride, &plans[p], h - j < chunk ? h - j : chunk);
    }
#elif defined(EVOREG_SSD_THUMB_)
    // Chunks of rows summed in 32 bits, the chunks in 64.
    const int32_t chunk = rows_per_sum(w, h, static_cast<uint32_t>(kMaxSweepArea));
    const int32_t w16 = w & ~int32_t(15);
    const ThumbPlan plan = {w16, 10u * static_cast<uint32_t>(15 - (w & 15)),
                            static_cast<uint32_t>(a_stride) - static_cast<uint32_t>(w16),
                            static_cast<uint32_t>(b_stride) - static_cast<uint32_t>(w16)};
    for (int32_t j = 0; j < h; j += chunk)
        total += rows_ssd_thumb(a + size_t(j) * a_stride, b + size_t(j) * b_stride, &plan,
                                h - j < chunk ? h - j : chunk);
#else
    // A row's sum fits 32 bits (EVOREG_MAX_DIMENSION * 255^2 < 2^31). Row j
    // at a + j * stride: never a pointer past the last row, which a huge
    // stride would wrap (check_image bounds only the rows that exist).
    for (int32_t j = 0; j < h; ++j)
        total += row_ssd(a + size_t(j) * a_stride, b + size_t(j) * b_stride, w);
#endif
    return total;
}

void ssd_sweep(const uint8_t *a, size_t a_stride, const uint8_t *t, int32_t w, int32_t h,
               int32_t count, uint32_t *acc) {
#if defined(EVOREG_SSD_DSP_) || defined(EVOREG_SSD_THUMB_)
    // Five positions a pass on Cortex-M4, four on M0. The count's remainder
    // takes the rectangle kernel a position, or the last group's positions
    // again (their sums are stored, not added), whichever the instruction
    // counts say is cheaper: per row about 21 + 2 w a position against
    // 12 + 8 w a group on M4, 14 + 5 w against 18 + 15 w on M0.
#if defined(EVOREG_SSD_DSP_)
    constexpr int32_t kGroup = 5;
    // Sums below 2^31 for SMLAD.
    const bool fits = uint64_t(w) * uint32_t(h) <= 33025;
    const int32_t one = 21 + 2 * w, group = 12 + 8 * w;
#else
    constexpr int32_t kGroup = 4;
    const bool fits = true;
    const int32_t one = 14 + 5 * w, group = 18 + 15 * w;
#endif
    if (w >= 4 && h >= 1 && fits) {
        const int32_t groups = count / kGroup, rest = count - groups * kGroup;
        const bool again = groups > 0 && rest * (90 + h * one) > 20 + h * group;
        EVOREG_COUNT_PIXELS_(uint64_t(w) * uint64_t(h) * uint64_t(again ? count : count - rest));
#if defined(EVOREG_SSD_DSP_)
        const int32_t blocks = w >> 2;
        const uint32_t a_step = static_cast<uint32_t>(a_stride) - 4u * static_cast<uint32_t>(blocks);
#define EVOREG_SWEEP_(a, acc, groups) sweep_dsp(a, t, acc, groups, h, a_step, blocks, w & 3)
#else
        const uint32_t a_step = static_cast<uint32_t>(a_stride) - static_cast<uint32_t>(w);
        const uint32_t entry = static_cast<uint32_t>(-w) & 3u;
#define EVOREG_SWEEP_(a, acc, groups) sweep_thumb(a, t, acc, groups, h, a_step, w, entry)
#endif
        if (groups > 0) EVOREG_SWEEP_(a, acc, groups);
        if (again) {
            EVOREG_SWEEP_(a + (count - kGroup), acc + (count - kGroup), 1);
            return;
        }
#undef EVOREG_SWEEP_
        for (int32_t k = count - rest; k < count; ++k)
            acc[k] = static_cast<uint32_t>(ssd(a + k, a_stride, t, size_t(w), w, h));
        return;
    }
#endif
    // The loop below runs along the positions, which a short row of them
    // (a local search's) leaves to the loop's overhead: the rectangle's
    // kernel a position instead.
    if (count < 8) {
#if !defined(EVOREG_SSD_DSP_) && !defined(EVOREG_SSD_THUMB_)
        // One row (a streamed local search's): the row kernel directly, a
        // call fewer a position.
        if (h == 1 && w > 0) {
            EVOREG_COUNT_PIXELS_(uint64_t(w) * uint64_t(count));
            for (int32_t k = 0; k < count; ++k) acc[k] = row_ssd(a + k, t, w);
            return;
        }
#endif
        for (int32_t k = 0; k < count; ++k)
            acc[k] = static_cast<uint32_t>(ssd(a + k, a_stride, t, size_t(w), w, h));
        return;
    }
    EVOREG_COUNT_PIXELS_(uint64_t(w) * uint64_t(h) * uint64_t(count));
    for (int32_t k = 0; k < count; ++k) acc[k] = 0;
    for (int32_t j = 0; j < h; ++j) {
        const uint8_t *row = a + size_t(j) * a_stride;
        const uint8_t *tr = t + size_t(j) * size_t(w);
        int32_t i = 0;
        // Two template pixels a pass halve the accumulators' loads and
        // stores; the sum is the same integer.
        for (; i + 2 <= w; i += 2) {
            const int32_t v0 = tr[i], v1 = tr[i + 1];
            const uint8_t *p = row + i;
            for (int32_t k = 0; k < count; ++k) {
                const int32_t d0 = int32_t(p[k]) - v0, d1 = int32_t(p[k + 1]) - v1;
                acc[k] += static_cast<uint32_t>(d0 * d0 + d1 * d1);
            }
        }
        for (; i < w; ++i) {
            const int32_t v = tr[i];
            const uint8_t *p = row + i;
            for (int32_t k = 0; k < count; ++k) {
                const int32_t d = int32_t(p[k]) - v;
                acc[k] += static_cast<uint32_t>(d * d);
            }
        }
    }
}

}  // namespace evoreg
