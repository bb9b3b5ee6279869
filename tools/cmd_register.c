/* evoreg register SCENE TEMPLATE: one registration of two image files, its
 * verdict and the work it took; the exit status says whether to trust it.
 * Its parts (registration.h) are batch's too. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "image_io.h"
#include "config_build.h"
#include "out_file.h"
#include "outline.h"
#include "raster.h"
#include "registration.h"
#include "score_map.h"

static const char cmd[] = "register";

/* The overlay's colours: a reliable match solid red, any other dashed
 * yellow, so that the picture never passes an unreliable pose for one. */
enum { OVERLAY_RELIABLE = 0xff0000, OVERLAY_UNRELIABLE = 0xffff00 };

/* What the overlay shows, as its legend and register's line say it; with
 * a rival found (rivals not NULL), its score after the match's. */
static void overlay_legend(const evoreg_result *r, const score_map *rivals, char *buf,
                           size_t size) {
    char rival[48] = "";
    if (rivals != NULL && rivals->rival.score != SCORE_MAP_NONE)
        snprintf(rival, sizeof rival, "; rival %.4f (magenta)", rivals->rival.score);
    if (r->evaluations == 0) snprintf(buf, size, "no pose evaluated");
    else if (r->reliable) snprintf(buf, size, "reliable match, score %.4f%s", (double)r->score, rival);
    else snprintf(buf, size, "not reliable, score %.4f%s", (double)r->score, rival);
}

/* r's footprint as outlined. */
static outline outline_of(const evoreg_result *r) {
    const outline o = {r->pose.x, r->pose.y, r->fw, r->fh, (double)r->angle};
    return o;
}

/* The footprint of r outlined (2 px, clipped) in its colour: solid red if
 * reliable, else dashed yellow; turned by its angle. */
static void outline_match(rgb_image *img, const evoreg_result *r) {
    const outline o = outline_of(r);
    outline_draw(img, &o, !r->reliable, r->reliable ? OVERLAY_RELIABLE : OVERLAY_UNRELIABLE);
}

/* The overlay of g, the scene in gray with its result's outline, or with
 * --matches every match's; no outline if no pose was evaluated; the rival
 * (rivals not NULL: its score map's) dashed magenta. A legend in the
 * first's colour on black says which, at the bottom left, or the top left
 * if the footprint is there. */
static int write_overlay(out_file *out, const gray_image *scene, const registration *g,
                         const score_map *rivals, char *err, size_t err_size) {
    const evoreg_result *r = &g->result;
    rgb_image img;
    if (rgb_image_alloc(&img, scene->width, scene->height) != 0) {
        snprintf(err, err_size, "%s: out of memory", out->path);
        return -1;
    }
    const size_t n = (size_t)scene->width * (size_t)scene->height;
    for (size_t k = 0; k < n; ++k) memset(img.pixels + 3 * k, scene->pixels[k], 3);
    const uint32_t colour = r->reliable ? OVERLAY_RELIABLE : OVERLAY_UNRELIABLE;
    int x, y, w, h;
    const outline o = outline_of(r);
    outline_box(&o, &x, &y, &w, &h);
    if (rivals != NULL && rivals->rival.score != SCORE_MAP_NONE) {
        const score_map_pose *p = &rivals->rival;
        const outline rival = {p->x, p->y, p->fw, p->fh, 0};
        outline_draw(&img, &rival, 1, SCORE_MAP_RIVAL);
    }
    for (uint32_t k = 1; k < g->match_count; ++k) outline_match(&img, &g->matches[k]);
    if (r->evaluations > 0) outline_match(&img, r);
    char legend[128];
    overlay_legend(r, rivals, legend, sizeof legend);
    const int scale = 1 + scene->width / 640, pad = 2 * scale;
    const int box_w = raster_text_width(legend, scale) + 2 * pad, box_h = 7 * scale + 2 * pad;
    int box_y = scene->height - box_h;
    if (r->evaluations > 0 && rects_meet(0, box_y, box_w, box_h, x, y, w, h))
        box_y = 0;
    raster_rect(&img, 0, box_y, box_w, box_h, 0x000000);
    raster_text(&img, pad, box_y + pad, scale, -1, 0, legend, colour);
    int rc = rgb_image_write_png_stream(out->stream, &img);
    rgb_image_free(&img);
    if (rc != 0) snprintf(err, err_size, "%s: PNG encoding failed", out->path);
    else rc = out_commit(out, err, err_size);
    return rc;
}

/* Whether every pixel of image is one gray level, *level. */
static int flat(const gray_image *image, int *level) {
    const size_t n = (size_t)image->width * (size_t)image->height;
    for (size_t k = 1; k < n; ++k)
        if (image->pixels[k] != image->pixels[0]) return 0;
    *level = image->pixels[0];
    return 1;
}

int register_note(const gray_image *scene, const gray_image *tmpl, const char *scene_name,
                  const char *tmpl_name, char *msg, size_t msg_size) {
    int level;
    if (tmpl->width > scene->width && tmpl->height > scene->height)
        snprintf(msg, msg_size, "note: the template %s (%dx%d) is larger than the scene %s "
                 "(%dx%d) both ways; are SCENE and TEMPLATE swapped?", tmpl_name, tmpl->width,
                 tmpl->height, scene_name, scene->width, scene->height);
    else if (flat(tmpl, &level))
        snprintf(msg, msg_size, "note: the template %s is flat (every pixel %d): it matches "
                 "anywhere equally", tmpl_name, level);
    else if (flat(scene, &level))
        snprintf(msg, msg_size, "note: the scene %s is flat (every pixel %d): the template "
                 "matches anywhere on it equally", scene_name, level);
    else
        return 0;
    return 1;
}

