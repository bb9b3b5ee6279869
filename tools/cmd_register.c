/* evoreg register SCENE TEMPLATE: one registration of two image files, its
 * verdict and the work it took; the exit status says whether to trust it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "image_io.h"
#include "methods.h"
#include "out_file.h"
#include "raster.h"

static const char cmd[] = "register";

/* The scene in colour with the footprint outlined (2 px, red, clipped); no
 * outline if no pose was evaluated. */
static int write_overlay(out_file *out, const gray_image *scene, const evoreg_result *r,
                         char *err, size_t err_size) {
    rgb_image img;
    if (rgb_image_alloc(&img, scene->width, scene->height) != 0) {
        snprintf(err, err_size, "%s: out of memory", out->path);
        return -1;
    }
    const size_t n = (size_t)scene->width * (size_t)scene->height;
    for (size_t k = 0; k < n; ++k) memset(img.pixels + 3 * k, scene->pixels[k], 3);
    const uint32_t red = 0xff0000;
    const int x = r->pose.x, y = r->pose.y, w = r->fw, h = r->fh;
    if (r->evaluations > 0) {
        raster_rect(&img, x - 1, y - 1, w + 2, 2, red);
        raster_rect(&img, x - 1, y + h - 1, w + 2, 2, red);
        raster_rect(&img, x - 1, y - 1, 2, h + 2, red);
        raster_rect(&img, x + w - 1, y - 1, 2, h + 2, red);
    }
    int rc = rgb_image_write_png_stream(out->stream, &img);
    rgb_image_free(&img);
    if (rc != 0) snprintf(err, err_size, "%s: PNG encoding failed", out->path);
    else rc = out_commit(out, err, err_size);
    return rc;
}

/* The score as printed: the rival's -1 means the run had none. */
static void format_score(char *buf, size_t size, evoreg_real score) {
    if ((double)score == -1.0) snprintf(buf, size, "none");
    else snprintf(buf, size, "%.4f", (double)score);
}

/* What a run printed: seconds < 0 leaves the time out, so that equal inputs
 * print equal bytes (--timing puts it in). */
static void print_result(int json, const char *scene_path, const char *tmpl_path,
                         const char *label, const char *preprocess, const evoreg_config *cfg,
                         const gray_image *tmpl, const evoreg_result *r, const run_timer *timer,
                         double seconds) {
    const double cx = r->pose.x + 0.5 * r->fw, cy = r->pose.y + 0.5 * r->fh;
    if (!json) {
        char rival[32], pixel_budget[48];
        format_score(rival, sizeof rival, r->rival_score);
        if (cfg->pixel_budget == 0) snprintf(pixel_budget, sizeof pixel_budget, "no budget");
        else snprintf(pixel_budget, sizeof pixel_budget, "budget %llu",
                      (unsigned long long)cfg->pixel_budget);
        if (r->evaluations == 0)
            printf("no pose: nothing was evaluated at full resolution\n");
        else
            printf("x=%d y=%d s=%.6g footprint %dx%d centre (%.1f, %.1f) error %.6g\n", r->pose.x,
                   r->pose.y, (double)r->pose.s, r->fw, r->fh, cx, cy, (double)r->error);
        printf("verdict: %s, score %.4f, rival %s, %s (thresholds: score >= %g, "
               "1 - rival >= %g (1 - score), settled)\n",
               r->reliable ? "reliable" : "not reliable", (double)r->score, rival,
               r->settled ? "settled" : "not settled", EVOREG_RELIABLE_SCORE,
               EVOREG_RELIABLE_RIVAL_RATIO);
        char ms[48] = "", limit[48] = "";
        if (seconds >= 0) snprintf(ms, sizeof ms, "%.2f ms; ", 1e3 * seconds);
        if (run_timer_stopped(timer, r)) snprintf(limit, sizeof limit, " (--timeout %g)", timer->seconds);
        printf("%s (%s): %u evaluations at full resolution (budget %u) and %llu coarse; %s%s%s\n",
               label, preprocess, r->evaluations, cfg->budget,
               (unsigned long long)r->preprocess_evaluations, ms, stop_string(timer, r), limit);
        printf("pixel comparisons: %llu, %llu of them coarse (%s)\n",
               (unsigned long long)r->pixel_comparisons,
               (unsigned long long)r->preprocess_pixel_comparisons, pixel_budget);
        return;
    }
    printf("{\"scene\": ");
    cli_json_string(stdout, scene_path);
    printf(", \"template\": ");
    cli_json_string(stdout, tmpl_path);
    printf(", \"method\": ");
    cli_json_string(stdout, label);
    printf(", \"preprocess\": ");
    cli_json_string(stdout, preprocess);
    /* Without an evaluation the library's pose is a placeholder: say none. */
    if (r->evaluations == 0)
        printf(", \"pose\": null, \"footprint\": null, \"centre\": null, \"effective_scale\": "
               "null, \"error\": null, ");
    else
        printf(", \"pose\": {\"x\": %d, \"y\": %d, \"s\": %.9g}, \"footprint\": {\"width\": "
               "%d, \"height\": %d}, \"centre\": {\"x\": %.1f, \"y\": %.1f}, "
               "\"effective_scale\": {\"x\": %.9g, \"y\": %.9g}, \"error\": %.9g, ",
               r->pose.x, r->pose.y, (double)r->pose.s, r->fw, r->fh, cx, cy,
               (double)r->fw / tmpl->width, (double)r->fh / tmpl->height, (double)r->error);
    printf("\"score\": %.6f, \"rival_score\": %.6f, \"settled\": %s, \"reliable\": %s, "
           "\"thresholds\": {\"score\": %g, \"rival_ratio\": %g}, ",
           (double)r->score, (double)r->rival_score, r->settled ? "true" : "false",
           r->reliable ? "true" : "false", EVOREG_RELIABLE_SCORE, EVOREG_RELIABLE_RIVAL_RATIO);
    printf("\"evaluations\": %u, \"budget\": %u, \"preprocess_evaluations\": %llu, "
           "\"pixel_comparisons\": %llu, \"preprocess_pixel_comparisons\": %llu, "
           "\"pixel_budget\": %llu, ",
           r->evaluations, cfg->budget, (unsigned long long)r->preprocess_evaluations,
           (unsigned long long)r->pixel_comparisons,
           (unsigned long long)r->preprocess_pixel_comparisons,
           (unsigned long long)cfg->pixel_budget);
    if (timer->seconds > 0) printf("\"timeout\": %.9g, ", timer->seconds);
    else printf("\"timeout\": null, ");
    printf("\"restarts\": %u, \"stop\": ", r->restarts);
    cli_json_string(stdout, stop_string(timer, r));
    if (seconds >= 0) printf(", \"seconds\": %.6f", seconds);
    printf("}\n");
}

