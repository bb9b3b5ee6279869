// A turned footprint's span sums on x86-64 (SSE2, which every x86-64 CPU
// has): sixteen pixels at once, and a span's last few as sixteen with the
// lanes past its end cleared where sixteen bytes may be read there, where
// the compiler's loop left them to one pixel at a time (at the pyramid's
// coarse levels most spans are shorter than sixteen). The same sums as
// add_span()'s loop: integers, added in 32-bit lanes and 64-bit ones.
// A part of turned.cpp, included there inside namespace evoreg's anonymous
// namespace when EVOREG_TURNED_SSE2_ is defined (after <emmintrin.h>); not
// a header of its own.

// The two 64-bit lanes' sum, and the four 32-bit lanes' in 64 bits (each
// lane below 2^32, their sum not: a footprint of 66,000 pixels of 255
// between two flushes fills 2^32 with its squares).
inline uint64_t lanes64(__m128i v) {
    return uint64_t(_mm_cvtsi128_si64(v)) + uint64_t(_mm_cvtsi128_si64(_mm_unpackhi_epi64(v, v)));
}
inline uint64_t lanes32(__m128i v) {
    const __m128i zero = _mm_setzero_si128();
    return lanes64(_mm_add_epi64(_mm_unpacklo_epi32(v, zero), _mm_unpackhi_epi32(v, zero)));
}

// A block of sixteen scene pixels va (the lanes that do not count cleared)
// against the template's, unpacked to 16 bits (t0, t1): the SSD's squares
// added to ssd, and with kMoments the scene's sum (64-bit lanes) and its
// squares to sa and saa.
template <bool kMoments>
__attribute__((always_inline)) inline void add_scene_block(__m128i va, __m128i t0, __m128i t1, __m128i &ssd,
                                                           __m128i &sa, __m128i &saa) {
    const __m128i zero = _mm_setzero_si128();
    const __m128i a0 = _mm_unpacklo_epi8(va, zero), a1 = _mm_unpackhi_epi8(va, zero);
    const __m128i d0 = _mm_sub_epi16(a0, t0), d1 = _mm_sub_epi16(a1, t1);
    ssd = _mm_add_epi32(ssd, _mm_add_epi32(_mm_madd_epi16(d0, d0), _mm_madd_epi16(d1, d1)));
    if constexpr (kMoments) {
        sa = _mm_add_epi64(sa, _mm_sad_epu8(va, zero));
        saa = _mm_add_epi32(saa, _mm_add_epi32(_mm_madd_epi16(a0, a0), _mm_madd_epi16(a1, a1)));
    }
}

// The vectors' sums over a footprint's spans, added to the footprint's
// sums once at its end (flush()) rather than once a span: the SSD's and
// squares' 32-bit lanes gain at most 4 x 255^2 a block of sixteen, so they
// are emptied every kBlocks blocks, below 2^32; the sums' 64-bit lanes
// (_mm_sad_epu8()'s) cannot fill.
struct SpanLanes {
    static constexpr uint32_t kBlocks = 16000;
    __m128i ssd = _mm_setzero_si128(), sa = _mm_setzero_si128(), saa = _mm_setzero_si128();
    __m128i st = _mm_setzero_si128(), stt = _mm_setzero_si128(), n = _mm_setzero_si128();
    uint32_t blocks = 0;

    void flush(FootprintSums &s) {
        s.ssd += lanes32(ssd), s.sa += lanes64(sa), s.saa += lanes32(saa);
        s.st += lanes64(st), s.stt += lanes32(stt), s.n_in += lanes64(n);
        *this = SpanLanes();
    }
};

