// The zero-mean objective, EVOREG_OBJECTIVE_ZNCC (evoreg.h's top comment),
// in both builds:
//   - its kernels (lib/kernels/moments.h): add_moments() and the windows' sums by columns
//     against plain loops on random rectangles and strides, at the widest
//     rows and the largest window they are given (kMaxSweepArea);
//   - its exact centred sums (ZeroMeanError::centred()) against 128-bit
//     integers, below and above 2^24 pixels;
//   - its error (ZeroMeanError::error(), error_terms()) on hand-made sums:
//     a perfect match, a scene patch changed by gain and offset, an
//     inverted one, flat sides, the penalty, each against a double
//     reference within the build's own rounding;
//   - through the public API: evoreg_evaluate() against a double reference
//     of the formula at random poses, clipped ones included; invariance to
//     the scene's gain and offset and the template's offset, where the SSD
//     objective is not (and the template's contrast: the error in its own
//     units); templates changed by gain, offset or a tone curve found by
//     auto, and by the exhaustive (and certify) exactly at the minimum of
//     a brute-force scan through evoreg_evaluate(); every method's result
//     the objective's error at its pose, and the verdict's score in its
//     terms; unknown objectives refused; the objective's names;
//   - the pyramid search and the objective streamed under a workspace
//     limit: the results are the unlimited run's, bit for bit.
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <vector>

extern "C" {
#include <cmocka.h>

#include "method_runs.h"
#include "support.h"
}

#include "../lib/kernels/moments.h"
#include "../lib/kernels/ssd.h"
#include "../lib/kernels/sums.h"
#include "../lib/objective/error.h"
#include "../lib/registration/validate.h"

using namespace evoreg;

