/* How fast a run stops: every method with every pre-processing it takes,
 * on a 4096^2 scene with a 2048^2 template cut from it (the issue's
 * large case), with budget 1, and with a callback that stops at its first
 * call. Prints the median wall and thread CPU times of --runs calls
 * (default 5) each, the
 * workspace touched beforehand as a caller reusing it would. A benchmark,
 * not a test (make bench-stop). */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../include/evoreg.h"
#include "method_runs.h"

static double clock_s(clockid_t id) {
    struct timespec t;
    clock_gettime(id, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}
/* Wall time, and the thread's CPU time: on this shared machine the second
 * is the one to read when others run. */
static double now(void) { return clock_s(CLOCK_MONOTONIC); }
static double cpu_now(void) { return clock_s(CLOCK_THREAD_CPUTIME_ID); }

static int stop_at_once(void *user, const evoreg_progress *p) {
    (void)p;
    (void)user;
    return 1;
}

static int by_value(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int main(int argc, char **argv) {
    int runs = 5;
    if (argc == 3 && strcmp(argv[1], "--runs") == 0) runs = atoi(argv[2]);
    if (runs < 1 || runs > 101) {
        fprintf(stderr, "usage: bench_stop [--runs N]   (N in 1..101)\n");
        return 2;
    }
    const int32_t sw = 4096, tw = 2048;
    uint8_t *s = malloc((size_t)sw * sw), *t = malloc((size_t)tw * tw);
    if (s == NULL || t == NULL) return 1;
    uint32_t r = 1;
    for (size_t i = 0; i < (size_t)sw * sw; ++i) {
        r = r * 1103515245u + 12345u;
        s[i] = (uint8_t)(r >> 24);
    }
    for (int32_t j = 0; j < tw; ++j) memcpy(t + (size_t)j * tw, s + (size_t)(j + 100) * sw + 100, tw);
    const evoreg_image scene = {s, sw, sw, sw}, tmpl = {t, tw, tw, tw};
    static const char *const kPre[] = {"none", "grid", "pyramid"};
    printf("%-11s %-8s %16s %16s   (median ms wall / cpu of %d, 4096^2 scene, 2048^2 template)\n",
           "method", "pre", "budget 1", "stop at once", runs);
    double worst = 0;
    for (size_t k = 0; k < RUN_COUNT; ++k) {
        double median[2], median_cpu[2];
        for (int mode = 0; mode < 2; ++mode) {
            evoreg_config c;
            if (evoreg_config_init(&c, sw, sw, tw, tw) != EVOREG_OK) return 1;
            c.method = (evoreg_method)kRuns[k][0];
            c.preprocess = (evoreg_preprocess)kRuns[k][1];
            if (mode == 0) c.budget = 1;
            else c.progress = stop_at_once;
            size_t need;
            evoreg_status st = evoreg_workspace_size(&c, sw, sw, tw, tw, &need);
            void *ws = st == EVOREG_OK ? malloc(need) : NULL;
            if (ws == NULL) {
                fprintf(stderr, "%s: %s\n", evoreg_method_name(c.method), evoreg_status_string(st));
                return 1;
            }
            memset(ws, 1, need);
            double times[101], cpu[101];
            for (int i = 0; i < runs; ++i) {
                evoreg_result res;
                const double t0 = now(), c0 = cpu_now();
                st = evoreg_register(&scene, &tmpl, &c, ws, need, &res);
                cpu[i] = cpu_now() - c0;
                times[i] = now() - t0;
                if (st != EVOREG_OK) return 1;
            }
            qsort(times, (size_t)runs, sizeof times[0], by_value);
            qsort(cpu, (size_t)runs, sizeof cpu[0], by_value);
            median[mode] = times[runs / 2] * 1e3;
            median_cpu[mode] = cpu[runs / 2] * 1e3;
            if (median_cpu[mode] > worst) worst = median_cpu[mode];
            free(ws);
        }
        printf("%-11s %-8s %7.1f / %6.1f %7.1f / %6.1f\n",
               evoreg_method_name((evoreg_method)kRuns[k][0]), kPre[kRuns[k][1]], median[0],
               median_cpu[0], median[1], median_cpu[1]);
    }
    printf("slowest: %.1f ms of CPU\n", worst);
    free(s);
    free(t);
    return 0;
}