void register_format_score(char *buf, size_t size, evoreg_real score) {
    if ((double)score == -1.0) snprintf(buf, size, "none");
    else snprintf(buf, size, "%.4f", (double)score);
}

void register_options_init(register_options *o) {
    memset(o, 0, sizeof *o);
    o->method = "auto";
    o->seed = 1;
    o->preprocess = PREPROCESS_DEFAULT;
}

void register_options_free(register_options *o) { gray_image_free(&o->mask); }

int register_option(const char *command, int argc, char **argv, int *k, register_options *o) {
    const char *opt = argv[*k], *val;
    int used = config_option(command, argc, argv, k, &o->config);
    if (used == 0) used = timeout_option(command, argc, argv, k, &o->timer);
    if (used != 0) return used;
    if (strcmp(opt, "--json") == 0) {
        o->json = 1;
    } else if (strcmp(opt, "--timing") == 0) {
        o->timing = 1;
    } else if (strcmp(opt, "--accept-unreliable") == 0) {
        o->accept_unreliable = 1;
    } else if (strcmp(opt, "--certify") == 0) {
        o->config.certify = 1;
    } else if (strcmp(opt, "--method") == 0) {
        if ((o->method = cli_value(command, argc, argv, k)) == NULL) return -1;
        o->method_given = 1;
    } else if (strcmp(opt, "--preset") == 0) {
        if ((o->preset = cli_value(command, argc, argv, k)) == NULL) return -1;
    } else if (strcmp(opt, "--seed") == 0) {
        if ((val = cli_value(command, argc, argv, k)) == NULL ||
            cli_uint64(command, opt, val, &o->seed) != 0)
            return -1;
        o->seed_given = 1;
    } else if (strcmp(opt, "--mask") == 0) {
        if ((o->mask_path = cli_value(command, argc, argv, k)) == NULL) return -1;
    } else if (strcmp(opt, "--no-mask") == 0) {
        o->no_mask = 1;
    } else if (strcmp(opt, "--max-error") == 0) {
        if ((val = cli_value(command, argc, argv, k)) == NULL ||
            cli_double(command, opt, val, 0, 1e30, &o->max_error) != 0)
            return -1;
        o->has_max_error = 1;
    } else {
        return 0;
    }
    return 1;
}

/* The presets of method (its variants "METHOD/PRESET") into buf, ", "
 * between; 0 if it has none. */
static int list_presets(const char *method, char *buf, size_t size) {
    const size_t n = strlen(method);
    size_t at = 0, count;
    const variant *table = variant_table(&count);
    buf[0] = '\0';
    for (size_t k = 0; k < count; ++k)
        if (strncmp(table[k].label, method, n) == 0 && table[k].label[n] == '/' && at < size)
            at += (size_t)snprintf(buf + at, size - at, "%s%s", at ? ", " : "",
                                   table[k].label + n + 1);
    return at > 0;
}

/* --preset NAME without a variant METHOD/NAME: the method that has it, or
 * the presets there are. */
static int refuse_preset(const char *command, const register_options *o) {
    char list[160];
    size_t count;
    const variant *table = variant_table(&count);
    for (size_t k = 0; k < count; ++k) {
        const char *slash = strchr(table[k].label, '/');
        if (slash == NULL || strcmp(slash + 1, o->preset) != 0) continue;
        return cli_error(command, "--preset %s applies to --method %.*s only (the method is %s)",
                         o->preset, (int)(slash - table[k].label), table[k].label, o->method);
    }
    if (list_presets(o->method, list, sizeof list))
        return cli_error(command, "--preset %s: not a preset of %s (%s)", o->preset, o->method,
                         list);
    char all[320] = "";
    size_t at = 0;
    for (size_t k = 0; k < count; ++k)
        if (table[k].tweak == NULL && list_presets(table[k].label, list, sizeof list) &&
            at < sizeof all)
            at += (size_t)snprintf(all + at, sizeof all - at, "%s%s: %s", at ? "; " : "",
                                   table[k].label, list);
    return cli_error(command, "--preset %s: unknown preset (%s)", o->preset, all);
}

/* The methods that draw random numbers, "a, b and c", into buf. */
static void seeded_methods(char *buf, size_t size) {
    size_t count, n = 0, at = 0;
    const variant *table = variant_table(&count);
    for (size_t k = 0; k < count; ++k) n += table[k].tweak == NULL && variant_reads_seed(&table[k]);
    buf[0] = '\0';
    for (size_t k = 0, i = 0; k < count && at < size; ++k) {
        if (table[k].tweak != NULL || !variant_reads_seed(&table[k])) continue;
        ++i;
        at += (size_t)snprintf(buf + at, size - at, "%s%s", i == 1 ? "" : i == n ? " and " : ", ",
                               table[k].label);
    }
}

