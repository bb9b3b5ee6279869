/* The exact exhaustive with rotation (lib/methods/turned_proof.h), in both
 * builds, against a plain scan of the same grid through
 * evoreg_evaluate_turned(): every footprint size between the scale
 * limits, each size's angles (lo + k step, step = max(1, floor(3754936 /
 * the diagonal)) Q16.16 degrees, hi too unless a full turn), every
 * position; the least (error, walk index: size, angle, y, x). On small
 * scenes with a template drawn turned into them, the exhaustive's result
 * is that least pose, or a pose off the grid (the pre-processing's) with a
 * strictly lower error; it is certified; its SSD bound skipped most poses
 * (its exact evaluations, beyond the auto method's pre-processing, are
 * under a tenth of the grid's poses); the
 * zero-mean objective (no bound) agrees too; cfg.certify = 1 on a turned
 * auto run certifies it and ends no worse; the workspace asked for
 * suffices and one 16 bytes smaller is refused; both builds find the same
 * pose. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#define EVOREG_STATIC_LINKING_ONLY
#include "../include/evoreg.h"
#include "support.h"

static evoreg_real angle_real(int32_t q16) {
#ifdef EVOREG_FIXED_POINT
    return q16;
#else
    return (evoreg_real)((double)q16 / 65536.0);
#endif
}

static int32_t diagonal(int32_t fw, int32_t fh) {
    const int64_t d2 = (int64_t)fw * fw + (int64_t)fh * fh;
    int64_t d = (int64_t)sqrt((double)d2);
    while (d * d > d2) --d;
    while ((d + 1) * (d + 1) <= d2) ++d;
    return (int32_t)(d * d < d2 ? d + 1 : d);
}

/* The grid's angles of a fw x fh footprint over [lo, hi] (Q16.16). */
static uint32_t grid_angles(int32_t lo, int32_t hi, int32_t fw, int32_t fh, int32_t *out,
                            uint32_t capacity) {
    int32_t step = 3754936 / diagonal(fw, fh);
    if (step < 1) step = 1;
    const int full = (int64_t)hi - lo == 360 * 65536;
    uint32_t n = 0;
    int64_t a = lo;
    for (; a <= hi && n < capacity; a += step) {
        if (full && a == hi) break;
        out[n++] = (int32_t)a;
    }
    if (!full && out[n - 1] != hi && n < capacity) out[n++] = hi;
    assert_true(n < capacity);
    return n;
}

typedef struct grid_best {
    evoreg_error error;
    int32_t x, y, fw, fh, angle;
    uint64_t pixels; /* every pose's footprint pixels, summed */
    uint64_t poses;
} grid_best;

/* The plain scan: sizes from a fine walk of the scale (ascending, each
 * with a scale that gives it), then angles, y, x. */
static grid_best scan(const evoreg_image *scene, const evoreg_image *tmpl,
                      const evoreg_config *cfg) {
    grid_best b = {0, 0, 0, 0, 0, 0, 0, 0};
    int have = 0;
    size_t n;
    assert_ok(evoreg_workspace_size(cfg, scene->width, scene->height, tmpl->width, tmpl->height, &n));
    void *ws = malloc(n);
    assert_non_null(ws);
    const int32_t lo = (int32_t)lround(EVOREG_REAL_TO_DOUBLE(cfg->angle_min) * 65536.0);
    const int32_t hi = (int32_t)lround(EVOREG_REAL_TO_DOUBLE(cfg->angle_max) * 65536.0);
    const double s0 = EVOREG_REAL_TO_DOUBLE(cfg->s_min), s1 = EVOREG_REAL_TO_DOUBLE(cfg->s_max);
    int32_t last_w = 0, last_h = 0;
    for (int k = 0;; ++k) {
        double sd = s0 + k * 1e-4;
        if (sd > s1) sd = s1;
        const evoreg_real s = EVOREG_REAL(sd);
        int32_t fw, fh;
        assert_ok(evoreg_footprint(tmpl->width, tmpl->height, s, &fw, &fh));
        if (fw != last_w || fh != last_h) {
            last_w = fw, last_h = fh;
            int32_t angles[4096];
            const uint32_t count = grid_angles(lo, hi, fw, fh, angles, 4096);
            for (uint32_t i = 0; i < count; ++i)
                for (int32_t y = cfg->y_min; y <= cfg->y_max; ++y)
                    for (int32_t x = cfg->x_min; x <= cfg->x_max; ++x) {
                        const evoreg_turned_pose p = {x, y, s, angle_real(angles[i])};
                        evoreg_evaluation e;
                        assert_ok(evoreg_evaluate_turned(scene, tmpl, cfg, p, ws, n, &e));
                        assert_int_equal(e.fw, fw);
                        b.pixels += e.n_in + e.n_out;
                        ++b.poses;
                        if (!have || e.error < b.error) {
                            have = 1;
                            b.error = e.error;
                            b.x = x, b.y = y, b.fw = fw, b.fh = fh, b.angle = angles[i];
                        }
                    }
        }
        if (sd >= s1) break;
    }
    free(ws);
    return b;
}

