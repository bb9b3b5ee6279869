// The SSD kernels on the other Cortex-M cores (M0/M0+/M3, Thumb-1): the
// assembly byte loop of a rectangle, and the sweep by a window of scene bytes.
// A part of ssd.cpp, included there inside namespace evoreg's anonymous
// namespace when EVOREG_SSD_THUMB_ is defined; not a header of its own.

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