int register_options_resolve(const char *command, register_options *o) {
    o->v = variant_find(o->method, strlen(o->method));
    if (o->v == NULL)
        return cli_error(command, "--method: unknown method '%s' (see evoreg register --help)",
                         o->method);
    if (o->preset != NULL) {
        char label[64];
        snprintf(label, sizeof label, "%s/%s", o->method, o->preset);
        o->v = variant_find(label, strlen(label));
        if (o->v == NULL) return refuse_preset(command, o);
    }
    /* A seed that no random number reads would change nothing: refused
     * like a method option of another method. */
    if (o->seed_given && !variant_reads_seed(o->v)) {
        char seeded[128];
        seeded_methods(seeded, sizeof seeded);
        return cli_error(command, "--seed applies to --method %s only (%s draws no random "
                         "numbers)", seeded, evoreg_method_name(o->v->method));
    }
    if (o->config.certify && variant_proves(o->v))
        return cli_error(command, "--certify applies to every method but %s, which proves its "
                         "answer whenever it completes", evoreg_method_name(o->v->method));
    const config_options *c = &o->config;
    if (c->preprocess_count > 1)
        return cli_error(command, "--preprocess: give one of none, grid, pyramid (a list is for "
                         "bench)");
    o->preprocess = c->preprocess_count ? (int)c->preprocess[0] : PREPROCESS_DEFAULT;
    /* Auto and exhaustive do not read the choice: refuse one they would not
     * follow rather than ignore it. */
    const evoreg_preprocess p = (evoreg_preprocess)o->preprocess;
    const evoreg_preprocess runs = variant_preprocess(o->v, p);
    if (o->preprocess != PREPROCESS_DEFAULT && !variant_reads_preprocess(o->v) && runs != p)
        return cli_error(command, "--preprocess %s: %s %s", preprocess_name(p),
                         evoreg_method_name(o->v->method),
                         runs == EVOREG_PREPROCESS_PYRAMID
                             ? "always starts with the pyramid search"
                             : "has no pre-processing (it searches the whole grid)");
    if (o->mask_path != NULL && o->no_mask)
        return cli_error(command, "--mask and --no-mask: give one (--mask FILE counts its nonzero "
                         "pixels; --no-mask counts every pixel)");
    const int code = config_options_apply(command, o->v, o->preprocess, c, DEFAULTS_LIBRARY);
    if (code != 0 || o->mask_path == NULL) return code;
    /* Read once, here: a batch's every template is masked by it. */
    char err[512];
    if (gray_image_load(o->mask_path, &o->mask, err, sizeof err) != 0)
        return cli_error(command, "--mask: %s", err);
    return 0;
}

int register_load_template(const register_options *o, const char *path, gray_image *tmpl,
                           gray_image *alpha, char *msg, size_t msg_size) {
    /* --mask replaces the alpha and --no-mask ignores it: neither reads it. */
    if (o->mask_path != NULL || o->no_mask) {
        alpha->pixels = NULL;
        return gray_image_load(path, tmpl, msg, msg_size);
    }
    return gray_image_load_alpha(path, tmpl, alpha, msg, msg_size);
}

/* Whether some pixel of image is nonzero. */
static int counts_some(const evoreg_image *image) {
    const size_t n = (size_t)image->width * (size_t)image->height;
    for (size_t k = 0; k < n; ++k)
        if (image->pixels[k] != 0) return 1;
    return 0;
}

/* The mask of the run (pixels NULL: none) and which it is, into g->mask:
 * 0, or EXIT_USAGE with the reason in msg for a mask of another size than
 * the template's or that counts no pixel (the library's EVOREG_ERR_MASK,
 * said with the sizes and files). */
static int choose_mask(const register_options *o, const gray_image *tmpl, const gray_image *alpha,
                       const char *tmpl_name, evoreg_image *mask, registration *g, char *msg,
                       size_t msg_size) {
    const evoreg_image none = {NULL, 0, 0, 0};
    *mask = none;
    g->mask = "none";
    if (o->mask_path != NULL) {
        *mask = gray_image_view(&o->mask);
        g->mask = "file";
        if (mask->width != tmpl->width || mask->height != tmpl->height) {
            snprintf(msg, msg_size, "--mask %s is %dx%d and the template %s is %dx%d: the mask "
                     "must be the template's size", o->mask_path, mask->width, mask->height,
                     tmpl_name, tmpl->width, tmpl->height);
            return EXIT_USAGE;
        }
        if (!counts_some(mask)) {
            snprintf(msg, msg_size, "--mask %s is 0 everywhere: it counts no pixel of the "
                     "template", o->mask_path);
            return EXIT_USAGE;
        }
    } else if (alpha != NULL && alpha->pixels != NULL) {
        *mask = gray_image_view(alpha);
        g->mask = "alpha";
        if (!counts_some(mask)) {
            snprintf(msg, msg_size, "%s: its alpha, the template's mask, is 0 everywhere: it "
                     "counts no pixel (--no-mask ignores it)", tmpl_name);
            return EXIT_USAGE;
        }
    }
    return 0;
}

void workspace_free(workspace *ws) {
    free(ws->data);
    ws->data = NULL;
    ws->size = 0;
}

