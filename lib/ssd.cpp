#include "ssd.h"

// Test builds only (make test's budget test): every pixel the kernels
// compare is reported, so that a test can count the work independently of
// the run's own accounting. The library proper has no hook.
#ifdef EVOREG_PIXEL_HOOK
extern "C" void evoreg_pixel_hook(uint64_t pixels);
#define EVOREG_COUNT_PIXELS_(n) evoreg_pixel_hook(n)
#else
#define EVOREG_COUNT_PIXELS_(n) ((void)0)
#endif

// Three versions of the rectangle SSD, one integer result:
//   Cortex-M4/M7/M33 (the DSP extension): the assembly kernel below, four
//     pixels per aligned word with USUB8/SEL/UXTB16/SMLAD;
//   other Cortex-M cores (M0/M0+/M3, no DSP): an assembly byte loop, 16
//     pixels a pass, in Thumb-1 (the compiler's loop spills on M0);
//   everything else (the host): a plain loop the compiler vectorises.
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

// The plan of a row whose scene pointer a has a given phase (a & 3): `head`
// single pixels bring a to a word boundary, then `blocks` blocks of 16
// pixels (four words of a by one LDM, four unaligned words of b), `quads`
// words and `tail` single pixels. The blocks run two to a loop pass:
// `entry` 0 none, 1 from the pass's start, 2 from its middle (an odd
// count), then `pairs` = (blocks - 1) >> 1 more passes. After the row the
// pointers move on by the steps, to the next row's plan. The field order is
// the assembly's (two LDMs).
struct PhasePlan {
    int32_t pairs, head, entry;  // LDM 1
    int32_t quads, tail;         // LDM 2, with the next three
    uint32_t b_step, a_step;
    const PhasePlan *next;
};
static_assert(sizeof(PhasePlan) == 32, "the assembly's offsets");

void plan_phase(PhasePlan *p, uint32_t phase, int32_t w) {
    int32_t head = static_cast<int32_t>((4u - phase) & 3u);
    if (head > w) head = w;
    const int32_t n = w - head, blocks = n >> 4;
    p->pairs = (blocks - 1) >> 1;
    p->head = head;
    p->entry = blocks == 0 ? 0 : ((blocks & 1) ? 2 : 1);
    p->quads = (n >> 2) & 3;
    p->tail = n & 3;
}

// One step of 4 pixels: the word of a in ra (clobbered), b's word loaded
// unaligned, |a - b| per byte by the two USUB8s' GE flags and SEL, then
// the even and the odd bytes as halfword pairs squared and added by SMLAD.
// r8, r9 scratch, r2 the sum.
#define EVOREG_SSD_WORD_(ra)                 \
    "ldr    r8, [r1], #4\n\t"                \
    "usub8  r9, r8, " ra "\n\t"              \
    "usub8  " ra ", " ra ", r8\n\t"          \
    "sel    " ra ", " ra ", r9\n\t"          \
    "uxtb16 r9, " ra "\n\t"                  \
    "smlad  r2, r9, r9, r2\n\t"              \
    "uxtb16 r9, " ra ", ror #8\n\t"          \
    "smlad  r2, r9, r9, r2\n\t"
// One pixel: (a - b)^2 added to r2, both pointers moved on.
#define EVOREG_SSD_PIXEL_(ra, rb)            \
    "ldrb   " ra ", [r0], #1\n\t"            \
    "ldrb   " rb ", [r1], #1\n\t"            \
    "sub    " ra ", " ra ", " rb "\n\t"      \
    "mla    r2, " ra ", " ra ", r2\n\t"

