/* evoreg batch: many registrations in one process, each the run `register`
 * makes (registration.h): a line per pair in order, then a summary. A pair
 * whose input is bad is reported on its own line and the batch goes on. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "image_io.h"
#include "registration.h"

static const char cmd[] = "batch";

typedef struct pair {
    const char *scene, *tmpl;
} pair;

/* The pairs to run; from a file, they point into its text. */
typedef struct pair_list {
    pair *items;
    size_t count, capacity;
    char *text;
} pair_list;

static int add_pair(pair_list *l, const char *scene, const char *tmpl) {
    if (l->count == l->capacity) {
        const size_t capacity = l->capacity ? 2 * l->capacity : 16;
        pair *items = realloc(l->items, capacity * sizeof *items);
        if (items == NULL) return cli_error(cmd, "out of memory for the pairs");
        l->items = items, l->capacity = capacity;
    }
    l->items[l->count].scene = scene, l->items[l->count].tmpl = tmpl;
    ++l->count;
    return 0;
}

/* The whole of a file ("-": standard input), NUL-terminated; NULL after a
 * message. */
static char *read_whole(const char *path) {
    FILE *f = strcmp(path, "-") == 0 ? stdin : fopen(path, "rb");
    if (f == NULL) {
        cli_error(cmd, "--pairs: %s: cannot read: %s", path, strerror(errno));
        return NULL;
    }
    size_t n = 0, capacity = 4096;
    char *text = malloc(capacity);
    const char *failure = NULL;
    for (;;) {
        if (text == NULL) {
            failure = "out of memory";
            break;
        }
        n += fread(text + n, 1, capacity - 1 - n, f);
        if (ferror(f)) failure = "read failed";
        if (ferror(f) || feof(f)) break;
        char *more = realloc(text, 2 * capacity);
        if (more == NULL) free(text);
        text = more, capacity *= 2;
    }
    if (f != stdin) fclose(f);
    if (failure != NULL) {
        free(text);
        cli_error(cmd, "--pairs: %s: %s", path, failure);
        return NULL;
    }
    text[n] = '\0';
    return text;
}

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/* --pairs FILE: every line checked before any pair runs, so that a file
 * that is not a list of pairs is bad usage, not a run of bad pairs. */
static int read_pairs(const char *path, pair_list *l) {
    if ((l->text = read_whole(path)) == NULL) return EXIT_USAGE;
    int line_no = 0;
    for (char *line = l->text, *next; line != NULL; line = next) {
        ++line_no;
        char *end = strchr(line, '\n');
        next = end ? end + 1 : NULL;
        if (end != NULL) *end = '\0';
        /* The fields, each cut out by a NUL over the blank after it. */
        char *fields[3];
        int n = 0;
        for (char *p = line; n < 3;) {
            while (is_blank(*p)) *p++ = '\0';
            if (*p == '\0' || (n == 0 && *p == '#')) break;
            fields[n++] = p;
            while (*p != '\0' && !is_blank(*p)) ++p;
        }
        if (n != 0 && n != 2)
            return cli_error(cmd, "--pairs: %s:%d: not a pair (SCENE TEMPLATE, separated by "
                             "blanks)", path, line_no);
        if (n == 2 && add_pair(l, fields[0], fields[1]) != 0) return EXIT_USAGE;
    }
    if (l->count == 0) return cli_error(cmd, "--pairs: %s lists no pair", path);
    return 0;
}

/* A pair's outcome, and the exit status it calls for. */
typedef enum { PAIR_MATCH, PAIR_NO_MATCH, PAIR_BAD_INPUT } pair_status;
static const char *const status_names[] = {"match", "no match", "bad input"};

/* The pair's line, text: SCENE TEMPLATE, then the result in brief (no
 * result: the reason alone). */