/* A smooth scene (noise, box-blurred twice) with the template drawn into
 * it turned by `degrees` about (cx, cy), bilinear. */
typedef struct scene_case {
    test_image scene, tmpl;
} scene_case;

static uint8_t sample(const evoreg_image *im, double x, double y) {
    if (x < 0) x = 0;
    if (y < 0) y = 0;
    if (x > im->width - 1) x = im->width - 1;
    if (y > im->height - 1) y = im->height - 1;
    const int32_t i = (int32_t)x, j = (int32_t)y;
    const int32_t i1 = i + 1 < im->width ? i + 1 : i, j1 = j + 1 < im->height ? j + 1 : j;
    const double fx = x - i, fy = y - j;
    const uint8_t *p = im->pixels;
    const size_t st = im->stride;
    const double v = (1 - fy) * ((1 - fx) * p[j * st + i] + fx * p[j * st + i1]) +
                     fy * ((1 - fx) * p[j1 * st + i] + fx * p[j1 * st + i1]);
    return (uint8_t)(v + 0.5);
}

static scene_case make_case(int32_t sw, int32_t sh, int32_t tw, int32_t th, double cx, double cy,
                            double degrees, uint64_t seed) {
    scene_case c;
    c.scene = image_random(sw, sh, (size_t)sw, seed);
    uint8_t *tmp = malloc((size_t)sw * sh);
    for (int pass = 0; pass < 2; ++pass) {
        for (int32_t y = 0; y < sh; ++y)
            for (int32_t x = 0; x < sw; ++x) {
                int sum = 0, cnt = 0;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int32_t u = x + dx, v = y + dy;
                        if (u < 0 || v < 0 || u >= sw || v >= sh) continue;
                        sum += c.scene.pixels[v * sw + u], ++cnt;
                    }
                tmp[y * sw + x] = (uint8_t)(sum / cnt);
            }
        memcpy(c.scene.pixels, tmp, (size_t)sw * sh);
    }
    free(tmp);
    /* The template: the scene read along a turned grid (the footprint's
     * convention: a template pixel at offset (u, v) from its centre lies
     * at the centre + R(angle) (u, v)). */
    c.tmpl = image_random(tw, th, (size_t)tw, seed + 1);
    const double a = degrees * 3.14159265358979323846 / 180.0, co = cos(a), si = sin(a);
    for (int32_t j = 0; j < th; ++j)
        for (int32_t i = 0; i < tw; ++i) {
            const double u = i + 0.5 - tw / 2.0, v = j + 0.5 - th / 2.0;
            c.tmpl.pixels[j * tw + i] =
                sample(&c.scene.view, cx + co * u - si * v - 0.5, cy + si * u + co * v - 0.5);
        }
    return c;
}

static void free_case(scene_case *c) {
    image_free(&c->scene);
    image_free(&c->tmpl);
}

static evoreg_config turned_config(const scene_case *c, int method, int objective, double s_min,
                                   double s_max, double a_min, double a_max) {
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, c->scene.view.width, c->scene.view.height,
                                 c->tmpl.view.width, c->tmpl.view.height));
    cfg.method = method;
    cfg.objective = objective;
    cfg.budget = UINT32_MAX;
    cfg.s_min = EVOREG_REAL(s_min);
    cfg.s_max = EVOREG_REAL(s_max);
    cfg.angle_min = EVOREG_REAL(a_min);
    cfg.angle_max = EVOREG_REAL(a_max);
    return cfg;
}