// sum over `rows` rows (rows >= 1) of w pixels, the first row's plan at
// `plan`; the caller bounds the sum below 2^31, so that SMLAD's signed
// accumulation never overflows (nor sets the Q flag). a's words are read
// aligned (LDM), b's unaligned (LDR, which Cortex-M4 allows: CCR.UNALIGN_TRP
// clear, its reset value); nothing outside the rows' pixels is read. Every dispatch
// is a TBB into a run of unrolled steps: per row, ten instructions besides
// the pixels' own.
//   r0 a, r1 b, r2 sum, r3 pass count, r4-r7 a's words, r8 b's word,
//   r9 scratch, r10 rows left, r12 the plan.
__attribute__((naked, noinline, noclone)) uint32_t rows_ssd_dsp(const uint8_t * /*a*/,
                                                               const uint8_t * /*b*/,
                                                               const PhasePlan * /*plan*/,
                                                               int32_t /*rows*/) {
    asm volatile(
        "push   {r4-r10, lr}\n\t"
        "mov    r12, r2\n\t"
        "mov    r10, r3\n\t"
        "movs   r2, #0\n"
        "20:\n\t"  // a row
        "ldmia  r12!, {r3, r8, r9}\n\t"  // pairs, head, entry
        "tbb    [pc, r8]\n"
        "21:\n\t"
        ".byte  (25f - 21b) / 2, (24f - 21b) / 2, (23f - 21b) / 2, (22f - 21b) / 2\n"
        "22:\n\t" EVOREG_SSD_PIXEL_("r4", "r5")
        "23:\n\t" EVOREG_SSD_PIXEL_("r4", "r5")
        "24:\n\t" EVOREG_SSD_PIXEL_("r4", "r5")
        "25:\n\t"
        "tbb    [pc, r9]\n"
        "26:\n\t"
        ".byte  (29f - 26b) / 2, (27f - 26b) / 2, (28f - 26b) / 2, 0\n"
        "27:\n\t"  // a pass: two blocks of 16 pixels
        "ldmia  r0!, {r4-r7}\n\t"
        EVOREG_SSD_WORD_("r4") EVOREG_SSD_WORD_("r5") EVOREG_SSD_WORD_("r6") EVOREG_SSD_WORD_("r7")
        "28:\n\t"
        "ldmia  r0!, {r4-r7}\n\t"
        EVOREG_SSD_WORD_("r4") EVOREG_SSD_WORD_("r5") EVOREG_SSD_WORD_("r6") EVOREG_SSD_WORD_("r7")
        "subs   r3, r3, #1\n\t"
        "bge    27b\n"
        "29:\n\t"
        "ldmia  r12, {r4, r5, r6, r7, r12}\n\t"  // quads, tail, b_step, a_step, next
        "tbb    [pc, r4]\n"
        "30:\n\t"
        ".byte  (34f - 30b) / 2, (33f - 30b) / 2, (32f - 30b) / 2, (31f - 30b) / 2\n"
        "31:\n\t"
        "ldr    r3, [r0], #4\n\t" EVOREG_SSD_WORD_("r3")
        "32:\n\t"
        "ldr    r3, [r0], #4\n\t" EVOREG_SSD_WORD_("r3")
        "33:\n\t"
        "ldr    r3, [r0], #4\n\t" EVOREG_SSD_WORD_("r3")
        "34:\n\t"
        "tbb    [pc, r5]\n"
        "35:\n\t"
        ".byte  (39f - 35b) / 2, (38f - 35b) / 2, (37f - 35b) / 2, (36f - 35b) / 2\n"
        "36:\n\t" EVOREG_SSD_PIXEL_("r8", "r9")
        "37:\n\t" EVOREG_SSD_PIXEL_("r8", "r9")
        "38:\n\t" EVOREG_SSD_PIXEL_("r8", "r9")
        "39:\n\t"
        "add    r0, r0, r7\n\t"
        "add    r1, r1, r6\n\t"
        "subs   r10, r10, #1\n\t"
        "bne    20b\n\t"
        "mov    r0, r2\n\t"
        "pop    {r4-r10, pc}\n");
}

#undef EVOREG_SSD_WORD_
#undef EVOREG_SSD_PIXEL_

#elif defined(EVOREG_SSD_THUMB_)