static void print_text(const register_options *o, const pair *p, pair_status st,
                       const registration *g, const char *msg) {
    printf("%s %s: ", p->scene, p->tmpl);
    if (g == NULL) {
        printf("%s%s\n", st == PAIR_BAD_INPUT ? "bad input: " : "", msg);
        return;
    }
    const evoreg_result *r = &g->result;
    char rival[32], ms[48] = "", limit[48] = "", ran[160], pose[160];
    register_format_score(rival, sizeof rival, r->rival_score);
    /* A turned footprint's place is its centre, the point it turns about. */
    register_format_pose(pose, sizeof pose, g, r, register_turns(g));
    if (r->evaluations == 0) printf("no pose");
    else printf("%s error %.6g", pose, (double)r->error);
    if (g->seconds >= 0) snprintf(ms, sizeof ms, "%.2f ms; ", 1e3 * g->seconds);
    if (run_timer_stopped(&o->timer, r))
        snprintf(limit, sizeof limit, " (--timeout %g)", o->timer.seconds);
    register_format_run(ran, sizeof ran, o, g);
    printf("; %s (score %.4f, rival %s, %s); %s: %u evaluations and %llu coarse; %s%s%s",
           r->reliable ? "reliable" : "not reliable", (double)r->score, rival,
           r->settled ? "settled" : "not settled", ran, r->evaluations,
           (unsigned long long)r->preprocess_evaluations, ms, stop_string(&o->timer, r), limit);
    if (st == PAIR_NO_MATCH) printf("; %s", msg);
    printf("\n");
}

static void print_json_failure(const pair *p, pair_status st, const char *msg) {
    printf("{\"scene\": ");
    cli_json_string(stdout, p->scene);
    printf(", \"template\": ");
    cli_json_string(stdout, p->tmpl);
    printf(", \"status\": ");
    cli_json_string(stdout, status_names[st]);
    printf(", \"message\": ");
    cli_json_string(stdout, msg);
    printf("}\n");
}

/* The scene of the pairs run now: read again only when a pair names
 * another. */
typedef struct scene_cache {
    const char *path;  /* NULL: none read yet */
    gray_image image;
    int loaded;
    char err[512];
} scene_cache;

static const gray_image *scene_for(scene_cache *c, const char *path) {
    if (c->path == NULL || strcmp(c->path, path) != 0) {
        if (c->loaded) gray_image_free(&c->image);
        c->path = path;
        c->loaded = gray_image_load(path, &c->image, c->err, sizeof c->err) == 0;
    }
    return c->loaded ? &c->image : NULL;
}

/* On a terminal: how many pairs are done, below the lines. */
static void draw_pairs(size_t done, size_t count) {
    enum { WIDTH = 30 };
    const int fill = (int)(done * WIDTH / count);
    fprintf(stderr, "\r[%.*s%*s] %zu/%zu pairs\033[K", fill, "##############################",
            WIDTH - fill, "", done, count);
    fflush(stderr);
}

/* Run pair p: its status, with its line printed. */
static pair_status run_pair(register_options *o, const pair *p, scene_cache *scenes,
                            workspace *ws) {
    char msg[512];
    pair_status st = PAIR_BAD_INPUT;
    registration g;
    int ran = 0;
    gray_image tmpl = {NULL, 0, 0}, alpha = {NULL, 0, 0};
    const gray_image *scene = scene_for(scenes, p->scene);
    if (scene == NULL) {
        snprintf(msg, sizeof msg, "%s", scenes->err);
    } else if (register_load_template(o, p->tmpl, &tmpl, &alpha, msg, sizeof msg) == 0) {
        const int code =
            register_run(o, scene, &tmpl, &alpha, p->scene, p->tmpl, ws, &g, msg, sizeof msg);
        ran = code == EXIT_OK;
        if (code == EXIT_FAILED) st = PAIR_NO_MATCH;
        char note[512];
        if (ran && register_note(scene, &tmpl, p->scene, p->tmpl, note, sizeof note))
            cli_error(cmd, "%s", note);
        if (ran) st = register_no_match(o, &g, !o->json, msg, sizeof msg) ? PAIR_NO_MATCH : PAIR_MATCH;
    }
    if (o->json && ran)
        register_print_json(o, p->scene, p->tmpl, status_names[st], st == PAIR_MATCH ? NULL : msg,
                            &tmpl, &g);
    else if (o->json)
        print_json_failure(p, st, msg);
    else
        print_text(o, p, st, ran ? &g : NULL, msg);
    fflush(stdout);
    gray_image_free(&alpha);
    gray_image_free(&tmpl);
    return st;
}