static int on_grid(const evoreg_config *cfg, const evoreg_result *r) {
    const int32_t lo = (int32_t)lround(EVOREG_REAL_TO_DOUBLE(cfg->angle_min) * 65536.0);
    const int32_t hi = (int32_t)lround(EVOREG_REAL_TO_DOUBLE(cfg->angle_max) * 65536.0);
    const int32_t a = (int32_t)lround(EVOREG_REAL_TO_DOUBLE(r->angle) * 65536.0);
    int32_t angles[4096];
    const uint32_t n = grid_angles(lo, hi, r->fw, r->fh, angles, 4096);
    for (uint32_t i = 0; i < n; ++i)
        if (angles[i] == a) return 1;
    return 0;
}

/* The exhaustive's result against the scan: the grid's least pose, or
 * one off the grid with a strictly lower error (which evaluates to it).
 * Returns whether it was the grid's. */
static int check_against_scan(const scene_case *c, const evoreg_config *cfg,
                              const evoreg_result *r, const grid_best *b) {
    assert_true(r->certified);
    assert_int_equal(r->stop, EVOREG_STOP_COMPLETE);
    assert_true(r->error <= b->error);
    if (r->error == b->error) {
        assert_int_equal(r->pose.x, b->x);
        assert_int_equal(r->pose.y, b->y);
        assert_int_equal(r->fw, b->fw);
        assert_int_equal(r->fh, b->fh);
        assert_int_equal((int32_t)lround(EVOREG_REAL_TO_DOUBLE(r->angle) * 65536.0), b->angle);
        return 1;
    }
    assert_false(on_grid(cfg, r));
    size_t n;
    assert_ok(evoreg_workspace_size(cfg, c->scene.view.width, c->scene.view.height,
                                    c->tmpl.view.width, c->tmpl.view.height, &n));
    void *ws = malloc(n);
    const evoreg_turned_pose p = {r->pose.x, r->pose.y, r->pose.s, r->angle};
    evoreg_evaluation e;
    assert_ok(evoreg_evaluate_turned(&c->scene.view, &c->tmpl.view, cfg, p, ws, n, &e));
    assert_true(e.error == r->error);
    free(ws);
    return 0;
}

typedef struct ssd_case {
    int32_t sw, sh;
    double cx, cy, degrees, s_min, s_max, a_min, a_max;
    uint64_t seed;
} ssd_case;

static const ssd_case kSsdCases[] = {
    {40, 32, 20.0, 15.0, 20.0, 0.9, 1.15, -30.0, 30.0, 11},
    {40, 32, 14.5, 18.0, -12.0, 0.95, 1.1, -30.0, 30.0, 12},
    {40, 32, 22.0, 14.0, 100.0, 1.0, 1.0, -180.0, 180.0, 13},
    {40, 32, 17.0, 16.5, -150.0, 0.9, 1.0, -180.0, 180.0, 14},
    {36, 30, 10.0, 9.0, 0.0, 1.0, 1.1, -30.0, 30.0, 15},
    /* Cut from the scene unturned (centre on a pixel corner): error 0 at
     * angle 0, the range's first angle. */
    {40, 32, 13.5, 11.0, 0.0, 0.9, 1.1, 0.0, 45.0, 16},
    {40, 32, 25.5, 20.0, 0.0, 1.0, 1.0, 0.0, 90.0, 17},
};

static void exhaustive_is_the_grids_least(void **state) {
    (void)state;
    int on = 0;
    for (size_t k = 0; k < sizeof kSsdCases / sizeof kSsdCases[0]; ++k) {
        const ssd_case *q = &kSsdCases[k];
        scene_case c = make_case(q->sw, q->sh, 7, 6, q->cx, q->cy, q->degrees, q->seed);
        const evoreg_config cfg = turned_config(&c, EVOREG_METHOD_EXHAUSTIVE, EVOREG_OBJECTIVE_SSD,
                                                q->s_min, q->s_max, q->a_min, q->a_max);
        const evoreg_result r = register_ok(&c.scene.view, &c.tmpl.view, &cfg);
        const grid_best b = scan(&c.scene.view, &c.tmpl.view, &cfg);
        on += check_against_scan(&c, &cfg, &r, &b);
        if (k == 0) {
            /* The pose both builds find (the float build's, written here). */
            assert_int_equal(r.pose.x, 17);
            assert_int_equal(r.pose.y, 12);
            assert_int_equal(r.fw, 6);
            assert_int_equal(r.fh, 6);
            assert_int_equal(lround(EVOREG_REAL_TO_DOUBLE(r.angle) * 65536.0), 1371640);
        }
        /* The bound skipped most poses: the walk's exact evaluations (the
         * pre-processing evaluations beyond the auto method's, whose
         * pre-processing is the exhaustive's incumbent) are fewer than a
         * tenth of the grid's poses. */
        evoreg_config auto_cfg = cfg;
        auto_cfg.method = EVOREG_METHOD_AUTO;
        const evoreg_result a = register_ok(&c.scene.view, &c.tmpl.view, &auto_cfg);
        assert_true(r.preprocess_evaluations >= a.preprocess_evaluations);
        assert_true(r.preprocess_evaluations - a.preprocess_evaluations < b.poses / 10);
        free_case(&c);
    }
    /* At least the cut ones are the grid's own. */
    assert_true(on >= 2);
}

