// The template mask (evoreg_config's mask), in both builds:
//   - its kernels (lib/kernels/mask.h): the resampled mask against the
//     resampling formula written out (a footprint pixel counts when every
//     template pixel its bilinear sample weighs counts), the levels' and
//     the grid's masks against plain loops, the masked sums against loops;
//   - through the public API: evoreg_evaluate() against a double reference
//     of both objectives over the pixels that count, inside, clipped and
//     outside the scene (counts exact); template pixels the mask leaves out
//     change no result of any method, bit for bit, where without the mask
//     they do; a mask that counts every pixel is no mask; an occluded
//     template found, and judged reliable, with its mask; the exhaustive
//     (no bound with a mask) the minimum of a brute-force scan; the field's
//     checks, the workspace's size and its macros.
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

#include "../lib/kernels/mask.h"

using namespace evoreg;

namespace {

// An image the test owns, and its view.
struct Pixels {
    std::vector<uint8_t> px;
    evoreg_image view;
};

Pixels blank(int32_t w, int32_t h, size_t stride, uint8_t v) {
    Pixels p;
    p.px.assign(stride * size_t(h), v);
    p.view = evoreg_image{p.px.data(), w, h, stride};
    return p;
}

Pixels crop(const evoreg_image &src, int32_t x, int32_t y, int32_t w, int32_t h) {
    Pixels p = blank(w, h, size_t(w), 0);
    for (int32_t j = 0; j < h; ++j)
        memcpy(&p.px[size_t(j) * size_t(w)], src.pixels + size_t(y + j) * src.stride + size_t(x),
               size_t(w));
    return p;
}

Pixels resized(const evoreg_image &src, int32_t w, int32_t h) {
    Pixels p = blank(w, h, size_t(w), 0);
    assert_ok(evoreg_resample(&src, p.px.data(), w, h, size_t(w)));
    return p;
}

uint8_t at(const evoreg_image &im, int32_t x, int32_t y) {
    return im.pixels[size_t(y) * im.stride + size_t(x)];
}

// A mask of w x h (rows `stride` apart, padding 7s) that counts all but a
// rectangle covering about `hidden` of its area, at a seeded place; the
// rectangle's pixels are 0, the others a nonzero value of the generator's.
Pixels occluding_mask(int32_t w, int32_t h, size_t stride, double hidden, uint64_t *rng,
                      int32_t rect[4]) {
    Pixels m = blank(w, h, stride, 7);
    const int32_t rw = int32_t(ceil(sqrt(hidden) * w)), rh = int32_t(ceil(hidden * w * h / rw));
    rect[0] = test_rand_range(rng, 0, w - rw),
    rect[1] = test_rand_range(rng, 0, h - (rh < h ? rh : h));
    rect[2] = rect[0] + rw, rect[3] = rect[1] + (rh < h ? rh : h);
    for (int32_t y = 0; y < h; ++y)
        for (int32_t x = 0; x < w; ++x) {
            const bool in = x >= rect[0] && x < rect[2] && y >= rect[1] && y < rect[3];
            m.px[size_t(y) * stride + size_t(x)] =
                in ? 0 : uint8_t(1 + test_rand_range(rng, 0, 254));
        }
    return m;
}

// The template's pixels where the mask does not count replaced by noise.
Pixels scribbled(const evoreg_image &tmpl, const evoreg_image &mask, uint64_t seed) {
    Pixels t = crop(tmpl, 0, 0, tmpl.width, tmpl.height);
    uint64_t rng = seed;
    for (int32_t y = 0; y < tmpl.height; ++y)
        for (int32_t x = 0; x < tmpl.width; ++x)
            if (at(mask, x, y) == 0)
                t.px[size_t(y) * size_t(tmpl.width) + size_t(x)] = uint8_t(test_rand(&rng));
    return t;
}

// ---- The kernels -------------------------------------------------------

// One axis of the resampling rule as evoreg.h writes it: destination i of
// n from m source pixels samples at uq = round((2i + 1) m 2^8 / (2n)) - 2^7
// (halves up), clamped to [0, (m - 1) 2^8]; it weighs source uq >> 8, and
// the next one too when the fraction is nonzero and there is a next.
void weighed(int32_t i, int32_t n, int32_t m, int32_t *i0, int32_t *i1) {
    const int64_t num = int64_t(2 * i + 1) * m * 256;
    int64_t uq = (num + n) / (2 * int64_t(n)) - 128;
    if (uq < 0) uq = 0;
    if (uq > int64_t(m - 1) * 256) uq = int64_t(m - 1) * 256;
    *i0 = int32_t(uq >> 8);
    *i1 = (uq & 255) != 0 && *i0 + 1 < m ? *i0 + 1 : *i0;
}

void resampled_mask_follows_the_taps(void **) {
    uint64_t rng = 77;
    int counted = 0, dropped = 0;
    for (int k = 0; k < 60; ++k) {
        const int32_t w = test_rand_range(&rng, 1, 40), h = test_rand_range(&rng, 1, 40);
        const size_t stride = size_t(w) + size_t(test_rand_range(&rng, 0, 5));
        Pixels m = blank(w, h, stride, 0);
        for (int32_t y = 0; y < h; ++y)
            for (int32_t x = 0; x < w; ++x)
                m.px[size_t(y) * stride + size_t(x)] =
                    test_rand_range(&rng, 0, 5) != 0 ? uint8_t(test_rand(&rng) | 1) : 0;
        const int32_t fw = test_rand_range(&rng, 1, 90), fh = test_rand_range(&rng, 1, 90);
        const ImageView v{m.view.pixels, w, h, stride};
        std::vector<uint8_t> out(size_t(fw) * size_t(fh) + 3, 9);
        resample_mask(v, out.data(), fw, fh, size_t(fw));
        for (int32_t j = 0; j < fh; ++j)
            for (int32_t i = 0; i < fw; ++i) {
                int32_t x0, x1, y0, y1;
                weighed(i, fw, w, &x0, &x1);
                weighed(j, fh, h, &y0, &y1);
                const bool all = at(m.view, x0, y0) && at(m.view, x1, y0) && at(m.view, x0, y1) &&
                                 at(m.view, x1, y1);
                assert_int_equal(out[size_t(j) * size_t(fw) + size_t(i)], all ? 1 : 0);
                counted += all;
                dropped += !all &&
                           at(m.view, x0, y0) != 0;  // the sample's nearest counts, a neighbour not
            }
        for (size_t e = size_t(fw) * size_t(fh); e < out.size(); ++e) assert_int_equal(out[e], 9);
    }
    assert_true(counted > 1000 && dropped > 100);
}

// A pyramid level of a masked template: a pixel counts where two or more of
// the four below count, its value the rounded mean of those (halves up),
// the others' values left as they were; the simplex grid's coarse mask
// counts the blocks whose every pixel counts.
void level_and_grid_masks(void **) {
    uint64_t rng = 5;
    int partial = 0;
    for (int k = 0; k < 20; ++k) {
        const int32_t w = test_rand_range(&rng, 2, 37), h = test_rand_range(&rng, 2, 37);
        const int32_t f = test_rand_range(&rng, 1, w < h ? (w < 6 ? w : 6) : (h < 6 ? h : 6));
        const size_t stride = size_t(w) + 3;
        Pixels m = blank(w, h, stride, 0), t = blank(w, h, stride, 0);
        for (auto &b : m.px) b = test_rand_range(&rng, 0, 3) != 0 ? 200 : 0;
        for (auto &b : t.px) b = uint8_t(test_rand(&rng));
        const ImageView v{m.view.pixels, w, h, stride}, tv{t.view.pixels, w, h, stride};
        const size_t half_n = size_t(w / 2) * size_t(h / 2);
        std::vector<uint8_t> half(half_n), values(half_n, 3), grid(size_t(w / f) * size_t(h / f));
        masked_halve(tv, v, values.data(), half.data());
        mask_shrink(v, f, grid.data());
        for (int32_t y = 0; y < h / 2; ++y)
            for (int32_t x = 0; x < w / 2; ++x) {
                int n = 0, sum = 0;
                for (int32_t q = 0; q < 2; ++q)
                    for (int32_t p = 0; p < 2; ++p)
                        if (at(m.view, 2 * x + p, 2 * y + q))
                            ++n, sum += at(t.view, 2 * x + p, 2 * y + q);
                const size_t i = size_t(y) * size_t(w / 2) + size_t(x);
                assert_int_equal(half[i], n >= 2 ? 1 : 0);
                assert_int_equal(values[i], n >= 2 ? int(floor(double(sum) / n + 0.5)) : 3);
                partial += n == 2 || n == 3;
            }
        const auto block = [&](int32_t bx, int32_t by, int32_t n) {
            for (int32_t q = 0; q < n; ++q)
                for (int32_t p = 0; p < n; ++p)
                    if (at(m.view, bx * n + p, by * n + q) == 0) return 0;
            return 1;
        };
        for (int32_t y = 0; y < h / f; ++y)
            for (int32_t x = 0; x < w / f; ++x)
                assert_int_equal(grid[size_t(y) * size_t(w / f) + size_t(x)], block(x, y, f));
    }
    assert_true(partial > 500);
}

void masked_sums_match_loops(void **) {
    uint64_t rng = 11;
    for (int k = 0; k < 40; ++k) {
        const int32_t w = test_rand_range(&rng, 0, 70), h = test_rand_range(&rng, 0, 9);
        const size_t as = size_t(w) + size_t(test_rand_range(&rng, 0, 9)), ts = size_t(w) + 2;
        std::vector<uint8_t> a(as * size_t(h) + 1), t(ts * size_t(h) + 1), m(ts * size_t(h) + 1);
        for (auto &b : a) b = uint8_t(test_rand(&rng));
        for (auto &b : t) b = k == 0 ? 255 : uint8_t(test_rand(&rng));
        for (auto &b : m) b = test_rand_range(&rng, 0, 3) != 0 ? uint8_t(1 + test_rand_range(&rng, 0, 254)) : 0;
        if (k == 0)
            for (auto &b : a) b = 0;
        FootprintSums s;
        s.n_in = 3, s.ssd = 5;  // added to
        add_masked_sums(s, a.data(), as, t.data(), m.data(), ts, w, h, true);
        // Without the moments: the counts and the SSD alone.
        FootprintSums bare;
        add_masked_sums(bare, a.data(), as, t.data(), m.data(), ts, w, h, false);
        assert_int_equal(bare.n_in + 3, s.n_in);
        assert_int_equal(bare.ssd + 5, s.ssd);
        assert_true(bare.sa == 0 && bare.saa == 0 && bare.st == 0 && bare.stt == 0);
        uint64_t n = 3, ssd = 5, sa = 0, saa = 0, st = 0, stt = 0;
        for (int32_t j = 0; j < h; ++j)
            for (int32_t i = 0; i < w; ++i) {
                if (!m[size_t(j) * ts + size_t(i)]) continue;
                const int64_t p = a[size_t(j) * as + size_t(i)], q = t[size_t(j) * ts + size_t(i)];
                ++n, ssd += uint64_t((p - q) * (p - q)), sa += uint64_t(p), saa += uint64_t(p * p);
                st += uint64_t(q), stt += uint64_t(q * q);
            }
        assert_int_equal(s.n_in, n);
        assert_int_equal(s.ssd, ssd);
        assert_int_equal(s.sa, sa);
        assert_int_equal(s.saa, saa);
        assert_int_equal(s.st, st);
        assert_int_equal(s.stt, stt);
        assert_int_equal(s.n_out, 0);
        assert_int_equal(mask_count(m.data(), ts, w, h), n - 3);
    }
}

// ---- Through the API ------------------------------------------------------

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

struct Reference {
    double error;
    uint64_t n_in, n_out;
};

// Both objectives at a pose over the footprint pixels that count, in
// double: the template and its mask resampled by the rule above; ZNCC's
// scale twice the variance of the template pixels that count (mean
// rounded, as the library's).
Reference reference(const evoreg_image &scene, const evoreg_image &tmpl, const evoreg_image &mask,
                    int objective, double c, evoreg_pose p) {
    int32_t fw, fh;
    assert_ok(evoreg_footprint(tmpl.width, tmpl.height, p.s, &fw, &fh));
    const Pixels t = resized(tmpl, fw, fh);
    double sa = 0, saa = 0, st = 0, stt = 0, sat = 0, ssd = 0;
    Reference r = {0, 0, 0};
    for (int32_t j = 0; j < fh; ++j)
        for (int32_t i = 0; i < fw; ++i) {
            int32_t x0, x1, y0, y1;
            weighed(i, fw, tmpl.width, &x0, &x1);
            weighed(j, fh, tmpl.height, &y0, &y1);
            if (!(at(mask, x0, y0) && at(mask, x1, y0) && at(mask, x0, y1) && at(mask, x1, y1)))
                continue;
            const int64_t x = int64_t(p.x) + i, y = int64_t(p.y) + j;
            if (x < 0 || y < 0 || x >= scene.width || y >= scene.height) {
                ++r.n_out;
                continue;
            }
            ++r.n_in;
            const double av = at(scene, int32_t(x), int32_t(y)),
                         tv = t.px[size_t(j) * size_t(fw) + size_t(i)];
            sa += av, saa += av * av, st += tv, stt += tv * tv, sat += av * tv,
                ssd += (av - tv) * (av - tv);
        }
    const double outside = c * double(r.n_out);
    if (objective == EVOREG_OBJECTIVE_SSD) {
        r.error = (r.n_in != 0 ? ssd / double(r.n_in) : 0.0) + outside;
        return r;
    }
    uint64_t n = 0, sum = 0;
    for (int32_t y = 0; y < tmpl.height; ++y)
        for (int32_t x = 0; x < tmpl.width; ++x)
            if (at(mask, x, y)) sum += at(tmpl, x, y), ++n;
    const int64_t mean = int64_t((sum + n / 2) / n);
    double squares = 0;
    for (int32_t y = 0; y < tmpl.height; ++y)
        for (int32_t x = 0; x < tmpl.width; ++x)
            if (at(mask, x, y))
                squares += double((at(tmpl, x, y) - mean) * (at(tmpl, x, y) - mean));
    const double scale = 2.0 * squares / double(n), k = double(r.n_in);
    const double aa = k * saa - sa * sa, tt = k * stt - st * st, cross = k * sat - sa * st;
    const double corr = aa == 0 || tt == 0 ? 0.0 : cross / sqrt(aa * tt);
    r.error = (r.n_in != 0 ? scale * (1.0 - corr) : 0.0) + outside;
    return r;
}

evoreg_config config_for(const evoreg_image &scene, const evoreg_image &tmpl, int objective) {
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, scene.width, scene.height, tmpl.width, tmpl.height));
    c.objective = evoreg_objective(objective);
    return c;
}

