#include "ssd.h"

#if defined(__ARM_FEATURE_SIMD32) && defined(__ARM_FEATURE_DSP)
#include <arm_acle.h>
#endif

// Test builds only (make test's budget test): every pixel the kernels
// compare is reported, so that a test can count the work independently of
// the run's own accounting. The library proper has no hook.
#ifdef EVOREG_PIXEL_HOOK
extern "C" void evoreg_pixel_hook(uint64_t pixels);
#define EVOREG_COUNT_PIXELS_(n) evoreg_pixel_hook(n)
#else
#define EVOREG_COUNT_PIXELS_(n) ((void)0)
#endif

namespace evoreg {

namespace {

#if defined(__ARM_FEATURE_SIMD32) && defined(__ARM_FEATURE_DSP)

// Cortex-M4/M7: four pixels a step with the DSP extension. UXTB16 spreads
// the even and the odd bytes of a word into halfwords, SSUB16 subtracts two
// halfwords at once, and SMLAD adds both squares to the row sum. The row sum
// stays below 2^31 (EVOREG_MAX_DIMENSION * 255^2); the result is the same
// integer as the portable loop's.
typedef uint32_t unaligned_word __attribute__((aligned(1), may_alias));

uint32_t row_ssd(const uint8_t *a, const uint8_t *b, int32_t w) {
    int32_t sum = 0, i = 0;
    for (; i + 4 <= w; i += 4) {
        const uint32_t wa = *reinterpret_cast<const unaligned_word *>(a + i);
        const uint32_t wb = *reinterpret_cast<const unaligned_word *>(b + i);
        const int32_t even = __ssub16(__uxtb16(wa), __uxtb16(wb));
        const int32_t odd = __ssub16(__uxtb16(wa >> 8), __uxtb16(wb >> 8));
        sum = __smlad(even, even, sum);
        sum = __smlad(odd, odd, sum);
    }
    uint32_t row = static_cast<uint32_t>(sum);
    for (; i < w; ++i) {
        const int32_t d = int32_t(a[i]) - int32_t(b[i]);
        row += static_cast<uint32_t>(d * d);
    }
    return row;
}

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
    uint64_t total = 0;
    // Row j at a + j * stride: never a pointer past the last row, which a
    // huge stride would wrap (check_image bounds only the rows that exist).
    for (int32_t j = 0; j < h; ++j)
        total += row_ssd(a + size_t(j) * a_stride, b + size_t(j) * b_stride, w);
    return total;
}

void ssd_sweep(const uint8_t *a, size_t a_stride, const uint8_t *t, int32_t w, int32_t h,
               int32_t count, uint32_t *acc) {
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
