#define _POSIX_C_SOURCE 200809L
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static int compare_doubles(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof *v, compare_doubles);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int bench_method(const evoreg_image *scene, const evoreg_image *tmpl, evoreg_pose truth,
                 const evoreg_config *cfg, int runs, bench_summary *out, bench_run *records,
                 bench_progress_fn progress, void *progress_user) {
    size_t need = 0;
    evoreg_status st = evoreg_workspace_size(cfg, scene->width, scene->height, tmpl->width,
                                             tmpl->height, &need);
    if (st != EVOREG_OK) {
        fprintf(stderr, "evoreg: %s: %s\n", evoreg_method_name(cfg->method), evoreg_status_string(st));
        return -1;
    }
    void *ws = malloc(need);
    double *dist = malloc(sizeof(double) * (size_t)runs), *evals = malloc(sizeof(double) * (size_t)runs);
    double *pixels = malloc(sizeof(double) * (size_t)runs), *secs = malloc(sizeof(double) * (size_t)runs);
    if (ws == NULL || dist == NULL || evals == NULL || pixels == NULL || secs == NULL) {
        fprintf(stderr, "evoreg: out of memory\n");
        free(ws), free(dist), free(evals), free(pixels), free(secs);
        return -1;
    }
    memset(out, 0, sizeof *out);
    out->method = cfg->method;
    out->runs = runs;
    evoreg_config c = *cfg;
    for (int k = 0; k < runs && st == EVOREG_OK; ++k) {
        c.seed = (uint64_t)k + 1;
        evoreg_result r;
        const double t0 = cli_seconds();
        st = evoreg_register(scene, tmpl, &c, ws, need, &r);
        secs[k] = cli_seconds() - t0;
        float d = 0;
        if (st != EVOREG_OK) memset(&r, 0, sizeof r);
        /* A run that evaluated nothing (its pixel budget ran out first) has
         * no pose: a miss at an infinite distance. */
        if (st == EVOREG_OK && r.evaluations == 0) d = INFINITY;
        else if (st == EVOREG_OK) st = evoreg_distance(tmpl->width, tmpl->height, r.pose, truth, &d);
        dist[k] = d;
        evals[k] = r.evaluations;
        pixels[k] = (double)r.pixel_comparisons;
        out->successes += d < 1.0f;
        out->histogram[d >= BENCH_BINS - 1 ? BENCH_BINS - 1 : (int)d]++;
        if (d > out->worst_distance) out->worst_distance = d;
        if (records != NULL && st == EVOREG_OK) {
            records[k].seed = c.seed;
            records[k].result = r;
            records[k].distance = d;
            records[k].seconds = secs[k];
        }
        if (progress != NULL) progress(progress_user, k + 1, runs);
    }
    if (st == EVOREG_OK) {
        out->median_distance = median(dist, runs);
        out->median_evaluations = median(evals, runs);
        out->median_pixel_comparisons = median(pixels, runs);
        out->median_seconds = median(secs, runs);
    } else {
        fprintf(stderr, "evoreg: %s: %s\n", evoreg_method_name(cfg->method), evoreg_status_string(st));
    }
    free(ws), free(dist), free(evals), free(pixels), free(secs);
    return st == EVOREG_OK ? 0 : -1;
}

void bench_print_header(FILE *out) {
    fprintf(out, "%-27s %7s  %-39s %8s %8s %8s %10s %9s\n", "method", "success",
            "histogram d: [0,1) [1,2) ... [9,inf)", "med d", "worst d", "med eval", "med pixels",
            "med ms");
}

void bench_print_row(FILE *out, const char *label, const bench_summary *s) {
    char hist[64] = "";
    size_t at = 0;
    for (int b = 0; b < BENCH_BINS; ++b)
        at += (size_t)snprintf(hist + at, sizeof hist - at, "%s%d", b ? " " : "", s->histogram[b]);
    fprintf(out, "%-27s %6.0f%%  %-39s %8.2f %8.2f %8.0f %10.3g %9.2f\n", label,
            100.0 * s->successes / s->runs, hist, s->median_distance, s->worst_distance,
            s->median_evaluations, s->median_pixel_comparisons, 1e3 * s->median_seconds);
}

void bench_print_bars(FILE *out, const bench_summary *s) {
    enum { WIDTH = 40 };
    for (int b = 0; b < BENCH_BINS; ++b) {
        char label[32], bar[WIDTH + 1];
        if (b + 1 < BENCH_BINS) snprintf(label, sizeof label, "[%d,%d)", b, b + 1);
        else snprintf(label, sizeof label, "[%d,inf)", b);
        /* Round up, so that a single run still shows. */
        const int len = (s->histogram[b] * WIDTH + s->runs - 1) / s->runs;
        memset(bar, '#', (size_t)len);
        bar[len] = '\0';
        fprintf(out, "    %-8s |%-*s %d\n", label, WIDTH, bar, s->histogram[b]);
    }
}

void bench_csv_header(FILE *out) {
    fputs("method,seed,x,y,s,fw,fh,error,distance,success,evaluations,pixel_comparisons,"
          "preprocess_evaluations,preprocess_pixel_comparisons,score,rival_score,reliable,stop,"
          "seconds\n", out);
}

void bench_csv_row(FILE *out, const char *label, const bench_run *run) {
    const evoreg_result *r = &run->result;
    fprintf(out, "%s,%llu,%d,%d,%.9g,%d,%d,%.9g,%.9g,%d,%u,%llu,%llu,%llu,%.6f,%.6f,%d,%s,%.6f\n",
            label, (unsigned long long)run->seed, r->pose.x, r->pose.y, (double)r->pose.s, r->fw,
            r->fh, (double)r->error, run->distance, run->distance < 1.0, r->evaluations,
            (unsigned long long)r->pixel_comparisons, (unsigned long long)r->preprocess_evaluations,
            (unsigned long long)r->preprocess_pixel_comparisons, (double)r->score,
            (double)r->rival_score, r->reliable != 0, evoreg_stop_string(r->stop), run->seconds);
}