// The plan of a call: w16 = w & ~15 pixels in blocks of 16, then w & 15
// single pixels entered `tail_jump` bytes into a run of 15 (10 bytes each),
// then the pointers move on by the steps.
struct ThumbPlan {
    int32_t w16;
    uint32_t tail_jump, a_step, b_step;
};

// One pixel at offset k of both pointers: two byte loads, a subtraction, a
// multiply and an add into r2; Thumb-1's LDRB takes offsets 0..31.
#define EVOREG_SSD_PIXEL_(k)            \
    "ldrb.n r4, [r0, #" #k "]\n\t"      \
    "ldrb.n r5, [r1, #" #k "]\n\t"      \
    "subs.n r4, r4, r5\n\t"             \
    "muls.n r4, r4, r4\n\t"             \
    "adds.n r2, r2, r4\n\t"
#define EVOREG_SSD_PIXELS4_(k0, k1, k2, k3) \
    EVOREG_SSD_PIXEL_(k0) EVOREG_SSD_PIXEL_(k1) EVOREG_SSD_PIXEL_(k2) EVOREG_SSD_PIXEL_(k3)

// sum over `rows` rows (rows >= 1) of w pixels, the caller bounding it below
// 2^32. Only the eight low registers, so that Cortex-M0 runs it (also M3):
//   r0 a, r1 b, r2 sum, r3 end of the blocks, r4-r5 scratch, r6 the plan,
//   r7 rows left.
__attribute__((naked, noinline, noclone)) uint32_t rows_ssd_thumb(const uint8_t * /*a*/,
                                                                 const uint8_t * /*b*/,
                                                                 const ThumbPlan * /*plan*/,
                                                                 int32_t /*rows*/) {
    asm volatile(
        ".syntax unified\n\t"  // GCC passes Thumb-1 inline asm as divided syntax
        "push   {r4-r7, lr}\n\t"
        "movs   r6, r2\n\t"
        "movs   r7, r3\n\t"
        "movs   r2, #0\n"
        "20:\n\t"  // a row
        "ldr    r3, [r6, #0]\n\t"
        "adds   r3, r0, r3\n\t"
        "cmp    r0, r3\n\t"
        "beq    22f\n"
        "21:\n\t"  // 16 pixels
        EVOREG_SSD_PIXELS4_(0, 1, 2, 3) EVOREG_SSD_PIXELS4_(4, 5, 6, 7)
        EVOREG_SSD_PIXELS4_(8, 9, 10, 11) EVOREG_SSD_PIXELS4_(12, 13, 14, 15)
        "adds   r0, #16\n\t"
        "adds   r1, #16\n\t"
        "cmp    r0, r3\n\t"
        "bne    21b\n"
        "22:\n\t"
        "ldr    r4, [r6, #4]\n\t"
        "add    pc, r4\n\t"  // to 23f + tail_jump (PC reads 4 ahead)
        "nop\n"
        "23:\n\t"
        EVOREG_SSD_PIXEL_(14) EVOREG_SSD_PIXEL_(13) EVOREG_SSD_PIXEL_(12)
        EVOREG_SSD_PIXELS4_(11, 10, 9, 8) EVOREG_SSD_PIXELS4_(7, 6, 5, 4)
        EVOREG_SSD_PIXELS4_(3, 2, 1, 0)
        "24:\n\t"
        "ldr    r4, [r6, #8]\n\t"
        "adds   r0, r0, r4\n\t"
        "ldr    r4, [r6, #12]\n\t"
        "adds   r1, r1, r4\n\t"
        "subs   r7, #1\n\t"
        "beq    25f\n\t"
        "b      20b\n"  // beyond a conditional branch's reach
        "25:\n\t"
        "movs   r0, r2\n\t"
        "pop    {r4-r7, pc}\n\t"
        ".if (24b - 23b) != 150\n\t"
        ".error \"evoreg ssd: a tail pixel is not 10 bytes\"\n\t"
        ".endif\n");
}

#undef EVOREG_SSD_PIXELS4_
#undef EVOREG_SSD_PIXEL_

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