// evoreg_evaluate() with a mask is each objective over the pixels that
// count, at random poses inside, clipped and outside the scene, under
// penalties 0, 0.5 and 1000: the counts exact, the error within the build's
// rounding (float: relative 2^-17; fixed: a few Q16.16 steps besides).
void evaluate_counts_only_the_mask(void **) {
    test_image camera = image_load("camera.png");
    const Pixels scene = crop(camera.view, 60, 40, 96, 80);
    uint64_t rng = 404;
    Evaluator ev;
    int clipped = 0, outside = 0, hidden = 0;
    for (int k = 0; k < 8; ++k) {
        const int32_t tw = test_rand_range(&rng, 6, 30), th = test_rand_range(&rng, 6, 30);
        const Pixels tmpl = crop(camera.view, test_rand_range(&rng, 0, 255 - tw),
                                 test_rand_range(&rng, 0, 255 - th), tw, th);
        int32_t rect[4];
        const Pixels mask = occluding_mask(tw, th, size_t(tw) + 1, 0.3, &rng, rect);
        const int objective = k % 2 == 0 ? EVOREG_OBJECTIVE_SSD : EVOREG_OBJECTIVE_ZNCC;
        evoreg_config c = config_for(scene.view, tmpl.view, objective);
        c.s_min = EVOREG_REAL(0.4);
        c.s_max = EVOREG_REAL(1.8);
        const double penalties[3] = {0.0, 0.5, 1000.0};
        const double penalty = penalties[k % 3];
        c.penalty = EVOREG_REAL(penalty);
        c.mask = mask.view;
        for (int i = 0; i < 120; ++i) {
            const double s = 0.4 + 1.4 * double(test_rand_range(&rng, 0, 1000)) / 1000.0;
            evoreg_pose p = {0, 0, EVOREG_REAL(s)};
            if (p.s < c.s_min) p.s = c.s_min;
            if (p.s > c.s_max) p.s = c.s_max;
            int32_t fw, fh;
            assert_ok(evoreg_footprint(tw, th, p.s, &fw, &fh));
            p.x = test_rand_range(&rng, -fw - 2, scene.view.width + 2);
            p.y = test_rand_range(&rng, -fh - 2, scene.view.height + 2);
            const evoreg_evaluation e = ev.at(scene.view, tmpl.view, c, p);
            const Reference r = reference(scene.view, tmpl.view, mask.view, objective, penalty, p);
            assert_int_equal(e.n_in, r.n_in);
            assert_int_equal(e.n_out, r.n_out);
            assert_true(e.n_in + e.n_out < uint64_t(fw) * uint64_t(fh));
            const double got = EVOREG_ERROR_TO_DOUBLE(e.error);
            const double tol = fabs(r.error) * (1.0 / 131072.0) + 8.0 * TEST_REAL_STEP + 1e-9;
            if (!(fabs(got - r.error) <= tol))
                fail_msg("%s at (%d, %d, %.4f) %dx%d, n_in %llu n_out %llu: %.9g, reference %.9g",
                         evoreg_objective_name(c.objective), p.x, p.y, EVOREG_REAL_TO_DOUBLE(p.s),
                         fw, fh, (unsigned long long)r.n_in, (unsigned long long)r.n_out, got,
                         r.error);
            clipped += r.n_in != 0 && r.n_out != 0;
            outside += r.n_in == 0 && r.n_out != 0;
            hidden += r.n_in + r.n_out != 0;
        }
    }
    print_message("masked evaluate: %d clipped, %d outside of 960 poses\n", clipped, outside);
    assert_true(clipped >= 100 && outside >= 10 && hidden == 960);
    image_free(&camera);
}