int register_run(register_options *o, const gray_image *scene, const gray_image *tmpl,
                 const gray_image *alpha, const char *scene_name, const char *tmpl_name,
                 workspace *ws, registration *g, char *msg, size_t msg_size) {
    const evoreg_image sv = gray_image_view(scene), tv = gray_image_view(tmpl);
    /* The options with this template's mask. */
    config_options c = o->config;
    if (choose_mask(o, tmpl, alpha, tmpl_name, &c.mask, g, msg, msg_size) != 0) return EXIT_USAGE;
    size_t need = 0;
    if (config_check(o->v, o->preprocess, &c, DEFAULTS_LIBRARY, &sv, &tv, scene_name, tmpl_name,
                     &g->cfg, &need, msg, msg_size) != 0)
        return EXIT_USAGE;
    g->cfg.seed = o->seed;
    if (o->matches > 0) {
        /* The further matches are the pyramid's candidates: it carries at
         * least as many as asked, unless --candidates says how many. */
        if (!config_option_given(&o->config, OPT_CANDIDATES) &&
            g->cfg.pyramid.candidates < o->matches)
            g->cfg.pyramid.candidates = o->matches;
        if (o->min_score_given) g->cfg.min_score = (evoreg_real)o->min_score;
        const evoreg_status st = evoreg_workspace_size(&g->cfg, scene->width, scene->height,
                                                       tmpl->width, tmpl->height, &need);
        if (st != EVOREG_OK) {
            snprintf(msg, msg_size, "%s", evoreg_status_string(st));
            return EXIT_USAGE;
        }
    }
    g->workspace_bytes = need;
    g->scene_w = scene->width, g->scene_h = scene->height;
    /* Grown only: a batch's pairs of like sizes run in the one workspace. */
    if (need > ws->size) {
        workspace_free(ws);
        if ((ws->data = malloc(need)) == NULL) {
            snprintf(msg, msg_size, "out of memory for a %zu-byte workspace", need);
            return EXIT_USAGE;
        }
        ws->size = need;
    }
    const double t0 = cli_seconds();
    run_timer_start(&o->timer, &g->cfg);
    evoreg_status st;
    g->match_count = 0;
    /* Zeroed first: a library older than the header leaves the fields it
     * does not know (the angle, the centre) unwritten. */
    memset(&g->result, 0, sizeof g->result);
    memset(g->matches, 0, sizeof g->matches);
    if (o->matches == 0) {
        st = evoreg_register(&sv, &tv, &g->cfg, ws->data, ws->size, &g->result);
    } else {
        st = evoreg_register_all(&sv, &tv, &g->cfg, ws->data, ws->size, g->matches, o->matches,
                                 &g->match_count);
        /* None scored --min-score: no pose to print, as when none was
         * evaluated. */
        if (st == EVOREG_OK && g->match_count > 0) g->result = g->matches[0];
        else if (st == EVOREG_OK) memset(&g->result, 0, sizeof g->result);
    }
    g->seconds = o->timing ? cli_seconds() - t0 : -1;
    run_timer_end(&o->timer);
    if (st != EVOREG_OK) {
        snprintf(msg, msg_size, "registration failed: %s", evoreg_status_string(st));
        return EXIT_FAILED;
    }
    return EXIT_OK;
}

int register_no_match(const register_options *o, const registration *g, int brief, char *msg,
                      size_t msg_size) {
    const evoreg_result *r = &g->result;
    const run_timer *t = &o->timer;
    char rival[32];
    register_format_score(rival, sizeof rival, r->rival_score);
    if (o->matches > 0 && g->match_count == 0)
        snprintf(msg, msg_size, "no match: the best pose scores below --min-score %g",
                 o->min_score);
    else if (r->evaluations == 0 && run_timer_stopped(t, r))
        snprintf(msg, msg_size, "no match: --timeout %g stopped the run before any evaluation at "
                 "full resolution", t->seconds);
    else if (r->evaluations == 0 && r->stop == EVOREG_STOP_PIXEL_BUDGET)
        snprintf(msg, msg_size, "no match: the pixel budget ran out before any evaluation at full "
                 "resolution (--pixel-budget %llu)", (unsigned long long)g->cfg.pixel_budget);
    else if (r->evaluations == 0 && r->stop == EVOREG_STOP_BUDGET && g->cfg.pixel_budget != 0)
        /* With a pixel budget the evaluation budget bounds the coarse work
         * too (evoreg.h, budget): a budget too small for the scene's
         * pre-processing spends that before any evaluation. */
        snprintf(msg, msg_size, "no match: the coarse work (%llu coarse evaluations) used up what "
                 "the budget of %u evaluations allows it (2^24 + 2 x %u x %dx%d = %llu pixel "
                 "comparisons, 128 more a coarse evaluation) before any evaluation at full "
                 "resolution; raise --budget, or give --pixel-budget 0",
                 (unsigned long long)r->preprocess_evaluations, g->cfg.budget, g->cfg.budget,
                 g->scene_w, g->scene_h,
                 (unsigned long long)coarse_allowance(&g->cfg, g->scene_w, g->scene_h));
    else if (r->evaluations == 0)
        /* Whatever else stopped the run first: its own words. */
        snprintf(msg, msg_size, "no match: the run stopped before any evaluation at full "
                 "resolution: %s", evoreg_stop_string(r->stop));
    else if (run_timer_stopped(t, r))
        /* A cut-short run is not the method's answer, whatever its verdict. */
        snprintf(msg, msg_size, "no match: --timeout %g stopped the run before the method "
                 "finished (the best result so far is printed)", t->seconds);
    else if (o->has_max_error && (double)r->error > o->max_error)
        snprintf(msg, msg_size, "no match: the best error %.6g is above --max-error %g",
                 (double)r->error, o->max_error);
    else if (!r->reliable && !o->accept_unreliable && brief)
        snprintf(msg, msg_size, "no reliable match");
    else if (!r->reliable && !o->accept_unreliable)
        /* Without a turn, the likeliest cause a first run would not guess. */
        snprintf(msg, msg_size, "no reliable match (score %.4f, rival %s, %s; thresholds score "
                 ">= %g, 1 - rival >= %g (1 - score), settled)%s", (double)r->score, rival,
                 r->settled ? "settled" : "not settled", EVOREG_RELIABLE_SCORE,
                 EVOREG_RELIABLE_RIVAL_RATIO,
                 g->cfg.angle_min == 0 && g->cfg.angle_max == 0
                     ? "; if the template may be turned, try --angles -180,180"
                     : "");
    else
        return 0;
    return 1;
}