namespace {

typedef unsigned __int128 u128;
typedef __int128 i128;

// ---- The build's numbers -----------------------------------------------

double as_double(value v) {
    return EVOREG_ERROR_TO_DOUBLE(value_to_api(v));
}

value value_of(double d) {
#ifdef EVOREG_FIXED_POINT
    return Q47::from_raw(int64_t(llround(d * 65536.0)));
#else
    return value(d);
#endif
}

real real_of(double d) {
    return real_from_api(EVOREG_REAL(d));
}

// How far the build's error may lie from scale (1 - r) + c n_out computed
// in double from the exact r, scale being the library's own value (the
// caller adds the rounding of the scale itself where it computes its own).
//   float: r = at / sqrtf(aa * tt) takes six roundings (three conversions,
//   the product, the root, the quotient), each within 2^-24 relative, so
//   |r - r_exact| <= 6 * 2^-24 (8 for margin); 1 - r, scale * (1 - r), c *
//   n_out and the sum one rounding each, within 2^-24 of a result at most
//   |ref|: 4 * 2^-24 |ref|.
//   fixed: each side is brought to [2^60, 2^62), its isqrt64 within 1 of a
//   root >= 2^30 (2^-30 relative), the product's >> 30 within another
//   2^-30, the Q30 quotient truncated (2^-30): |r - r_exact| <= 4 * 2^-30,
//   8 * 2^-30 for margin, times scale (2^-12, 16 steps, at the largest
//   scale, 32512); scale * (1 - r) rounded to the Q16 step (half a step);
//   c * n_out and the Q47 sum exact: one step for those.
double build_tolerance(double scale, double ref) {
#ifdef EVOREG_FIXED_POINT
    (void)ref;
    return scale * (8.0 / 1073741824.0) + 1.0 / 65536.0;
#else
    return scale * (8.0 / 16777216.0) + fabs(ref) * (4.0 / 16777216.0);
#endif
}

// The library's scale 2 v_T against one computed in double: value_ratio()
// is within 2 float roundings of it (the integer quotient exact, the
// remainder's fraction and the sum rounded), or within half a Q16 step;
// times 1 - r <= 2.
double scale_rounding(double scale) {
#ifdef EVOREG_FIXED_POINT
    (void)scale;
    return 1.0 / 65536.0;
#else
    return 4.0 * scale / 16777216.0;
#endif
}

// ---- Exact sums ---------------------------------------------------------

struct Exact {
    u128 aa, tt;
    i128 at;
};

// n times the centred sums, in 128 bits: exact for any footprint.
Exact exact_centred(uint64_t n, uint64_t sa, uint64_t saa, uint64_t st, uint64_t stt,
                    uint64_t sat) {
    Exact e;
    e.aa = u128(n) * saa - u128(sa) * sa;
    e.tt = u128(n) * stt - u128(st) * st;
    e.at = i128(u128(n) * sat) - i128(u128(sa) * st);
    return e;
}

int bits(u128 v) {
    int b = 0;
    while (v != 0) v >>= 1, ++b;
    return b;
}

// The exact correlation, 0 if either side is flat.
long double exact_r(const Exact &e) {
    if (e.aa == 0 || e.tt == 0) return 0.0L;
    return (long double)e.at / sqrtl((long double)e.aa * (long double)e.tt);
}

// A footprint's sums over n pixel pairs (a the scene's, t the template's),
// that pattern repeated `times` times (so huge footprints cost little);
// n_out outside. *sat is sum a t, taken directly (centred() derives it from
// the others).
FootprintSums pattern_sums(const uint8_t *a, const uint8_t *t, size_t n, uint64_t times,
                           uint64_t n_out, uint64_t *sat) {
    FootprintSums s;
    uint64_t at = 0;
    for (size_t i = 0; i < n; ++i) {
        const int32_t d = int32_t(a[i]) - int32_t(t[i]);
        s.sa += a[i], s.saa += uint64_t(a[i]) * a[i];
        s.st += t[i], s.stt += uint64_t(t[i]) * t[i];
        s.ssd += uint64_t(d * d), at += uint64_t(a[i]) * t[i];
    }
    s.sa *= times, s.saa *= times, s.st *= times, s.stt *= times, s.ssd *= times;
    s.n_in = uint64_t(n) * times, s.n_out = n_out;
    if (sat != nullptr) *sat = at * times;
    return s;
}

Exact exact_of(const FootprintSums &s, uint64_t sat) {
    return exact_centred(s.n_in, s.sa, s.saa, s.st, s.stt, sat);
}

// centred() is the exact sums scaled down by the least power of two that
// brings the larger side below 2^62 (none at most 2^24 pixels), the cross
// term by the same (its magnitude truncated); the correlation from them is
// the exact one within that truncation.
void check_centred(const FootprintSums &s, uint64_t sat) {
    const Exact e = exact_of(s, sat);
    const ZeroMeanError::Centred c = ZeroMeanError::centred(s);
    const int most = bits(e.aa > e.tt ? e.aa : e.tt);
    const int k = most > 62 ? most - 62 : 0;
    if (s.n_in <= (uint64_t(1) << 24)) assert_int_equal(k, 0);  // the 64-bit path's bound
    const u128 mag = e.at < 0 ? u128(-e.at) : u128(e.at);
    if (c.aa != uint64_t(e.aa >> k) || c.tt != uint64_t(e.tt >> k) ||
        c.at != (e.at < 0 ? -int64_t(mag >> k) : int64_t(mag >> k)))
        fail_msg(
            "centred() of n %llu, shift %d: aa %llu tt %llu at %lld; exact >> shift: aa %llu tt "
            "%llu at %lld",
            (unsigned long long)s.n_in, k, (unsigned long long)c.aa, (unsigned long long)c.tt,
            (long long)c.at, (unsigned long long)(e.aa >> k), (unsigned long long)(e.tt >> k),
            (long long)(e.at < 0 ? -int64_t(mag >> k) : int64_t(mag >> k)));
    assert_true(c.aa < (uint64_t(1) << 62) && c.tt < (uint64_t(1) << 62));
    if (c.aa == 0 || c.tt == 0) {
        // 0 after the shift only if flat: a side of integers that is not
        // flat has n aa >= n - 1, above 2^24 where there is a shift, and
        // the shift is at most 12 for n <= 32767^2.
        assert_true(e.aa == 0 || e.tt == 0);
        return;
    }
    const long double r = (long double)c.at / sqrtl((long double)c.aa * (long double)c.tt);
    const long double r0 = exact_r(e);
    const long double unit = ldexpl(1.0L, k);
    const long double slack = (mag != 0 ? unit / (long double)mag : 0.0L) +
                              unit / (long double)e.aa + unit / (long double)e.tt;
    assert_true(fabsl(r - r0) <= 2.0L * slack * fabsl(r0) + 1e-15L);
}

// ---- The kernels ---------------------------------------------------------

void fill(uint8_t *p, size_t n, uint64_t *rng, int kind) {
    for (size_t i = 0; i < n; ++i) {
        const uint64_t v = test_rand(rng);
        p[i] = kind == 0 ? uint8_t(v >> 56) : (kind == 1 ? ((v >> 60) & 1 ? 255 : 0) : 255);
    }
}

PatchMoments moments_by_hand(const uint8_t *a, size_t a_stride, const uint8_t *t, size_t t_stride,
                             int32_t w, int32_t h, PatchMoments m) {
    for (int32_t j = 0; j < h; ++j)
        for (int32_t i = 0; i < w; ++i) {
            const uint64_t p = a[size_t(j) * a_stride + size_t(i)],
                           q = t[size_t(j) * t_stride + size_t(i)];
            m.sa += p, m.saa += p * p, m.st += q, m.stt += q * q;
            m.ssd += (p - q) * (p - q);  // modulo 2^64 the square of |p - q|
        }
    return m;
}

void assert_same_moments(const PatchMoments &a, const PatchMoments &b) {
    assert_int_equal(a.sa, b.sa);
    assert_int_equal(a.saa, b.saa);
    assert_int_equal(a.st, b.st);
    assert_int_equal(a.stt, b.stt);
    assert_int_equal(a.ssd, b.ssd);
}

// add_moments() adds the five sums of the rectangle to what *out holds,
// exactly, for any strides (0 for a single row, as the streamed rows give
// it), nothing for an empty rectangle; at rows of 32767 pixels of 255
// against 0, each of its 32-bit row sums at its largest. add_sums() with
// the moments gives the SSD the SSD kernel gives.
void add_moments_matches_loops(void **) {
    uint64_t rng = 1901;
    std::vector<uint8_t> a(80 * 20), t(80 * 20);
    for (int k = 0; k < 400; ++k) {
        const int32_t w = test_rand_range(&rng, k < 10 ? -1 : 0, 64);
        const int32_t h = test_rand_range(&rng, k < 10 ? -1 : 0, 14);
        size_t as = size_t(w > 0 ? w : 0) + size_t(test_rand_range(&rng, 0, 15));
        size_t ts = size_t(w > 0 ? w : 0) + size_t(test_rand_range(&rng, 0, 15));
        if (h == 1 && k % 3 == 0) as = ts = 0;
        fill(a.data(), a.size(), &rng, k % 3);
        fill(t.data(), t.size(), &rng, (k / 3) % 2);
        PatchMoments m = {test_rand(&rng) >> 24, test_rand(&rng) >> 24, test_rand(&rng) >> 24,
                          test_rand(&rng) >> 24, test_rand(&rng) >> 24};
        const PatchMoments want = moments_by_hand(a.data(), as, t.data(), ts, w, h, m);
        add_moments(a.data(), as, t.data(), ts, w, h, &m);
        assert_same_moments(m, want);
        if (w > 0 && h > 0) {
            const PatchMoments zero = {};
            const PatchMoments alone = moments_by_hand(a.data(), as, t.data(), ts, w, h, zero);
            FootprintSums s, plain;
            add_sums(s, a.data(), as, t.data(), ts, w, h, true);
            add_sums(plain, a.data(), as, t.data(), ts, w, h, false);
            assert_same_moments(PatchMoments{s.sa, s.saa, s.st, s.stt, s.ssd}, alone);
            assert_int_equal(plain.ssd, alone.ssd);
            assert_int_equal(plain.sa + plain.saa + plain.st + plain.stt, 0);  // not asked
        }
    }
    // The widest rows: 32767 pixels, two rows, at the row sums' largest and
    // at random, and a few widths just below.
    const int32_t wide = EVOREG_MAX_DIMENSION;
    std::vector<uint8_t> ra(size_t(wide) * 2 + 8), rt(size_t(wide) * 2 + 8);
    for (int k = 0; k < 6; ++k) {
        const int32_t w = wide - (k < 2 ? 0 : test_rand_range(&rng, 1, 7));
        if (k == 0) {
            memset(ra.data(), 255, ra.size());
            memset(rt.data(), 0, rt.size());
        } else {
            fill(ra.data(), ra.size(), &rng, k % 2);
            fill(rt.data(), rt.size(), &rng, 0);
        }
        PatchMoments m = {}, zero = {};
        const PatchMoments want =
            moments_by_hand(ra.data(), size_t(w), rt.data(), size_t(wide), w, 2, zero);
        add_moments(ra.data(), size_t(w), rt.data(), size_t(wide), w, 2, &m);
        assert_same_moments(m, want);
        if (k == 0) assert_int_equal(m.saa, 2ull * 32767 * 65025);  // each row 2130674175 < 2^31
    }
}

// The windows' sums by columns (column_sums(), move_columns(),
// column_windows()): for each of count windows w x h starting one pixel
// apart, the sum and the sum of squares of its pixels, exactly (column sums
// whose differences wrap modulo 2^32), and nothing past count; then moved
// down a row at a time, `below` times (img holds h + below rows). At w * h
// == kMaxSweepArea, every pixel 255, sum a^2 = 66051 * 255^2 = 2^32 - 1021
// fits still.
void check_windows(const uint8_t *img, size_t stride, int32_t w, int32_t h, int32_t count,
                   int32_t below) {
    const int32_t columns = count + w - 1;
    std::vector<uint32_t> ca(static_cast<size_t>(columns)), caa(static_cast<size_t>(columns));
    column_sums(img, stride, columns, h, ca.data(), caa.data());
    for (int32_t row = 0; row <= below; ++row) {
        if (row > 0)
            move_columns(img + size_t(row - 1) * stride, img + size_t(row - 1 + h) * stride, columns,
                         ca.data(), caa.data());
        std::vector<uint32_t> sa(size_t(count) + 1, 0xA5A5A5A5u), saa(size_t(count) + 1, 0x5A5A5A5Au);
        column_windows(ca.data(), caa.data(), w, count, sa.data(), saa.data());
        for (int32_t k = 0; k < count; ++k) {
            uint64_t s = 0, ss = 0;
            for (int32_t j = 0; j < h; ++j)
                for (int32_t i = 0; i < w; ++i) {
                    const uint64_t p = img[size_t(row + j) * stride + size_t(k + i)];
                    s += p, ss += p * p;
                }
            if (sa[size_t(k)] != s || saa[size_t(k)] != ss)
                fail_msg("windows %dx%d, stride %zu, row %d, window %d of %d: %llu %llu, by hand %llu %llu",
                         w, h, stride, row, k, count, (unsigned long long)sa[size_t(k)],
                         (unsigned long long)saa[size_t(k)], (unsigned long long)s, (unsigned long long)ss);
        }
        assert_int_equal(sa[size_t(count)], 0xA5A5A5A5u);
        assert_int_equal(saa[size_t(count)], 0x5A5A5A5Au);
    }
}

void window_sums_matches_loops(void **) {
    uint64_t rng = 1902;
    for (int k = 0; k < 300; ++k) {
        const int32_t w = test_rand_range(&rng, 1, 48), h = test_rand_range(&rng, 1, 16);
        const int32_t count = k < 20 ? 1 : test_rand_range(&rng, 1, 60);
        const size_t stride = size_t(w + count - 1 + test_rand_range(&rng, 0, 7));
        std::vector<uint8_t> img(stride * size_t(h + 3));
        fill(img.data(), img.size(), &rng, k % 2);  // 0/255 pixels: the widest running differences
        check_windows(img.data(), stride, w, h, count, 3);
    }
    // w * h == kMaxSweepArea = 66051 = 9 * 41 * 179, three shapes, every
    // pixel 255 (the 32-bit sums' largest) and at random.
    static_assert(
        369 * 179 == kMaxSweepArea && 22017 * 3 == kMaxSweepArea && 41 * 1611 == kMaxSweepArea,
        "the shapes' area");
    const int32_t shapes[3][2] = {{369, 179}, {22017, 3}, {41, 1611}};
    for (const auto &sh : shapes)
        for (int pass = 0; pass < 2; ++pass) {
            const int32_t count = pass == 0 ? 1 : 6;
            const size_t stride = size_t(sh[0] + count - 1 + 3);
            std::vector<uint8_t> img(stride * size_t(sh[1] + 1));
            fill(img.data(), img.size(), &rng, pass == 0 ? 2 : 0);
            check_windows(img.data(), stride, sh[0], sh[1], count, 1);
            if (pass == 0) {
                std::vector<uint32_t> ca(static_cast<size_t>(sh[0])), caa(static_cast<size_t>(sh[0]));
                uint32_t sa = 0, saa = 0;
                column_sums(img.data(), stride, sh[0], sh[1], ca.data(), caa.data());
                column_windows(ca.data(), caa.data(), sh[0], 1, &sa, &saa);
                assert_int_equal(saa, uint32_t(kMaxSweepArea * 65025u));
                assert_int_equal(sa, uint32_t(kMaxSweepArea * 255u));
            }
        }
}

// template_sums(): the template's own sum and sum of squares, nothing else.
void template_sums_match_loops(void **) {
    uint64_t rng = 1903;
    for (int k = 0; k < 50; ++k) {
        const size_t n = size_t(test_rand_range(&rng, 0, 5000));
        std::vector<uint8_t> t(n + 1);
        fill(t.data(), t.size(), &rng, k % 3);
        uint64_t s = 0, ss = 0;
        for (size_t i = 0; i < n; ++i) s += t[i], ss += uint64_t(t[i]) * t[i];
        const FootprintSums f = template_sums(t.data(), n);
        assert_int_equal(f.st, s);
        assert_int_equal(f.stt, ss);
        assert_int_equal(f.n_in + f.n_out + f.ssd + f.sa + f.saa, 0);
    }
}

// ---- The centred sums ----------------------------------------------------

// Below 2^24 pixels: random footprints, and the 64-bit path's largest at
// exactly 2^24 (half the pixels 0, half 255, either side, and the two
// sides equal or opposite: n aa = n^2 255^2 / 4, just below 2^62).
void centred_is_exact_below_2_24(void **) {
    uint64_t rng = 1904;
    std::vector<uint8_t> a(4096), t(4096);
    for (int k = 0; k < 500; ++k) {
        const size_t n = size_t(test_rand_range(&rng, 1, 4096));
        fill(a.data(), n, &rng, k % 2);
        fill(t.data(), n, &rng, (k / 2) % 2);
        if (k % 7 == 0) memcpy(t.data(), a.data(), n);
        if (k % 11 == 0) memset(a.data(), 17, n);  // flat scene side
        uint64_t sat;
        const FootprintSums s = pattern_sums(a.data(), t.data(), n, 1, uint64_t(k % 5), &sat);
        check_centred(s, sat);
    }
    const uint8_t zero_255[2] = {0, 255}, same[2] = {0, 255}, opposite[2] = {255, 0},
                  flat[2] = {9, 9};
    const uint8_t *sides[3] = {same, opposite, flat};
    for (const uint8_t *other : sides) {
        uint64_t sat;
        const FootprintSums s = pattern_sums(zero_255, other, 2, uint64_t(1) << 23, 0, &sat);
        assert_int_equal(s.n_in, uint64_t(1) << 24);
        check_centred(s, sat);
        const ZeroMeanError::Centred c = ZeroMeanError::centred(s);
        if (other != flat) assert_int_equal(c.aa, (u128(1) << 48) * 65025 / 4);
        if (other == opposite) assert_true(c.at == -int64_t(c.aa));
        if (other == same) assert_true(c.at == int64_t(c.aa) && c.tt == c.aa);
        if (other == flat) assert_int_equal(c.tt, 0);
    }
}

// Above 2^24 pixels (the 128-bit path): 2^24 + 1, random footprints up to
// 32767^2, the extremes at 32767^2 (n aa near 2^74: a shift of 12), flat
// and opposite sides.
void centred_is_exact_above_2_24(void **) {
    uint64_t rng = 1905;
    std::vector<uint8_t> a(32767), t(32767);
    // 2^24 + 1 = 97 * 257 * 673.
    for (int k = 0; k < 20; ++k) {
        fill(a.data(), 97, &rng, k % 3);
        fill(t.data(), 97, &rng, (k / 3) % 2);
        uint64_t sat;
        const FootprintSums s = pattern_sums(a.data(), t.data(), 97, 257 * 673, 0, &sat);
        assert_int_equal(s.n_in, (uint64_t(1) << 24) + 1);
        check_centred(s, sat);
    }
    const uint64_t most = uint64_t(32767) * 32767;
    for (int k = 0; k < 300; ++k) {
        const size_t m = size_t(test_rand_range(&rng, 1, 700));
        const uint64_t lo = (uint64_t(1) << 24) / m + 1, hi = most / m;
        const uint64_t times = lo + test_rand(&rng) % (hi - lo + 1);
        fill(a.data(), m, &rng, k % 3);
        fill(t.data(), m, &rng, (k / 3) % 3);
        if (k % 5 == 0)
            for (size_t i = 0; i < m; ++i) t[i] = uint8_t(255 - a[i]);  // opposite
        if (k % 13 == 0) memset(t.data(), 77, m);                       // flat template side
        uint64_t sat;
        const FootprintSums s = pattern_sums(a.data(), t.data(), m, times, 0, &sat);
        assert_true(s.n_in > (uint64_t(1) << 24) && s.n_in <= most);
        check_centred(s, sat);
        if (k % 5 == 0 && k % 13 != 0) {
            const ZeroMeanError::Centred c = ZeroMeanError::centred(s);
            assert_true(c.at == -int64_t(c.aa) && c.tt == c.aa);
        }
    }
    // 32767^2 pixels, a 32767-pixel row repeated: 0/255 halves, random.
    for (int k = 0; k < 4; ++k) {
        fill(a.data(), a.size(), &rng, k < 2 ? 1 : 0);
        fill(t.data(), t.size(), &rng, k == 0 ? 1 : 0);
        if (k == 1) memcpy(t.data(), a.data(), t.size());
        uint64_t sat;
        const FootprintSums s = pattern_sums(a.data(), t.data(), a.size(), 32767, 0, &sat);
        assert_int_equal(s.n_in, most);
        check_centred(s, sat);
        if (k == 1) {
            const ZeroMeanError::Centred c = ZeroMeanError::centred(s);
            assert_true(c.at == int64_t(c.aa) && c.tt == c.aa);
            assert_true(bits(exact_of(s, sat).aa) > 70);
        }
    }
}

// ---- The error on hand-made sums ----------------------------------------

// The exact error of sums s under terms: scale (1 - r) + c n_out, r exact.
double exact_error(const FootprintSums &s, uint64_t sat, const ErrorTerms &terms) {
    const double outside = EVOREG_REAL_TO_DOUBLE(real_to_api(terms.penalty)) * double(s.n_out);
    if (s.n_in == 0) return outside;
    return as_double(terms.scale) * double(1.0L - exact_r(exact_of(s, sat))) + outside;
}

void check_error(const FootprintSums &s, uint64_t sat, const ErrorTerms &terms,
                 double slack = 0.0) {
    const double want = exact_error(s, sat, terms);
    const double got = as_double(ZeroMeanError::error(s, terms));
    const double tol = build_tolerance(as_double(terms.scale), want) + slack;
    if (!(fabs(got - want) <= tol))
        fail_msg("zero-mean error of n_in %llu, n_out %llu: %.9g, exact %.9g +- %.3g",
                 (unsigned long long)s.n_in, (unsigned long long)s.n_out, got, want, tol);
    // The dispatch reads the terms' objective.
    assert_true(Error::error(s, terms) == ZeroMeanError::error(s, terms));
}

ImageView view_of(const std::vector<uint8_t> &px, int32_t w, int32_t h, size_t stride) {
    return ImageView{px.data(), w, h, stride};
}

// error_terms(): the SSD objective's terms are the penalty alone; the
// zero-mean objective's scale is twice the template's own variance, plus
// at most 1/2 (the mean rounded to an integer adds at most 1/4 to the
// variance), within the ratio's rounding; a flat template's is 0. Read
// through the stride, whatever lies between the rows.
void scale_is_twice_the_template_variance(void **) {
    uint64_t rng = 1906;
    const real c = real_of(3.5);
    for (int k = 0; k < 60; ++k) {
        const int32_t w = test_rand_range(&rng, 1, 90), h = test_rand_range(&rng, 1, 70);
        const size_t stride = size_t(w + test_rand_range(&rng, 0, 9));
        std::vector<uint8_t> px(stride * size_t(h));
        fill(px.data(), px.size(), &rng, k % 2);
        if (k % 9 == 0) memset(px.data(), 200, px.size());
        if (k % 4 == 1)
            for (auto &p : px)
                p = uint8_t(100 + p % 7);  // small variances, where the rounding shows
        const ImageView t = view_of(px, w, h, stride);
        double sum = 0, squares = 0;
        for (int32_t j = 0; j < h; ++j)
            for (int32_t i = 0; i < w; ++i) sum += t.row(j)[i];
        const double n = double(w) * double(h), mean = sum / n;
        for (int32_t j = 0; j < h; ++j)
            for (int32_t i = 0; i < w; ++i) squares += (t.row(j)[i] - mean) * (t.row(j)[i] - mean);
        const double twice_variance = 2.0 * squares / n;
        const ErrorTerms z = error_terms(t, EVOREG_OBJECTIVE_ZNCC, c);
        assert_true(z.zero_mean() && Error::moments(z) && !Error::ssd_bound_holds(z));
        assert_true(z.penalty == c);
        const double got = as_double(z.scale), tol = scale_rounding(twice_variance);
        if (!(got >= twice_variance - tol && got <= twice_variance + 0.5 + tol))
            fail_msg("scale %.9g of a %dx%d template, 2 v_T %.9g", got, w, h, twice_variance);
        if (k % 9 == 0) assert_true(z.scale == value(0));
        const ErrorTerms plain = error_terms(t, EVOREG_OBJECTIVE_SSD, c);
        assert_true(!plain.zero_mean() && !Error::moments(plain) && Error::ssd_bound_holds(plain));
        assert_true(plain.penalty == c);
    }
}

// The error on sums of random patches: a perfect match (0), a scene patch
// that is the template under a positive gain and an offset in integers (0:
// r = 1; within the build's rounding of it, the same bound), the same
// patch after its own gain 2 or 4 and an offset (the same error, bit for
// bit: every centred sum scales by a power of two), an inverted one (r =
// -1: 2 scale), a flat scene or template side (the scale itself), pixels
// outside (c n_out added; none inside: c n_out alone), and random patches,
// each within build_tolerance() of the exact error.
void error_on_hand_sums(void **) {
    uint64_t rng = 1907;
    std::vector<uint8_t> a(1600), t(1600), b(1600);
    const double penalties[3] = {0.0, 1.5, 1000.0};
    for (int k = 0; k < 300; ++k) {
        const int32_t w = test_rand_range(&rng, 2, 40), h = test_rand_range(&rng, 1, 40);
        const size_t n = size_t(w) * size_t(h);
        // The template: 0..50 so that gains up to 5 keep within a byte.
        for (size_t i = 0; i < n; ++i) t[i] = uint8_t(test_rand(&rng) % 51);
        t[0] = 0, t[1] = 50;  // never flat
        const ErrorTerms terms = error_terms(ImageView{t.data(), w, h, size_t(w)},
                                             EVOREG_OBJECTIVE_ZNCC, real_of(penalties[k % 3]));
        const double scale = as_double(terms.scale);
        uint64_t sat;
        const uint64_t n_out = k % 4 == 0 ? uint64_t(test_rand_range(&rng, 1, 500)) : 0;
        // A perfect match, then the template under gain g and offset o.
        const int32_t g = test_rand_range(&rng, 1, 5), o = test_rand_range(&rng, 0, 255 - 50 * g);
        for (int pass = 0; pass < 2; ++pass) {
            for (size_t i = 0; i < n; ++i) a[i] = pass == 0 ? t[i] : uint8_t(g * t[i] + o);
            FootprintSums s = pattern_sums(a.data(), t.data(), n, 1, 0, &sat);
            const double e = as_double(ZeroMeanError::error(s, terms));
#ifdef EVOREG_FIXED_POINT
            // Its r is never below the exact one's Q30 floor (the roots
            // and the divisor are floors), 1 here: clamped, exactly 0.
            assert_true(e == 0.0);
#endif
            assert_true(e >= 0.0 && e <= build_tolerance(scale, 0.0));
            s.n_out = n_out;
            check_error(s, sat, terms);
        }
        // Random scene pixels (0..63), and their images under 2a + o and
        // 4a + o: the same error, bit for bit.
        for (size_t i = 0; i < n; ++i) a[i] = uint8_t(test_rand(&rng) % 64);
        FootprintSums s = pattern_sums(a.data(), t.data(), n, 1, n_out, &sat);
        check_error(s, sat, terms);
        const value e = ZeroMeanError::error(s, terms);
        for (int gain = 2; gain <= 4; gain += 2) {
            const int32_t off = test_rand_range(&rng, 0, 255 - 63 * gain);
            for (size_t i = 0; i < n; ++i) b[i] = uint8_t(gain * a[i] + off);
            uint64_t sat_b;
            const FootprintSums sb = pattern_sums(b.data(), t.data(), n, 1, n_out, &sat_b);
            assert_true(ZeroMeanError::error(sb, terms) == e);
        }
        // Gain 3: the same correlation, within the rounding.
        for (size_t i = 0; i < n; ++i) b[i] = uint8_t(3 * a[i] + 50);
        uint64_t sat3;
        const FootprintSums s3 = pattern_sums(b.data(), t.data(), n, 1, n_out, &sat3);
        check_error(s3, sat3, terms);
        assert_near(as_double(ZeroMeanError::error(s3, terms)), as_double(e),
                    2 * build_tolerance(scale, as_double(e)));
        // The template's offset: the same scale and error, bit for bit.
        for (size_t i = 0; i < n; ++i) b[i] = uint8_t(t[i] + 200);
        const ErrorTerms shifted = error_terms(ImageView{b.data(), w, h, size_t(w)},
                                               EVOREG_OBJECTIVE_ZNCC, real_of(penalties[k % 3]));
        assert_true(shifted.scale == terms.scale);
        uint64_t sat_t;
        const FootprintSums st = pattern_sums(a.data(), b.data(), n, 1, n_out, &sat_t);
        assert_true(ZeroMeanError::error(st, shifted) == e);
        // Inverted: 255 - t, and 250 - 5 t (a negative gain): r = -1.
        for (int inv = 0; inv < 2; ++inv) {
            for (size_t i = 0; i < n; ++i) b[i] = uint8_t(inv == 0 ? 255 - t[i] : 250 - 5 * t[i]);
            uint64_t sat_i;
            const FootprintSums si = pattern_sums(b.data(), t.data(), n, 1, 0, &sat_i);
            assert_near(as_double(ZeroMeanError::error(si, terms)), 2 * scale,
                        build_tolerance(scale, 2 * scale));
            check_error(si, sat_i, terms);
        }
        // A flat scene patch: the scale itself (r = 0), exactly; plus c n_out.
        memset(b.data(), test_rand_range(&rng, 0, 255), n);
        uint64_t sat_f;
        FootprintSums sf = pattern_sums(b.data(), t.data(), n, 1, 0, &sat_f);
        assert_true(ZeroMeanError::error(sf, terms) == terms.scale);
        sf.n_out = n_out;
        check_error(sf, sat_f, terms);
        // The penalty: c n_out on top of the error inside; none inside, c
        // n_out alone (exactly the build's product).
        FootprintSums inside = s;
        inside.n_out = 0;
        const value in_error = ZeroMeanError::error(inside, terms);
        FootprintSums out = s;
        out.n_out = 321;
        assert_near(as_double(ZeroMeanError::error(out, terms)) - as_double(in_error),
                    penalties[k % 3] * 321,
                    build_tolerance(scale, penalties[k % 3] * 321 + 2 * scale));
        FootprintSums none;
        none.n_out = uint64_t(n);
        assert_true(ZeroMeanError::error(none, terms) == value_penalty(terms.penalty, n));
        // The SSD objective's error of the same sums is not this one.
        assert_true(!(Error::error(s, ssd_terms(terms.penalty)) == e));
    }
    // A flat template side under any scale: the scale itself.
    for (size_t i = 0; i < 100; ++i) a[i] = uint8_t(i), t[i] = 31;
    uint64_t sat;
    const FootprintSums flat_t = pattern_sums(a.data(), t.data(), 100, 1, 0, &sat);
    ErrorTerms terms = ssd_terms(real_of(2.0));
    terms.set_zero_mean(value_of(123.25));
    assert_true(ZeroMeanError::error(flat_t, terms) == value_of(123.25));
}

// The error above 2^24 pixels (the 128-bit centred sums): against the exact
// one within the build's rounding and the centred sums' truncation.
void error_above_2_24(void **) {
    uint64_t rng = 1908;
    std::vector<uint8_t> a(600), t(600);
    for (int k = 0; k < 100; ++k) {
        const size_t m = size_t(test_rand_range(&rng, 2, 600));
        const uint64_t times = (uint64_t(1) << 24) / m + 1 + test_rand(&rng) % 1000000;
        fill(a.data(), m, &rng, 0);
        fill(t.data(), m, &rng, 0);
        if (k % 4 == 0)
            for (size_t i = 0; i < m; ++i) a[i] = uint8_t((t[i] >> 1) + 64);  // r near 1
        const ErrorTerms terms = error_terms(ImageView{t.data(), int32_t(m), 1, m},
                                             EVOREG_OBJECTIVE_ZNCC, real_of(k % 2 ? 0.25 : 0.0));
        uint64_t sat;
        const FootprintSums s =
            pattern_sums(a.data(), t.data(), m, times, uint64_t(k) * 1000, &sat);
        // The truncation by 2^k of sides above 2^62: a relative 2^(k-62)
        // of the larger, and of the smaller its own share; with the
        // pattern's repetitions the sides are of like size.
        check_error(s, sat, terms, as_double(terms.scale) * 1e-12);
    }
}

// ---- Through the public API ---------------------------------------------

// An image the test owns: moved, never copied, so that the view keeps
// pointing at its own pixels.
struct Pixels {
    std::vector<uint8_t> px;
    evoreg_image view;
    Pixels() = default;
    Pixels(const Pixels &) = delete;
    Pixels &operator=(const Pixels &) = delete;
    Pixels(Pixels &&) = default;
    Pixels &operator=(Pixels &&) = default;
};

Pixels pixels(int32_t w, int32_t h) {
    Pixels p;
    p.px.assign(size_t(w) * size_t(h), 0);
    p.view = evoreg_image{p.px.data(), w, h, size_t(w)};
    return p;
}

Pixels crop(const evoreg_image &src, int32_t x, int32_t y, int32_t w, int32_t h) {
    Pixels p = pixels(w, h);
    for (int32_t j = 0; j < h; ++j)
        memcpy(&p.px[size_t(j) * size_t(w)], src.pixels + size_t(y + j) * src.stride + size_t(x),
               size_t(w));
    return p;
}

// Each pixel through f.
template <typename F>
Pixels changed(const evoreg_image &src, F f) {
    Pixels p = crop(src, 0, 0, src.width, src.height);
    for (auto &v : p.px) v = uint8_t(f(v));
    return p;
}

// Another picture's tones: a gain and an offset (into 80..220: nothing
// clipped), and a gamma curve.
int gain_offset(int v) {
    return int(lround(0.55 * v + 80));
}

int gamma_curve(int v) {
    return int(lround(255.0 * pow(v / 255.0, 0.5)));
}

// The template's own scale as evoreg.h and error.h define it: 2 sum (t -
// m)^2 / n, m the mean rounded to an integer.
double template_scale(const evoreg_image &t) {
    uint64_t sum = 0, squares = 0;
    const uint64_t n = uint64_t(t.width) * uint64_t(t.height);
    for (int32_t j = 0; j < t.height; ++j)
        for (int32_t i = 0; i < t.width; ++i) sum += t.pixels[size_t(j) * t.stride + size_t(i)];
    const int64_t m = int64_t((sum + n / 2) / n);
    for (int32_t j = 0; j < t.height; ++j)
        for (int32_t i = 0; i < t.width; ++i) {
            const int64_t d = int64_t(t.pixels[size_t(j) * t.stride + size_t(i)]) - m;
            squares += uint64_t(d * d);
        }
    return 2.0 * double(squares) / double(n);
}

struct Reference {
    double error, scale;
    int32_t fw, fh;
    uint64_t n_in, n_out;
    double var_a, var_t;  // each side's variance over the pixels inside
};

// The zero-mean error at a pose in double: the footprint's template by the
// objective's rule (evoreg_resample(), which test_objective checks against
// a pixel-by-pixel reference), the correlation over the pixels inside from
// plain sums, 0 when either side is flat there.
Reference reference(const evoreg_image &scene, const evoreg_image &tmpl, double c, evoreg_pose p) {
    Reference r = {0, template_scale(tmpl), 0, 0, 0, 0, 0, 0};
    assert_ok(evoreg_footprint(tmpl.width, tmpl.height, p.s, &r.fw, &r.fh));
    std::vector<uint8_t> ts(size_t(r.fw) * size_t(r.fh));
    assert_ok(evoreg_resample(&tmpl, ts.data(), r.fw, r.fh, size_t(r.fw)));
    double sa = 0, saa = 0, st = 0, stt = 0, sat = 0;
    for (int32_t j = 0; j < r.fh; ++j)
        for (int32_t i = 0; i < r.fw; ++i) {
            const int64_t x = int64_t(p.x) + i, y = int64_t(p.y) + j;
            if (x < 0 || y < 0 || x >= scene.width || y >= scene.height) {
                ++r.n_out;
                continue;
            }
            ++r.n_in;
            const double av = scene.pixels[size_t(y) * scene.stride + size_t(x)];
            const double tv = ts[size_t(j) * size_t(r.fw) + size_t(i)];
            sa += av, saa += av * av, st += tv, stt += tv * tv, sat += av * tv;
        }
    const double n = double(r.n_in);
    // Integers below 2^53: the centred sums exact in double.
    const double aa = n * saa - sa * sa, tt = n * stt - st * st, at = n * sat - sa * st;
    const double corr = aa == 0 || tt == 0 ? 0.0 : at / sqrt(aa * tt);
    r.error = (r.n_in != 0 ? r.scale * (1.0 - corr) : 0.0) + c * double(r.n_out);
    if (r.n_in != 0) r.var_a = aa / (n * n), r.var_t = tt / (n * n);
    return r;
}

double api_tolerance(const Reference &r) {
    return build_tolerance(r.scale, r.error) + scale_rounding(r.scale);
}

evoreg_config zncc_config(const evoreg_image &scene, const evoreg_image &tmpl) {
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, scene.width, scene.height, tmpl.width, tmpl.height));
    assert_int_equal(c.objective, EVOREG_OBJECTIVE_ZNCC);  // the default
    c.objective = EVOREG_OBJECTIVE_ZNCC;
    return c;
}