// The run of a registration, its workspace sized by the library.
evoreg_result run(const evoreg_image &scene, const evoreg_image &tmpl, const evoreg_config &c) {
    return register_ok(&scene, &tmpl, &c);
}

// The cases of the invariance and occlusion tests: a 96 x 80 part of the
// camera, a 24 x 20 template cut from it at (40, 30) and resized to 1.25x,
// a third of it hidden by a mask.
struct Occluded {
    Pixels scene, tmpl, mask;
    int32_t rect[4];
};

Occluded occluded_case(const evoreg_image &camera, uint64_t seed) {
    Occluded o;
    o.scene = crop(camera, 70, 60, 96, 80);
    const Pixels cut = crop(o.scene.view, 40, 30, 24, 20);
    o.tmpl = resized(cut.view, 30, 25);
    uint64_t rng = seed;
    o.mask = occluding_mask(30, 25, 33, 0.3, &rng, o.rect);
    return o;
}

// Every method (with each pre-processing it takes) and both objectives: a
// template whose pixels the mask leaves out are replaced by noise gives the
// same result, bit for bit; without the mask the noise changes results.
void left_out_pixels_change_nothing(void **) {
    test_image camera = image_load("camera.png");
    const Occluded o = occluded_case(camera.view, 3);
    const Pixels other = scribbled(o.tmpl.view, o.mask.view, 99);
    int changed = 0;
    for (int objective = 0; objective < EVOREG_OBJECTIVE_COUNT_; ++objective)
        for (size_t k = 0; k < RUN_COUNT; ++k) {
            evoreg_config c = config_for(o.scene.view, o.tmpl.view, objective);
            c.method = evoreg_method(kRuns[k][0]);
            c.preprocess = evoreg_preprocess(kRuns[k][1]);
            c.s_min = EVOREG_REAL(0.6);
            c.s_max = EVOREG_REAL(1.0);
            c.x_min = 20, c.x_max = 50, c.y_min = 14, c.y_max = 40;
            if (c.method == EVOREG_METHOD_EXHAUSTIVE)
                c.s_min = EVOREG_REAL(0.75), c.s_max = EVOREG_REAL(0.85);
            evoreg_config unmasked = c;
            c.mask = o.mask.view;
            const evoreg_result a = run(o.scene.view, o.tmpl.view, c);
            const evoreg_result b = run(o.scene.view, other.view, c);
            assert_same_result(&a, &b);
            const evoreg_result u = run(o.scene.view, o.tmpl.view, unmasked);
            const evoreg_result v = run(o.scene.view, other.view, unmasked);
            changed += memcmp(&u.error, &v.error, sizeof u.error) != 0;
        }
    assert_int_equal(changed, 2 * int(RUN_COUNT));
    image_free(&camera);
}

