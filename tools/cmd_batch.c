/* evoreg batch: many registrations in one process, each the run `register`
 * makes (registration.h), on -j worker threads with a workspace each: a
 * line per pair in the input's order, then a summary, the same bytes
 * whatever -j (the time fields aside). A pair whose input is bad is
 * reported on its own line and the batch goes on. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "help.h"
#include "image_io.h"
#include "ordered_pool.h"
#include "pairs_file.h"
#include "registration.h"

static const char cmd[] = "batch";

/* -j's range: a thread a pair at most, each with its workspace. */
enum { MAX_THREADS = 256 };

/* A pair's outcome, and the exit status it calls for. */
typedef enum { PAIR_MATCH, PAIR_NO_MATCH, PAIR_BAD_INPUT } pair_status;
static const char *const status_names[] = {"match", "no match", "bad input"};

/* The scene of the pairs a thread runs now: read again only when a pair
 * names another. `owned`: 0 for the one SCENE of the first form, read once
 * before any thread starts and shared by them all. */
typedef struct scene_cache {
    const char *path; /* NULL: none read yet */
    gray_image image;
    int loaded, owned;
    char err[512];
} scene_cache;

static const gray_image *scene_for(scene_cache *c, const char *path) {
    if (c->path == NULL || strcmp(c->path, path) != 0) {
        if (c->loaded && c->owned) gray_image_free(&c->image);
        c->path = path;
        c->loaded = gray_image_load(path, &c->image, c->err, sizeof c->err) == 0;
        c->owned = 1;
    }
    return c->loaded ? &c->image : NULL;
}

static void scene_cache_free(scene_cache *c) {
    if (c->loaded && c->owned) gray_image_free(&c->image);
    c->loaded = 0;
}

/* What a worker thread keeps from pair to pair. */
typedef struct worker {
    workspace ws;
    scene_cache scenes;
} worker;

/* What a pair's run leaves for its lines, which the calling thread prints
 * in order. */
typedef struct pair_run {
    register_options o; /* the pair's own, as it ran (its timer too) */
    registration g;
    gray_image tmpl; /* its size only, for the JSON line */
    pair_status st;
    int ran, own_mask, noted;
    char msg[512], note[512];
} pair_run;

typedef struct batch {
    register_options given; /* the command line's, as given */
    register_options base;  /* the same resolved: a pair's without options of its own */
    pair_list pairs;
    scene_cache scene; /* the first form's one SCENE */
    int show;          /* stderr is a terminal: the bar */
    int show_runs;     /* one thread: each run's own progress line too */
    size_t counts[3];
} batch;

/* "batch: --pairs: FILE:LINE", the prefix of a pair's option's message. */
static void where_of(const batch *b, const pair *p, char *where, size_t size) {
    snprintf(where, size, "%s: --pairs: %s:%d", cmd, b->pairs.name, p->line);
}

/* An option register_option() does not take, in a pair. */
static int refuse_in_pair(const char *where, const char *name) {
    const char *owners = help_option_commands(name);
    if (owners == NULL)
        return cli_error(where, "%s: unknown option (see evoreg register --help)", name);
    if (strcmp(owners, "batch") == 0)
        return cli_error(where, "%s applies to the whole batch: give it on the command line", name);
    return cli_error(where, "%s applies to %s only", name, owners);
}

/* Pair p's options: the command line's with p's own parsed by register's
 * parser over them (one of the command line's given again takes its
 * place), then resolved, all but the reading of a mask of its own, which
 * its run reads as it does the template. 0, or EXIT_USAGE after a message
 * naming FILE:LINE. Called on every pair before any runs (whose messages
 * then go out), and by each pair's run, which thus cannot fail. */
static int pair_options(const batch *b, const pair *p, register_options *o) {
    if (p->option_count == 0) {
        *o = b->base;
        return 0;
    }
    char where[4200];
    where_of(b, p, where, sizeof where);
    *o = b->given;
    /* --json and --timing shape the whole output: a pair may not. */
    o->json = o->timing = 0;
    cli_seen seen = {{NULL}, 0};
    for (int k = 0; k < p->option_count; ++k) {
        const pair_option *opt = &p->options[k];
        if (cli_once(where, &seen, opt->name) != 0) return EXIT_USAGE;
        char *argv[2] = {opt->name, opt->value};
        const int argc = opt->value != NULL ? 2 : 1;
        int at = 0;
        /* A JSON false leaves the flag out: parsed, to be a flag, then dropped. */
        register_options dropped = *o;
        const int used = register_option(where, argc, argv, &at, opt->off ? &dropped : o);
        if (used < 0) return EXIT_USAGE;
        if (used == 0) return refuse_in_pair(where, opt->name);
        if (at + 1 != argc)
            return cli_error(where, "%s takes no value ('%s' given)", opt->name, opt->value);
        if (o->json || o->timing || dropped.json || dropped.timing)
            return cli_error(where, "%s applies to the whole batch: give it on the command line",
                             opt->name);
    }
    o->json = b->given.json, o->timing = b->given.timing;
    const char *mask = o->mask_path;
    if (mask != NULL && !o->no_mask) o->mask_path = NULL;
    const int code = register_options_resolve(where, o);
    o->mask_path = mask;
    return code;
}

