// The resampler's row kernel on the other Cortex-M cores (M0/M0+/M3,
// Thumb-1): the assembly loop of the direct sum.
// A part of resample.cpp, included there inside namespace evoreg's anonymous
// namespace when EVOREG_RESAMPLE_THUMB_ is defined; not a header of its own.

// The pixels of taps [taps, end) of step 1 (end > taps) in Thumb-1: a
// pixel's four bytes by LDRB, each row's pair of columns as
// p0 * 256 + (p1 - p0) * f, the rows as top * 256 + (bottom - top) * wy1
// with 2^15 added as 128 to top: 28 instructions a pixel.
//   r0 row 0, r1 row 1, r2 taps, r3 out, r4-r7 scratch, r8 wy1, r9 end.
__attribute__((naked, noinline, noclone)) void row_thumb(const uint8_t * /*r0*/, const uint8_t * /*r1*/,
                                                          uint32_t /*wy1*/, uint8_t * /*out*/,
                                                          const Tap * /*taps*/, const Tap * /*end*/) {
    asm volatile(
        ".syntax unified\n\t"  // GCC passes Thumb-1 inline asm as divided syntax
        "push   {r4-r7, lr}\n\t"
        "mov    r4, r8\n\t"
        "mov    r5, r9\n\t"
        "push   {r4, r5}\n\t"
        "mov    r8, r2\n\t"
        "ldr    r2, [sp, #28]\n\t"
        "ldr    r4, [sp, #32]\n\t"
        "mov    r9, r4\n"
        "1:\n\t"
        "ldm    r2!, {r4}\n\t"
        "uxth   r5, r4\n\t"
        "lsrs   r4, r4, #24\n\t"    // f
        "ldrb   r6, [r0, r5]\n\t"
        "adds   r5, r5, #1\n\t"
        "ldrb   r7, [r0, r5]\n\t"
        "subs   r7, r7, r6\n\t"
        "muls   r7, r4, r7\n\t"
        "lsls   r6, r6, #8\n\t"
        "adds   r6, r6, r7\n\t"     // top
        "ldrb   r7, [r1, r5]\n\t"
        "subs   r5, r5, #1\n\t"
        "ldrb   r5, [r1, r5]\n\t"
        "subs   r7, r7, r5\n\t"
        "muls   r7, r4, r7\n\t"
        "lsls   r5, r5, #8\n\t"
        "adds   r5, r5, r7\n\t"     // bottom
        "subs   r5, r5, r6\n\t"
        "mov    r4, r8\n\t"
        "muls   r5, r4, r5\n\t"
        "adds   r6, r6, #128\n\t"
        "lsls   r6, r6, #8\n\t"
        "adds   r6, r6, r5\n\t"
        "lsrs   r6, r6, #16\n\t"
        "strb   r6, [r3]\n\t"
        "adds   r3, r3, #1\n\t"
        "cmp    r2, r9\n\t"
        "bne    1b\n\t"
        "pop    {r4, r5}\n\t"
        "mov    r8, r4\n\t"
        "mov    r9, r5\n\t"
        "pop    {r4-r7, pc}\n");
}
