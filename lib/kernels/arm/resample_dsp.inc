// The resampler's row kernels on Cortex-M4/M7/M33 (the DSP extension): the
// tile's table and the SMLAD/SMUAD assembly.
// A part of resample.cpp, included there inside namespace evoreg's anonymous
// namespace when EVOREG_RESAMPLE_DSP_ is defined; not a header of its own.

// The pixels of taps of step 1 (LDRH reads columns a, a + 1, unaligned,
// which Cortex-M4 allows). A pixel, f its column weight in 1/256 and
// WY = wy0 | wy1 << 16:
//   x = r0[a] | r0[a + 1] << 8 | r1[a] << 16 | r1[a + 1] << 24   (LDRH, LDRH, PKHBT)
//   va = UXTB16(x) . WY, vb = UXTB16(x, ror 8) . WY   (the columns blended, <= 65280)
//   pixel = (va * (256 - f) + vb * f + 2^15) >> 16   (below 2^24: bits 16-23)
// and four pixels' sums make one word by PKHTB (pixels 0 and 2, 1 and 3)
// and ORR. No sum comes near SMLAD's overflow (nor sets the Q flag).

// A tile's table, made once for all its rows: per group of four pixels
// eight words, each pixel's source offset a and packed weights
// (256 - f) | f << 16, pixels in the order 0, 2, 1, 3. With the table the
// blends are biased by -2^15 (va - 2^15 fits a signed halfword, as SMLAD's
// operands are), the pair (va, vb) packed by PKHBT and weighted by one
// SMLAD, whose accumulator 2^15 * 256 + 2^15 undoes the bias and rounds.
constexpr int32_t kTableSlot[4] = {0, 4, 2, 6};

// A tile's job, for its n pixels of step 1: the rows' walk (an AxisTaps,
// its words in a known order), the source, the destination, the table (the
// end of its whole groups, the pixels after them: 0..3, their slots in
// order) and the kernel's two constants. The field order is the
// assembly's.
struct TileJob {
    TileJob(const ImageView &s, uint8_t *o, size_t o_stride, int32_t h, const uint32_t *t, int32_t n)
        : walk(s.height, h), src(s.pixels), stride(uint32_t(s.stride)), out(o),
          out_stride(uint32_t(o_stride)), rows(h), table(t), end(t + 8 * (n >> 2)), tail(n & 3),
          minus_half(0xFFFF8000u), bias((1u << 23) + (1u << 15)) {}

    AxisTaps walk;               // 0..24: q, r, dq, dr, den, last, src_len
    const uint8_t *src;          // 28
    uint32_t stride;             // 32
    uint8_t *out;                // 36: the current row's first pixel
    uint32_t out_stride;         // 40
    int32_t rows;                // 44: rows left, >= 1
    const uint32_t *table, *end; // 48, 52
    int32_t tail;                // 56
    uint32_t minus_half, bias;   // 60, 64: -2^15, 2^23 + 2^15
};
static_assert(AxisTaps::words_in_order() && offsetof(TileJob, src) == 28 &&
                  offsetof(TileJob, out) == 36 && offsetof(TileJob, table) == 48 &&
                  offsetof(TileJob, minus_half) == 60,
              "the assembly's offsets");

// One pixel of offset `o` and weights `w`, its sum left in w.
//   r0 row 0, r1 row 1, r2 WY, r5 -2^15, r6 2^23 + 2^15, r11 r12 scratch.
#define EVOREG_TABLE_PIXEL_(o, w)            \
    "ldrh   r11, [r0, " o "]\n\t"            \
    "ldrh   r12, [r1, " o "]\n\t"            \
    "pkhbt  r11, r11, r12, lsl #16\n\t"      \
    "uxtb16 r12, r11\n\t"                    \
    "uxtb16 r11, r11, ror #8\n\t"            \
    "smlad  r12, r12, r2, r5\n\t"            \
    "smlad  r11, r11, r2, r5\n\t"            \
    "pkhbt  r12, r12, r11, lsl #16\n\t"      \
    "smlad  " w ", r12, " w ", r6\n\t"