// A mask whose every pixel is nonzero (any values, any stride) is no mask:
// results and evaluations bit for bit.
void full_mask_is_no_mask(void **) {
    test_image camera = image_load("camera.png");
    const Occluded o = occluded_case(camera.view, 4);
    Pixels full = blank(30, 25, 41, 0);
    uint64_t rng = 8;
    for (auto &b : full.px) b = uint8_t(1 + test_rand_range(&rng, 0, 254));
    Evaluator ev;
    for (int objective = 0; objective < EVOREG_OBJECTIVE_COUNT_; ++objective) {
        const int methods[2] = {EVOREG_METHOD_AUTO, EVOREG_METHOD_SIMPLEX};
        for (int m : methods) {
            evoreg_config c = config_for(o.scene.view, o.tmpl.view, objective);
            c.method = evoreg_method(m);
            evoreg_config masked = c;
            masked.mask = full.view;
            const evoreg_result a = run(o.scene.view, o.tmpl.view, c);
            const evoreg_result b = run(o.scene.view, o.tmpl.view, masked);
            assert_same_result(&a, &b);
            const evoreg_pose p = {-3, 50, EVOREG_REAL(1.1)};
            const evoreg_evaluation e = ev.at(o.scene.view, o.tmpl.view, c, p);
            const evoreg_evaluation f = ev.at(o.scene.view, o.tmpl.view, masked, p);
            assert_memory_equal(&e.error, &f.error, sizeof e.error);
            assert_true(e.fw == f.fw && e.fh == f.fh && e.n_in == f.n_in && e.n_out == f.n_out);
        }
    }
    image_free(&camera);
}

