/* The methods end to end through the public API: the paper's protocol
 * (seeds 1..50, 1000 evaluations, bounds x, y in [0, 255], s in [0.2, 1.5],
 * the paper's pre-processing: the simplex's grid, none for the others) on
 * the paper case of two images, the same with the pyramid pre-processing,
 * the progress callback, and determinism. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "../include/evoreg.h"
#include "support.h"

/* The paper's bounds with the library's defaults otherwise (the pyramid). */
static evoreg_config bounded_config(evoreg_method method) {
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, 170, 138));
    c.method = method;
    c.x_min = 0, c.x_max = 255, c.y_min = 0, c.y_max = 255;
    c.s_min = 0.2f, c.s_max = 1.5f;
    return c;
}

/* The paper's experiment: its bounds, its pre-processing, no pixel budget. */
static evoreg_config paper_config(evoreg_method method) {
    evoreg_config c = bounded_config(method);
    c.preprocess = method == EVOREG_METHOD_SIMPLEX ? EVOREG_PREPROCESS_GRID : EVOREG_PREPROCESS_NONE;
    c.pixel_budget = 0;
    c.objective = EVOREG_OBJECTIVE_SSD; /* the paper's */
    return c;
}

/* Successes (distance < 1 from the truth) in seeds 1..50. */
static int successes(const char *image, evoreg_config c) {
    test_image scene = image_load(image);
    test_image tmpl = paper_template(&scene.view);
    const evoreg_pose truth = {PAPER_X, PAPER_Y, PAPER_S};
    int ok = 0;
    for (uint64_t seed = 1; seed <= 50; ++seed) {
        c.seed = seed;
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &c);
        assert_true(r.evaluations <= evoreg_budget(&c));
        float d;
        assert_ok(evoreg_distance(170, 138, r.pose, truth, &d));
        ok += d < 1.0f;
    }
    image_free(&tmpl);
    image_free(&scene);
    return ok;
}

/* Each threshold is about 5 points under the rate measured with
 * `evoreg bench --paper-case` (README, "Measured"). */
typedef struct protocol_case {
    evoreg_method method;
    int constriction;
    int percent_astronaut, percent_camera;
} protocol_case;

static const protocol_case protocol[] = {
    {EVOREG_METHOD_SIMPLEX, 0, 95, 95},   /* measured 100, 100 */
    {EVOREG_METHOD_ANNEALING, 0, 55, 69}, /* measured 60, 74 */
    {EVOREG_METHOD_GENETIC, 0, 15, 39},   /* measured 20, 44 */
    {EVOREG_METHOD_SWARM, 1, 9, 69},      /* constriction; measured 14, 74 */
};

/* With the pyramid every method starts from polished candidates; measured
 * 100% for each on both images (README), so the floor is 90%. */
static void pyramid_protocol(void **state) {
    (void)state;
    int failures = 0;
    for (int m = EVOREG_METHOD_SIMPLEX; m < EVOREG_METHOD_COUNT_; ++m) {
        const evoreg_config c = bounded_config((evoreg_method)m);
        const int a = 2 * successes("astronaut.png", c), b = 2 * successes("camera.png", c);
        print_message("%-10s pyramid: astronaut %3d%%  camera %3d%% (>= 90)\n",
                      evoreg_method_name(c.method), a, b);
        failures += a < 90 || b < 90;
    }
    assert_int_equal(failures, 0);
}

static void paper_protocol(void **state) {
    (void)state;
    int failures = 0;
    for (size_t k = 0; k < sizeof protocol / sizeof protocol[0]; ++k) {
        evoreg_config c = paper_config(protocol[k].method);
        if (protocol[k].constriction) evoreg_swarm_set_preset(&c.swarm, EVOREG_SWARM_CONSTRICTION);
        const int a = 2 * successes("astronaut.png", c), b = 2 * successes("camera.png", c);
        print_message("%-10s astronaut %3d%% (>= %d)  camera %3d%% (>= %d)\n",
                      evoreg_method_name(c.method), a, protocol[k].percent_astronaut, b,
                      protocol[k].percent_camera);
        failures += a < protocol[k].percent_astronaut || b < protocol[k].percent_camera;
    }
    assert_int_equal(failures, 0);
}

/* The simplex reports its pre-processing apart from the budget. */
static void simplex_reports_preprocessing(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = paper_template(&scene.view);
    const evoreg_config c = paper_config(EVOREG_METHOD_SIMPLEX);
    const evoreg_result r = register_ok(&scene.view, &tmpl.view, &c);
    /* x, y every 4 px over [0, 255] (64 each) times 14 scales. */
    assert_int_equal(r.preprocess_evaluations, 64 * 64 * 14);
    assert_true(r.preprocess_pixel_comparisons > 0);
    assert_true(r.pixel_comparisons > r.preprocess_pixel_comparisons);
    assert_true(r.evaluations <= evoreg_budget(&c));
    assert_true(r.restarts <= c.simplex.starts - 1);
    image_free(&tmpl);
    image_free(&scene);
}