/* The pair's mask, once its options are resolved: the command line's,
 * read once, or one of its own, read now (as its template is: one that
 * cannot be read is its bad input). 0, or -1 with the reason in s->msg. */
static int pair_mask(const batch *b, pair_run *s) {
    register_options *o = &s->o;
    if (o->mask_path == NULL || o->mask.pixels != NULL) return 0;
    if (o->mask_path == b->given.mask_path) {
        o->mask = b->base.mask;
        return 0;
    }
    char err[sizeof s->msg - 16];
    if (gray_image_load(o->mask_path, &o->mask, err, sizeof err) != 0) {
        snprintf(s->msg, sizeof s->msg, "--mask: %s", err);
        return -1;
    }
    s->own_mask = 1;
    return 0;
}

/* Run pair k on a worker: its outcome into the slot, nothing printed. */
static void run_pair(void *ctx, void *state, size_t k, void *slot) {
    batch *b = ctx;
    worker *w = state;
    pair_run *s = slot;
    const pair *p = &b->pairs.items[k];
    s->st = PAIR_BAD_INPUT;
    s->ran = s->own_mask = s->noted = 0;
    s->tmpl.pixels = NULL, s->tmpl.width = s->tmpl.height = 0;
    if (pair_options(b, p, &s->o) != 0) {
        snprintf(s->msg, sizeof s->msg, "its options were refused (see above)");
        return;
    }
    if (pair_mask(b, s) != 0) return;
    if (b->show_runs) {
        /* The template's file name: the line has 79 columns. */
        const char *slash = strrchr(p->tmpl, '/');
        char label[160];
        snprintf(label, sizeof label, "%zu/%zu %s (%s)", k + 1, b->pairs.count,
                 slash ? slash + 1 : p->tmpl, s->o.v->label);
        run_timer_show(&s->o.timer, label);
    }
    gray_image tmpl = {NULL, 0, 0}, alpha = {NULL, 0, 0};
    const gray_image *scene = scene_for(&w->scenes, p->scene);
    if (scene == NULL) {
        snprintf(s->msg, sizeof s->msg, "%s", w->scenes.err);
    } else if (register_load_template(&s->o, p->tmpl, &tmpl, &alpha, s->msg, sizeof s->msg) == 0) {
        const int code = register_run(&s->o, scene, &tmpl, &alpha, p->scene, p->tmpl, &w->ws, &s->g,
                                      s->msg, sizeof s->msg);
        s->ran = code == EXIT_OK;
        if (code == EXIT_FAILED) s->st = PAIR_NO_MATCH;
        if (s->ran) {
            s->noted = register_note(scene, &tmpl, p->scene, p->tmpl, s->note, sizeof s->note);
            s->st = register_no_match(&s->o, &s->g, !b->given.json, s->msg, sizeof s->msg)
                        ? PAIR_NO_MATCH
                        : PAIR_MATCH;
        }
        s->tmpl.width = tmpl.width, s->tmpl.height = tmpl.height;
    }
    gray_image_free(&alpha);
    gray_image_free(&tmpl);
}

/* The pair's line, text: SCENE TEMPLATE, then the result in brief (no
 * result: the reason alone). */
