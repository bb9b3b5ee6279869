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

// The sweep's kernel: five consecutive positions at once, their sums held
// in r0-r3 and lr over every row. The scene enters as halfword pairs G_q =
// (a[q], a[q+2]) (UXTB16 of the word at q, ROR #8 of it gives G_{q+1});
// position p at template pixels i, i+2 is SSUB16 of G_{q+p} and T = (t[i],
// t[i+2]), squared and added by SMLAD. A block of four template pixels (T0 =
// (t0, t2), T1 = (t1, t3)) takes G_q .. G_{q+5}, each shared by two
// positions, and leaves G_{q+4}, G_{q+5} as the next block's G_q, G_{q+1}:
// 30 instructions for 20 pixel comparisons. Then w & 3 pixels by the halves
// alone (SMLABB/SMLATT). Nothing beyond position 4's last pixel (q + 3 +
// (w & 3) after the blocks) is read.
//   r0-r3, lr the five sums, r4 the scene (one before the block's q), r5
//   the template, r6 blocks left, r7 T0, r8 T1, r9-r11 G's, r12 scratch.
// The frame: [sp] a - 1 of the next group, [sp, #4] t, [sp, #8] acc,
// [sp, #12] groups left, then r4-r11, [sp, #48] rows left (r12's slot), lr,
// then the stack arguments [sp, #56] h, [sp, #60] a_step = a_stride - 4
// blocks, [sp, #64] blocks = w >> 2 (>= 1), [sp, #68] tail = w & 3. The
// caller keeps h * w <= 33025, so that SMLAD never overflows.
#define EVOREG_SWEEP_SQ_(acc, g, tv, mac)   \
    "ssub16 r12, " g ", " tv "\n\t"         \
    mac "  " acc ", r12, r12, " acc "\n\t"