const char *register_preprocess_name(const register_options *o, const registration *g) {
    return preprocess_name(variant_preprocess(o->v, g->cfg.preprocess));
}

const char *register_objective_name(const registration *g) {
    const char *name = evoreg_objective_name(g->cfg.objective);
    return name != NULL ? name : "?";
}

void register_format_run(char *buf, size_t size, const register_options *o,
                         const registration *g) {
    /* A mask and the angles are named only when there are: most runs have
     * neither. */
    const int masked = strcmp(g->mask, "none") != 0;
    char angles[64] = "";
    if (register_turns(g))
        snprintf(angles, sizeof angles, ", angles %g,%g", (double)g->cfg.angle_min,
                 (double)g->cfg.angle_max);
    snprintf(buf, size, "%s (%s, objective %s%s%s%s)", o->v->label, register_preprocess_name(o, g),
             register_objective_name(g), masked ? ", mask " : "", masked ? g->mask : "", angles);
}

/* r's angle as printed, in degrees (-0 as 0). */
static double register_angle(const evoreg_result *r) { return (double)r->angle + 0.0; }

int register_turns(const registration *g) {
    return (double)g->cfg.angle_min != 0 || (double)g->cfg.angle_max != 0;
}

void register_format_pose(char *buf, size_t size, const registration *g, const evoreg_result *r,
                          int centre) {
    char angle[48] = "", at[64] = "";
    if (register_turns(g)) snprintf(angle, sizeof angle, " angle=%.6g", register_angle(r));
    if (centre)
        snprintf(at, sizeof at, " centre (%.1f, %.1f)", r->pose.x + 0.5 * r->fw,
                 r->pose.y + 0.5 * r->fh);
    snprintf(buf, size, "x=%d y=%d s=%.6g%s footprint %dx%d%s", r->pose.x, r->pose.y,
             (double)r->pose.s, angle, r->fw, r->fh, at);
}

/* "pose": its x, y and s, its angle (0 without rotation), the centre the
 * footprint is turned about, (x + fw/2, y + fh/2), and the footprint's
 * (unturned) size: the turned footprint whole. */
static void print_json_pose(const evoreg_result *r) {
    printf("\"pose\": {\"x\": %d, \"y\": %d, \"s\": %.9g, \"angle\": %.9g, \"centre\": [%.1f, "
           "%.1f], \"size\": [%d, %d]}", r->pose.x, r->pose.y, (double)r->pose.s,
           register_angle(r), r->pose.x + 0.5 * r->fw, r->pose.y + 0.5 * r->fh, r->fw, r->fh);
}

/* register's five lines. */
static void print_text(const register_options *o, const registration *g) {
    const evoreg_result *r = &g->result;
    const evoreg_config *cfg = &g->cfg;
    char rival[32], pixel_budget[48], pose[160];
    register_format_score(rival, sizeof rival, r->rival_score);
    if (cfg->pixel_budget == 0) snprintf(pixel_budget, sizeof pixel_budget, "no budget");
    else snprintf(pixel_budget, sizeof pixel_budget, "budget %llu",
                  (unsigned long long)cfg->pixel_budget);
    if (o->matches > 0 && g->match_count == 0)
        printf("no pose: none scores at least --min-score %g\n", (double)cfg->min_score);
    else if (r->evaluations == 0)
        printf("no pose: nothing was evaluated at full resolution\n");
    else {
        register_format_pose(pose, sizeof pose, g, r, 1);
        printf("%s error %.6g\n", pose, (double)r->error);
    }
    printf("verdict: %s, score %.4f, rival %s, %s (thresholds: score >= %g, "
           "1 - rival >= %g (1 - score), settled)\n",
           r->reliable ? "reliable" : "not reliable", (double)r->score, rival,
           r->settled ? "settled" : "not settled", EVOREG_RELIABLE_SCORE,
           EVOREG_RELIABLE_RIVAL_RATIO);
    /* Asked for (--certify) or given (a complete exhaustive walk). */
    if (cfg->certify || r->certified)
        printf("proof: %s\n", !r->certified ? "not finished within the budget"
                               : cfg->angle_min != cfg->angle_max
                                   ? "certified, the objective's exact minimum over every footprint, "
                                     "position and angle of the proof's grid"
                                   : "certified, the objective's exact minimum over every footprint and position");
    char ms[48] = "", limit[48] = "", ran[160];
    if (g->seconds >= 0) snprintf(ms, sizeof ms, "%.2f ms; ", 1e3 * g->seconds);
    if (run_timer_stopped(&o->timer, r))
        snprintf(limit, sizeof limit, " (--timeout %g)", o->timer.seconds);
    register_format_run(ran, sizeof ran, o, g);
    printf("%s: %u evaluations at full resolution (budget %u) and %llu coarse; %s%s%s\n", ran,
           r->evaluations, cfg->budget, (unsigned long long)r->preprocess_evaluations, ms,
           stop_string(&o->timer, r), limit);
    printf("pixel comparisons: %llu, %llu of them coarse (%s)\n",
           (unsigned long long)r->pixel_comparisons,
           (unsigned long long)r->preprocess_pixel_comparisons, pixel_budget);
    if (cfg->workspace_limit == 0)
        printf("workspace: %zu bytes (no limit)\n", g->workspace_bytes);
    else
        printf("workspace: %zu bytes (limit %llu)\n", g->workspace_bytes,
               (unsigned long long)cfg->workspace_limit);
    if (o->matches == 0) return;
    printf("matches: %u of %u asked (min score %g; the first is the match above)\n",
           g->match_count, o->matches, (double)cfg->min_score);
    for (uint32_t k = 0; k < g->match_count; ++k) {
        const evoreg_result *m = &g->matches[k];
        register_format_pose(pose, sizeof pose, g, m, 1);
        printf("match %u: %s error %.6g, score %.4f, %s\n", k + 1, pose, (double)m->error,
               (double)m->score, m->reliable ? "reliable" : "not reliable");
    }
}

