// The verdict's pieces (lib/objective/verdict.h) on the cases the
// registrations rarely reach, in both builds: the score on footprints whose
// centred sums pass 2^31, and the rival scan's edges. (test_search holds
// the score to a double-precision reference on the float build.)
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

extern "C" {
#include <cmocka.h>

#include "support.h"
}

#include "../lib/objective/objective.h"
#include "../lib/objective/verdict.h"

using namespace evoreg;

namespace {

// 0/255 noise over 400 x 400, whose centred sums pass 2^31 (the score then
// divides by the product of the roots): against itself dimmed plus noise
// nearly 1, against its negative -1.
void score_of_large_footprints(void **) {
    static uint8_t big[400 * 400], other[400 * 400];
    uint64_t seed = 77;
    for (auto &v : big) v = test_rand(&seed) & 1 ? 255 : 0;
    for (int i = 0; i < 400 * 400; ++i)
        other[i] = uint8_t(big[i] ? 200 + test_rand(&seed) % 50 : test_rand(&seed) % 50);
    const ImageView bv{big, 400, 400, 400};
    FootprintRows near_rows(other, bv, 400, 400, nullptr, nullptr);
    const real near = match_score(bv, near_rows, 400, 400, 0, 0);
    assert_true(near > real(0.98) && near <= real(1));
    for (int i = 0; i < 400 * 400; ++i) other[i] = uint8_t(255 - big[i]);
    FootprintRows negative_rows(other, bv, 400, 400, nullptr, nullptr);
    assert_true(match_score(bv, negative_rows, 400, 400, 0, 0) < real(-0.999));
}

// The rival scan's edges: a flat template correlates at no shift (step 1);
// one constant along its rows at every shift (the longest power of two
// under its width and within `most`); an empty region costs nothing and
// finds nothing; corners lie on the grid through the centre even when the
// centre lies outside the region.
void rival_scan_edges(void **) {
    static uint8_t flat[40 * 20], rows[40 * 20], scene[120 * 100];
    memset(flat, 90, sizeof flat);
    for (int i = 0; i < 40 * 20; ++i) rows[i] = uint8_t(i / 40 * 11);
    const ImageView fv{flat, 40, 20, 40};
    FootprintRows flat_rows(flat, fv, 40, 20, nullptr, nullptr);
    assert_int_equal(rival_scan_step(flat_rows, 40, 20, 16), 1);
    FootprintRows row_rows(rows, fv, 40, 20, nullptr, nullptr);
    assert_int_equal(rival_scan_step(row_rows, 40, 20, 16), 16);
    assert_int_equal(rival_scan_step(row_rows, 40, 20, 64), 32);
    uint64_t seed = 5;
    for (auto &v : scene) v = uint8_t(test_rand(&seed));
    const ImageView sv{scene, 120, 100, 120};
    RivalScan scan = {{10, 10, 9, 50}, 2, 30, 30, 0};
    assert_int_equal(rival_scan_cost(40, 20, scan), 0);
    scan.region[2] = 60, scan.region[3] = 9;
    assert_int_equal(rival_scan_cost(40, 20, scan), 0);
    SampledMinima m;
    sampled_minima(sv, flat_rows, 40, 20, scan, &m);
    assert_int_equal(m.count, 0);
    const RivalScan outside = {{200, 0, 260, 50}, 2, 210, 10, 0};
    sampled_minima(sv, flat_rows, 40, 20, outside, &m);
    assert_int_equal(m.count, 0);
    const RivalScan left = {{20, 10, 70, 60}, 4, -7, 33, 0};
    sampled_minima(sv, row_rows, 40, 20, left, &m);
    assert_true(m.count > 0);
    for (int32_t k = 0; k < m.count; ++k) {
        assert_true(m.x[k] >= 20 && m.x[k] <= 70 && m.y[k] >= 10 && m.y[k] <= 60);
        assert_int_equal(((m.x[k] + 7) % 4 + 4) % 4, 0);
        assert_int_equal(((m.y[k] - 33) % 4 + 4) % 4, 0);
    }
}

// The score's other edges: a flat template or a flat scene under the
// footprint scores 0; a scene of low contrast (centred sum below 2^31)
// against a template of high contrast (above it), a linear copy of it,
// scores 1 (the centred sums' roots taken apart: 2000 and 50800).
void score_of_flat_and_unequal_sides(void **) {
    static uint8_t noise[400 * 400], low[400 * 400], flat[400 * 400];
    for (int i = 0; i < 400 * 400; ++i) {  // a checkerboard: means exact
        noise[i] = (i / 400 + i % 400) & 1 ? 254 : 0;
        low[i] = uint8_t(noise[i] ? 110 : 100);
    }
    memset(flat, 90, sizeof flat);
    const ImageView nv{noise, 400, 400, 400}, lv{low, 400, 400, 400}, fv{flat, 400, 400, 400};
    FootprintRows flat_rows(flat, fv, 400, 400, nullptr, nullptr);
    assert_true(match_score(nv, flat_rows, 400, 400, 0, 0) == real(0));
    FootprintRows noise_rows(noise, nv, 400, 400, nullptr, nullptr);
    assert_true(match_score(fv, noise_rows, 400, 400, 0, 0) == real(0));
    const real same = match_score(lv, noise_rows, 400, 400, 0, 0);
    assert_true(same > real(0.999) && same <= real(1));
    FootprintRows low_rows(low, lv, 400, 400, nullptr, nullptr);
    const real mirrored = match_score(nv, low_rows, 400, 400, 0, 0);
    assert_true(mirrored > real(0.999) && mirrored <= real(1));
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(score_of_large_footprints),
        cmocka_unit_test(rival_scan_edges),
        cmocka_unit_test(score_of_flat_and_unequal_sides),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