typedef struct watcher {
    uint32_t calls, evaluated, stop_at;
    float last_best;
} watcher;

/* Called after every evaluation and during coarse work: evaluations never
 * go back, at most one more each call, and the best never gets worse. */
static int watch(void *user, const evoreg_progress *p) {
    watcher *w = user;
    ++w->calls;
    assert_true(p->evaluations == w->evaluated || p->evaluations == w->evaluated + 1);
    if (w->evaluated > 0) assert_true(p->best_error <= w->last_best);
    w->evaluated = p->evaluations;
    w->last_best = p->best_error;
    return p->evaluations >= w->stop_at;
}

static void progress_callback_stops(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    test_image tmpl = paper_template(&scene.view);
    for (int preprocess = 0; preprocess < 2; ++preprocess)
        for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
            evoreg_config c = preprocess ? bounded_config((evoreg_method)m) : paper_config((evoreg_method)m);
            /* The exact exhaustive proves its answer in a few dozen full
             * evaluations: stop it sooner. */
            const uint32_t stop_at = m == EVOREG_METHOD_EXHAUSTIVE ? 10 : 123;
            watcher w = {0, 0, stop_at, 0};
            c.progress = watch;
            c.progress_user = &w;
            const evoreg_result r = register_ok(&scene.view, &tmpl.view, &c);
            assert_int_equal(r.evaluations, stop_at);
            assert_int_equal(w.evaluated, stop_at);
            assert_int_equal(r.stop, EVOREG_STOP_CALLBACK);
            assert_true(r.error == w.last_best);
        }
    image_free(&tmpl);
    image_free(&scene);
}

static int stop_at_once(void *user, const evoreg_progress *p) {
    (void)p;
    ++*(uint32_t *)user;
    return 1;
}

/* A callback that stops at its first call stops every method, coarse work
 * included, within the first 65536 pixel comparisons of it. */
static void callback_stops_coarse_work(void **state) {
    (void)state;
    test_image scene = image_load("camera.png");
    test_image tmpl = paper_template(&scene.view);
    for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
        evoreg_config c = bounded_config((evoreg_method)m);
        uint32_t calls = 0;
        c.progress = stop_at_once;
        c.progress_user = &calls;
        const evoreg_result r = register_ok(&scene.view, &tmpl.view, &c);
        assert_int_equal(calls, 1);
        assert_int_equal(r.stop, EVOREG_STOP_CALLBACK);
        assert_true(r.evaluations <= 1);
        /* One row of a coarse scan, or one evaluation, past the poll. */
        assert_true(r.pixel_comparisons < 65536 + 256 * 255 * 207);
        if (r.evaluations == 0) {
            assert_int_equal(r.reliable, 0);
            assert_int_equal(r.pose.x, c.x_min);
            assert_int_equal(r.pose.y, c.y_min);
        }
    }
    image_free(&tmpl);
    image_free(&scene);
}

static void deterministic_by_seed(void **state) {
    (void)state;
    test_image scene = image_load("astronaut.png");
    test_image tmpl = paper_template(&scene.view);
    for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
        if (m == EVOREG_METHOD_EXHAUSTIVE) continue; /* no random numbers; tested elsewhere */
        evoreg_config c = paper_config((evoreg_method)m);
        c.seed = 99;
        const evoreg_result a = register_ok(&scene.view, &tmpl.view, &c);
        const evoreg_result b = register_ok(&scene.view, &tmpl.view, &c);
        assert_same_result(&a, &b);
        /* Deterministic by design: the simplex, auto, and the stochastic
         * methods' pre-processing; the latter still vary in their region. */
        if (m == EVOREG_METHOD_SIMPLEX || m == EVOREG_METHOD_AUTO) continue;
        c.seed = 100;
        const evoreg_result d = register_ok(&scene.view, &tmpl.view, &c);
        assert_true(d.pixel_comparisons != a.pixel_comparisons || d.error != a.error ||
                    d.pose.s != a.pose.s);
    }
    image_free(&tmpl);
    image_free(&scene);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_protocol),
        cmocka_unit_test(pyramid_protocol),
        cmocka_unit_test(callback_stops_coarse_work),
        cmocka_unit_test(simplex_reports_preprocessing),
        cmocka_unit_test(progress_callback_stops),
        cmocka_unit_test(deterministic_by_seed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
