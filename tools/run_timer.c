#include "run_timer.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int timeout_option(const char *command, int argc, char **argv, int *k, run_timer *t) {
    if (strcmp(argv[*k], "--timeout") != 0) return 0;
    const char *val = cli_value(command, argc, argv, k);
    if (val == NULL) return -1;
    char *end;
    errno = 0;
    const double v = strtod(val, &end);
    /* ERANGE also refuses an underflow to 0 or a denormal: no usable limit. */
    if (end == val || *end != '\0' || errno == ERANGE || !isfinite(v) || !(v > 0)) {
        cli_error(command, "--timeout: '%s' is not a positive number of seconds", val);
        return -1;
    }
    t->seconds = v;
    return 1;
}

/* The progress line: the time, then the fraction of the evaluation budget
 * used, as a bar, a percentage and the count, when there is a budget, and
 * the best error so far; cut to 79 columns, since a line that wraps cannot
 * be redrawn in place. The exhaustive's whole grid has no budget, and the
 * library's progress (evoreg_progress: evaluations, the best error, its
 * pose and angle) tells nothing of how far its walk has gone, so that line
 * says the fraction is unknown rather than guess it. The line draws no
 * pose, so no angle either. */
static void draw_progress(run_timer *t, const evoreg_progress *p, double now) {
    enum { WIDTH = 16 };
    char work[128], limit[48] = "", line[320];
    const int budgeted = t->budget != UINT32_MAX;
    const int fill = budgeted ? (int)((uint64_t)p->evaluations * WIDTH / t->budget) : 0;
    const unsigned percent = budgeted ? (unsigned)((uint64_t)p->evaluations * 100 / t->budget) : 0;
    if (p->evaluations == 0 && !budgeted)
        snprintf(work, sizeof work, "no evaluation yet, fraction done unknown");
    else if (p->evaluations == 0)
        snprintf(work, sizeof work, "coarse search, no evaluation yet");
    else if (budgeted)
        snprintf(work, sizeof work, "[%.*s%*s] %u%% %u/%u evaluations, best error %.6g", fill,
                 "################", WIDTH - fill, "", percent, p->evaluations, t->budget,
                 (double)p->best_error);
    else
        snprintf(work, sizeof work, "%u evaluation%s, fraction done unknown, best error %.6g",
                 p->evaluations, p->evaluations == 1 ? "" : "s", (double)p->best_error);
    if (t->seconds > 0) snprintf(limit, sizeof limit, " of %g", t->seconds);
    /* Cut to 79 columns below anyway: the time first, so that a cut takes
     * the best error's last digits. */
    if (snprintf(line, sizeof line, "%s, %.1f%s s: %s", t->label, now - t->start, limit, work) < 0)
        line[0] = '\0';
    fprintf(stderr, "\r%.79s\033[K", line);
    fflush(stderr);
    t->drawn = 1;
    t->next_draw = now + 0.1;
}

/* Sticky: once the deadline has passed every later poll says stop too. */
static int on_progress(void *user, const evoreg_progress *progress) {
    run_timer *t = user;
    const double now = cli_seconds();
    if (t->show && now >= t->next_draw) draw_progress(t, progress, now);
    return t->seconds > 0 && now >= t->deadline;
}

void run_timer_restart(run_timer *t) { t->deadline = cli_seconds() + t->seconds; }

void run_timer_show(run_timer *t, const char *label) {
    t->show = 1;
    snprintf(t->label, sizeof t->label, "%s", label);
}

void run_timer_start(run_timer *t, evoreg_config *cfg) {
    if (t->seconds <= 0 && !t->show) return;
    run_timer_restart(t);
    t->start = cli_seconds();
    /* Quick runs draw nothing, so that they do not flicker. */
    t->next_draw = t->start + 0.25;
    t->budget = cfg->budget;
    cfg->progress = on_progress;
    cfg->progress_user = t;
}

void run_timer_end(run_timer *t) {
    if (t->drawn) fputs("\r\033[K", stderr);
    t->drawn = 0;
}

int run_timer_stopped(const run_timer *t, const evoreg_result *r) {
    return t->seconds > 0 && r->stop == EVOREG_STOP_CALLBACK;
}

const char *stop_string(const run_timer *t, const evoreg_result *r) {
    return run_timer_stopped(t, r) ? "time limit used up" : evoreg_stop_string(r->stop);
}