static void print_text(const pair *p, const pair_run *s) {
    const register_options *o = &s->o;
    printf("%s %s: ", p->scene, p->tmpl);
    if (!s->ran) {
        printf("%s%s\n", s->st == PAIR_BAD_INPUT ? "bad input: " : "", s->msg);
        return;
    }
    const registration *g = &s->g;
    const evoreg_result *r = &g->result;
    char rival[32], ms[48] = "", limit[48] = "", ran[160], pose[160];
    register_format_score(rival, sizeof rival, r->rival_score);
    /* A turned footprint's place is its centre, the point it turns about. */
    register_format_pose(pose, sizeof pose, g, r, register_turns(g));
    if (r->evaluations == 0)
        printf("no pose");
    else
        printf("%s error %.6g", pose, (double)r->error);
    if (g->seconds >= 0) snprintf(ms, sizeof ms, "%.2f ms; ", 1e3 * g->seconds);
    if (run_timer_stopped(&o->timer, r))
        snprintf(limit, sizeof limit, " (--timeout %g)", o->timer.seconds);
    register_format_run(ran, sizeof ran, o, g);
    printf("; %s (score %.4f, rival %s, %s); %s: %u evaluations and %llu coarse; %s%s%s",
           r->reliable ? "reliable" : "not reliable", (double)r->score, rival,
           r->settled ? "settled" : "not settled", ran, r->evaluations,
           (unsigned long long)r->preprocess_evaluations, ms, stop_string(&o->timer, r), limit);
    if (s->st == PAIR_NO_MATCH) printf("; %s", s->msg);
    printf("\n");
}

static void print_json_failure(const pair *p, const pair_run *s) {
    printf("{\"scene\": ");
    cli_json_string(stdout, p->scene);
    printf(", \"template\": ");
    cli_json_string(stdout, p->tmpl);
    printf(", \"status\": ");
    cli_json_string(stdout, status_names[s->st]);
    printf(", \"message\": ");
    cli_json_string(stdout, s->msg);
    printf("}\n");
}

/* On a terminal: how many pairs are done, below the lines. */
static void draw_pairs(size_t done, size_t count) {
    enum { WIDTH = 30 };
    const int fill = (int)(done * WIDTH / count);
    fprintf(stderr, "\r[%.*s%*s] %zu/%zu pairs\033[K", fill, "##############################",
            WIDTH - fill, "", done, count);
    fflush(stderr);
}

/* Pair k's lines, on the calling thread in order: its note on stderr, its
 * line on stdout, flushed; then the bar again. */
static void print_pair(void *ctx, size_t k, void *slot) {
    batch *b = ctx;
    pair_run *s = slot;
    const pair *p = &b->pairs.items[k];
    if (b->show) fputs("\r\033[K", stderr);
    if (s->noted) cli_error(cmd, "%s", s->note);
    if (b->given.json && s->ran)
        register_print_json(&s->o, p->scene, p->tmpl, status_names[s->st],
                            s->st == PAIR_MATCH ? NULL : s->msg, &s->tmpl, &s->g);
    else if (b->given.json)
        print_json_failure(p, s);
    else
        print_text(p, s);
    fflush(stdout);
    ++b->counts[s->st];
    if (s->own_mask) register_options_free(&s->o);
    if (b->show) draw_pairs(k + 1, b->pairs.count);
}

/* The threads -j asks for, or by default the cores online; a thread a
 * pair at most. */
static int thread_count(long asked, size_t pairs) {
    long n = asked > 0 ? asked : sysconf(_SC_NPROCESSORS_ONLN);
    if (n < 1) n = 1;
    if (n > MAX_THREADS) n = MAX_THREADS;
    if ((size_t)n > pairs) n = (long)pairs;
    return (int)n;
}

static void print_summary(const batch *b, int threads, double seconds) {
    const size_t n = b->pairs.count, *c = b->counts;
    const double rate = seconds > 0 ? (double)n / seconds : 0;
    if (b->given.json) {
        printf("{\"pairs\": %zu, \"matched\": %zu, \"no_match\": %zu, \"bad_input\": %zu", n,
               c[PAIR_MATCH], c[PAIR_NO_MATCH], c[PAIR_BAD_INPUT]);
        if (b->given.timing)
            printf(", \"seconds\": %.6f, \"pairs_per_second\": %.3f, \"threads\": %d", seconds,
                   rate, threads);
        printf("}\n");
    } else {
        printf("%zu pair%s: %zu matched, %zu no match, %zu bad input", n, n == 1 ? "" : "s",
               c[PAIR_MATCH], c[PAIR_NO_MATCH], c[PAIR_BAD_INPUT]);
        if (b->given.timing)
            printf("; %.2f ms, %.1f pairs/s on %d thread%s", 1e3 * seconds, rate, threads,
                   threads == 1 ? "" : "s");
        printf("\n");
    }
}