void register_print_json(const register_options *o, const char *scene_name,
                         const char *tmpl_name, const char *status, const char *message,
                         const gray_image *tmpl, const registration *g) {
    const evoreg_result *r = &g->result;
    const evoreg_config *cfg = &g->cfg;
    const run_timer *timer = &o->timer;
    printf("{\"scene\": ");
    cli_json_string(stdout, scene_name);
    printf(", \"template\": ");
    cli_json_string(stdout, tmpl_name);
    if (status != NULL) {
        printf(", \"status\": ");
        cli_json_string(stdout, status);
        printf(", \"message\": ");
        if (message != NULL) cli_json_string(stdout, message);
        else printf("null");
    }
    printf(", \"method\": ");
    cli_json_string(stdout, o->v->label);
    printf(", \"objective\": ");
    cli_json_string(stdout, register_objective_name(g));
    printf(", \"preprocess\": ");
    cli_json_string(stdout, register_preprocess_name(o, g));
    /* The grid's reduction, which the tool chooses (config_build.c, fit_grid). */
    if (variant_preprocess(o->v, cfg->preprocess) == EVOREG_PREPROCESS_GRID)
        printf(", \"preprocess_factor\": %u", cfg->simplex.preprocess_factor);
    else
        printf(", \"preprocess_factor\": null");
    printf(", \"mask\": ");
    cli_json_string(stdout, g->mask);
    /* Without an evaluation the library's pose is a placeholder: say none. */
    if (r->evaluations == 0) {
        printf(", \"pose\": null, \"footprint\": null, \"centre\": null, \"effective_scale\": "
               "null, \"error\": null, ");
    } else {
        printf(", ");
        print_json_pose(r);
        printf(", \"footprint\": {\"width\": %d, \"height\": %d}, \"centre\": {\"x\": %.1f, "
               "\"y\": %.1f}, \"effective_scale\": {\"x\": %.9g, \"y\": %.9g}, \"error\": %.9g, ",
               r->fw, r->fh, r->pose.x + 0.5 * r->fw, r->pose.y + 0.5 * r->fh,
               (double)r->fw / tmpl->width, (double)r->fh / tmpl->height, (double)r->error);
    }
    printf("\"score\": %.6f, \"rival_score\": %.6f, \"settled\": %s, \"reliable\": %s, "
           "\"certified\": %s, \"thresholds\": {\"score\": %g, \"rival_ratio\": %g}, ",
           (double)r->score, (double)r->rival_score, r->settled ? "true" : "false",
           r->reliable ? "true" : "false", r->certified ? "true" : "false",
           EVOREG_RELIABLE_SCORE, EVOREG_RELIABLE_RIVAL_RATIO);
    printf("\"evaluations\": %u, \"budget\": %u, \"preprocess_evaluations\": %llu, "
           "\"pixel_comparisons\": %llu, \"preprocess_pixel_comparisons\": %llu, "
           "\"pixel_budget\": %llu, \"workspace_bytes\": %zu, \"workspace_limit\": %llu, ",
           r->evaluations, cfg->budget, (unsigned long long)r->preprocess_evaluations,
           (unsigned long long)r->pixel_comparisons,
           (unsigned long long)r->preprocess_pixel_comparisons,
           (unsigned long long)cfg->pixel_budget, g->workspace_bytes,
           (unsigned long long)cfg->workspace_limit);
    if (timer->seconds > 0) printf("\"timeout\": %.9g, ", timer->seconds);
    else printf("\"timeout\": null, ");
    /* The turns searched (--angles; [0, 0] none), after what bounded the
     * run, so that the fields before stay as they were. */
    printf("\"angles\": [%g, %g], ", (double)cfg->angle_min, (double)cfg->angle_max);
    printf("\"restarts\": %u, \"stop\": ", r->restarts);
    cli_json_string(stdout, stop_string(timer, r));
    if (g->seconds >= 0) printf(", \"seconds\": %.6f", g->seconds);
    if (o->matches > 0) {
        /* Each match's pose, footprint, error, score and reliable, as the
         * top level's (the first match's). */
        printf(", \"min_score\": %g, \"matches\": [", (double)cfg->min_score);
        for (uint32_t k = 0; k < g->match_count; ++k) {
            const evoreg_result *m = &g->matches[k];
            printf("%s{", k ? ", " : "");
            print_json_pose(m);
            printf(", \"footprint\": {\"width\": %d, \"height\": %d}, \"error\": %.9g, "
                   "\"score\": %.6f, \"reliable\": %s}", m->fw, m->fh, (double)m->error,
                   (double)m->score, m->reliable ? "true" : "false");
        }
        printf("]");
    }
    printf("}\n");
}