struct Evaluator {
    std::vector<uint8_t> ws;
    evoreg_evaluation at(const evoreg_image &scene, const evoreg_image &tmpl,
                         const evoreg_config &c, evoreg_pose p) {
        size_t n = 0;
        assert_ok(
            evoreg_workspace_size(&c, scene.width, scene.height, tmpl.width, tmpl.height, &n));
        if (ws.size() < n) ws.resize(n);
        evoreg_evaluation e;
        assert_ok(evoreg_evaluate(&scene, &tmpl, &c, p, ws.data(), n, &e));
        return e;
    }
};

evoreg_pose random_pose(uint64_t *rng, const evoreg_image &scene, const evoreg_image &tmpl,
                        const evoreg_config &c) {
    const double s_min = EVOREG_REAL_TO_DOUBLE(c.s_min), s_max = EVOREG_REAL_TO_DOUBLE(c.s_max);
    const double s = s_min + (s_max - s_min) * double(test_rand_range(rng, 0, 1000)) / 1000.0;
    evoreg_pose p = {0, 0, EVOREG_REAL(s)};
    if (p.s < c.s_min) p.s = c.s_min;
    if (p.s > c.s_max) p.s = c.s_max;
    int32_t fw, fh;
    assert_ok(evoreg_footprint(tmpl.width, tmpl.height, p.s, &fw, &fh));
    p.x = test_rand_range(rng, -fw - 2, scene.width + 2);
    p.y = test_rand_range(rng, -fh - 2, scene.height + 2);
    return p;
}