// A group of four pixels from the table at r4, packed into lr; r7-r10
// scratch.
#define EVOREG_TABLE_GROUP_                  \
    "ldmia  r4!, {r7-r10}\n\t"               \
    EVOREG_TABLE_PIXEL_("r7", "r8")          \
    EVOREG_TABLE_PIXEL_("r9", "r10")         \
    "pkhtb  lr, r10, r8, asr #16\n\t"        \
    "ldmia  r4!, {r7-r10}\n\t"               \
    EVOREG_TABLE_PIXEL_("r7", "r8")          \
    EVOREG_TABLE_PIXEL_("r9", "r10")         \
    "pkhtb  r8, r10, r8, asr #16\n\t"        \
    "orr    lr, lr, r8, lsl #8\n\t"

// The job's rows, each from the two source rows the walk gives (the last
// source row twice, its weight then 0) weighted 256 - wy1, wy1: 45
// instructions for four pixels, 14 a tail pixel, 42 a row besides. The
// frame: [sp] the table's end, [sp, #4] the tail, [sp, #8] the job.
__attribute__((naked, noinline, noclone)) void tile_dsp(TileJob * /*job*/) {
    asm volatile(
        "push   {r4-r11, lr}\n\t"
        "sub    sp, sp, #16\n\t"
        "ldrd   r4, r5, [r0, #52]\n\t"
        "strd   r4, r5, [sp]\n\t"
        "str    r0, [sp, #8]\n"
        "50:\n\t"  // a row: its position uq = clamp(q - 128, 0, last), then the walk's step
        "ldr    lr, [sp, #8]\n\t"
        "ldmia  lr, {r4-r10}\n\t"  // q, r, dq, dr, den, last, src_len
        "subs   r11, r4, #128\n\t"
        "it     lo\n\t"
        "movlo  r11, #0\n\t"
        "cmp    r11, r9\n\t"
        "it     hi\n\t"
        "movhi  r11, r9\n\t"
        "add    r4, r4, r6\n\t"
        "add    r5, r5, r7\n\t"
        "cmp    r5, r8\n\t"
        "itt    hs\n\t"
        "subhs  r5, r5, r8\n\t"
        "addhs  r4, r4, #1\n\t"
        "stmia  lr, {r4, r5}\n\t"
        "ldrd   r0, r1, [lr, #28]\n\t"  // src, stride
        "lsr    r4, r11, #8\n\t"
        "mla    r0, r4, r1, r0\n\t"     // row i0
        "adds   r4, r4, #1\n\t"
        "cmp    r4, r10\n\t"
        "ite    lo\n\t"
        "addlo  r1, r0, r1\n\t"         // row i0 + 1
        "movhs  r1, r0\n\t"
        "uxtb   r2, r11\n\t"
        "rsb    r7, r2, #256\n\t"
        "orr    r2, r7, r2, lsl #16\n\t"  // WY
        "ldr    r3, [lr, #36]\n\t"
        "ldr    r4, [lr, #48]\n\t"
        "ldrd   r5, r6, [lr, #60]\n\t"
        "ldr    r7, [sp]\n\t"
        "cmp    r4, r7\n\t"
        "beq    52f\n"
        "51:\n\t" EVOREG_TABLE_GROUP_
        "str    lr, [r3], #4\n\t"
        "ldr    r7, [sp]\n\t"
        "cmp    r4, r7\n\t"
        "bne    51b\n"
        "52:\n\t"  // the tail's pixels one by one, their slots in order
        "ldr    r9, [sp, #4]\n\t"
        "cmp    r9, #0\n\t"
        "beq    53f\n"
        "54:\n\t"
        "ldrd   r7, r8, [r4], #8\n\t" EVOREG_TABLE_PIXEL_("r7", "r8")
        "lsr    r8, r8, #16\n\t"
        "strb   r8, [r3], #1\n\t"
        "subs   r9, r9, #1\n\t"
        "bne    54b\n"
        "53:\n\t"  // the next row
        "ldr    lr, [sp, #8]\n\t"
        "ldrd   r3, r4, [lr, #36]\n\t"
        "ldr    r5, [lr, #44]\n\t"
        "add    r3, r3, r4\n\t"
        "str    r3, [lr, #36]\n\t"
        "subs   r5, r5, #1\n\t"
        "str    r5, [lr, #44]\n\t"
        "bne    50b\n\t"
        "add    sp, sp, #16\n\t"
        "pop    {r4-r11, pc}\n");
}
#undef EVOREG_TABLE_GROUP_
#undef EVOREG_TABLE_PIXEL_

