/* evoreg bench and evoreg demo: the paper's experiment on one case. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench.h"
#include "cli.h"
#include "commands.h"
#include "distort.h"
#include "image_io.h"
#include "config_build.h"
#include "out_file.h"
#include "paper_case.h"
#include "plot.h"
#include "run_timer.h"

/* Where demo finds its default scene: the source tree's test images for a
 * build in the tree (run from its top), the installed copies for a build
 * that `make install` makes (it sets this to PREFIX/share/evoreg). */
#ifndef EVOREG_DATA_DIR
#define EVOREG_DATA_DIR "tests/data"
#endif
#define DEMO_SCENE EVOREG_DATA_DIR "/astronaut.png"

/* The case a benchmark runs on. */
typedef struct bench_case {
    gray_image scene, tmpl;
    evoreg_pose truth;
} bench_case;

/* The paper case of c->scene (read from scene_path), distorted: 0, or
 * EXIT_USAGE after a message (the scene then freed). */
static int make_paper_case(const char *command, const char *scene_path,
                           const distortion_list *list, uint64_t seed, bench_case *c) {
    char err[512];
    if (synth_case(&c->scene, &paper_crop, list, seed, &c->tmpl, &c->truth, err, sizeof err) != 0) {
        gray_image_free(&c->scene);
        return cli_error(command, "%s: %s", scene_path, err);
    }
    return 0;
}

/* The paper case of scene_path, distorted: 0, or EXIT_USAGE after a message. */
static int load_paper_case(const char *command, const char *scene_path,
                           const distortion_list *list, uint64_t seed, bench_case *c) {
    char err[512];
    if (gray_image_load(scene_path, &c->scene, err, sizeof err) != 0)
        return cli_error(command, "%s", err);
    return make_paper_case(command, scene_path, list, seed, c);
}

static void free_case(bench_case *c) {
    gray_image_free(&c->tmpl);
    gray_image_free(&c->scene);
}

/* The default scene could not be read: say where the tool looked (a
 * relative EVOREG_DATA_DIR is the working directory's) and that SCENE can
 * be given. err is the loader's "PATH: reason". */
static int no_default_scene(const char *err) {
    char cwd[4096] = "";
    const size_t n = strlen(DEMO_SCENE);
    const char *reason = strncmp(err, DEMO_SCENE, n) == 0 && err[n] == ':' ? err + n + 2 : err;
    if (DEMO_SCENE[0] != '/' && getcwd(cwd, sizeof cwd - 1) != NULL) strcat(cwd, "/");
    return cli_error("demo", "default scene %s%s: %s; demo takes a SCENE argument (evoreg demo "
                     "SCENE)", cwd, DEMO_SCENE, reason);
}

/* Each method once on the paper case: a line each. */
int cmd_demo(int argc, char **argv) {
    for (int k = 0; k < argc; ++k)
        if (argv[k][0] == '-' && argv[k][1] != '\0') return cli_unknown_option("demo", argv[k]);
    if (argc > 1) return cli_error("demo", "%s: unexpected argument (see evoreg demo --help)", argv[1]);
    const char *scene_path = argc == 1 ? argv[0] : DEMO_SCENE;
    bench_case c;
    char err[512];
    if (gray_image_load(scene_path, &c.scene, err, sizeof err) != 0)
        return argc == 1 ? cli_error("demo", "%s", err) : no_default_scene(err);
    int code = make_paper_case("demo", scene_path, NULL, 1, &c);
    if (code != 0) return code;
    const evoreg_image sv = gray_image_view(&c.scene), tv = gray_image_view(&c.tmpl);
    const char *labels[] = {"auto", "simplex", "annealing", "genetic", "swarm"};
    enum { N = sizeof labels / sizeof labels[0] };
    config_options opts;
    memset(&opts, 0, sizeof opts);
    /* Every config first, so that a refused one fails before any output. */
    evoreg_config cfgs[N];
    for (size_t k = 0; k < N && code == 0; ++k) {
        size_t need = 0;
        code = config_make("demo", variant_find(labels[k], strlen(labels[k])), PREPROCESS_DEFAULT,
                           &opts, DEFAULTS_BENCH, &sv, &tv, scene_path, &cfgs[k], &need);
    }
    if (code != 0) {
        free_case(&c);
        return code;
    }
    printf("paper case on %s: template %dx%d = region 85x69 at (109, 117) upscaled 2.0;\n"
           "truth x=%d y=%d s=%.3f; bounds x, y in [0, %d], s in [0.2, 1.5]; budget 1000, seed 1\n",
           scene_path, tv.width, tv.height, c.truth.x, c.truth.y, (double)c.truth.s, sv.width - 1);
    for (size_t k = 0; k < N && code == 0; ++k) {
        bench_summary s;
        bench_run run;
        if (bench_method(&sv, &tv, c.truth, &cfgs[k], 1, &s, &run, NULL, NULL) != 0) {
            code = EXIT_FAILED;
            break;
        }
        const evoreg_result *r = &run.result;
        printf("%-10s x=%3d y=%3d s=%.3f  error %9.2f  d=%6.2f %-7s %4u evals %10llu pixels %7.2f ms  %s\n",
               labels[k], r->pose.x, r->pose.y, (double)r->pose.s, (double)r->error, run.distance,
               run.distance < 1 ? "success" : "miss", r->evaluations,
               (unsigned long long)r->pixel_comparisons, 1e3 * run.seconds,
               evoreg_stop_string(r->stop));
    }
    free_case(&c);
    return code;
}

