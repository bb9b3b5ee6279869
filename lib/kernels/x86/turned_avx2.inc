// The turned resample's interior run on x86-64 CPUs with AVX2, chosen at run
// time (the library is built for the baseline x86-64): eight pixels at
// once, each pixel's two source rows' pairs of columns fetched by a gather
// of four bytes. The same integers as interior_samples()' loop: the walks'
// positions in 64 bits, then each pixel's taps, its blends
// 256 p + f (q - p) and its rounding (<= 2^24: no lane overflows).
// A part of turned.cpp, included there inside namespace evoreg's anonymous
// namespace when EVOREG_TURNED_AVX2_ is defined (after <immintrin.h>); not
// a header of its own.

// Whether this CPU runs the AVX2 code: the compiler runtime's record of the
// CPU (made before main()), a load and a test, no state of ours.
inline bool cpu_has_avx2() { return __builtin_cpu_supports("avx2") != 0; }

// The high halves of four 64-bit lanes of a and four of b, as eight 32-bit
// lanes in order.
__attribute__((target("avx2"))) inline __m256i high_halves(__m256i a, __m256i b) {
    const __m256i pick = _mm256_setr_epi32(1, 3, 5, 7, 0, 0, 0, 0);
    const __m128i lo = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(a, pick));
    const __m128i hi = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(b, pick));
    return _mm256_inserti128_si256(_mm256_castsi128_si256(lo), hi, 1);
}

// The eight 32-bit lanes' sum.
__attribute__((target("avx2"))) inline uint32_t lanes_total(__m256i v) {
    __m128i h = _mm_add_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
    h = _mm_add_epi32(h, _mm_shuffle_epi32(h, 0x4E));
    h = _mm_add_epi32(h, _mm_shuffle_epi32(h, 0xB1));
    return uint32_t(_mm_cvtsi128_si32(h));
}

// Samples the first pixels of an interior run of count, eight at a time
// (the last group's lanes past the run neither read nor written), from
// positions x, y stepping dx, dy (interior_samples()'s walk), adding their
// sum and sum of squares to *sum and *squares; returns how many it wrote,
// leaving the rest to the scalar loop.
// A gather reads four bytes from each tap's first column, two past the
// pair it uses: so a group is taken only where those stay inside the
// template's rows, the bottom taps above its last row or two columns or
// more from its right end (the taps' rows and columns are monotone along
// the run, so the group's first and last pixels bound them).
__attribute__((target("avx2"))) int32_t interior_samples_avx2(const ImageView &tmpl, int64_t x, int64_t y,
                                                              int64_t dx, int64_t dy, uint8_t *out,
                                                              int32_t count, uint32_t *sum,
                                                              uint32_t *squares) {
    const int32_t m = tmpl.width, mh = tmpl.height;
    // The gathers' offsets are 32-bit.
    if (uint64_t(tmpl.stride) * uint64_t(mh) >= (uint64_t(1) << 31)) return 0;
    const uint8_t *base = tmpl.pixels;
    const int32_t stride = int32_t(tmpl.stride);
    const __m256i step4x = _mm256_set1_epi64x(4 * dx), step4y = _mm256_set1_epi64x(4 * dy);
    __m256i xa = _mm256_setr_epi64x(x, x + dx, x + 2 * dx, x + 3 * dx), xb = _mm256_add_epi64(xa, step4x);
    __m256i ya = _mm256_setr_epi64x(y, y + dy, y + 2 * dy, y + 3 * dy), yb = _mm256_add_epi64(ya, step4y);
    const __m256i step8x = _mm256_add_epi64(step4x, step4x), step8y = _mm256_add_epi64(step4y, step4y);
    const __m256i bytes = _mm256_set1_epi32(255), half = _mm256_set1_epi32(1 << 15);
    const __m256i rows = _mm256_set1_epi32(stride);
    const __m256i first_byte = _mm256_setr_epi8(0, 4, 8, 12, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1,
                                                0, 4, 8, 12, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1);
    // The rows then columns of pixels i and j's taps within the reach.
    const auto safe = [&](int64_t i, int64_t j) {
        const int64_t ri = (y + i * dy) >> 40, rj = (y + j * dy) >> 40;
        const int64_t ci = (x + i * dx) >> 40, cj = (x + j * dx) >> 40;
        return (ri + 2 < mh && rj + 2 < mh) || (ci + 3 < m && cj + 3 < m);
    };
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), zero = _mm256_setzero_si256();
    int32_t done = 0;
    __m256i sums = zero, sq = zero;  // below 2^29 a lane
    while (done < count) {
        const int32_t live = count - done < 8 ? count - done : 8;
        if (!safe(done, done + live - 1)) break;
        // A lane past the run gathers nothing: its pixel is 0, its sums too.
        const __m256i on = _mm256_cmpgt_epi32(_mm256_set1_epi32(live), lane);
        const __m256i ux = high_halves(xa, xb), uy = high_halves(ya, yb);
        const __m256i fx = _mm256_and_si256(ux, bytes), fy = _mm256_and_si256(uy, bytes);
        const __m256i at = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_srli_epi32(uy, 8), rows),
                                            _mm256_srli_epi32(ux, 8));
        const __m256i r0 = _mm256_mask_i32gather_epi32(zero, reinterpret_cast<const int *>(base), at, on, 1);
        const __m256i r1 = _mm256_mask_i32gather_epi32(zero, reinterpret_cast<const int *>(base + stride), at, on, 1);
        const __m256i p0 = _mm256_and_si256(r0, bytes), q0 = _mm256_and_si256(_mm256_srli_epi32(r0, 8), bytes);
        const __m256i p1 = _mm256_and_si256(r1, bytes), q1 = _mm256_and_si256(_mm256_srli_epi32(r1, 8), bytes);
        const __m256i top = _mm256_add_epi32(_mm256_slli_epi32(p0, 8), _mm256_mullo_epi32(fx, _mm256_sub_epi32(q0, p0)));
        const __m256i bottom =
            _mm256_add_epi32(_mm256_slli_epi32(p1, 8), _mm256_mullo_epi32(fx, _mm256_sub_epi32(q1, p1)));
        const __m256i v = _mm256_srli_epi32(
            _mm256_add_epi32(_mm256_add_epi32(_mm256_slli_epi32(top, 8), _mm256_mullo_epi32(fy, _mm256_sub_epi32(bottom, top))),
                             half),
            16);
        sums = _mm256_add_epi32(sums, v), sq = _mm256_add_epi32(sq, _mm256_mullo_epi32(v, v));
        const __m256i packed = _mm256_shuffle_epi8(v, first_byte);
        const uint64_t eight = uint64_t(uint32_t(_mm_cvtsi128_si32(_mm256_castsi256_si128(packed)))) |
                               uint64_t(uint32_t(_mm_cvtsi128_si32(_mm256_extracti128_si256(packed, 1)))) << 32;
        if (live == 8)
            __builtin_memcpy(out + done, &eight, 8);
        else
            for (int32_t k = 0; k < live; ++k) out[done + k] = uint8_t(eight >> (8 * k));
        done += live;
        xa = _mm256_add_epi64(xa, step8x), xb = _mm256_add_epi64(xb, step8x);
        ya = _mm256_add_epi64(ya, step8y), yb = _mm256_add_epi64(yb, step8y);
    }
    *sum += lanes_total(sums), *squares += lanes_total(sq);
    return done;
}