// A streamed row's pixels straight from its column taps (each read as the
// word i0 | step << 16 | f << 24): the blends unbiased (SMUAD), the columns
// as va * 256 + (vb - va) * f by one MLA, 2^15 added with va * 256. 55
// instructions for four pixels, then single pixels.
//   r0 row 0, r1 row 1, r2 WY, r3 out, r4 taps, r5 2^15, r6 the taps' end
//   of whole groups, r7 their end, r8-r11 taps then sums, r12 lr scratch.
#define EVOREG_TAP_PIXEL_(t)                 \
    "uxth   r12, " t "\n\t"                  \
    "ldrh   lr, [r1, r12]\n\t"               \
    "ldrh   r12, [r0, r12]\n\t"              \
    "pkhbt  r12, r12, lr, lsl #16\n\t"       \
    "uxtb16 lr, r12\n\t"                     \
    "uxtb16 r12, r12, ror #8\n\t"            \
    "smuad  lr, lr, r2\n\t"                  \
    "smuad  r12, r12, r2\n\t"                \
    "sub    r12, r12, lr\n\t"                \
    "add    lr, r5, lr, lsl #8\n\t"          \
    "lsr    " t ", " t ", #24\n\t"           \
    "mla    " t ", r12, " t ", lr\n\t"
__attribute__((naked, noinline, noclone)) void row_taps_dsp(const uint8_t * /*r0*/, const uint8_t * /*r1*/,
                                                             uint32_t /*wy1*/, uint8_t * /*out*/,
                                                             const Tap * /*taps*/, int32_t /*n*/) {
    asm volatile(
        "push   {r4-r11, lr}\n\t"
        "ldrd   r4, r7, [sp, #36]\n\t"    // taps, n
        "rsb    r5, r2, #256\n\t"
        "orr    r2, r5, r2, lsl #16\n\t"  // WY
        "mov    r5, #0x8000\n\t"
        "bic    r6, r7, #3\n\t"
        "add    r6, r4, r6, lsl #2\n\t"
        "add    r7, r4, r7, lsl #2\n\t"
        "cmp    r4, r6\n\t"
        "beq    62f\n"
        "61:\n\t"
        "ldmia  r4!, {r8-r11}\n\t"
        EVOREG_TAP_PIXEL_("r8") EVOREG_TAP_PIXEL_("r10")
        "pkhtb  r8, r10, r8, asr #16\n\t"
        EVOREG_TAP_PIXEL_("r9") EVOREG_TAP_PIXEL_("r11")
        "pkhtb  r9, r11, r9, asr #16\n\t"
        "orr    r8, r8, r9, lsl #8\n\t"
        "str    r8, [r3], #4\n\t"
        "cmp    r4, r6\n\t"
        "bne    61b\n"
        "62:\n\t"
        "cmp    r4, r7\n\t"
        "beq    64f\n"
        "63:\n\t"
        "ldr    r8, [r4], #4\n\t" EVOREG_TAP_PIXEL_("r8")
        "lsr    r8, r8, #16\n\t"
        "strb   r8, [r3], #1\n\t"
        "cmp    r4, r7\n\t"
        "bne    63b\n"
        "64:\n\t"
        "pop    {r4-r11, pc}\n");
}
#undef EVOREG_TAP_PIXEL_

static_assert(sizeof(Tap) == 4 && offsetof(Tap, i0) == 0 && offsetof(Tap, step) == 2 &&
                  offsetof(Tap, frac) == 3,
              "the assembly reads a tap as one little-endian word");