/* After each run: the progress bar, one line on stderr redrawn in place
 * (on a terminal), and the next run's --timeout clock. */
typedef struct progress_state {
    const char *label;
    int method, methods;
    int draw;
    run_timer *timer;
} progress_state;

static void after_run(void *user, int done, int runs) {
    const progress_state *p = user;
    run_timer_restart(p->timer);
    if (!p->draw) return;
    enum { WIDTH = 30 };
    const int fill = done * WIDTH / runs;
    fprintf(stderr, "\r[%.*s%*s] %d/%d %s %d/%d\033[K", fill,
            "##############################", WIDTH - fill, "", p->method + 1, p->methods,
            p->label, done, runs);
    fflush(stderr);
}

/* The --methods list into chosen[] (room for the variant table), each variant
 * once however it is named: 0, or EXIT_USAGE after a message. */
static int parse_methods(const char *text, const variant **chosen, size_t *n) {
    *n = 0;
    if (text == NULL || strcmp(text, "all") == 0) {
        size_t count;
        const variant *table = variant_table(&count);
        for (size_t k = 0; k < count; ++k)
            if (variant_in_all(&table[k])) chosen[(*n)++] = &table[k];
        return 0;
    }
    for (const char *p = text;;) {
        const size_t len = strcspn(p, ",");
        const variant *v = variant_find(p, len);
        if (v == NULL) return cli_error("bench", "--methods: unknown method '%.*s'", (int)len, p);
        int seen = 0;
        for (size_t k = 0; k < *n; ++k) seen |= variant_canonical(chosen[k]) == variant_canonical(v);
        if (!seen) chosen[(*n)++] = v;
        if (p[len] == '\0') return 0;
        p += len + 1;
    }
}

/* One row of the table: a variant with a pre-processing. */
typedef struct bench_row {
    const variant *v;
    int preprocess;  /* an evoreg_preprocess or PREPROCESS_DEFAULT (the paper's) */
    char label[64];  /* the variant's, "/NAME" added if not the paper's pre-processing */
} bench_row;

/* The rows: each chosen variant with each --preprocess it takes (auto and
 * exhaustive once: they do not read it). A pre-processing the library
 * refuses for a method that it otherwise takes is skipped, so that `all`
 * with `grid` runs the simplex only. 0, or EXIT_USAGE after a message. */