// A template cut from a photo, resized by 1.3 and with 30% of its area
// covered by another photo's pixels: auto finds it with its mask (within a
// pixel, the footprint within a pixel) and calls it reliable, with either
// objective (without the mask it mostly does not: printed).
void occluded_template_found_with_its_mask(void **) {
    test_image camera = image_load("camera.png");
    test_image astronaut = image_load("astronaut.png");
    int found_without = 0;
    for (int k = 0; k < 6; ++k) {
        uint64_t rng = 1000 + uint64_t(k);
        const int32_t tw = test_rand_range(&rng, 40, 70), th = test_rand_range(&rng, 40, 70);
        const int32_t x = test_rand_range(&rng, 10, 250 - tw),
                      y = test_rand_range(&rng, 10, 250 - th);
        const Pixels cut = crop(camera.view, x, y, tw, th);
        const int32_t rw = int32_t(lround(tw * 1.3)), rh = int32_t(lround(th * 1.3));
        Pixels tmpl = resized(cut.view, rw, rh);
        int32_t rect[4];
        const Pixels mask = occluding_mask(rw, rh, size_t(rw), 0.3, &rng, rect);
        for (int32_t j = rect[1]; j < rect[3]; ++j)
            for (int32_t i = rect[0]; i < rect[2]; ++i)
                tmpl.px[size_t(j) * size_t(rw) + size_t(i)] = at(astronaut.view, 100 + i, 120 + j);
        for (int objective = 0; objective < EVOREG_OBJECTIVE_COUNT_; ++objective) {
            evoreg_config c = config_for(camera.view, tmpl.view, objective);
            evoreg_config without = c;
            c.mask = mask.view;
            const evoreg_result r = run(camera.view, tmpl.view, c);
            const auto near = [&](const evoreg_result &q) {
                return abs(q.pose.x - x) <= 1 && abs(q.pose.y - y) <= 1 && abs(q.fw - tw) <= 1 &&
                       abs(q.fh - th) <= 1;
            };
            if (!near(r) || !r.reliable)
                fail_msg("case %d (%s): truth (%d, %d) %dx%d, found (%d, %d) %dx%d reliable %d", k,
                         evoreg_objective_name(c.objective), x, y, tw, th, r.pose.x, r.pose.y, r.fw,
                         r.fh, r.reliable);
            found_without += near(run(camera.view, tmpl.view, without));
        }
    }
    print_message("occluded: 12 of 12 found with the mask, %d without\n", found_without);
    image_free(&camera);
    image_free(&astronaut);
}