/* The matches the pictures mark: --matches' list, else the result; none
 * if no pose was evaluated. */
static const evoreg_result *marked_matches(const registration *g, uint32_t *count) {
    if (g->match_count > 0) {
        *count = g->match_count;
        return g->matches;
    }
    *count = g->result.evaluations > 0 ? 1 : 0;
    return &g->result;
}

/* Why the overlay marks no rival (NULL: it does): the tool's scan
 * correlates unturned footprints over every template pixel. */
static const char *no_rival_why(const registration *g) {
    if (g->result.evaluations == 0) return NULL;
    if (register_turns(g)) return "the rival's scan is of unturned footprints, not --angles";
    if (strcmp(g->mask, "none") != 0) return "the rival's scan counts every template pixel, not a mask";
    return NULL;
}

/* The score map of g's run: every footprint size between its scale
 * limits, or (every_size 0, the overlay's rival alone) the match's. 0, or
 * -1 with the reason in err. */
static int scan_scores(const gray_image *scene, const gray_image *tmpl, const registration *g,
                       int every_size, score_map *m, char *err, size_t err_size) {
    const evoreg_config *c = &g->cfg;
    score_map_request q;
    q.s_min = every_size ? (double)c->s_min : (double)g->result.pose.s;
    q.s_max = every_size ? (double)c->s_max : (double)g->result.pose.s;
    q.bounds[0] = c->x_min, q.bounds[1] = c->y_min, q.bounds[2] = c->x_max, q.bounds[3] = c->y_max;
    q.matches = marked_matches(g, &q.match_count);
    q.max_work = SCORE_MAP_MAX_WORK;
    return score_map_compute(scene, tmpl, &q, m, err, err_size);
}

/* --score-map: the map drawn and committed to out, its legend joined by
 * "; " into line. 0, or -1 with the reason in err. */
static int write_score_map(out_file *out, const score_map *m, const gray_image *scene,
                           const registration *g, char *line, size_t line_size, char *err,
                           size_t err_size) {
    uint32_t count;
    const evoreg_result *matches = marked_matches(g, &count);
    score_map_legend items;
    const int n = score_map_describe(m, matches, count, items);
    size_t at = 0;
    line[0] = '\0';
    for (int k = 0; k < n && at < line_size; ++k)
        at += (size_t)snprintf(line + at, line_size - at, "%s%s", k ? "; " : "", items[k]);
    rgb_image img;
    if (score_map_render(m, scene->width, scene->height, matches, count, items, n, &img) != 0) {
        snprintf(err, err_size, "%s: out of memory", out->path);
        return -1;
    }
    int rc = rgb_image_write_png_stream(out->stream, &img);
    rgb_image_free(&img);
    if (rc != 0) snprintf(err, err_size, "%s: PNG encoding failed", out->path);
    else rc = out_commit(out, err, err_size);
    return rc;
}

/* register's pictures after a run: the score map (--score-map map_path
 * into map_out), then the overlay (--overlay overlay into overlay_out),
 * each with a line on stderr; the rival they mark from the map, or for the
 * overlay alone from a scan at the match's footprint. EXIT_OK, or
 * EXIT_USAGE after a message. */
static int write_pictures(const char *map_path, out_file *map_out, const char *overlay,
                          out_file *overlay_out, const gray_image *scene, const gray_image *tmpl,
                          const registration *g) {
    char err[512], scan_err[512];
    score_map m = {0};
    const char *why = no_rival_why(g);
    int have_map = 0;
    if (map_path != NULL || (overlay != NULL && why == NULL && g->result.evaluations > 0)) {
        if (scan_scores(scene, tmpl, g, map_path != NULL, &m, scan_err, sizeof scan_err) == 0)
            have_map = 1;
        else if (map_path != NULL)
            return cli_error(cmd, "--score-map: %s", scan_err);
        else
            why = scan_err; /* the overlay without its rival */
    }
    if (map_path != NULL) {
        static char line[SCORE_MAP_LEGEND_ITEMS * SCORE_MAP_LEGEND_CHARS];
        if (write_score_map(map_out, &m, scene, g, line, sizeof line, err, sizeof err) != 0) {
            score_map_free(&m);
            return cli_error(cmd, "--score-map: %s", err);
        }
        cli_error(cmd, "wrote the score map %s (%s)", map_path, line);
    }
    if (overlay != NULL) {
        const score_map *rivals = have_map && why == NULL ? &m : NULL;
        if (write_overlay(overlay_out, scene, g, rivals, err, sizeof err) != 0) {
            score_map_free(&m);
            return cli_error(cmd, "--overlay: %s", err);
        }
        char legend[128];
        overlay_legend(&g->result, rivals, legend, sizeof legend);
        cli_error(cmd, "wrote the overlay %s (%s: %s%s%s)", overlay,
                  g->result.evaluations == 0 ? "nothing drawn"
                  : g->result.reliable       ? "solid red"
                                             : "dashed yellow",
                  legend, why ? "; no rival marked: " : "", why ? why : "");
    }
    score_map_free(&m);
    return EXIT_OK;
}

/* --score-map's refusals before any work: the map correlates unturned
 * footprints over every template pixel. 0, or EXIT_USAGE. */
