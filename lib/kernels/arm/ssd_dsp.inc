// The SSD kernels on Cortex-M4/M7/M33 (the DSP extension): the row plans
// and the assembly of a rectangle and of a sweep.
// A part of ssd.cpp, included there inside namespace evoreg's anonymous
// namespace when EVOREG_SSD_DSP_ is defined; not a header of its own.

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