int cmd_register(int argc, char **argv) {
    const char *paths[2] = {NULL, NULL}, *method = "auto", *preset = NULL, *overlay = NULL;
    config_options opts;
    memset(&opts, 0, sizeof opts);
    uint64_t seed = 1;
    int json = 0, timing = 0, has_max_error = 0, accept_unreliable = 0, n_paths = 0;
    double max_error = 0;
    run_timer timer = {0, 0};
    for (int k = 0; k < argc; ++k) {
        const char *opt = argv[k], *val;
        int used = config_option(cmd, argc, argv, &k, &opts);
        if (used == 0) used = timeout_option(cmd, argc, argv, &k, &timer);
        if (used < 0) return EXIT_USAGE;
        if (used > 0) continue;
        if (strcmp(opt, "--json") == 0) {
            json = 1;
        } else if (strcmp(opt, "--timing") == 0) {
            timing = 1;
        } else if (strcmp(opt, "--accept-unreliable") == 0) {
            accept_unreliable = 1;
        } else if (strcmp(opt, "--method") == 0) {
            if ((method = cli_value(cmd, argc, argv, &k)) == NULL) return EXIT_USAGE;
        } else if (strcmp(opt, "--preset") == 0) {
            if ((preset = cli_value(cmd, argc, argv, &k)) == NULL) return EXIT_USAGE;
        } else if (strcmp(opt, "--overlay") == 0) {
            if ((overlay = cli_value(cmd, argc, argv, &k)) == NULL) return EXIT_USAGE;
        } else if (strcmp(opt, "--seed") == 0) {
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL || cli_uint64(cmd, opt, val, &seed) != 0)
                return EXIT_USAGE;
        } else if (strcmp(opt, "--max-error") == 0) {
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL ||
                cli_double(cmd, opt, val, 0, 1e30, &max_error) != 0)
                return EXIT_USAGE;
            has_max_error = 1;
        } else if (opt[0] == '-' && opt[1] != '\0') {
            return cli_error(cmd, "%s: unknown option (see evoreg register --help)", opt);
        } else if (n_paths == 2) {
            return cli_error(cmd, "%s: unexpected argument: give SCENE and TEMPLATE only", opt);
        } else {
            paths[n_paths++] = opt;
        }
    }
    if (n_paths < 2) return cli_error(cmd, "SCENE and TEMPLATE are required (see evoreg register --help)");
    char label[64];
    snprintf(label, sizeof label, "%s%s%s", method, preset ? "/" : "", preset ? preset : "");
    const variant *v = variant_find(label, strlen(label));
    if (v == NULL)
        return cli_error(cmd, "--method/--preset: unknown method '%s' (see evoreg register --help)",
                         label);
    if (opts.preprocess_count > 1)
        return cli_error(cmd, "--preprocess: give one of none, grid, pyramid (a list is for bench)");
    const int preprocess = opts.preprocess_count ? (int)opts.preprocess[0] : PREPROCESS_DEFAULT;
    /* Auto and exhaustive do not read the choice: refuse one they would not
     * follow rather than ignore it. */
    if (preprocess != PREPROCESS_DEFAULT && !variant_reads_preprocess(v) &&
        variant_preprocess(v, (evoreg_preprocess)preprocess) != (evoreg_preprocess)preprocess)
        return cli_error(cmd, "--preprocess %s: %s", preprocess_name((evoreg_preprocess)preprocess),
                         v->method == EVOREG_METHOD_AUTO
                             ? "auto always starts with the pyramid search"
                             : "exhaustive has no pre-processing (it searches the whole grid)");

    char err[512];
    /* Opened first, so that an unwritable path fails before any work. */
    out_file out = {NULL, NULL, NULL};
    if (overlay != NULL && out_open(&out, overlay, err, sizeof err) != 0)
        return cli_error(cmd, "--overlay: %s", err);
    gray_image scene, tmpl;
    if (gray_image_load(paths[0], &scene, err, sizeof err) != 0) {
        out_abort(&out);
        return cli_error(cmd, "%s", err);
    }
    if (gray_image_load(paths[1], &tmpl, err, sizeof err) != 0) {
        out_abort(&out);
        gray_image_free(&scene);
        return cli_error(cmd, "%s", err);
    }
    const evoreg_image sv = gray_image_view(&scene), tv = gray_image_view(&tmpl);
    evoreg_config cfg;
    size_t need = 0;
    int code = config_make(cmd, v, preprocess, &opts, DEFAULTS_LIBRARY, &sv, &tv, paths[1], &cfg,
                           &need);
    cfg.seed = seed;
    void *ws = code == 0 ? malloc(need) : NULL;
    if (code == 0 && ws == NULL) code = cli_error(cmd, "out of memory for a %zu-byte workspace", need);
    if (code == 0) {
        evoreg_result r;
        const double t0 = cli_seconds();
        run_timer_start(&timer, &cfg);
        const evoreg_status st = evoreg_register(&sv, &tv, &cfg, ws, need, &r);
        const double seconds = cli_seconds() - t0;
        if (st != EVOREG_OK) {
            cli_error(cmd, "registration failed: %s", evoreg_status_string(st));
            code = EXIT_FAILED;
        } else {
            print_result(json, paths[0], paths[1], v->label,
                         preprocess_name(variant_preprocess(v, cfg.preprocess)), &cfg, &tmpl, &r,
                         &timer, timing ? seconds : -1);
            char rival[32];
            format_score(rival, sizeof rival, r.rival_score);
            /* One line on stderr for the first reason the match fails. */
            if (overlay != NULL && write_overlay(&out, &scene, &r, err, sizeof err) != 0) {
                code = cli_error(cmd, "--overlay: %s", err);
            } else if (r.evaluations == 0 && run_timer_stopped(&timer, &r)) {
                cli_error(cmd, "no match: --timeout %g stopped the run before any evaluation at "
                          "full resolution", timer.seconds);
                code = EXIT_FAILED;
            } else if (r.evaluations == 0 && r.stop == EVOREG_STOP_PIXEL_BUDGET) {
                cli_error(cmd, "no match: the pixel budget ran out before any evaluation at full "
                          "resolution (--pixel-budget %llu)", (unsigned long long)cfg.pixel_budget);
                code = EXIT_FAILED;
            } else if (r.evaluations == 0) {
                /* Whatever else stopped the run first (a library's limit on the work
                 * outside evaluations): its own words. */
                cli_error(cmd, "no match: the run stopped before any evaluation at full "
                          "resolution: %s", evoreg_stop_string(r.stop));
                code = EXIT_FAILED;
            } else if (run_timer_stopped(&timer, &r)) {
                /* A cut-short run is not the method's answer, whatever its verdict. */
                cli_error(cmd, "no match: --timeout %g stopped the run before the method finished "
                          "(the best result so far is printed)", timer.seconds);
                code = EXIT_FAILED;
            } else if (has_max_error && (double)r.error > max_error) {
                cli_error(cmd, "no match: the best error %.6g is above --max-error %g",
                          (double)r.error, max_error);
                code = EXIT_FAILED;
            } else if (!r.reliable && !accept_unreliable) {
                cli_error(cmd, "no reliable match (score %.4f, rival %s, %s; thresholds score "
                          ">= %g, 1 - rival >= %g (1 - score), settled)", (double)r.score, rival,
                          r.settled ? "settled" : "not settled", EVOREG_RELIABLE_SCORE,
                          EVOREG_RELIABLE_RIVAL_RATIO);
                code = EXIT_FAILED;
            }
        }
    }
    out_abort(&out);
    free(ws);
    gray_image_free(&tmpl);
    gray_image_free(&scene);
    return code;
}
