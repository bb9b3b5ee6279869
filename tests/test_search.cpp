// The pieces of the coarse-to-fine search, through the library's internals:
// every footprint size enumerated exactly, the footprint cache's pool
// returning the right template whatever it evicted, the verdict's score
// against a double-precision reference.
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

extern "C" {
#include <cmocka.h>
}

#include "../lib/objective/footprint_cache.h"
#include "../lib/common/numeric.h"
#include "../lib/common/footprint_sizes.h"
#include "../lib/kernels/box_filter.h"
#include "../lib/kernels/image_pyramid.h"
#include "../lib/objective/objective.h"
#include "../lib/kernels/resample.h"
#include "../lib/objective/verdict.h"
#include "../lib/common/workspace.h"

using namespace evoreg;

namespace {

uint64_t next(uint64_t *s) {  // SplitMix64
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
int32_t range(uint64_t *s, int32_t lo, int32_t hi) {
    return lo + int32_t(next(s) % uint64_t(hi - lo + 1));
}

// Every footprint of a w x h template for s in [lo, hi], by brute force: a
// scale sweep far finer than any size's interval, in the build's own
// footprint rule, plus both limits.
int brute_sizes(int32_t w, int32_t h, real lo, real hi, Footprint *out, int cap) {
    int n = 0;
    const int steps = 200000;
    for (int k = 0; k <= steps; ++k) {
        const real s = k == steps ? hi : lo + (hi - lo) * real(float(k) / float(steps));
        const Footprint f = footprint_of(w, h, s);
        if (n == 0 || !(out[n - 1] == f)) {
            assert_true(n < cap);
            out[n++] = f;
        }
    }
    return n;
}

void every_footprint_size(void **) {
    static Footprint brute[4096];
    uint64_t seed = 5;
    for (int trial = 0; trial < 60; ++trial) {
        const int32_t w = range(&seed, 1, 300), h = range(&seed, 1, 300);
        real lo = real(float(range(&seed, 1, 1000)) / 1000.0f);
        real hi = lo + real(float(range(&seed, 0, 1500)) / 1000.0f);
        if (trial == 0) lo = hi = real(1);  // one scale
        const int n = brute_sizes(w, h, lo, hi, brute, 4096);
        FootprintSizes sizes(w, h, lo, hi);
        Footprint f;
        real s;
        int k = 0;
        while (sizes.next(&f, &s)) {
            // Ascending, each given by its scale, within the limits.
            assert_true(s >= lo && s <= hi);
            assert_true(footprint_of(w, h, s) == f);
            // The sweep found it too, in the same order.
            while (k < n && !(brute[k] == f)) ++k;
            assert_true(k < n);
            ++k;
        }
        // And nothing the sweep found was skipped: count them.
        FootprintSizes again(w, h, lo, hi);
        int count = 0;
        while (again.next(&f, &s)) ++count;
        assert_int_equal(count, n);
    }
}

// A 254 px template gets its 254 px footprint (the old exhaustive's grid
// stepped past it).
void the_template_size_itself(void **) {
    FootprintSizes sizes(254, 254, real(0.9), real(1.0));
    Footprint f, last = {0, 0};
    real s;
    while (sizes.next(&f, &s)) last = f;
    assert_int_equal(last.w, 254);
    assert_int_equal(last.h, 254);
}

void cache_returns_the_right_template(void **) {
    uint64_t seed = 11;
    const int32_t tw = 37, th = 29;
    uint8_t tmpl[37 * 29];
    for (auto &v : tmpl) v = uint8_t(next(&seed));
    const ImageView t{tmpl, tw, th, size_t(tw)};
    const int32_t max_w = 60, max_h = 50;
    static unsigned char space[1 << 16];
    Arena arena(space, sizeof space);
    FootprintCache cache;
    assert_true(cache.carve(arena, 2, size_t(max_w) * max_h,
                            FootprintCache::pool_for(2, size_t(max_w) * max_h)));
    static uint8_t expect[60 * 50];
    for (int k = 0; k < 3000; ++k) {
        // Mostly small sizes near each other, some large: evictions of
        // every kind, two template ids.
        const bool large = next(&seed) % 8 == 0;
        const int32_t fw = large ? range(&seed, 40, max_w) : range(&seed, 1, 14);
        const int32_t fh = large ? range(&seed, 30, max_h) : range(&seed, 1, 12);
        const uint32_t id = uint32_t(next(&seed) % 2);
        const uint8_t *got = cache.get(t, id, fw, fh);
        resample(t, expect, fw, fh, size_t(fw));
        assert_memory_equal(got, expect, size_t(fw) * size_t(fh));
    }
}

// A pool smaller than the largest footprint (a workspace limit): entries up
// to its max_area come back right, larger ones are refused (nullptr), and
// the refusal evicts nothing.
void small_pool_refuses_large_footprints(void **) {
    uint64_t seed = 5;
    uint8_t tmpl[40 * 30];
    for (auto &v : tmpl) v = uint8_t(next(&seed));
    const ImageView t{tmpl, 40, 30, 40};
    static unsigned char space[1 << 14];
    Arena arena(space, sizeof space);
    FootprintCache cache;
    assert_true(cache.carve(arena, 4, 700, 704));
    static uint8_t expect[80 * 60];
    for (int k = 0; k < 2000; ++k) {
        const int32_t fw = range(&seed, 1, 80), fh = range(&seed, 1, 60);
        const uint8_t *got = cache.get(t, 0, fw, fh);
        if (fw * fh > 700) {
            assert_null(got);
            continue;
        }
        resample(t, expect, fw, fh, size_t(fw));
        assert_memory_equal(got, expect, size_t(fw) * size_t(fh));
    }
}

// A template streamed a row at a time, any columns of any row, gives the
// pixels resample() writes.
void streamed_rows_equal_the_resample(void **) {
    uint64_t seed = 9;
    static uint8_t tmpl[90 * 70], whole[200 * 150], room[200];
    static Tap taps[200];
    ColumnTaps column_taps;
    column_taps.set_room(taps);
    for (auto &v : tmpl) v = uint8_t(next(&seed));
    for (int k = 0; k < 300; ++k) {
        const int32_t tw = range(&seed, 1, 90), th = range(&seed, 1, 70);
        const ImageView t{tmpl, tw, th, 90};
        const int32_t fw = range(&seed, 1, 200), fh = range(&seed, 1, 150);
        resample(t, whole, fw, fh, size_t(fw));
        FootprintRows rows(nullptr, t, fw, fh, room, &column_taps);
        for (int n = 0; n < 8; ++n) {
            const int32_t j = range(&seed, 0, fh - 1);
            const int32_t i0 = range(&seed, 0, fw - 1), i1 = range(&seed, i0 + 1, fw);
            const uint8_t *row = rows.row(j, i0, i1);
            assert_memory_equal(row + i0, whole + size_t(j) * size_t(fw) + i0, size_t(i1 - i0));
        }
    }
}

// Every level of a pyramid, stored or streamed from any level on, equals
// the 2x2 means taken level by level; odd sides included.
void streamed_levels_equal_the_means(void **) {
    uint64_t seed = 13;
    static uint8_t image[131 * 97], levels[8][131 * 97], out[131];
    for (auto &v : image) v = uint8_t(next(&seed));
    const ImageView base{image, 131, 97, 131};
    ImageView ref[8] = {base};
    for (int k = 1; k < 6; ++k) {
        box_filter(ref[k - 1], 2, levels[k]);
        ref[k] = ImageView{levels[k], ref[k - 1].width / 2, ref[k - 1].height / 2,
                           size_t(ref[k - 1].width / 2)};
    }
    for (int first = 1; first <= 6; ++first) {
        static unsigned char space[1 << 15];
        Arena arena(space, sizeof space);
        ImagePyramid p;
        assert_true(p.carve(arena, base, 5, first));
        assert_true(sizeof space - arena.remaining() <= ImagePyramid::bytes(131, 97, 5, first) + 15);
        for (int k = 1; k <= 5; ++k) {
            assert_int_equal(p.width(k), ref[k].width);
            assert_int_equal(p.height(k), ref[k].height);
            assert_int_equal(p.stored(k), k >= first);
            for (int32_t r = 0; r < ref[k].height; ++r) {
                const int32_t c0 = range(&seed, 0, ref[k].width - 1);
                const int32_t n = range(&seed, 1, ref[k].width - c0);
                assert_memory_equal(p.row(k, r, c0, n, out), ref[k].row(r) + c0, size_t(n));
            }
        }
    }
}

double score_reference(const uint8_t *a, size_t stride, const uint8_t *b, int w, int h) {
    double sa = 0, sb = 0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) sa += a[j * stride + i], sb += b[j * w + i];
    const double ma = sa / (w * h), mb = sb / (w * h);
    double c = 0, va = 0, vb = 0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const double da = a[j * stride + i] - ma, db = b[j * w + i] - mb;
            c += da * db, va += da * da, vb += db * db;
        }
    return va == 0 || vb == 0 ? 0 : c / sqrt(va * vb);
}