// evoreg_evaluate() with the zero-mean objective is the formula at random
// poses, inside, clipped and wholly outside the scene (counts exact, the
// error within api_tolerance()), on a photo, on a scene with flat regions
// (r = 0 there: the scale), and under the penalties 0, 0.5 and 1000.
void evaluate_matches_the_formula(void **) {
    test_image camera = image_load("camera.png");
    Pixels scene = crop(camera.view, 60, 40, 96, 80);
    // Flat rectangles: footprints wholly within them are flat on the
    // scene's side.
    for (int32_t y = 5; y < 45; ++y) memset(&scene.px[size_t(y) * 96 + 2], 140, 40);
    uint64_t rng = 1909;
    Evaluator ev;
    int flat = 0, clipped = 0, outside = 0;
    for (int k = 0; k < 6; ++k) {
        const int32_t tw = test_rand_range(&rng, 6, 30), th = test_rand_range(&rng, 6, 30);
        Pixels tmpl = crop(camera.view, test_rand_range(&rng, 0, 255 - tw),
                           test_rand_range(&rng, 0, 255 - th), tw, th);
        if (k == 5) tmpl = changed(tmpl.view, gamma_curve);
        evoreg_config c = zncc_config(scene.view, tmpl.view);
        c.s_min = EVOREG_REAL(0.4);
        c.s_max = EVOREG_REAL(1.8);
        const double penalty = k % 3 == 0 ? 0.0 : (k % 3 == 1 ? 0.5 : 1000.0);
        c.penalty = EVOREG_REAL(penalty);
        for (int i = 0; i < 150; ++i) {
            evoreg_pose p = random_pose(&rng, scene.view, tmpl.view, c);
            if (i < 10) {  // in the flat part
                p.x = test_rand_range(&rng, 3, 10);
                p.y = test_rand_range(&rng, 6, 12);
            }
            const evoreg_evaluation e = ev.at(scene.view, tmpl.view, c, p);
            const Reference r = reference(scene.view, tmpl.view, penalty, p);
            assert_int_equal(e.fw, r.fw);
            assert_int_equal(e.fh, r.fh);
            assert_int_equal(e.n_in, r.n_in);
            assert_int_equal(e.n_out, r.n_out);
            const double got = EVOREG_ERROR_TO_DOUBLE(e.error), tol = api_tolerance(r);
            if (!(fabs(got - r.error) <= tol))
                fail_msg(
                    "evaluate at (%d, %d, %.4f) %dx%d, n_in %llu n_out %llu: %.9g, reference %.9g "
                    "+- %.3g",
                    p.x, p.y, EVOREG_REAL_TO_DOUBLE(p.s), r.fw, r.fh, (unsigned long long)r.n_in,
                    (unsigned long long)r.n_out, got, r.error, tol);
            if (r.n_in == 0) assert_true(got == penalty * double(r.n_out));
            flat += r.n_in != 0 && r.n_out == 0 && fabs(r.error - r.scale) < 1e-9 &&
                    p.x + r.fw <= 42 && p.y + r.fh <= 45;
            clipped += r.n_in != 0 && r.n_out != 0;
            outside += r.n_in == 0;
        }
    }
    print_message("zero-mean evaluate: %d flat, %d clipped, %d outside of 900 poses\n", flat,
                  clipped, outside);
    assert_true(flat >= 5 && clipped >= 100 && outside >= 10);
    image_free(&camera);
}

