/* --timeout SECONDS and the progress line: a run's time limit, kept by the
 * library's progress callback (polled during every phase, so that a run
 * stops within one evaluation or 65536 pixel comparisons of its deadline),
 * never by a signal; the same callback draws a run's progress on stderr
 * when asked (run_timer_show). */
#ifndef EVOREG_TOOL_RUN_TIMER_H
#define EVOREG_TOOL_RUN_TIMER_H

#include <stdint.h>

#include "../include/evoreg.h"

/* Zero it before use. */
typedef struct run_timer {
    double seconds;   /* the limit; 0: none */
    double deadline;  /* cli_seconds() at which the run stops */
    /* Progress: shown when `show` is set, from a quarter of a second into
     * the run, redrawn at most ten times a second. */
    int show, drawn;
    char label[160];  /* what runs, first on the line */
    uint32_t budget;  /* the run's evaluations; UINT32_MAX: no bar */
    double start, next_draw;
} run_timer;

/* If argv[*k] is --timeout, parse its value (a positive finite number,
 * advancing *k) and return 1; 0 if it is not; -1 after a message. */
int timeout_option(const char *command, int argc, char **argv, int *k, run_timer *t);

/* Draw the progress of the runs started after this on stderr (the caller
 * decides: register and batch do when stderr is a terminal), each line
 * starting with label. */
void run_timer_show(run_timer *t, const char *label);

/* With a limit, make cfg stop its run t->seconds from now; with progress
 * shown, have cfg's callback draw it; else leave cfg alone. */
void run_timer_start(run_timer *t, evoreg_config *cfg);

/* After a run: clear the progress line, if one was drawn. */
void run_timer_end(run_timer *t);

/* Restart the clock, for the next run of a config already started. */
void run_timer_restart(run_timer *t);

/* Whether the run that gave r was stopped by its time limit (the tool sets
 * no other callback). */
int run_timer_stopped(const run_timer *t, const evoreg_result *r);

/* The stop reason as printed: the library's, or the time limit's. */
const char *stop_string(const run_timer *t, const evoreg_result *r);

#endif