int cmd_batch(int argc, char **argv) {
    register_options o;
    register_options_init(&o);
    pair_list pairs = {NULL, 0, 0, NULL};
    const char *pairs_path = NULL, *scene_path = NULL;
    int code = 0;
    cli_seen seen = {{NULL}, 0};
    for (int k = 0; k < argc && code == 0; ++k) {
        const char *opt = argv[k];
        if ((code = cli_once(cmd, &seen, opt)) != 0) break;
        const int used = register_option(cmd, argc, argv, &k, &o);
        if (used < 0) code = EXIT_USAGE;
        if (used != 0) continue;
        if (strcmp(opt, "--pairs") == 0) {
            if ((pairs_path = cli_value(cmd, argc, argv, &k)) == NULL) code = EXIT_USAGE;
        } else if (opt[0] == '-' && opt[1] != '\0') {
            code = cli_unknown_option(cmd, opt);
        } else if (scene_path == NULL) {
            scene_path = opt;
        } else {
            code = add_pair(&pairs, scene_path, opt);
        }
    }
    if (code == 0 && pairs_path != NULL && scene_path != NULL)
        code = cli_error(cmd, "give SCENE TEMPLATE... or --pairs FILE, not both");
    if (code == 0 && pairs_path == NULL && pairs.count == 0)
        code = cli_error(cmd, "SCENE and a TEMPLATE at least, or --pairs FILE, are required "
                         "(see evoreg batch --help)");
    if (code == 0) code = register_options_resolve(cmd, &o);
    if (code == 0 && pairs_path != NULL) code = read_pairs(pairs_path, &pairs);
    scene_cache scenes;
    memset(&scenes, 0, sizeof scenes);
    /* The one SCENE given is every pair's: unreadable, it is bad input
     * before any run. */
    if (code == 0 && pairs_path == NULL && scene_for(&scenes, scene_path) == NULL)
        code = cli_error(cmd, "%s", scenes.err);
    size_t counts[3] = {0, 0, 0};
    if (code == 0) {
        const int show = isatty(STDERR_FILENO);
        workspace ws = {NULL, 0};
        const double t0 = cli_seconds();
        for (size_t k = 0; k < pairs.count; ++k) {
            if (show) {
                /* The template's file name: the line has 79 columns. */
                const char *name = pairs.items[k].tmpl, *slash = strrchr(name, '/');
                char label[160];
                snprintf(label, sizeof label, "%zu/%zu %s (%s)", k + 1, pairs.count,
                         slash ? slash + 1 : name, o.v->label);
                run_timer_show(&o.timer, label);
                fputs("\r\033[K", stderr);
            }
            ++counts[run_pair(&o, &pairs.items[k], &scenes, &ws)];
            if (show) draw_pairs(k + 1, pairs.count);
        }
        if (show) fputs("\r\033[K", stderr);
        const double seconds = cli_seconds() - t0;
        workspace_free(&ws);
        if (o.json) {
            printf("{\"pairs\": %zu, \"matched\": %zu, \"no_match\": %zu, \"bad_input\": %zu",
                   pairs.count, counts[PAIR_MATCH], counts[PAIR_NO_MATCH], counts[PAIR_BAD_INPUT]);
            if (o.timing) printf(", \"seconds\": %.6f", seconds);
            printf("}\n");
        } else {
            printf("%zu pair%s: %zu matched, %zu no match, %zu bad input", pairs.count,
                   pairs.count == 1 ? "" : "s", counts[PAIR_MATCH], counts[PAIR_NO_MATCH],
                   counts[PAIR_BAD_INPUT]);
            if (o.timing) printf("; %.2f ms", 1e3 * seconds);
            printf("\n");
        }
        const size_t failed = counts[PAIR_NO_MATCH] + counts[PAIR_BAD_INPUT];
        if (failed > 0)
            cli_error(cmd, "%zu of %zu pair%s not matched (%zu no match, %zu bad input; see "
                      "their lines)", failed, pairs.count, pairs.count == 1 ? "" : "s",
                      counts[PAIR_NO_MATCH], counts[PAIR_BAD_INPUT]);
        code = counts[PAIR_BAD_INPUT] ? EXIT_USAGE : counts[PAIR_NO_MATCH] ? EXIT_FAILED : EXIT_OK;
    }
    if (scenes.loaded) gray_image_free(&scenes.image);
    register_options_free(&o);
    free(pairs.items);
    free(pairs.text);
    return code;
}