// The exhaustive with a mask (no lower bound: every pose evaluated) and
// auto with certify return exactly the minimum of a brute-force scan
// through evoreg_evaluate(), for both objectives and penalties 1000 and 0.
void exhaustive_matches_brute_force(void **) {
    test_image camera = image_load("camera.png");
    const Pixels scene = crop(camera.view, 100, 70, 44, 38);
    Pixels tmpl = crop(scene.view, 17, 11, 13, 11);
    Pixels mask = blank(13, 11, 13, 1);
    for (int32_t j = 0; j < 5; ++j)
        for (int32_t i = 0; i < 6; ++i) {
            mask.px[size_t(j) * 13 + size_t(i)] = 0;
            tmpl.px[size_t(j) * 13 + size_t(i)] =
                uint8_t(255 - tmpl.px[size_t(j) * 13 + size_t(i)]);
        }
    Evaluator ev;
    for (int k = 0; k < 4; ++k) {
        evoreg_config c = config_for(scene.view, tmpl.view, k % 2);
        c.s_min = EVOREG_REAL(0.8);
        c.s_max = EVOREG_REAL(1.2);
        c.x_min = -3, c.x_max = 36, c.y_min = -2, c.y_max = 30;
        c.penalty = EVOREG_REAL(k < 2 ? 1000.0 : 0.0);
        c.mask = mask.view;
        c.budget = UINT32_MAX;
        c.pixel_budget = 0;
        // Every footprint size between the limits (scales 1/4000 apart
        // reach each), at every position of the bounds.
        evoreg_error best = 0;
        int32_t bx = 0, by = 0, bw = 0, bh = 0, lw = 0, lh = 0;
        bool have = false;
        for (int32_t q = 0; q <= 4000; ++q) {
            const evoreg_real s = EVOREG_REAL(0.8 + 0.4 * q / 4000.0);
            if (s < c.s_min || s > c.s_max) continue;
            int32_t fw, fh;
            assert_ok(evoreg_footprint(13, 11, s, &fw, &fh));
            if (fw == lw && fh == lh) continue;
            lw = fw, lh = fh;
            for (int32_t y = c.y_min; y <= c.y_max; ++y)
                for (int32_t x = c.x_min; x <= c.x_max; ++x) {
                    const evoreg_evaluation e =
                        ev.at(scene.view, tmpl.view, c, evoreg_pose{x, y, s});
                    if (!have || e.error < best)
                        best = e.error, bx = x, by = y, bw = fw, bh = fh, have = true;
                }
        }
        assert_true(bx == 17 && by == 11 && bw == 13 && bh == 11);
        evoreg_config ex = c;
        ex.method = EVOREG_METHOD_EXHAUSTIVE;
        const evoreg_result r = run(scene.view, tmpl.view, ex);
        assert_int_equal(r.pose.x, 17);
        assert_int_equal(r.pose.y, 11);
        assert_int_equal(r.fw, 13);
        assert_int_equal(r.fh, 11);
        assert_memory_equal(&r.error, &best, sizeof best);
        assert_int_equal(r.certified, 1);
        evoreg_config proof = c;
        proof.certify = 1;
        const evoreg_result p = run(scene.view, tmpl.view, proof);
        assert_true(p.pose.x == 17 && p.pose.y == 11 && p.fw == 13 && p.fh == 11 &&
                    p.certified == 1);
        assert_memory_equal(&p.error, &best, sizeof best);
    }
    image_free(&camera);
}

// ---- The field -------------------------------------------------------------

evoreg_status register_with(const evoreg_image &scene, const evoreg_image &tmpl,
                            const evoreg_config &c, std::vector<uint8_t> &ws) {
    evoreg_result r;
    return evoreg_register(&scene, &tmpl, &c, ws.data(), ws.size(), &r);
}