// add_span()'s sums of len pixels, `room` bytes readable from a, t (and m)
// on, into the lanes (the template's count of an unmasked span and the
// few pixels the vectors leave, add_span()'s, into s). Returns false, adding nothing,
// where the vectors would leave more than the loop does (a span too short
// to fill a vector and no room to read one).
template <bool kMoments, bool kMasked, bool kTemplate>
bool add_span_sse2(SpanLanes &lanes, FootprintSums &s, const uint8_t *a, const uint8_t *t, const uint8_t *m,
                   int32_t len, int64_t room) {
    const int32_t whole = len & ~15, rest = len - whole;
    const bool tail = rest != 0 && int64_t(whole) + 16 <= room;
    if (whole == 0 && !tail) return false;
    if (lanes.blocks + uint32_t(len / 16 + 1) > SpanLanes::kBlocks) lanes.flush(s);
    lanes.blocks += uint32_t(len / 16 + 1);
    const __m128i zero = _mm_setzero_si128();
    __m128i ssd = lanes.ssd, sa = lanes.sa, saa = lanes.saa, st = lanes.st, stt = lanes.stt, n = lanes.n;
    const auto block = [&](int32_t i, __m128i live) {
        __m128i va = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i *>(a + i)), live);
        const __m128i vt = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i *>(t + i)), live);
        if constexpr (kMasked) {
            const __m128i vm = _mm_loadu_si128(reinterpret_cast<const __m128i *>(m + i));
            const __m128i counts = _mm_andnot_si128(_mm_cmpeq_epi8(vm, zero), live);
            va = _mm_and_si128(va, counts);
            if constexpr (kTemplate) n = _mm_add_epi64(n, _mm_sad_epu8(_mm_and_si128(counts, _mm_set1_epi8(1)), zero));
        }
        const __m128i t0 = _mm_unpacklo_epi8(vt, zero), t1 = _mm_unpackhi_epi8(vt, zero);
        add_scene_block<kMoments>(va, t0, t1, ssd, sa, saa);
        if constexpr (kTemplate && kMoments) {
            st = _mm_add_epi64(st, _mm_sad_epu8(vt, zero));
            stt = _mm_add_epi32(stt, _mm_add_epi32(_mm_madd_epi16(t0, t0), _mm_madd_epi16(t1, t1)));
        }
    };
    const __m128i all = _mm_set1_epi8(-1);
    for (int32_t i = 0; i < whole; i += 16) block(i, all);
    int32_t done = whole;
    if (tail) {
        const __m128i lane = _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        block(whole, _mm_cmpgt_epi8(_mm_set1_epi8(char(rest)), lane));
        done = len;
    }
    lanes.ssd = ssd, lanes.sa = sa, lanes.saa = saa, lanes.st = st, lanes.stt = stt, lanes.n = n;
    // An unmasked span's count is its length; the pixels the vectors left,
    // add_span()'s.
    if constexpr (kTemplate && !kMasked) s.n_in += uint32_t(done);
    if (done < len) add_span<kMoments, kMasked, kTemplate>(s, a + done, t + done, m + done, len - done);
    return true;
}

