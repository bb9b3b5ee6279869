/* The paper's experiment (DESIGN.md, "Benchmark protocol"): many seeded
 * runs of each method on one case, summarised as success rate, distance
 * histogram and median costs. */
#ifndef EVOREG_TOOL_BENCH_H
#define EVOREG_TOOL_BENCH_H

#include <stdio.h>

#include "../include/evoreg.h"

#define BENCH_BINS 10

typedef struct bench_summary {
    evoreg_method method;
    int runs;
    int successes;                   /* distance < 1 */
    int histogram[BENCH_BINS];       /* bins of width 1; the last holds >= 9 */
    double median_distance, worst_distance;
    double median_evaluations;
    double median_pixel_comparisons;
    double median_seconds;
} bench_summary;

/* The benchmark's bounds: x, y in [0, Ws-1] x [0, Hs-1], s in [0.2, 1.5]. */
void bench_bounds(evoreg_config *cfg, const evoreg_image *scene);

/* Runs cfg (method included) with seeds 1..runs; 0 on success, else -1 with
 * a reason on stderr. */
int bench_method(const evoreg_image *scene, const evoreg_image *tmpl, evoreg_pose truth,
                 const evoreg_config *cfg, int runs, bench_summary *out);

/* One row of the results table; bench_print_header() first. */
void bench_print_header(FILE *out);
void bench_print_row(FILE *out, const char *label, const bench_summary *s);

#endif