// A scene patch under gain 4 and an offset, and a template under an offset:
// the zero-mean error unchanged, bit for bit, at every pose (its centred
// sums scale by powers of two; the template's scale is the same), where the
// SSD objective's error changes wherever a pixel is inside; so that the
// objective field is read by evaluate. The template under gain 2: the same
// 1 - r, in its own units (its scale four times the other's): not
// unchanged.
void evaluate_is_invariant_where_ssd_is_not(void **) {
    test_image camera = image_load("camera.png");
    Pixels low =
        changed(crop(camera.view, 30, 20, 120, 100).view, [](int v) { return v >> 2; });  // 0..63
    Pixels high = changed(low.view, [](int v) { return 4 * v + 3; });
    Pixels tmpl = crop(low.view, 40, 30, 24, 20);
    Pixels brighter = changed(tmpl.view, [](int v) { return v + 150; });
    Pixels contrast = changed(tmpl.view, [](int v) { return 2 * v + 50; });
    uint64_t rng = 1910;
    Evaluator ev;
    evoreg_config z = zncc_config(low.view, tmpl.view), ssd = z;
    ssd.objective = EVOREG_OBJECTIVE_SSD;
    z.penalty = ssd.penalty = EVOREG_REAL(0.75);
    for (int i = 0; i < 300; ++i) {
        const evoreg_pose p = random_pose(&rng, low.view, tmpl.view, z);
        const evoreg_evaluation e = ev.at(low.view, tmpl.view, z, p);
        const evoreg_evaluation scene_changed = ev.at(high.view, tmpl.view, z, p);
        const evoreg_evaluation tmpl_changed = ev.at(low.view, brighter.view, z, p);
        assert_memory_equal(&scene_changed.error, &e.error, sizeof e.error);
        assert_memory_equal(&tmpl_changed.error, &e.error, sizeof e.error);

        const evoreg_evaluation s0 = ev.at(low.view, tmpl.view, ssd, p);
        const evoreg_evaluation s1 = ev.at(high.view, tmpl.view, ssd, p);
        const evoreg_evaluation s2 = ev.at(low.view, brighter.view, ssd, p);
        if (e.n_in != 0) {
            assert_true(s1.error != s0.error && s2.error != s0.error);
            assert_true(s0.error != e.error);
        } else {
            assert_true(s0.error == e.error);  // c n_out alone in both
        }
    }
    // The template's contrast, at its own size (where the footprint is
    // the template itself: a resampled one rounds 2 t + 50 otherwise than
    // t), penalty 0: the same 1 - r (its centred sums scale by 4 and 2),
    // the error in the template's own units, 2 v_T, four times larger.
    evoreg_config z0 = z;
    z0.penalty = EVOREG_REAL(0);
    for (int i = 0; i < 100; ++i) {
        const evoreg_pose p = {test_rand_range(&rng, -10, 110), test_rand_range(&rng, -8, 92),
                               EVOREG_REAL(1.0)};
        const Reference r1 = reference(low.view, tmpl.view, 0.0, p);
        const Reference r2 = reference(low.view, contrast.view, 0.0, p);
        assert_true(r1.fw == 24 && r1.fh == 20 && r2.scale > 3.9 * r1.scale);
        const double e1 = EVOREG_ERROR_TO_DOUBLE(ev.at(low.view, tmpl.view, z0, p).error);
        const double e2 = EVOREG_ERROR_TO_DOUBLE(ev.at(low.view, contrast.view, z0, p).error);
        assert_near(e2 / r2.scale, e1 / r1.scale,
                    api_tolerance(r1) / r1.scale + api_tolerance(r2) / r2.scale);
    }
    image_free(&camera);
}