// turned_sums_around()'s sums with every box inside the scene and no mask:
// a row's span in blocks of sixteen (its last block's lanes past the span
// cleared, as add_span_sse2()'s), each block of template pixels loaded once
// for the nine corners' scene pixels, which lie a pixel apart; a row that
// has no room for its last block at the bottom-right corner (the least of
// the nine: the scene's last row, the footprint's last) by add_span()'s
// loop. Each corner's SSD from its cross term, sum (a - t)^2 = sum a^2 -
// 2 sum a t + sum t^2, and the scene's moments of each row of three corners
// from its middle one's, the left's and right's spans a pixel either way
// (one pixel in and one out at each end): per block one product a corner
// and the moments once a row of corners, where each corner's own SSD and
// moments took three. The same sums exactly (integers).
template <bool kMoments>
void add_spans_around_sse2(FootprintSums sums[9], const ImageView &scene, const TurnedFootprint &f,
                           int32_t x, int32_t y) {
    const size_t w = size_t(f.box.w), area = w * size_t(f.box.h), stride = scene.stride;
    const __m128i zero = _mm_setzero_si128(), all = _mm_set1_epi8(-1);
    const __m128i lane = _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    // 32-bit lanes for the cross terms and squares (SpanLanes' bound),
    // 64-bit ones for the sums; the left and right corners' moments as the
    // middle's plus `shift`.
    __m128i cross[9], sa[3], saa[3], tt = zero;
    for (int32_t k = 0; k < 9; ++k) cross[k] = zero;
    for (int32_t r = 0; r < 3; ++r) sa[r] = saa[r] = zero;
    int64_t shift_a[9] = {}, shift_aa[9] = {};
    uint32_t blocks = 0;
    const auto flush = [&] {
        const uint64_t t2 = lanes32(tt);
        for (int32_t k = 0; k < 9; ++k) {
            const uint64_t a2 = lanes32(saa[k / 3]) + uint64_t(shift_aa[k]);
            sums[k].ssd += a2 - 2 * lanes32(cross[k]) + t2;
            if constexpr (kMoments) sums[k].sa += lanes64(sa[k / 3]) + uint64_t(shift_a[k]), sums[k].saa += a2;
            cross[k] = zero, shift_a[k] = shift_aa[k] = 0;
        }
        for (int32_t r = 0; r < 3; ++r) sa[r] = saa[r] = zero;
        tt = zero;
        blocks = 0;
    };
    for (int32_t j = 0; j < f.box.h; ++j) {
        const int32_t i0 = f.spans[j].i0, len = f.spans[j].i1 - i0;
        if (len <= 0) continue;
        const size_t at = size_t(j) * w + size_t(i0);
        const uint8_t *t = f.pixels + at;
        // Corner k's pixels at a + (k / 3) stride + k % 3.
        const uint8_t *a = scene.row(y + j - 1) + (x + i0 - 1);
        const int32_t far_x = x + i0 + 1, far_y = y + j + 1;
        int64_t room = (far_y + 1 < scene.height ? int64_t(stride) : 0) + scene.width - far_x;
        if (int64_t(2 * area - at) < room) room = int64_t(2 * area - at);
        if ((len & 15) != 0 && int64_t(len & ~15) + 16 > room) {
            for (int32_t k = 0; k < 9; ++k)
                add_span<kMoments, false, false>(sums[k], a + size_t(k / 3) * stride + size_t(k % 3), t, nullptr, len);
            continue;
        }
        if (blocks + uint32_t(len / 16 + 1) > SpanLanes::kBlocks) flush();
        blocks += uint32_t(len / 16 + 1);
        for (int32_t i = 0; i < len; i += 16) {
            const __m128i live = len - i >= 16 ? all : _mm_cmpgt_epi8(_mm_set1_epi8(char(len - i)), lane);
            const __m128i vt = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i *>(t + i)), live);
            const __m128i t0 = _mm_unpacklo_epi8(vt, zero), t1 = _mm_unpackhi_epi8(vt, zero);
            tt = _mm_add_epi32(tt, _mm_add_epi32(_mm_madd_epi16(t0, t0), _mm_madd_epi16(t1, t1)));
            // Unrolled: the corners' lanes in registers, their offsets
            // constants.
#pragma GCC unroll 9
            for (int32_t k = 0; k < 9; ++k) {
                const uint8_t *p = a + size_t(k / 3) * stride + size_t(k % 3) + size_t(i);
                const __m128i va = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i *>(p)), live);
                const __m128i a0 = _mm_unpacklo_epi8(va, zero), a1 = _mm_unpackhi_epi8(va, zero);
                cross[k] = _mm_add_epi32(cross[k], _mm_add_epi32(_mm_madd_epi16(a0, t0), _mm_madd_epi16(a1, t1)));
                if (k % 3 == 1) {
                    sa[k / 3] = _mm_add_epi64(sa[k / 3], _mm_sad_epu8(va, zero));
                    saa[k / 3] =
                        _mm_add_epi32(saa[k / 3], _mm_add_epi32(_mm_madd_epi16(a0, a0), _mm_madd_epi16(a1, a1)));
                }
            }
        }
        // A row's left corner's span is the middle's with a[0] in and
        // a[len] out, the right's with a[len + 1] in and a[1] out.
        for (int32_t r = 0; r < 3; ++r) {
            const uint8_t *p = a + size_t(r) * stride;
            const int64_t first = p[0], second = p[1], last = p[len], after = p[len + 1];
            shift_a[3 * r] += first - last, shift_aa[3 * r] += first * first - last * last;
            shift_a[3 * r + 2] += after - second, shift_aa[3 * r + 2] += after * after - second * second;
        }
    }
    flush();
}