void score_matches_reference(void **) {
    uint64_t seed = 3;
    static uint8_t scene[120 * 100], t[60 * 60];
    for (auto &v : scene) v = uint8_t(next(&seed));
    const ImageView sv{scene, 120, 100, 120};
    for (int k = 0; k < 40; ++k) {
        const int32_t w = range(&seed, 2, 60), h = range(&seed, 2, 60);
        const int32_t x = range(&seed, 0, 120 - w), y = range(&seed, 0, 100 - h);
        // Half the cases: the scene itself plus noise (high scores).
        for (int i = 0; i < w * h; ++i) {
            const int v = scene[(y + i / w) * 120 + x + i % w];
            t[i] = k % 2 ? uint8_t(next(&seed)) : uint8_t(v / 2 + int(next(&seed) % 20));
        }
        const double want = score_reference(scene + y * 120 + x, 120, t, w, h);
        FootprintRows rows(t, sv, w, h, nullptr, nullptr);
        const double got = double(match_score(sv, rows, w, h, x, y));
        assert_true(fabs(got - want) < 2e-3);
    }
    // Footprints whose centred sums pass 2^31 (the score then divides by
    // the product of the roots): 0/255 noise, 400 x 400, against itself
    // dimmed plus noise, and against its negative.
    static uint8_t big[400 * 400], near_copy[400 * 400];
    for (auto &v : big) v = next(&seed) & 1 ? 255 : 0;
    for (int i = 0; i < 400 * 400; ++i)
        near_copy[i] = uint8_t(big[i] ? 200 + next(&seed) % 50 : next(&seed) % 50);
    const ImageView bv{big, 400, 400, 400};
    FootprintRows copy_rows(near_copy, bv, 400, 400, nullptr, nullptr);
    const double want = score_reference(big, 400, near_copy, 400, 400);
    assert_true(want > 0.9);
    assert_true(fabs(double(match_score(bv, copy_rows, 400, 400, 0, 0)) - want) < 2e-3);
    for (int i = 0; i < 400 * 400; ++i) near_copy[i] = uint8_t(255 - big[i]);
    FootprintRows negative_rows(near_copy, bv, 400, 400, nullptr, nullptr);
    assert_true(fabs(double(match_score(bv, negative_rows, 400, 400, 0, 0)) + 1) < 2e-3);
    // A template of a gray level or two (a crop of a flat, blurred region:
    // its variance about 1): the means' rounding alone, at a whole gray
    // level, moved such a score by 0.05 (0.797 for 0.851 in a traced case).
    for (int k = 0; k < 20; ++k) {
        const int32_t w = range(&seed, 20, 60), h = range(&seed, 20, 60);
        const int32_t x = range(&seed, 0, 120 - w), y = range(&seed, 0, 100 - h);
        for (int i = 0; i < w * h; ++i) {
            const int v = scene[(y + i / w) * 120 + x + i % w];
            t[i] = uint8_t(100 + (v > 128) + (next(&seed) % 4 == 0));
        }
        const double exact = score_reference(scene + y * 120 + x, 120, t, w, h);
        FootprintRows rows(t, sv, w, h, nullptr, nullptr);
        assert_true(fabs(double(match_score(sv, rows, w, h, x, y)) - exact) < 2e-3);
    }
    // Flat: 0; fully outside: 0.
    memset(t, 7, sizeof t);
    FootprintRows flat(t, sv, 10, 10, nullptr, nullptr);
    assert_true(match_score(sv, flat, 10, 10, 5, 5) == real(0));
    assert_true(match_score(sv, flat, 10, 10, 200, 5) == real(0));
}