static void zero_mean_exhaustive_agrees(void **state) {
    (void)state;
    scene_case c = make_case(24, 20, 6, 5, 12.0, 10.0, 15.0, 21);
    const evoreg_config cfg =
        turned_config(&c, EVOREG_METHOD_EXHAUSTIVE, EVOREG_OBJECTIVE_ZNCC, 1.0, 1.0, -20.0, 20.0);
    const evoreg_result r = register_ok(&c.scene.view, &c.tmpl.view, &cfg);
    const grid_best b = scan(&c.scene.view, &c.tmpl.view, &cfg);
    check_against_scan(&c, &cfg, &r, &b);
    free_case(&c);
}

static void certify_a_turned_auto_run(void **state) {
    (void)state;
    for (size_t k = 0; k < sizeof kSsdCases / sizeof kSsdCases[0]; ++k) {
        const ssd_case *q = &kSsdCases[k];
        scene_case c = make_case(q->sw, q->sh, 7, 6, q->cx, q->cy, q->degrees, q->seed);
        evoreg_config cfg = turned_config(&c, EVOREG_METHOD_AUTO, EVOREG_OBJECTIVE_SSD, q->s_min,
                                          q->s_max, q->a_min, q->a_max);
        const evoreg_result plain = register_ok(&c.scene.view, &c.tmpl.view, &cfg);
        assert_false(plain.certified);
        cfg.certify = 1;
        const evoreg_result proved = register_ok(&c.scene.view, &c.tmpl.view, &cfg);
        assert_true(proved.certified);
        assert_true(proved.error <= plain.error);
        const grid_best b = scan(&c.scene.view, &c.tmpl.view, &cfg);
        assert_true(proved.error <= b.error);
        if (proved.error == b.error) {
            assert_int_equal(proved.pose.x, b.x);
            assert_int_equal(proved.pose.y, b.y);
            assert_int_equal(proved.fw, b.fw);
        }
        free_case(&c);
    }
}

static void workspace_suffices_and_less_is_refused(void **state) {
    (void)state;
    scene_case c = make_case(40, 32, 7, 6, 20.0, 15.0, 20.0, 11);
    const int methods[2] = {EVOREG_METHOD_EXHAUSTIVE, EVOREG_METHOD_AUTO};
    for (int m = 0; m < 2; ++m) {
        evoreg_config cfg = turned_config(&c, methods[m], EVOREG_OBJECTIVE_SSD, 0.9, 1.15, -30.0, 30.0);
        cfg.certify = m == 1;
        size_t n;
        assert_ok(evoreg_workspace_size(&cfg, 40, 32, 7, 6, &n));
        /* The turned walk's scratch, within what is asked for. */
        assert_true(n >= EVOREG_EXHAUSTIVE_TURNED_BYTES(40, 32, 8, 7));
        void *ws = malloc(n);
        evoreg_result r;
        assert_ok(evoreg_register(&c.scene.view, &c.tmpl.view, &cfg, ws, n, &r));
        assert_true(r.certified);
        assert_int_equal(evoreg_register(&c.scene.view, &c.tmpl.view, &cfg, ws, n - 16, &r),
                         EVOREG_ERR_WORKSPACE);
        free(ws);
    }
    free_case(&c);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(exhaustive_is_the_grids_least),
        cmocka_unit_test(zero_mean_exhaustive_agrees),
        cmocka_unit_test(certify_a_turned_auto_run),
        cmocka_unit_test(workspace_suffices_and_less_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