/* Every pair run, printed and counted: the exit status. */
static int run_all(batch *b, long jobs) {
    const int threads = thread_count(jobs, b->pairs.count);
    worker *workers = calloc((size_t)threads, sizeof *workers);
    if (workers == NULL) return cli_error(cmd, "out of memory for %d threads", threads);
    /* The first form's SCENE, read already, is every thread's. */
    for (int t = 0; t < threads; ++t) {
        workers[t].scenes = b->scene;
        workers[t].scenes.owned = 0;
    }
    b->show = isatty(STDERR_FILENO);
    b->show_runs = b->show && threads == 1;
    const ordered_pool pool = {.count = b->pairs.count,
                               .threads = threads,
                               .states = workers,
                               .state_size = sizeof *workers,
                               .slot_size = sizeof(pair_run),
                               .run = run_pair,
                               .done = print_pair,
                               .ctx = b};
    const double t0 = cli_seconds();
    const int ran_on = ordered_pool_run(&pool);
    const double seconds = cli_seconds() - t0;
    if (b->show) fputs("\r\033[K", stderr);
    for (int t = 0; t < threads; ++t) {
        workspace_free(&workers[t].ws);
        scene_cache_free(&workers[t].scenes);
    }
    free(workers);
    if (ran_on == 0) return cli_error(cmd, "out of memory for the pairs' results");
    print_summary(b, ran_on, seconds);
    const size_t n = b->pairs.count, *c = b->counts, failed = c[PAIR_NO_MATCH] + c[PAIR_BAD_INPUT];
    if (failed > 0)
        cli_error(cmd,
                  "%zu of %zu pair%s not matched (%zu no match, %zu bad input; see "
                  "their lines)",
                  failed, n, n == 1 ? "" : "s", c[PAIR_NO_MATCH], c[PAIR_BAD_INPUT]);
    return c[PAIR_BAD_INPUT] ? EXIT_USAGE : c[PAIR_NO_MATCH] ? EXIT_FAILED : EXIT_OK;
}

/* Every pair's own options, checked before any pair runs. */
static int check_pairs(const batch *b) {
    for (size_t k = 0; k < b->pairs.count; ++k) {
        if (b->pairs.items[k].option_count == 0) continue;
        register_options o;
        if (pair_options(b, &b->pairs.items[k], &o) != 0) return EXIT_USAGE;
    }
    return 0;
}

int cmd_batch(int argc, char **argv) {
    batch b;
    memset(&b, 0, sizeof b);
    register_options_init(&b.given);
    const char *pairs_path = NULL, *scene_path = NULL;
    long jobs = 0;
    int code = 0;
    cli_seen seen = {{NULL}, 0};
    for (int k = 0; k < argc && code == 0; ++k) {
        const char *opt = argv[k], *val;
        if ((code = cli_once(cmd, &seen, opt)) != 0) break;
        const int used = register_option(cmd, argc, argv, &k, &b.given);
        if (used < 0) code = EXIT_USAGE;
        if (used != 0) continue;
        if (strcmp(opt, "--pairs") == 0) {
            if ((pairs_path = cli_value(cmd, argc, argv, &k)) == NULL) code = EXIT_USAGE;
        } else if (strcmp(opt, "-j") == 0) {
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL ||
                cli_long(cmd, opt, val, 1, MAX_THREADS, &jobs) != 0)
                code = EXIT_USAGE;
        } else if (opt[0] == '-' && opt[1] != '\0') {
            code = cli_unknown_option(cmd, opt);
        } else if (scene_path == NULL) {
            scene_path = opt;
        } else if (pair_list_add(&b.pairs, scene_path, opt) != 0) {
            code = cli_error(cmd, "out of memory for the pairs");
        }
    }
    if (code == 0 && pairs_path != NULL && scene_path != NULL)
        code = cli_error(cmd, "give SCENE TEMPLATE... or --pairs FILE, not both");
    if (code == 0 && pairs_path == NULL && b.pairs.count == 0)
        code = cli_error(cmd,
                         "SCENE and a TEMPLATE at least, or --pairs FILE, are required "
                         "(see evoreg batch --help)");
    b.base = b.given;
    if (code == 0) code = register_options_resolve(cmd, &b.base);
    char msg[4400];
    if (code == 0 && pairs_path != NULL &&
        pairs_file_read(pairs_path, &b.pairs, msg, sizeof msg) != 0)
        code = cli_error(cmd, "--pairs: %s", msg);
    if (code == 0) code = check_pairs(&b);
    /* The one SCENE given is every pair's: unreadable, it is bad input
     * before any run. */
    if (code == 0 && pairs_path == NULL && scene_for(&b.scene, scene_path) == NULL)
        code = cli_error(cmd, "%s", b.scene.err);
    if (code == 0) code = run_all(&b, jobs);
    scene_cache_free(&b.scene);
    register_options_free(&b.base);
    pair_list_free(&b.pairs);
    return code;
}