// The float build's own log and exp (no libm) stay within 3 ulp of the
// exact values over annealing's range and beyond.
void log_and_exp_without_libm(void **) {
    for (float v = 1e-30f; v < 1e30f; v *= 1.0013f) {
        const double exact = log((double)v);
        const double ulp = nextafterf((float)exact, INFINITY) - (float)exact;
        assert_true(fabs((double)evoreg::real_log(v) - exact) <= 3 * fabs(ulp) + 1e-45);
    }
    for (float v = -87.0f; v < 88.0f; v += 0.00037f) {
        const double exact = exp((double)v);
        assert_true(fabs((double)evoreg::real_exp(v) - exact) <= 2.5e-7 * exact);
    }
    assert_true(evoreg::real_exp(-100.0f) == 0.0f);
    assert_true(evoreg::real_exp(100.0f) > 1e38f);  // past float's range: infinity
    assert_true(evoreg::real_log(0.0f) < -1e38f);
    // The integer logarithm both builds use for annealing's noise: within
    // 2^-15 of ln over Q16.16's whole positive range.
    for (double v = 1; v < 2147483647.0; v *= 1.0007) {
        const int32_t raw = (int32_t)v;
        const double got = evoreg::log_q16(raw) / 65536.0, exact = log(raw / 65536.0);
        assert_true(fabs(got - exact) <= 1.0 / 32768);
    }
}

}  // namespace

int main() {
    const CMUnitTest tests[] = {
        cmocka_unit_test(every_footprint_size),
        cmocka_unit_test(log_and_exp_without_libm),
        cmocka_unit_test(the_template_size_itself),
        cmocka_unit_test(cache_returns_the_right_template),
        cmocka_unit_test(small_pool_refuses_large_footprints),
        cmocka_unit_test(streamed_rows_equal_the_resample),
        cmocka_unit_test(streamed_levels_equal_the_means),
        cmocka_unit_test(score_matches_reference),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