static int refuse_for_map(const register_options *o) {
    const double *a = o->config.angles;
    if (config_option_given(&o->config, OPT_ANGLES) && (a[0] != 0 || a[1] != 0))
        return cli_error(cmd, "--score-map: the map is of unturned footprints; not with --angles");
    if (o->mask_path != NULL)
        return cli_error(cmd, "--score-map: the map counts every template pixel; not with --mask");
    return 0;
}

int cmd_register(int argc, char **argv) {
    const char *paths[2] = {NULL, NULL}, *overlay = NULL, *map_path = NULL;
    register_options o;
    register_options_init(&o);
    int n_paths = 0;
    cli_seen seen = {{NULL}, 0};
    for (int k = 0; k < argc; ++k) {
        const char *opt = argv[k];
        if (cli_once(cmd, &seen, opt) != 0) return EXIT_USAGE;
        const int used = register_option(cmd, argc, argv, &k, &o);
        if (used < 0) return EXIT_USAGE;
        if (used > 0) continue;
        const char *val;
        if (strcmp(opt, "--overlay") == 0) {
            if ((overlay = cli_value(cmd, argc, argv, &k)) == NULL) return EXIT_USAGE;
        } else if (strcmp(opt, "--score-map") == 0) {
            if ((map_path = cli_value(cmd, argc, argv, &k)) == NULL) return EXIT_USAGE;
        } else if (strcmp(opt, "--matches") == 0) {
            long n;
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL ||
                cli_long(cmd, opt, val, 1, EVOREG_MAX_CANDIDATES, &n) != 0)
                return EXIT_USAGE;
            o.matches = (uint32_t)n;
        } else if (strcmp(opt, "--min-score") == 0) {
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL ||
                cli_double(cmd, opt, val, -1, 1, &o.min_score) != 0)
                return EXIT_USAGE;
            o.min_score_given = 1;
        } else if (opt[0] == '-' && opt[1] != '\0') {
            return cli_unknown_option(cmd, opt);
        } else if (n_paths == 2) {
            return cli_error(cmd, "%s: unexpected argument: give SCENE and TEMPLATE only", opt);
        } else {
            paths[n_paths++] = opt;
        }
    }
    if (n_paths < 2) return cli_error(cmd, "SCENE and TEMPLATE are required (see evoreg register --help)");
    if (o.min_score_given && o.matches == 0)
        return cli_error(cmd, "--min-score applies with --matches K only");
    if (map_path != NULL && refuse_for_map(&o) != 0) return EXIT_USAGE;
    if (register_options_resolve(cmd, &o) != 0) return EXIT_USAGE;

    char err[512];
    /* Opened first, so that an unwritable path fails before any work. */
    out_file out = {NULL, NULL, NULL}, map_out = {NULL, NULL, NULL};
    if (overlay != NULL && (out_check_name(overlay, "png", "PNG", err, sizeof err) != 0 ||
                            out_open(&out, overlay, err, sizeof err) != 0)) {
        register_options_free(&o);
        return cli_error(cmd, "--overlay: %s", err);
    }
    if (map_path != NULL && (out_check_name(map_path, "png", "PNG", err, sizeof err) != 0 ||
                             out_open(&map_out, map_path, err, sizeof err) != 0)) {
        out_abort(&out);
        register_options_free(&o);
        return cli_error(cmd, "--score-map: %s", err);
    }
    gray_image scene, tmpl, alpha;
    if (gray_image_load(paths[0], &scene, err, sizeof err) != 0) {
        out_abort(&out);
        out_abort(&map_out);
        register_options_free(&o);
        return cli_error(cmd, "%s", err);
    }
    if (register_load_template(&o, paths[1], &tmpl, &alpha, err, sizeof err) != 0) {
        out_abort(&out);
        out_abort(&map_out);
        gray_image_free(&scene);
        register_options_free(&o);
        return cli_error(cmd, "%s", err);
    }
    int code = EXIT_OK;
    if (map_path != NULL && alpha.pixels != NULL)
        code = cli_error(cmd, "--score-map: the map counts every template pixel, and %s's alpha "
                         "masks the run; give --no-mask", paths[1]);
    if (code == EXIT_OK && isatty(STDERR_FILENO)) run_timer_show(&o.timer, o.v->label);
    workspace ws = {NULL, 0};
    registration g;
    if (code == EXIT_OK) {
        code = register_run(&o, &scene, &tmpl, &alpha, paths[0], paths[1], &ws, &g, err,
                            sizeof err);
        if (code != EXIT_OK) cli_error(cmd, "%s", err);
    }
    if (code == EXIT_OK) {
        if (o.json) register_print_json(&o, paths[0], paths[1], NULL, NULL, &tmpl, &g);
        else print_text(&o, &g);
        /* On stderr: a note on the input, where the pictures went, and last
         * one line for the first reason the match fails. */
        if (register_note(&scene, &tmpl, paths[0], paths[1], err, sizeof err))
            cli_error(cmd, "%s", err);
        code = write_pictures(map_path, &map_out, overlay, &out, &scene, &tmpl, &g);
        if (code == EXIT_OK && register_no_match(&o, &g, 0, err, sizeof err)) {
            cli_error(cmd, "%s", err);
            code = EXIT_FAILED;
        }
    }
    out_abort(&out);
    out_abort(&map_out);
    workspace_free(&ws);
    gray_image_free(&alpha);
    gray_image_free(&tmpl);
    gray_image_free(&scene);
    register_options_free(&o);
    return code;
}