__attribute__((naked, noinline, noclone)) void sweep_dsp(const uint8_t * /*a*/, const uint8_t * /*t*/,
                                                          uint32_t * /*acc*/, int32_t /*groups*/,
                                                          int32_t /*h*/, uint32_t /*a_step*/,
                                                          int32_t /*blocks*/, int32_t /*tail*/) {
    asm volatile(
        "subs   r0, r0, #1\n\t"
        "push   {r0-r12, lr}\n"
        "40:\n\t"  // a group of five positions
        "ldr    r4, [sp, #0]\n\t"
        "ldr    r5, [sp, #4]\n\t"
        "ldr    r6, [sp, #56]\n\t"
        "str    r6, [sp, #48]\n\t"
        "movs   r0, #0\n\t"
        "movs   r1, #0\n\t"
        "movs   r2, #0\n\t"
        "movs   r3, #0\n\t"
        "mov    lr, r0\n"
        "41:\n\t"  // a row
        "ldr    r10, [r4, #1]\n\t"
        "uxtb16 r9, r10\n\t"  // G_q
        "uxtb16 r10, r10, ror #8\n\t"  // G_{q+1}
        "ldr    r6, [sp, #64]\n"
        "42:\n\t"  // a block: G_q in r9, G_{q+1} in r10
        "ldr    r7, [r5], #4\n\t"
        "uxtb16 r8, r7, ror #8\n\t"
        "uxtb16 r7, r7\n\t"
        "ssub16 r9, r9, r7\n\t"
        "smlad  r0, r9, r9, r0\n\t"
        EVOREG_SWEEP_SQ_("r0", "r10", "r8", "smlad")
        "ssub16 r10, r10, r7\n\t"
        "smlad  r1, r10, r10, r1\n\t"
        "ldr    r11, [r4, #3]\n\t"
        "uxtb16 r9, r11\n\t"  // G_{q+2}
        "uxtb16 r11, r11, ror #8\n\t"  // G_{q+3}
        EVOREG_SWEEP_SQ_("r1", "r9", "r8", "smlad")
        "ssub16 r9, r9, r7\n\t"
        "smlad  r2, r9, r9, r2\n\t"
        EVOREG_SWEEP_SQ_("r2", "r11", "r8", "smlad")
        "ssub16 r11, r11, r7\n\t"
        "smlad  r3, r11, r11, r3\n\t"
        "ldr    r9, [r4, #4]!\n\t"
        "uxtb16 r9, r9, ror #8\n\t"  // G_{q+4}: the next G_q
        EVOREG_SWEEP_SQ_("r3", "r9", "r8", "smlad")
        EVOREG_SWEEP_SQ_("lr", "r9", "r7", "smlad")
        "ldr    r10, [r4, #1]\n\t"
        "uxtb16 r10, r10, ror #8\n\t"  // G_{q+5}: the next G_{q+1}
        EVOREG_SWEEP_SQ_("lr", "r10", "r8", "smlad")
        "subs   r6, r6, #1\n\t"
        "bne    42b\n\t"
        "ldr    r6, [sp, #68]\n\t"
        "tbb    [pc, r6]\n"
        "43:\n\t"
        ".byte  (47f - 43b) / 2, (44f - 43b) / 2, (45f - 43b) / 2, (46f - 43b) / 2\n"
        "44:\n\t"  // one pixel, t0 in both halves
        "ldrb   r7, [r5], #1\n\t"
        "orr    r7, r7, r7, lsl #16\n\t"
        EVOREG_SWEEP_SQ_("r0", "r9", "r7", "smlabb")
        "smlatt r2, r12, r12, r2\n\t"
        EVOREG_SWEEP_SQ_("r1", "r10", "r7", "smlabb")
        "smlatt r3, r12, r12, r3\n\t"
        "ldr    r11, [r4, #2]\n\t"
        "uxtb16 r11, r11, ror #8\n\t"  // G_{q+2}
        EVOREG_SWEEP_SQ_("lr", "r11", "r7", "smlatt")
        "b      47f\n"
        "45:\n\t"  // two pixels, t0 and t1 (each in both halves)
        "ldrb   r7, [r5], #1\n\t"
        "ldrb   r8, [r5], #1\n\t"
        "orr    r7, r7, r7, lsl #16\n\t"
        "orr    r8, r8, r8, lsl #16\n\t"
        EVOREG_SWEEP_SQ_("r0", "r9", "r7", "smlabb")
        "smlatt r2, r12, r12, r2\n\t"
        EVOREG_SWEEP_SQ_("r1", "r10", "r7", "smlabb")
        "smlatt r3, r12, r12, r3\n\t"
        EVOREG_SWEEP_SQ_("r0", "r10", "r8", "smlabb")
        "smlatt r2, r12, r12, r2\n\t"
        "ldr    r11, [r4, #3]\n\t"
        "uxtb16 r9, r11\n\t"  // G_{q+2}
        "uxtb16 r11, r11, ror #8\n\t"  // G_{q+3}
        EVOREG_SWEEP_SQ_("lr", "r9", "r7", "smlatt")
        EVOREG_SWEEP_SQ_("r1", "r9", "r8", "smlabb")
        "smlatt r3, r12, r12, r3\n\t"
        EVOREG_SWEEP_SQ_("lr", "r11", "r8", "smlatt")
        "b      47f\n"
        "46:\n\t"  // three pixels: T0 = (t0, t2) as a block's, t1 in both halves
        "ldrb   r7, [r5], #1\n\t"
        "ldrb   r8, [r5], #1\n\t"
        "ldrb   r12, [r5], #1\n\t"
        "orr    r7, r7, r12, lsl #16\n\t"
        "orr    r8, r8, r8, lsl #16\n\t"
        EVOREG_SWEEP_SQ_("r0", "r9", "r7", "smlad")
        EVOREG_SWEEP_SQ_("r1", "r10", "r7", "smlad")
        EVOREG_SWEEP_SQ_("r0", "r10", "r8", "smlabb")
        "smlatt r2, r12, r12, r2\n\t"
        "ldr    r11, [r4, #3]\n\t"
        "uxtb16 r9, r11\n\t"  // G_{q+2}
        "uxtb16 r11, r11, ror #8\n\t"  // G_{q+3}
        EVOREG_SWEEP_SQ_("r2", "r9", "r7", "smlad")
        EVOREG_SWEEP_SQ_("r3", "r11", "r7", "smlad")
        EVOREG_SWEEP_SQ_("r1", "r9", "r8", "smlabb")
        "smlatt r3, r12, r12, r3\n\t"
        EVOREG_SWEEP_SQ_("lr", "r11", "r8", "smlatt")
        "ldr    r9, [r4, #4]\n\t"
        "uxtb16 r9, r9, ror #8\n\t"  // G_{q+4}
        EVOREG_SWEEP_SQ_("lr", "r9", "r7", "smlad")
        "47:\n\t"  // the next row
        "ldr    r6, [sp, #60]\n\t"
        "add    r4, r4, r6\n\t"
        "ldr    r6, [sp, #48]\n\t"
        "subs   r6, r6, #1\n\t"
        "str    r6, [sp, #48]\n\t"
        "bne    41b\n\t"
        "ldr    r6, [sp, #8]\n\t"
        "stmia  r6!, {r0-r3, lr}\n\t"
        "str    r6, [sp, #8]\n\t"
        "ldr    r6, [sp, #0]\n\t"
        "adds   r6, r6, #5\n\t"
        "str    r6, [sp, #0]\n\t"
        "ldr    r6, [sp, #12]\n\t"
        "subs   r6, r6, #1\n\t"
        "str    r6, [sp, #12]\n\t"
        "bne    40b\n\t"
        "add    sp, sp, #16\n\t"
        "pop    {r4-r12, pc}\n");
}