int abs_diff(int32_t a, int32_t b) {
    return a > b ? a - b : b - a;
}

// Crops of a photo with some texture, resized by the objective's rule by
// 0.7..1.8 and then changed as another picture would be (gain and offset,
// a gamma curve): auto with the zero-mean objective finds them within 1 px
// of position and footprint (measured 16 of 16; 29 of 30 over 30 cases,
// the miss the objective's own: its minimum near the truth is the pose
// found; the SSD objective finds 1 of those 30), its error the
// evaluation's at its pose; at the truth the SSD objective's error of the
// changed template is many times the unchanged one's, the zero-mean one's
// small, and not the SSD's.
void auto_finds_changed_templates(void **) {
    test_image scene = image_load("camera.png");
    uint64_t rng = 1911;
    Evaluator ev;
    int found = 0, cases = 0;
    for (int k = 0; k < 16; ++k) {
        int32_t w, h, x, y, tw, th;
        Pixels plain;
        do {  // a crop with some texture (the sky's is nearly flat: r is noise there)
            w = test_rand_range(&rng, 28, 70), h = test_rand_range(&rng, 28, 70);
            x = test_rand_range(&rng, 0, 256 - w), y = test_rand_range(&rng, 0, 256 - h);
            const int32_t f100 = test_rand_range(&rng, 70, 180);
            tw = (w * f100 + 50) / 100, th = (h * f100 + 50) / 100;
            const Pixels region = crop(scene.view, x, y, w, h);
            plain = pixels(tw, th);
            assert_ok(evoreg_resample(&region.view, plain.px.data(), tw, th, size_t(tw)));
        } while (template_scale(plain.view) < 500);
        const Pixels tmpl =
            k % 2 == 0 ? changed(plain.view, gain_offset) : changed(plain.view, gamma_curve);
        evoreg_config c = zncc_config(scene.view, tmpl.view);
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &c);
        const int ok = abs_diff(r.pose.x, x) <= 1 && abs_diff(r.pose.y, y) <= 1 &&
                       abs_diff(r.fw, w) <= 1 && abs_diff(r.fh, h) <= 1;
        if (!ok)
            print_message("case %d (%s): truth (%d, %d) %dx%d, found (%d, %d) %dx%d error %g\n", k,
                          k % 2 == 0 ? "gain" : "gamma", x, y, w, h, r.pose.x, r.pose.y, r.fw, r.fh,
                          EVOREG_ERROR_TO_DOUBLE(r.error));
        found += ok, ++cases;
        const evoreg_evaluation at_result = ev.at(scene.view, tmpl.view, c, r.pose);
        assert_memory_equal(&at_result.error, &r.error, sizeof r.error);
        // At the truth: a scale that gives the crop's footprint.
        const evoreg_pose truth = {x, y, EVOREG_REAL(double(w) / double(tw))};
        evoreg_config ssd = c;
        ssd.objective = EVOREG_OBJECTIVE_SSD;
        const evoreg_evaluation ssd_plain = ev.at(scene.view, plain.view, ssd, truth);
        const evoreg_evaluation ssd_changed = ev.at(scene.view, tmpl.view, ssd, truth);
        const evoreg_evaluation z_changed = ev.at(scene.view, tmpl.view, c, truth);
        assert_int_equal(ssd_changed.n_out, 0);
        const double scale = template_scale(tmpl.view);
        assert_true(EVOREG_ERROR_TO_DOUBLE(ssd_changed.error) >
                    10 * EVOREG_ERROR_TO_DOUBLE(ssd_plain.error) + 100);
        assert_true(EVOREG_ERROR_TO_DOUBLE(z_changed.error) < 0.1 * scale);
        assert_true(z_changed.error != ssd_changed.error);
    }
    print_message("auto (zncc) found %d of %d changed templates\n", found, cases);
    assert_true(found >= cases - 1);
    image_free(&scene);
}

