/* evoreg synth SCENE: a template cut from a scene, upscaled and distorted,
 * and the pose at which it truly sits. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "distort.h"
#include "image_io.h"
#include "options.h"
#include "out_file.h"
#include "paper_case.h"

static const char cmd[] = "synth";

int cmd_synth(int argc, char **argv) {
    const char *scene_path = NULL, *out_path = NULL, *val;
    crop_spec spec;
    spec.angle = 0;
    int has_crop = 0, has_upscale = 0, has_angle = 0, json = 0;
    distortion_list list;
    list.count = 0;
    uint64_t seed = 1;
    cli_seen seen = {{NULL}, 0};
    for (int k = 0; k < argc; ++k) {
        const char *opt = argv[k];
        /* Distortions may repeat; every other option is given once. */
        const int used = distortion_option(cmd, argc, argv, &k, &list);
        if (used < 0) return EXIT_USAGE;
        if (used > 0) continue;
        if (cli_once(cmd, &seen, opt) != 0) return EXIT_USAGE;
        if (strcmp(opt, "--crop") == 0) {
            double c[4];
            int n;
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL ||
                cli_doubles(cmd, opt, val, 4, 4, c, &n) != 0)
                return EXIT_USAGE;
            for (int i = 0; i < 4; ++i)
                if (c[i] != (double)(int32_t)c[i] || c[i] < 0 || c[i] > EVOREG_MAX_DIMENSION)
                    return cli_error(cmd, "%s: '%s' is not four whole numbers in 0..%d", opt, val,
                                     EVOREG_MAX_DIMENSION);
            spec.x = (int32_t)c[0], spec.y = (int32_t)c[1];
            spec.width = (int32_t)c[2], spec.height = (int32_t)c[3];
            has_crop = 1;
        } else if (strcmp(opt, "--upscale") == 0) {
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL ||
                cli_double(cmd, opt, val, 1e-3, 1e3, &spec.upscale) != 0)
                return EXIT_USAGE;
            has_upscale = 1;
        } else if (strcmp(opt, "--angle") == 0) {
            /* The angles register searches (the library's table of ranges). */
            double lo, hi;
            config_angle_limits(&lo, &hi);
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL ||
                cli_double(cmd, opt, val, lo, hi, &spec.angle) != 0)
                return EXIT_USAGE;
            has_angle = 1;
        } else if (strcmp(opt, "--seed") == 0) {
            if ((val = cli_value(cmd, argc, argv, &k)) == NULL || cli_uint64(cmd, opt, val, &seed) != 0)
                return EXIT_USAGE;
        } else if (strcmp(opt, "-o") == 0 || strcmp(opt, "--output") == 0) {
            if ((out_path = cli_value(cmd, argc, argv, &k)) == NULL) return EXIT_USAGE;
        } else if (strcmp(opt, "--json") == 0) {
            json = 1;
        } else if (opt[0] == '-' && opt[1] != '\0') {
            return cli_unknown_option(cmd, opt);
        } else if (scene_path != NULL) {
            return cli_error(cmd, "%s: unexpected argument: give one SCENE", opt);
        } else {
            scene_path = opt;
        }
    }
    if (scene_path == NULL) return cli_error(cmd, "SCENE is required (see evoreg synth --help)");
    if (!has_crop) return cli_error(cmd, "--crop X,Y,W,H is required");
    if (!has_upscale) return cli_error(cmd, "--upscale F is required");
    if (out_path == NULL) return cli_error(cmd, "-o TEMPLATE.png is required");

    char err[512];
    if (out_check_name(out_path, "png", "PNG", err, sizeof err) != 0)
        return cli_error(cmd, "-o: %s", err);
    gray_image scene, tmpl;
    evoreg_pose truth;
    if (gray_image_load(scene_path, &scene, err, sizeof err) != 0) return cli_error(cmd, "%s", err);
    const int made = synth_case(&scene, &spec, &list, seed, &tmpl, &truth, err, sizeof err);
    gray_image_free(&scene);
    if (made != 0) return cli_error(cmd, "%s", err);
    int32_t fw = 0, fh = 0;
    evoreg_footprint(tmpl.width, tmpl.height, truth.s, &fw, &fh);
    if (gray_image_write_png(out_path, &tmpl, err, sizeof err) != 0) {
        gray_image_free(&tmpl);
        return cli_error(cmd, "-o: %s", err);
    }
    const double cx = truth.x + 0.5 * fw, cy = truth.y + 0.5 * fh;
    if (json) {
        /* The truth's angle always (0 unturned); the centre is the point
         * the footprint turns about. */
        printf("{\"template\": ");
        cli_json_string(stdout, out_path);
        printf(", \"width\": %d, \"height\": %d, \"truth\": {\"x\": %d, \"y\": %d, \"s\": %.9g, "
               "\"angle\": %.9g}, \"footprint\": {\"width\": %d, \"height\": %d}, \"centre\": "
               "{\"x\": %.1f, \"y\": %.1f}, \"seed\": %llu, \"distortions\": [",
               tmpl.width, tmpl.height, truth.x, truth.y, (double)truth.s, spec.angle, fw, fh, cx,
               cy, (unsigned long long)seed);
    } else {
        char angle[48] = "";
        if (has_angle) snprintf(angle, sizeof angle, " angle=%.9g", spec.angle);
        printf("%s: %dx%d template; truth x=%d y=%d s=%.9g%s footprint %dx%d centre (%.1f, %.1f)\n",
               out_path, tmpl.width, tmpl.height, truth.x, truth.y, (double)truth.s, angle, fw, fh,
               cx, cy);
        /* bench's truth and distance have no angle: a turned case is
         * register's, with --angles. */
        if (spec.angle == 0) printf("bench with: --truth %d,%d,%.9g\n", truth.x, truth.y, (double)truth.s);
        else {
            /* A range a run can take as given: 10 degrees either way, held
             * to [-180, 180] (a range does not wrap round). */
            const double lo = spec.angle - 10 < -180 ? -180 : spec.angle - 10;
            const double hi = spec.angle + 10 > 180 ? 180 : spec.angle + 10;
            printf("register with: --angles %.9g,%.9g (10 degrees either way of %.9g; -180,180 for any "
                   "turn; bench takes no turned case)\n", lo, hi, spec.angle);
        }
    }
    for (int k = 0; k < list.count; ++k) {
        char what[64];
        distortion_describe(&list.items[k], what, sizeof what);
        if (json) {
            printf("%s", k ? ", " : "");
            cli_json_string(stdout, what);
        } else {
            printf("distortion %d: %s%s\n", k + 1, what,
                   list.items[k].kind == DISTORT_STRETCH
                       ? " (changes the size: truth s is the mean of the axes' scales)"
                       : "");
        }
    }
    if (json) printf("]}\n");
    gray_image_free(&tmpl);
    return EXIT_OK;
}