// A mask of another width or height, a stride below its width, or one that
// counts no pixel: EVOREG_ERR_MASK from every entry point that takes a
// config; a workspace over the mask: EVOREG_ERR_OVERLAP; a workspace limit
// below a masked run's workspace: EVOREG_ERR_WORKSPACE (a masked run
// streams nothing), at it: accepted.
void mask_is_checked(void **) {
    test_image camera = image_load("camera.png");
    const Occluded o = occluded_case(camera.view, 6);
    evoreg_config c = config_for(o.scene.view, o.tmpl.view, EVOREG_OBJECTIVE_ZNCC);
    size_t n = 0;
    c.mask = o.mask.view;
    assert_ok(evoreg_workspace_size(&c, 96, 80, 30, 25, &n));
    std::vector<uint8_t> ws(n + 64);
    assert_ok(register_with(o.scene.view, o.tmpl.view, c, ws));
    Pixels zero = blank(30, 25, 30, 0);
    const evoreg_image bad[] = {{o.mask.px.data(), 29, 25, 33},
                                {o.mask.px.data(), 30, 26, 33},
                                {o.mask.px.data(), 30, 25, 29},
                                zero.view};
    for (const evoreg_image &m : bad) {
        evoreg_config b = c;
        b.mask = m;
        size_t size = 7;
        assert_int_equal(evoreg_workspace_size(&b, 96, 80, 30, 25, &size), EVOREG_ERR_MASK);
        assert_int_equal(size, 7);
        assert_int_equal(register_with(o.scene.view, o.tmpl.view, b, ws), EVOREG_ERR_MASK);
        evoreg_evaluation e;
        assert_int_equal(
            evoreg_evaluate(&o.scene.view, &o.tmpl.view, &b, evoreg_pose{0, 0, EVOREG_REAL(1.0)},
                            ws.data(), ws.size(), &e),
            EVOREG_ERR_MASK);
        evoreg_result results[2];
        uint32_t count = 9;
        assert_int_equal(evoreg_register_all(&o.scene.view, &o.tmpl.view, &b, ws.data(), ws.size(),
                                             results, 2, &count),
                         EVOREG_ERR_MASK);
        assert_int_equal(count, 9);
    }
    assert_string_equal(evoreg_status_string(EVOREG_ERR_MASK),
                        "the template mask is not the template's size or counts no pixel");
    // The workspace over the mask's bytes.
    std::vector<uint8_t> shared(n + 4096);
    evoreg_config over = c;
    memcpy(shared.data() + 64, o.mask.px.data(), o.mask.px.size());
    over.mask.pixels = shared.data() + 64;
    evoreg_result r;
    assert_int_equal(
        evoreg_register(&o.scene.view, &o.tmpl.view, &over, shared.data(), shared.size(), &r),
        EVOREG_ERR_OVERLAP);
    // A limit: below the masked run's workspace refused, at it the same.
    evoreg_config limited = c;
    limited.workspace_limit = n - 1;
    size_t m = 0;
    assert_int_equal(evoreg_workspace_size(&limited, 96, 80, 30, 25, &m), EVOREG_ERR_WORKSPACE);
    limited.workspace_limit = n;
    assert_ok(evoreg_workspace_size(&limited, 96, 80, 30, 25, &m));
    assert_int_equal(m, n);
    // A smaller workspace is refused.
    std::vector<uint8_t> small(n - 1);
    assert_int_equal(
        evoreg_register(&o.scene.view, &o.tmpl.view, &c, small.data(), small.size(), &r),
        EVOREG_ERR_WORKSPACE);
    image_free(&camera);
}

// The static section's macros add up to evoreg_workspace_size() with a
// mask: auto with either objective, the simplex's grid.
void workspace_macros_count_the_mask(void **) {
    const int32_t sw = 200, sh = 150, tw = 40, th = 30;
    Pixels mask = blank(tw, th, tw, 1);
    mask.px[0] = 0;
    for (int objective = 0; objective < EVOREG_OBJECTIVE_COUNT_; ++objective) {
        evoreg_config c;
        assert_ok(evoreg_config_init(&c, sw, sh, tw, th));
        c.objective = evoreg_objective(objective);
        c.mask = mask.view;
        int32_t fw, fh;
        assert_ok(evoreg_footprint(tw, th, c.s_max, &fw, &fh));
        size_t n = 0;
        assert_ok(evoreg_workspace_size(&c, sw, sh, tw, th, &n));
        const size_t pyramid = EVOREG_PYRAMID_BYTES(sw, sh, tw, th, fw, fh, c.pyramid.candidates) +
                               (objective == EVOREG_OBJECTIVE_ZNCC ? EVOREG_ZNCC_BYTES(sw) : 0) +
                               EVOREG_MASK_LEVEL_BYTES(tw, th);
        assert_int_equal(
            n, EVOREG_WORKSPACE_SIZE(EVOREG_MASK_CACHE_BYTES(fw, fh, c.cache_slots), pyramid));
        evoreg_config g = c;
        g.method = EVOREG_METHOD_SIMPLEX;
        g.preprocess = EVOREG_PREPROCESS_GRID;
        assert_ok(evoreg_workspace_size(&g, sw, sh, tw, th, &n));
        const int32_t f = int32_t(g.simplex.preprocess_factor);
        assert_int_equal(n, EVOREG_WORKSPACE_SIZE(EVOREG_MASK_CACHE_BYTES(fw, fh, g.cache_slots),
                                                  EVOREG_PREPROCESS_BYTES(sw, sh, tw, th, f) +
                                                      EVOREG_MASK_GRID_BYTES(tw, th, f)));
    }
}