// Every method with each pre-processing (method_runs.h) but the
// exhaustive (tested below), with the zero-mean objective: the result's
// error is the evaluation's at its pose, bit for bit, and not the SSD's;
// and it is the verdict's score in the objective's terms, scale (1 -
// score) + c n_out. The score is a separate computation of r, from each
// side's mean rounded to an integer (lib/objective/verdict.cpp): the
// means' errors d_a, d_t <= 1/2 add n d_a d_t to the covariance and n d^2
// to each variance, which moves r by at most (1/4)(1/var_a + 1/var_t);
// and it is a real, within a Q16 step or two or a few float steps.
void every_method_reports_the_objective(void **) {
    test_image scene = image_load("coins.png");
    const Pixels cut = crop(scene.view, 90, 120, 46, 38);
    const Pixels tmpl = changed(cut.view, gamma_curve);
    const double scale = template_scale(tmpl.view);
#ifdef EVOREG_FIXED_POINT
    const double score_step = 2.0 / 65536.0;
#else
    const double score_step = 1e-6;
#endif
    Evaluator ev;
    for (const auto &run : kRuns) {
        // The exhaustive's own test is below: here it would stop at the
        // pixel budget, every pose being open to it.
        if (run[0] == EVOREG_METHOD_EXHAUSTIVE) continue;
        evoreg_config c = zncc_config(scene.view, tmpl.view);
        c.method = static_cast<evoreg_method>(run[0]);
        c.preprocess = static_cast<evoreg_preprocess>(run[1]);
        c.x_min = c.y_min = -8;
        // The grid at factor 4: at the default 2 over this scene it is
        // larger than the budget's allowance, for either objective
        // (evoreg.h: the run stops before its first evaluation).
        c.simplex.preprocess_factor = 4;
        const double penalty = EVOREG_REAL_TO_DOUBLE(c.penalty);
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &c);
        assert_true(r.evaluations > 0);
        const evoreg_evaluation e = ev.at(scene.view, tmpl.view, c, r.pose);
        assert_memory_equal(&e.error, &r.error, sizeof r.error);
        const Reference ref = reference(scene.view, tmpl.view, penalty, r.pose);
        assert_true(e.n_in > 0 && ref.var_a > 0 && ref.var_t > 0);
        evoreg_config ssd = c;
        ssd.objective = EVOREG_OBJECTIVE_SSD;
        assert_true(ev.at(scene.view, tmpl.view, ssd, r.pose).error != r.error);
        const double want =
            scale * (1.0 - EVOREG_REAL_TO_DOUBLE(r.score)) + penalty * double(e.n_out);
        const double means = 0.25 * (1.0 / ref.var_a + 1.0 / ref.var_t);
        assert_near(
            EVOREG_ERROR_TO_DOUBLE(r.error), want,
            scale * (means + score_step) + build_tolerance(scale, want) + scale_rounding(scale));
    }
    image_free(&scene);
}

// ---- The exhaustive and certify against a brute-force scan --------------

// A scale in [s_min, s_max] whose footprint is a x b, or 0 if none: the
// middle of the exact interval of round(W s) = a and round(H s) = b, or a
// point of it (test_exhaustive.c's rule).
int scale_for(const evoreg_image &t, int32_t a, int32_t b, const evoreg_config &c,
              evoreg_real *out) {
    double lo = a <= 1 ? 0.0 : (a - 0.5) / t.width, hi = (a + 0.5) / t.width;
    lo = fmax(lo, b <= 1 ? 0.0 : (b - 0.5) / t.height);
    hi = fmin(fmin(hi, (b + 0.5) / t.height), EVOREG_REAL_TO_DOUBLE(c.s_max));
    lo = fmax(lo, EVOREG_REAL_TO_DOUBLE(c.s_min));
    for (int k = 0; k <= 64 && lo <= hi; ++k) {
        const evoreg_real s = EVOREG_REAL(lo + (hi - lo) * (k == 0 ? 0.5 : k / 64.0));
        int32_t fw, fh;
        if (s < c.s_min || s > c.s_max) continue;
        assert_ok(evoreg_footprint(t.width, t.height, s, &fw, &fh));
        if (fw == a && fh == b) return *out = s, 1;
    }
    return 0;
}

struct Minimum {
    evoreg_error error;
    int32_t x, y, fw, fh;
};

// Every footprint size between the scale limits, ascending, at every
// position of the bounds (y outer, x inner): the first least error.
Minimum brute_force(const evoreg_image &scene, const evoreg_image &tmpl, const evoreg_config &c) {
    Evaluator ev;
    int32_t a0, b0, a1, b1;
    assert_ok(evoreg_footprint(tmpl.width, tmpl.height, c.s_min, &a0, &b0));
    assert_ok(evoreg_footprint(tmpl.width, tmpl.height, c.s_max, &a1, &b1));
    Minimum best = {0, 0, 0, 0, 0};
    bool have = false;
    for (int32_t a = a0; a <= a1; ++a)
        for (int32_t b = b0; b <= b1; ++b) {
            evoreg_real s;
            if (!scale_for(tmpl, a, b, c, &s)) continue;
            for (int32_t y = c.y_min; y <= c.y_max; ++y)
                for (int32_t x = c.x_min; x <= c.x_max; ++x) {
                    const evoreg_evaluation e = ev.at(scene, tmpl, c, evoreg_pose{x, y, s});
                    if (!have || e.error < best.error)
                        best = Minimum{e.error, x, y, a, b}, have = true;
                }
        }
    return best;
}

// The result is the minimum, certified.
void assert_minimum(const evoreg_result &r, const Minimum &m) {
    if (r.pose.x != m.x || r.pose.y != m.y || r.fw != m.fw || r.fh != m.fh ||
        memcmp(&r.error, &m.error, sizeof m.error) != 0)
        fail_msg("found (%d, %d) %dx%d error %.9g; brute force (%d, %d) %dx%d error %.9g", r.pose.x,
                 r.pose.y, r.fw, r.fh, EVOREG_ERROR_TO_DOUBLE(r.error), m.x, m.y, m.fw, m.fh,
                 EVOREG_ERROR_TO_DOUBLE(m.error));
    assert_int_equal(r.certified, 1);
}

// A small scene and a template cut from it and changed (gain and offset,
// gamma), under penalties 1000, 40 and 0: the exhaustive method, and auto
// with certify, return exactly the minimum of a scan of every footprint
// and position through evoreg_evaluate(), which is the truth; bounds reach
// past the scene (the proof prunes by the zero-mean bound, test_certify.cpp).
void exhaustive_and_certify_match_brute_force(void **) {
    test_image camera = image_load("camera.png");
    const Pixels scene = crop(camera.view, 100, 70, 44, 38);
    for (int k = 0; k < 3; ++k) {
        const Pixels cut = crop(scene.view, 17, 11, 13, 11);
        const Pixels tmpl =
            k != 1 ? changed(cut.view, gain_offset) : changed(cut.view, gamma_curve);
        evoreg_config c = zncc_config(scene.view, tmpl.view);
        c.s_min = EVOREG_REAL(0.8);
        c.s_max = EVOREG_REAL(1.2);
        c.x_min = -3, c.x_max = 36, c.y_min = -2, c.y_max = 30;
        const double penalties[3] = {1000.0, 40.0, 0.0};
        c.penalty = EVOREG_REAL(penalties[k]);
        const Minimum m = brute_force(scene.view, tmpl.view, c);
        assert_true(m.x == 17 && m.y == 11 && m.fw == 13 && m.fh == 11);
        evoreg_config ex = c;
        ex.method = EVOREG_METHOD_EXHAUSTIVE;
        ex.budget = UINT32_MAX;
        ex.pixel_budget = 0;
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &ex);
        assert_minimum(r, m);
        evoreg_config proof = c;
        proof.certify = 1;
        proof.budget = UINT32_MAX;
        proof.pixel_budget = 0;
        assert_minimum(register_ok(&scene.view, &tmpl.view, &proof), m);
    }
    image_free(&camera);
}

// ---- The config ------------------------------------------------------------

