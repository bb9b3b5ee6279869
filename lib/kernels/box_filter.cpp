#include "box_filter.h"

namespace evoreg {

namespace {

// The means for a factor known at compile time: the same rounding, in
// loops the compiler unrolls and vectorises (the generic loop took 47 ms on
// a 4096^2 scene's pyramid, longer than a stopped run may): 3 and 4, the
// simplex grid's usual factors.
template <int32_t F>
void box_fixed(const ImageView &src, uint8_t *dst) {
    constexpr uint32_t kArea = uint32_t(F) * uint32_t(F);
    const int32_t w = src.width / F, h = src.height / F;
    for (int32_t j = 0; j < h; ++j) {
        uint8_t *out = dst + size_t(j) * size_t(w);
        for (int32_t i = 0; i < w; ++i) {
            uint32_t sum = kArea / 2;
            for (int32_t y = 0; y < F; ++y) {
                const uint8_t *row = src.row(j * F + y) + i * F;
                for (int32_t x = 0; x < F; ++x) sum += row[x];
            }
            out[i] = uint8_t(sum / kArea);
        }
    }
}

#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M' && defined(__ARM_FEATURE_SIMD32) && \
    defined(__ARM_FEATURE_DSP)

// The pyramid's 2x2 means on Cortex-M4/M7/M33 (the DSP extension): four
// output pixels a pass from a word of each row, twice. UXTAB16 adds a
// word's even and odd bytes to halfword lanes, so four of them sum each
// pair of columns of both rows into a lane, starting from 2 in each (the
// rounding): (a + b + c + d + 2) in 0..1022, no lane carries. The four
// sums are put in lanes (0, 2) and (1, 3) (PKHBT, PKHTB), shifted by 2 to
// their bytes and masked (AND with a shifted operand) and merged: 20
// instructions for four pixels, the same integers. Reads exactly the 8 *
// quads bytes of each row (unaligned LDR, which Cortex-M4 allows).
//   r0 row a, r1 row b, r2 out, r3 passes left, r4 r5 words, r8 2 | 2 << 16,
//   r9 0x00FF00FF, r10 0xFF00FF00, r12 lr sums.
__attribute__((naked, noinline, noclone)) void halve_dsp(const uint8_t * /*a*/, const uint8_t * /*b*/,
                                                          uint8_t * /*out*/, int32_t /*quads*/) {
    asm volatile(
        "push   {r4-r10, lr}\n\t"
        "mov    r8, #0x00020002\n\t"
        "mov    r9, #0x00FF00FF\n\t"
        "mov    r10, #0xFF00FF00\n"
        "1:\n\t"
        "ldr    r4, [r0], #4\n\t"
        "ldr    r5, [r1], #4\n\t"
        "uxtab16 r12, r8, r4\n\t"
        "uxtab16 r12, r12, r4, ror #8\n\t"
        "uxtab16 r12, r12, r5\n\t"
        "uxtab16 r12, r12, r5, ror #8\n\t"  // pixels 0, 1
        "ldr    r4, [r0], #4\n\t"
        "ldr    r5, [r1], #4\n\t"
        "uxtab16 lr, r8, r4\n\t"
        "uxtab16 lr, lr, r4, ror #8\n\t"
        "uxtab16 lr, lr, r5\n\t"
        "uxtab16 lr, lr, r5, ror #8\n\t"    // pixels 2, 3
        "pkhbt  r4, r12, lr, lsl #16\n\t"   // 0, 2
        "pkhtb  r5, lr, r12, asr #16\n\t"   // 1, 3
        "and    r4, r9, r4, lsr #2\n\t"
        "and    r5, r10, r5, lsl #6\n\t"
        "orr    r4, r4, r5\n\t"
        "str    r4, [r2], #4\n\t"
        "subs   r3, r3, #1\n\t"
        "bne    1b\n\t"
        "pop    {r4-r10, pc}\n");
}

void halve_row(const uint8_t *a, const uint8_t *b, uint8_t *out, int32_t w) {
    const int32_t quads = w >> 2;
    if (quads > 0) halve_dsp(a, b, out, quads);
    for (int32_t i = 4 * quads; i < w; ++i)
        out[i] = uint8_t((a[2 * i] + a[2 * i + 1] + b[2 * i] + b[2 * i + 1] + 2) >> 2);
}

#elif defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M'

// Other Cortex-M cores (M0/M0+/M3): the direct loop, a row out of line so
// that it has the registers to itself: 16 instructions an output pixel on
// M0 (the chunked loop below, which the host's compiler vectorises, takes
// 36 there).
__attribute__((noinline)) void halve_row(const uint8_t *a, const uint8_t *b, uint8_t *out,
                                         int32_t w) {
    for (int32_t i = 0; i < w; ++i, a += 2, b += 2)
        out[i] = uint8_t((a[0] + a[1] + b[0] + b[1] + 2) >> 2);
}

#else

// The pyramid's 2x2 means, the hot case: the two rows summed into a
// 16-bit chunk, then its pairs, each loop contiguous, so the compiler
// vectorises both (5 instructions a source pixel as box_fixed<2>, 1 here).
void halve_row(const uint8_t *a, const uint8_t *b, uint8_t *out, int32_t w) {
    constexpr int32_t kChunk = 64;  // output pixels per chunk (256 bytes of stack)
    uint16_t sums[2 * kChunk];
    for (int32_t i0 = 0; i0 < w; i0 += kChunk) {
        const int32_t n = w - i0 < kChunk ? w - i0 : kChunk;
        for (int32_t k = 0; k < 2 * n; ++k) sums[k] = uint16_t(a[2 * i0 + k] + b[2 * i0 + k]);
        for (int32_t i = 0; i < n; ++i) out[i0 + i] = uint8_t((sums[2 * i] + sums[2 * i + 1] + 2) >> 2);
    }
}

#endif

void halve(const ImageView &src, uint8_t *dst) {
    const int32_t w = src.width / 2, h = src.height / 2;
    for (int32_t j = 0; j < h; ++j)
        halve_row(src.row(2 * j), src.row(2 * j + 1), dst + size_t(j) * size_t(w), w);
}

}  // namespace

void box_halve(const ImageView &src, uint8_t *dst) { halve(src, dst); }

void box_halve_row(const uint8_t *a, const uint8_t *b, uint8_t *out, int32_t w) {
    halve_row(a, b, out, w);
}

void box_filter(const ImageView &src, int32_t factor, uint8_t *dst) {
    switch (factor) {
    case 2: return box_halve(src, dst);
    case 3: return box_fixed<3>(src, dst);
    case 4: return box_fixed<4>(src, dst);
    default: break;
    }
    const int32_t w = src.width / factor, h = src.height / factor;
    const uint32_t area = uint32_t(factor) * uint32_t(factor);  // <= 256: sums fit 32 bits
    for (int32_t j = 0; j < h; ++j)
        for (int32_t i = 0; i < w; ++i) {
            uint32_t sum = 0;
            for (int32_t y = 0; y < factor; ++y) {
                const uint8_t *row = src.row(j * factor + y) + i * factor;
                for (int32_t x = 0; x < factor; ++x) sum += row[x];
            }
            dst[size_t(j) * size_t(w) + size_t(i)] = static_cast<uint8_t>((sum + area / 2) / area);
        }
}

}  // namespace evoreg