#undef EVOREG_SWEEP_SQ_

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

// The sweep's kernel: four consecutive positions at once, their sums in
// r8-r11 over every row. A template pixel t[i] meets scene pixels a[i] ..
// a[i + 3] (positions 0..3), a window of four bytes in r4-r7 that each pixel
// moves on by one load into the register of the byte it drops; the pass of
// four pixels is unrolled so that the window's registers rotate back. A row
// enters the pass at slot (-w) & 3, both pointers moved back by as much,
// after three loads fill that slot's window; nothing beyond position 3's
// last pixel is read. 3.5 instructions a pixel comparison in the pass.
//   r0 the scene, r1 the template, r2 t[i], r3 scratch, r4-r7 the window,
//   r8-r11 the sums, r12 rows left, lr the template row's end.
// The frame: [sp] a of the next group, [sp, #4] t, [sp, #8] acc, [sp, #12]
// groups left, then r8-r11, r4-r7, lr, then the stack arguments [sp, #52]
// h, [sp, #56] a_step = a_stride - w, [sp, #60] w (>= 4), [sp, #64] the
// entry slot (-w) & 3.
#define EVOREG_SWEEP_SQ_(ra, acc)     \
    "subs   r3, " ra ", r2\n\t"       \
    "muls   r3, r3, r3\n\t"           \
    "add    " acc ", r3\n\t"
#define EVOREG_SWEEP_SLOT_(k, k3, load, a0, a1, a2, a3)                                     \
    "ldrb   r2, [r1, #" #k "]\n\t"                                                          \
    "ldrb   " load ", [r0, #" #k3 "]\n\t"                                                   \
    EVOREG_SWEEP_SQ_(a0, "r8") EVOREG_SWEEP_SQ_(a1, "r9") EVOREG_SWEEP_SQ_(a2, "r10")     \
    EVOREG_SWEEP_SQ_(a3, "r11")