// (Review) A mask whose only counting pixel is isolated: at any scale but 1
// every footprint pixel's bilinear sample weighs a pixel that does not
// count, so every footprint counts nothing and every error is the worst.
// A pose whose error is the worst is no match: not settled, in either
// build (the fixed build's value_times(value_worst(), 1.25) saturates to
// value_worst(), so rises_beyond()'s `v < limit` never holds and the
// plateau is called settled; the float build says 0).
void nothing_counted_is_not_settled(void **) {
    test_image camera = image_load("camera.png");
    const Pixels scene = crop(camera.view, 40, 40, 120, 100);
    const Pixels tmpl = crop(scene.view, 30, 30, 40, 30);
    Pixels mask = blank(40, 30, 40, 0);
    mask.px[15 * 40 + 20] = 1;
    const int methods[2][2] = {{EVOREG_METHOD_AUTO, EVOREG_PREPROCESS_PYRAMID},
                               {EVOREG_METHOD_SIMPLEX, EVOREG_PREPROCESS_NONE}};
    for (const auto &m : methods) {
        evoreg_config c = config_for(scene.view, tmpl.view, EVOREG_OBJECTIVE_SSD);
        c.method = evoreg_method(m[0]);
        c.preprocess = evoreg_preprocess(m[1]);
        c.s_min = EVOREG_REAL(0.7);
        c.s_max = EVOREG_REAL(0.9);
        c.mask = mask.view;
        const evoreg_result r = run(scene.view, tmpl.view, c);
        assert_true(r.evaluations > 0);
        assert_int_equal(r.settled, 0);
        assert_int_equal(r.reliable, 0);
    }
    image_free(&camera);
}

// (Review) A mask that counts every pixel runs as none (evoreg.h): its
// workspace and its workspace limits too. It takes the masked workspace
// (the cache twice, the levels' masks) and refuses any limit below it,
// where the same run without the mask streams within the limit; the
// tool's default (a PNG template's alpha is its mask) makes every opaque
// RGBA template such a mask.
void full_mask_workspace_is_no_masks(void **) {
    test_image camera = image_load("camera.png");
    const Occluded o = occluded_case(camera.view, 4);
    Pixels full = blank(30, 25, 30, 255);
    evoreg_config c = config_for(o.scene.view, o.tmpl.view, EVOREG_OBJECTIVE_SSD);
    evoreg_config masked = c;
    masked.mask = full.view;
    size_t a = 0, b = 0;
    assert_ok(evoreg_workspace_size(&c, 96, 80, 30, 25, &a));
    assert_ok(evoreg_workspace_size(&masked, 96, 80, 30, 25, &b));
    assert_int_equal(b, a);
    c.workspace_limit = masked.workspace_limit = a * 3 / 4;
    assert_ok(evoreg_workspace_size(&c, 96, 80, 30, 25, &a));
    assert_ok(evoreg_workspace_size(&masked, 96, 80, 30, 25, &b));
    assert_int_equal(b, a);
    image_free(&camera);
}


// (Review) A mask of one row: at scale 1 its footprints count the row, at
// other scales (the pyramid's levels, the polish's neighbours) most count
// nothing, whose error is value_worst(). auto finds the template, reliable,
// in both builds; but the fixed build's value_worst() is its saturation
// bound (kQ47Max, value_saturated()), so Run::evaluate() reports the run
// saturated ("less trustworthy") where the float build does not.
void zero_count_footprints_do_not_saturate(void **) {
    test_image camera = image_load("camera.png");
    const Pixels scene = crop(camera.view, 40, 40, 120, 100);
    const Pixels tmpl = crop(scene.view, 30, 30, 40, 30);
    Pixels mask = blank(40, 30, 40, 0);
    for (int32_t i = 0; i < 40; ++i) mask.px[15 * 40 + size_t(i)] = 1;
    evoreg_config c = config_for(scene.view, tmpl.view, EVOREG_OBJECTIVE_SSD);
    c.mask = mask.view;
    const evoreg_result r = run(scene.view, tmpl.view, c);
    assert_true(r.pose.x == 30 && r.pose.y == 30 && r.fw == 40 && r.fh == 30 && r.reliable == 1);
    assert_int_equal(r.saturated, 0);
    image_free(&camera);
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(resampled_mask_follows_the_taps),
        cmocka_unit_test(level_and_grid_masks),
        cmocka_unit_test(masked_sums_match_loops),
        cmocka_unit_test(evaluate_counts_only_the_mask),
        cmocka_unit_test(left_out_pixels_change_nothing),
        cmocka_unit_test(full_mask_is_no_mask),
        cmocka_unit_test(occluded_template_found_with_its_mask),
        cmocka_unit_test(exhaustive_matches_brute_force),
        cmocka_unit_test(mask_is_checked),
        cmocka_unit_test(workspace_macros_count_the_mask),
        cmocka_unit_test(nothing_counted_is_not_settled),
        cmocka_unit_test(full_mask_workspace_is_no_masks),
        cmocka_unit_test(zero_count_footprints_do_not_saturate),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