// The objective's names; an objective that is not one (past the list,
// negative) refused with EVOREG_ERR_CONFIG by every entry point that takes
// a config, nothing written; a config too short to hold the field gets
// SSD (what its library computed; the default is ZNCC), whatever lies past
// its size.
void objective_field_is_checked(void **) {
    assert_string_equal(evoreg_objective_name(EVOREG_OBJECTIVE_SSD), "ssd");
    assert_string_equal(evoreg_objective_name(EVOREG_OBJECTIVE_ZNCC), "zncc");
    const int32_t unknown[] = {EVOREG_OBJECTIVE_COUNT_, 7, -1, INT32_MIN, INT32_MAX};
    for (const int32_t o : unknown)
        assert_null(evoreg_objective_name(static_cast<evoreg_objective>(o)));

    test_image camera = image_load("camera.png");
    const Pixels scene = crop(camera.view, 0, 0, 64, 64);
    const Pixels tmpl = crop(camera.view, 20, 20, 16, 16);
    evoreg_config good = zncc_config(scene.view, tmpl.view);
    size_t need = 0;
    assert_ok(evoreg_workspace_size(&good, 64, 64, 16, 16, &need));
    std::vector<uint8_t> ws(need);
    const evoreg_pose pose = {23, 18,
                              EVOREG_REAL(1.0)};  // near the template's own place, not at it
    for (const int32_t o : unknown) {
        evoreg_config c = good;
        c.objective = static_cast<evoreg_objective>(o);
        size_t size = 12345;
        assert_int_equal(evoreg_workspace_size(&c, 64, 64, 16, 16, &size), EVOREG_ERR_CONFIG);
        assert_int_equal(size, 12345);
        evoreg_evaluation e, e0;
        memset(&e, 0x5A, sizeof e), memcpy(&e0, &e, sizeof e);
        assert_int_equal(evoreg_evaluate(&scene.view, &tmpl.view, &c, pose, ws.data(), need, &e),
                         EVOREG_ERR_CONFIG);
        assert_memory_equal(&e, &e0, sizeof e);
        evoreg_result r, r0;
        memset(&r, 0x5A, sizeof r), memcpy(&r0, &r, sizeof r);
        assert_int_equal(evoreg_register(&scene.view, &tmpl.view, &c, ws.data(), need, &r),
                         EVOREG_ERR_CONFIG);
        assert_memory_equal(&r, &r0, sizeof r);
        // Too short a config to hold the field: not read; the default.
        c.size = uint32_t(offsetof(evoreg_config, objective));
        evoreg_evaluation short_e;
        assert_ok(evoreg_workspace_size(&c, 64, 64, 16, 16, &size));
        assert_ok(evoreg_evaluate(&scene.view, &tmpl.view, &c, pose, ws.data(), need, &short_e));
        evoreg_config ssd = good;
        ssd.objective = EVOREG_OBJECTIVE_SSD;
        evoreg_evaluation ssd_e, z_e;
        assert_ok(evoreg_evaluate(&scene.view, &tmpl.view, &ssd, pose, ws.data(), need, &ssd_e));
        assert_ok(evoreg_evaluate(&scene.view, &tmpl.view, &good, pose, ws.data(), need, &z_e));
        assert_memory_equal(&short_e.error, &ssd_e.error, sizeof ssd_e.error);
        assert_true(z_e.error != ssd_e.error);
    }
    image_free(&camera);
}

// ---- Streaming under a workspace limit -----------------------------------

size_t workspace_for(const evoreg_config &c, const evoreg_image &scene, const evoreg_image &tmpl,
                     evoreg_status *status = nullptr) {
    size_t n = 0;
    const evoreg_status st =
        evoreg_workspace_size(&c, scene.width, scene.height, tmpl.width, tmpl.height, &n);
    if (status != nullptr)
        *status = st;
    else
        assert_ok(st);
    return st == EVOREG_OK ? n : 0;
}

// The smallest limit evoreg_workspace_size() accepts, by bisection.
uint64_t least_limit(evoreg_config c, const evoreg_image &scene, const evoreg_image &tmpl) {
    uint64_t lo = 1, hi = workspace_for(c, scene, tmpl);
    while (hi - lo > 1) {
        c.workspace_limit = lo + (hi - lo) / 2;
        evoreg_status st;
        workspace_for(c, scene, tmpl, &st);
        assert_true(st == EVOREG_OK || st == EVOREG_ERR_WORKSPACE);
        (st == EVOREG_OK ? hi : lo) = c.workspace_limit;
    }
    return hi;
}

// The plan the library makes for a config (validate.h): whether it streams.
Geometry plan_of(const evoreg_config &c, const evoreg_image &scene, const evoreg_image &tmpl) {
    Geometry g;
    assert_ok(check_config(&c, scene.width, scene.height, tmpl.width, tmpl.height, &g));
    return g;
}

void assert_identical(const evoreg_result &a, const evoreg_result &b) {
    assert_same_result(&a, &b);
    assert_int_equal(a.fw, b.fw);
    assert_int_equal(a.fh, b.fh);
    assert_int_equal(a.preprocess_pixel_comparisons, b.preprocess_pixel_comparisons);
    assert_memory_equal(&a.score, &b.score, sizeof a.score);
    assert_memory_equal(&a.rival_score, &b.rival_score, sizeof a.rival_score);
    assert_int_equal(a.settled, b.settled);
    assert_int_equal(a.reliable, b.reliable);
    assert_int_equal(a.saturated, b.saturated);
}

// auto, and simplex from the pyramid, with the zero-mean objective under
// limits from the smallest (which streams the scene's pyramid levels, so
// the local searches take the streamed rows' moments) to the unlimited
// size: every result the unlimited run's, bit for bit; and evaluate with
// footprints larger than a limited cache (the objective's rows streamed).
void streamed_runs_match_the_unlimited(void **) {
    test_image camera = image_load("camera.png");
    uint64_t rng = 1912;
    const evoreg_method methods[2] = {EVOREG_METHOD_AUTO, EVOREG_METHOD_SIMPLEX};
    int streamed_levels = 0;
    for (int k = 0; k < 4; ++k) {
        // Crops at the scene's edges (left, top, right, bottom), so that
        // the local searches' streamed rows meet clipped footprints.
        const int32_t w = test_rand_range(&rng, 30, 80), h = test_rand_range(&rng, 30, 80);
        int32_t x = test_rand_range(&rng, 0, 256 - w), y = test_rand_range(&rng, 0, 256 - h);
        if (k == 0) x = 0;
        if (k == 1) y = 0;
        if (k == 2) x = 256 - w;
        if (k == 3) y = 256 - h;
        const Pixels cut = crop(camera.view, x, y, w, h);
        const Pixels tmpl =
            k % 2 == 0 ? changed(cut.view, gain_offset) : changed(cut.view, gamma_curve);
        evoreg_config c = zncc_config(camera.view, tmpl.view);
        c.method = methods[k % 2];
        c.preprocess = EVOREG_PREPROCESS_PYRAMID;
        c.budget = 300;
        c.x_min = c.y_min = -10;
        c.x_max = c.y_max = 240;
        // Small penalties, so that clipped footprints' errors decide
        // candidates too.
        const double penalties[4] = {0.0, 1.0, 4.0, 1000.0};
        c.penalty = EVOREG_REAL(penalties[k]);
        const evoreg_result want = register_ok(&camera.view, &tmpl.view, &c);
        const uint64_t full = workspace_for(c, camera.view, tmpl.view),
                       least = least_limit(c, camera.view, tmpl.view);
        assert_true(least < full);
        for (int step = 0; step <= 3; ++step) {
            evoreg_config l = c;
            l.workspace_limit = least + (full - least) * uint64_t(step * step) / 9;
            assert_true(workspace_for(l, camera.view, tmpl.view) <= l.workspace_limit);
            const Geometry g = plan_of(l, camera.view, tmpl.view);
            if (step == 0) assert_true(g.streams);
            streamed_levels += g.scene_from > 1;
            assert_identical(register_ok(&camera.view, &tmpl.view, &l), want);
        }
        // Evaluations of footprints up to 1.5 times the template's under
        // the smallest limit, which streams the larger ones' rows.
        evoreg_config e = c;
        e.method = EVOREG_METHOD_SIMPLEX;
        e.preprocess = EVOREG_PREPROCESS_NONE;
        e.s_max = EVOREG_REAL(1.5);
        evoreg_config el = e;
        el.workspace_limit = least_limit(e, camera.view, tmpl.view);
        assert_true(plan_of(el, camera.view, tmpl.view).streams);
        Evaluator ev, ev_limited;
        for (int i = 0; i < 40; ++i) {
            const evoreg_pose p = random_pose(&rng, camera.view, tmpl.view, e);
            const evoreg_evaluation a = ev.at(camera.view, tmpl.view, e, p);
            const evoreg_evaluation b = ev_limited.at(camera.view, tmpl.view, el, p);
            assert_true(ev_limited.ws.size() <= el.workspace_limit);
            assert_memory_equal(&a.error, &b.error, sizeof a.error);
            assert_int_equal(a.n_in, b.n_in);
        }
    }
    assert_true(streamed_levels >= 4);  // the smallest limits streamed the scene's levels
    image_free(&camera);
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(add_moments_matches_loops),
        cmocka_unit_test(window_sums_matches_loops),
        cmocka_unit_test(template_sums_match_loops),
        cmocka_unit_test(centred_is_exact_below_2_24),
        cmocka_unit_test(centred_is_exact_above_2_24),
        cmocka_unit_test(scale_is_twice_the_template_variance),
        cmocka_unit_test(error_on_hand_sums),
        cmocka_unit_test(error_above_2_24),
        cmocka_unit_test(evaluate_matches_the_formula),
        cmocka_unit_test(evaluate_is_invariant_where_ssd_is_not),
        cmocka_unit_test(auto_finds_changed_templates),
        cmocka_unit_test(every_method_reports_the_objective),
        cmocka_unit_test(exhaustive_and_certify_match_brute_force),
        cmocka_unit_test(objective_field_is_checked),
        cmocka_unit_test(streamed_runs_match_the_unlimited),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