__attribute__((naked, noinline, noclone)) void sweep_thumb(const uint8_t * /*a*/, const uint8_t * /*t*/,
                                                            uint32_t * /*acc*/, int32_t /*groups*/,
                                                            int32_t /*h*/, uint32_t /*a_step*/,
                                                            int32_t /*w*/, uint32_t /*entry*/) {
    asm volatile(
        ".syntax unified\n\t"
        "push   {r4-r7, lr}\n\t"
        "mov    r4, r8\n\t"
        "mov    r5, r9\n\t"
        "mov    r6, r10\n\t"
        "mov    r7, r11\n\t"
        "push   {r4-r7}\n\t"
        "push   {r0-r3}\n"
        "50:\n\t"  // a group of four positions
        "movs   r3, #0\n\t"
        "mov    r8, r3\n\t"
        "mov    r9, r3\n\t"
        "mov    r10, r3\n\t"
        "mov    r11, r3\n\t"
        "ldr    r3, [sp, #52]\n\t"
        "mov    r12, r3\n\t"
        "ldr    r0, [sp, #0]\n\t"
        "ldr    r1, [sp, #4]\n"
        "51:\n\t"  // a row
        "ldr    r3, [sp, #60]\n\t"
        "adds   r3, r1, r3\n\t"
        "mov    lr, r3\n\t"
        "ldr    r3, [sp, #64]\n\t"
        "subs   r0, r0, r3\n\t"
        "subs   r1, r1, r3\n\t"
        "lsls   r3, r3, #3\n\t"
        "add    pc, r3\n\t"  // to 52f + 8 * entry (PC reads 4 ahead)
        "nop\n"
        "52:\n\t"  // the window of each slot, then into the pass
        "ldrb   r4, [r0, #0]\n\t"
        "ldrb   r5, [r0, #1]\n\t"
        "ldrb   r6, [r0, #2]\n\t"
        "b      53f\n\t"
        "ldrb   r5, [r0, #1]\n\t"
        "ldrb   r6, [r0, #2]\n\t"
        "ldrb   r7, [r0, #3]\n\t"
        "b      54f\n\t"
        "ldrb   r6, [r0, #2]\n\t"
        "ldrb   r7, [r0, #3]\n\t"
        "ldrb   r4, [r0, #4]\n\t"
        "b      55f\n\t"
        "ldrb   r7, [r0, #3]\n\t"
        "ldrb   r4, [r0, #4]\n\t"
        "ldrb   r5, [r0, #5]\n\t"
        "b      56f\n"
        "53:\n\t" EVOREG_SWEEP_SLOT_(0, 3, "r7", "r4", "r5", "r6", "r7")
        "54:\n\t" EVOREG_SWEEP_SLOT_(1, 4, "r4", "r5", "r6", "r7", "r4")
        "55:\n\t" EVOREG_SWEEP_SLOT_(2, 5, "r5", "r6", "r7", "r4", "r5")
        "56:\n\t" EVOREG_SWEEP_SLOT_(3, 6, "r6", "r7", "r4", "r5", "r6")
        "adds   r0, #4\n\t"
        "adds   r1, #4\n\t"
        "cmp    r1, lr\n\t"
        "bne    53b\n\t"
        "ldr    r3, [sp, #56]\n\t"
        "adds   r0, r0, r3\n\t"
        "mov    r3, r12\n\t"
        "subs   r3, #1\n\t"
        "mov    r12, r3\n\t"
        "bne    51b\n\t"
        "ldr    r3, [sp, #8]\n\t"
        "mov    r2, r8\n\t"
        "str    r2, [r3, #0]\n\t"
        "mov    r2, r9\n\t"
        "str    r2, [r3, #4]\n\t"
        "mov    r2, r10\n\t"
        "str    r2, [r3, #8]\n\t"
        "mov    r2, r11\n\t"
        "str    r2, [r3, #12]\n\t"
        "adds   r3, #16\n\t"
        "str    r3, [sp, #8]\n\t"
        "ldr    r3, [sp, #0]\n\t"
        "adds   r3, #4\n\t"
        "str    r3, [sp, #0]\n\t"
        "ldr    r3, [sp, #12]\n\t"
        "subs   r3, #1\n\t"
        "str    r3, [sp, #12]\n\t"
        "beq    57f\n\t"
        "b      50b\n"  // beyond a conditional branch's reach
        "57:\n\t"
        "add    sp, #16\n\t"
        "pop    {r4-r7}\n\t"
        "mov    r8, r4\n\t"
        "mov    r9, r5\n\t"
        "mov    r10, r6\n\t"
        "mov    r11, r7\n\t"
        "pop    {r4-r7, pc}\n\t"
        ".if (53b - 52b) != 32\n\t"
        ".error \"evoreg ssd_sweep: a window is not 8 bytes\"\n\t"
        ".endif\n");
}

#undef EVOREG_SWEEP_SLOT_
#undef EVOREG_SWEEP_SQ_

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