static int plan_rows(const variant **chosen, size_t n, const config_options *o,
                     const evoreg_image *scene, const evoreg_image *tmpl, bench_row *rows,
                     size_t *count) {
    *count = 0;
    for (size_t k = 0; k < n; ++k) {
        const variant *v = chosen[k];
        const int own = o->preprocess_count == 0 || !variant_reads_preprocess(v);
        for (int i = 0; i < (own ? 1 : o->preprocess_count); ++i) {
            const int p = own ? PREPROCESS_DEFAULT : (int)o->preprocess[i];
            if (!own && !config_accepted(v, p, o, DEFAULTS_BENCH, scene, tmpl) &&
                config_accepted(v, PREPROCESS_DEFAULT, o, DEFAULTS_BENCH, scene, tmpl))
                continue;
            bench_row *r = &rows[(*count)++];
            r->v = v;
            r->preprocess = p;
            if (own || (evoreg_preprocess)p == paper_preprocess(v->method))
                snprintf(r->label, sizeof r->label, "%s", v->label);
            else
                snprintf(r->label, sizeof r->label, "%s/%s", v->label,
                         preprocess_name((evoreg_preprocess)p));
        }
    }
    if (*count == 0)
        return cli_error("bench", "--preprocess: no method of --methods takes %s%s",
                         o->preprocess_count > 1 ? "any of those" : "it",
                         o->preprocess_count == 1 && o->preprocess[0] == EVOREG_PREPROCESS_GRID
                             ? " (grid is the simplex's pre-processing)" : "");
    return 0;
}

/* --csv, --svg, --png: opened before the runs, committed after them. */
enum { OUT_CSV, OUT_SVG, OUT_PNG, OUT_COUNT };
static const char *const out_options[OUT_COUNT] = {"--csv", "--svg", "--png"};
static const char *const out_extensions[OUT_COUNT] = {"csv", "svg", "png"};
static const char *const out_formats[OUT_COUNT] = {"CSV", "SVG", "PNG"};

/* Refuse an option that no row reads (one some rows read applies to
 * those): 0, or EXIT_USAGE after a message. */
static int options_apply(const bench_row *rows, size_t n_rows, const config_options *o) {
    for (int i = 0; i < OPT_COUNT; ++i) {
        const config_option_id id = (config_option_id)i;
        const char *scope = config_option_scope(id);
        if (!(o->given >> i & 1u) || scope == NULL) continue;
        int applies = 0;
        const variant *method_row = NULL;  /* a row of the method that reads it */
        for (size_t k = 0; k < n_rows; ++k) {
            const evoreg_preprocess runs = config_runs(rows[k].v, rows[k].preprocess, DEFAULTS_BENCH);
            applies |= config_option_applies(id, rows[k].v, runs);
            if (strcmp(evoreg_method_name(rows[k].v->method), scope) == 0) method_row = rows[k].v;
        }
        if (applies) continue;
        if (id == OPT_MIN_SIDE || id == OPT_CANDIDATES)
            return cli_error("bench", "%s applies to the pyramid search only, which no row runs "
                             "(auto does, and --preprocess pyramid)", config_option_name(id));
        if (method_row != NULL && method_row->fixes != NULL)  /* a preset that sets it */
            return cli_error("bench", "%s does not apply to %s (%s)", config_option_name(id),
                             method_row->label, method_row->fixes_why);
        return cli_error("bench", "%s applies to %s only, which --methods leaves out",
                         config_option_name(id), scope);
    }
    return 0;
}

