/* The paper's experiment (README, "The methods on the paper's protocol"): many seeded
 * runs of each method on one case, summarised as success rate, distance
 * histogram and median costs. */
#ifndef EVOREG_TOOL_BENCH_H
#define EVOREG_TOOL_BENCH_H

#include <stdint.h>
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

/* One run, for --csv. */
typedef struct bench_run {
    uint64_t seed;
    evoreg_result result;
    double distance, seconds;
} bench_run;

/* Told after each run: runs done so far of `runs`. */
typedef void (*bench_progress_fn)(void *user, int done, int runs);

/* Runs cfg (method included) with seeds 1..runs, filling *out and, unless
 * NULL, records[0..runs). 0 on success, else -1 with a reason on stderr. */
int bench_method(const evoreg_image *scene, const evoreg_image *tmpl, evoreg_pose truth,
                 const evoreg_config *cfg, int runs, bench_summary *out, bench_run *records,
                 bench_progress_fn progress, void *progress_user);

/* One row of the results table; bench_print_header() first. */
void bench_print_header(FILE *out);
void bench_print_row(FILE *out, const char *label, const bench_summary *s);

/* The histogram as a text bar chart, one line a bin, bars scaled to `runs`. */
void bench_print_bars(FILE *out, const bench_summary *s);

/* --csv: a header line, then one line per run. */
void bench_csv_header(FILE *out);
void bench_csv_row(FILE *out, const char *label, const bench_run *run);

#endif