int cmd_bench(int argc, char **argv) {
    static const char cmd[] = "bench";
    const char *paths[2] = {NULL, NULL}, *paper = NULL, *methods = NULL, *val;
    const char *out_paths[OUT_COUNT] = {NULL, NULL, NULL};
    config_options opts;
    memset(&opts, 0, sizeof opts);
    distortion_list list;
    list.count = 0;
    uint64_t seed = 1;
    long runs = 50;
    int n_paths = 0, has_truth = 0, has_seed = 0;
    double truth_v[3];
    run_timer timer;
    memset(&timer, 0, sizeof timer);
    cli_seen seen = {{NULL}, 0};
    for (int k = 0; k < argc; ++k) {
        const char *opt = argv[k];
        /* Distortions may repeat; every other option is given once. */
        int used = distortion_option(cmd, argc, argv, &k, &list);
        if (used == 0 && cli_once(cmd, &seen, opt) != 0) return EXIT_USAGE;
        /* The paper's cases, truth and distance have no angle: rotation is
         * register's and batch's. */
        if (used == 0 && strcmp(opt, "--angles") == 0) return cli_unknown_option(cmd, opt);
        if (used == 0) used = config_option(cmd, argc, argv, &k, &opts);
        if (used == 0) used = timeout_option(cmd, argc, argv, &k, &timer);
        if (used < 0) return EXIT_USAGE;
        if (used > 0) continue;
        int out = -1;
        for (int i = 0; i < OUT_COUNT; ++i)
            if (strcmp(opt, out_options[i]) == 0) out = i;
        if (out >= 0) {
            if ((out_paths[out] = cli_value(cmd, argc, argv, &k)) == NULL) return EXIT_USAGE;
        } else if (strcmp(opt, "--paper-case") == 0) {
            if ((paper = cli_value(cmd, argc, argv, &k)) == NULL) return EXIT_USAGE;
        } else if (strcmp(opt, "--methods") == 0) {
            if ((methods = cli_value(cmd, argc, argv, &k)) == NULL) return EXIT_USAGE;
        } else if (strcmp(opt, "--runs") == 0) {
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL ||
                cli_long(cmd, opt, val, 1, 100000, &runs) != 0)
                return EXIT_USAGE;
        } else if (strcmp(opt, "--seed") == 0) {
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL || cli_uint64(cmd, opt, val, &seed) != 0)
                return EXIT_USAGE;
            has_seed = 1;
        } else if (strcmp(opt, "--truth") == 0) {
            int n;
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL ||
                cli_doubles(cmd, opt, val, 3, 3, truth_v, &n) != 0)
                return EXIT_USAGE;
            if (truth_v[0] != (double)(int32_t)truth_v[0] || truth_v[1] != (double)(int32_t)truth_v[1] ||
                !(truth_v[2] > 0))
                return cli_error(cmd, "%s: '%s' is not whole X, Y and a positive S", opt, val);
            has_truth = 1;
        } else if (opt[0] == '-' && opt[1] != '\0') {
            return cli_unknown_option(cmd, opt);
        } else if (n_paths == 2) {
            return cli_error(cmd, "%s: unexpected argument", opt);
        } else {
            paths[n_paths++] = opt;
        }
    }
    if (paper != NULL && (n_paths > 0 || has_truth))
        return cli_error(cmd, "--paper-case SCENE takes no TEMPLATE and no --truth");
    if (paper == NULL && (n_paths < 2 || !has_truth))
        return cli_error(cmd, "give SCENE TEMPLATE --truth X,Y,S or --paper-case SCENE "
                              "(see evoreg bench --help)");
    if (paper == NULL && (list.count > 0 || has_seed))
        return cli_error(cmd, "distortions and --seed apply to --paper-case only; distort a "
                              "template with evoreg synth");
    enum { MAX_VARIANTS = 32, MAX_ROWS = MAX_VARIANTS * PREPROCESS_KINDS };
    const variant *chosen[MAX_VARIANTS];
    size_t n = 0, variants;
    variant_table(&variants);
    if (variants > MAX_VARIANTS) return cli_error(cmd, "internal: too many method variants");
    if (parse_methods(methods, chosen, &n) != 0) return EXIT_USAGE;

    char err[512];
    for (int i = 0; i < OUT_COUNT; ++i)
        if (out_paths[i] != NULL &&
            out_check_name(out_paths[i], out_extensions[i], out_formats[i], err, sizeof err) != 0)
            return cli_error(cmd, "%s: %s", out_options[i], err);
    out_file outs[OUT_COUNT];
    memset(outs, 0, sizeof outs);
    int code = 0;
    for (int i = 0; i < OUT_COUNT && code == 0; ++i)
        if (out_paths[i] != NULL && out_open(&outs[i], out_paths[i], err, sizeof err) != 0)
            code = cli_error(cmd, "%s: %s", out_options[i], err);
    bench_case c;
    const char *scene_name = paper != NULL ? paper : paths[0];
    if (code == 0 && paper != NULL) code = load_paper_case(cmd, paper, &list, seed, &c);
    if (code == 0 && paper == NULL) {
        if (gray_image_load(paths[0], &c.scene, err, sizeof err) != 0) {
            code = cli_error(cmd, "%s", err);
        } else if (gray_image_load(paths[1], &c.tmpl, err, sizeof err) != 0) {
            gray_image_free(&c.scene);
            code = cli_error(cmd, "%s", err);
        }
        c.truth.x = (int32_t)truth_v[0], c.truth.y = (int32_t)truth_v[1];
        c.truth.s = (evoreg_real)truth_v[2];
    }
    if (code != 0) {
        for (int i = 0; i < OUT_COUNT; ++i) out_abort(&outs[i]);
        return code;
    }
    const evoreg_image sv = gray_image_view(&c.scene), tv = gray_image_view(&c.tmpl);
    bench_row rows[MAX_ROWS];
    plot_series series[MAX_ROWS];
    size_t n_rows = 0;
    code = plan_rows(chosen, n, &opts, &sv, &tv, rows, &n_rows);
    if (code == 0) code = options_apply(rows, n_rows, &opts);
    /* Every row's config first, so that a refused one fails before any output. */
    evoreg_config cfgs[MAX_ROWS];
    char paper_name[600];
    snprintf(paper_name, sizeof paper_name, "the paper case of %s", scene_name);
    for (size_t k = 0; k < n_rows && code == 0; ++k) {
        size_t need;
        code = config_check(rows[k].v, rows[k].preprocess, &opts, DEFAULTS_BENCH, &sv, &tv,
                            scene_name, paper ? paper_name : paths[1], &cfgs[k], &need, err,
                            sizeof err);
        if (code != 0) cli_error(cmd, "%s", err);
    }
    bench_run *records = code == 0 ? malloc(sizeof *records * (size_t)runs) : NULL;
    if (code == 0 && records == NULL) code = cli_error(cmd, "out of memory");
    char title[160];
    snprintf(title, sizeof title, "%s%s, %ld runs", paper ? "paper case on " : "", scene_name, runs);
    /* An objective given is in the title, as a distortion is. */
    if (config_option_given(&opts, OPT_OBJECTIVE)) {
        const size_t at = strlen(title);
        snprintf(title + at, sizeof title - at, ", objective %s",
                 evoreg_objective_name(opts.objective));
    }
    for (int k = 0; k < list.count; ++k) {
        char what[64];
        distortion_describe(&list.items[k], what, sizeof what);
        const size_t at = strlen(title);
        snprintf(title + at, sizeof title - at, ", %s", what);
    }
    if (code == 0) {
        printf("%s; template %dx%d, truth x=%d y=%d s=%.9g; seeds 1..%ld\n", title, tv.width,
               tv.height, c.truth.x, c.truth.y, (double)c.truth.s, runs);
        if (outs[OUT_CSV].stream) bench_csv_header(outs[OUT_CSV].stream);
    }
    const int show_progress = isatty(STDERR_FILENO);
    for (size_t k = 0; k < n_rows && code == 0; ++k) {
        progress_state p = {rows[k].label, (int)k, (int)n_rows, show_progress, &timer};
        series[k].label = rows[k].label;
        /* --timeout is per run: after_run restarts the clock for the next. */
        run_timer_start(&timer, &cfgs[k]);
        if (bench_method(&sv, &tv, c.truth, &cfgs[k], (int)runs, &series[k].summary, records,
                         show_progress || timer.seconds > 0 ? after_run : NULL, &p) != 0) {
            code = EXIT_FAILED;
            break;
        }
        if (show_progress) fputs("\r\033[K", stderr);
        if (k == 0) bench_print_header(stdout);
        bench_print_row(stdout, rows[k].label, &series[k].summary);
        bench_print_bars(stdout, &series[k].summary);
        long stopped = 0;
        for (long r = 0; r < runs; ++r) stopped += run_timer_stopped(&timer, &records[r].result);
        if (stopped > 0)
            printf("    %ld of %ld runs stopped by --timeout %g, each counted as it stood\n",
                   stopped, runs, timer.seconds);
        fflush(stdout);
        for (long r = 0; r < runs && outs[OUT_CSV].stream; ++r)
            bench_csv_row(outs[OUT_CSV].stream, rows[k].label, &records[r]);
    }
    if (code == 0 && outs[OUT_SVG].stream && plot_svg(outs[OUT_SVG].stream, title, series, (int)n_rows) != 0)
        code = cli_error(cmd, "--svg: %s: write failed", out_paths[OUT_SVG]);
    if (code == 0 && outs[OUT_PNG].stream && plot_png(outs[OUT_PNG].stream, title, series, (int)n_rows) != 0)
        code = cli_error(cmd, "--png: %s: write failed", out_paths[OUT_PNG]);
    for (int i = 0; i < OUT_COUNT; ++i) {
        if (code == 0 && outs[i].stream != NULL && out_commit(&outs[i], err, sizeof err) != 0)
            code = cli_error(cmd, "%s: %s", out_options[i], err);
        out_abort(&outs[i]);
    }
    free(records);
    free_case(&c);
    return code;
}
