/*
 * bench_user - "a user's case": a benchmark, not a test (make bench-user).
 *
 * A user cuts a template out of a picture, resizes it with other software
 * and asks where it is in the scene, with no hint about the scale. This
 * program makes such cases, deterministically from a seed, registers them
 * through the public API only (include/evoreg.h) and prints figures: it
 * asserts nothing.
 *
 * Groups (--group, default all):
 *   user          random crops 24..120 px a side (independently) of the four
 *                 256x256 images in DATA, resized by f in [0.6, 3.0] with
 *                 stb_image_resize (its default filters); config defaults
 *   paper         the paper case (85x69 at (109, 117), upscaled 2.0 with
 *                 evoreg_resample) on astronaut and camera, with the
 *                 defaults and with the paper bounds, seeds 1..50
 *   paper-bounds  random crops 40..110 px a side, upscaled by f in [1.2, 3.0]
 *                 with evoreg_resample, astronaut and camera alternately,
 *                 registered within the paper bounds
 *   sizes         scenes 256x256 (the four images), 1024x1024 and 1920x1080
 *                 (the four images tiled 2x2 into 512x512 and resized with
 *                 stb_image_resize); crops 24..200 px resized by [0.6, 3.0]
 *   small         QQVGA (160x120) scenes, as a microcontroller's camera gives
 *                 them: each image's middle 256x192 resized with
 *                 stb_image_resize; crops 12..60 px resized by [0.6, 3.0]
 *   kinds         images of other kinds (DATA/kinds/256/: text, chessboard,
 *                 textures, microscopy, medical, graphics, blur; 256x256):
 *                 crops 24..120 px a side resized by [0.6, 3.0] with
 *                 stb_image_resize, as in user; 30 per image
 *   kinds-native  the same kinds at their own sizes (DATA/kinds/native/,
 *                 102x102 to 550x660; see its PROVENANCE.md): crops 24..200
 *                 px resized by [0.6, 3.0]; 15 per image
 *   whole         templates the size of the scene: the whole scene as it is
 *                 (the first case of each image: registering an image into
 *                 itself), the whole scene resized by [0.6, 3.0], and crops
 *                 of 90..100% of the scene's width and height, as they are
 *                 or resized; every image above (the four, the 256x256 kinds
 *                 and the native kinds); 7 per image
 *   instances     every instance (evoreg_register_all): a crop of one of the
 *                 four images pasted 2..5 times at sizes 0.67..1.5 of each
 *                 other into another; how often all K copies are the top K
 *                 matches, and the time; 120 scenes; each copy missed
 *                 counted by what the matches make of it (a smaller match
 *                 inside it, one overlapping it, none on it; -v: each, with
 *                 the objective's error at the copy)
 *   occlusion     the user group's crops (the same ones for the same --seed),
 *                 each with 30% of its pixels (--occlude F) replaced by
 *                 another of the four images: one rectangle at a random
 *                 place, aspect 0.5..2, the first round(F w h) of its pixels
 *                 in raster order (exactly that many), filled from a random
 *                 place of the other image (resized with stb_image_resize
 *                 only where the rectangle is larger than it), after
 *                 --change; each case registered twice, without cfg.mask
 *                 and with the mask that counts exactly the pixels not
 *                 replaced, reported as two groups (occlusion,
 *                 occlusion+mask), then side by side with the ratio of
 *                 their times (make bench-occlusion)
 *   occlusion-kinds  the same on the kinds group's crops (DATA/kinds/256/),
 *                 the occluder from another kind of image; 30 per image
 *   rotated       the user group's crops (the same ones for the same --seed),
 *                 each template turned by an angle uniform in [-180, 180)
 *                 (drawn from the crop's own numbers and --seed) about the
 *                 true footprint's centre and drawn into the scene with this
 *                 program's own resampler (draw_turned(): 4x4 supersampled
 *                 bicubic, not the library's bilinear); registered with
 *                 cfg.angle_min, angle_max = -180, 180
 *   rotated-small the same with angles uniform in [-10, 10], cfg [-10, 10]
 *   rotated-kinds as rotated on the kinds group's crops; 30 per image
 *   stereo        a real second picture: the Middlebury 2003 stereo pairs
 *                 (DATA/stereo/, teddy and cones, 450x375, rectified; see its
 *                 PROVENANCE.md): a crop 24..120 px a side of the left view
 *                 on one surface facing the cameras (every pixel's true
 *                 disparity known, within a pixel of the right view's for
 *                 the same point, and all within one pixel of each other),
 *                 resized by [0.6, 3.0] with stb_image_resize, looked for
 *                 in the right view; the truth is the crop moved left by its
 *                 mean disparity, rounded; 120 per pair
 * --group takes one name, a comma-separated list of them, or all (the first
 * five; the kinds groups take longer: make bench-kinds runs those three;
 * make bench-occlusion the occlusion groups, make bench-rotation the rotated
 * ones). --angles MIN,MAX sets cfg.angle_min, angle_max of every group (the
 * rotated groups' own range, else [0, 0], by default).
 *
 * Success: |x - cx| <= 1, |y - cy| <= 1, |fw - w| <= 1, |fh - h| <= 1, with
 * (cx, cy) the crop's corner and w x h its size (the true footprint), and
 * the result's angle within 1 degree of the truth's (0 but in the rotated
 * groups). The rotated groups judge the centre instead of the corner: the
 * result's footprint centre (x + fw/2, y + fh/2) within 1 px (Euclidean) of
 * the truth's, the angle within 1 degree (modulo 360), fw and fh within 1
 * px. Their truth is placed where the crop was, moved inward by the least
 * whole pixels that keep the turned footprint in the scene and its corner
 * in the default bounds (a truth past the scene's edge would pay the
 * penalty).
 * Times: CLOCK_MONOTONIC around evoreg_register() alone, in this process
 * (and the thread's CPU time, a check on a busy machine); making the cases
 * is excluded. --cases N sets every group's count (user cases, paper seeds,
 * paper-bounds cases, cases per scene size; cases per image in kinds,
 * kinds-native, whole, occlusion-kinds and rotated-kinds; per pair in stereo); the cases are a prefix of the default ones for
 * the same --seed (per image in the kinds groups).
 *
 * Per group: success, time, pixel comparisons, evaluations; the verdict
 * (result.reliable) on the wrong and the right poses and the same rule with
 * other thresholds; for each wrong pose whether the objective prefers it to
 * the truth (one evoreg_evaluate), and with --check-misses (user group)
 * whether the exhaustive method's minimum, over every footprint size, with
 * the run's objective and mask, is itself off the truth (an objective miss)
 * or on it (a search miss); in the rotated groups (the exhaustive's walk
 * covers an angle grid, not the truth's angle) whether evoreg_evaluate_turned() at the true pose is not below the
 * found pose's error (an objective miss: its minimum is elsewhere) or is
 * (a search miss). With a mask the exhaustive has no lower bound
 * and evaluates every pose (minutes a case at 256x256): --skip-masked-check
 * leaves the occlusion groups' masked runs out of it.
 *
 * The groups that crop images (user, small, kinds, kinds-native, whole,
 * occlusion, occlusion-kinds, the rotated ones) end with a table per
 * image: cases, found, objective and search misses (--check-misses, which
 * runs the exhaustive there, or the truth's evaluation, on every failure), ties
 * (wrong poses whose error equals the truth's), wrong poses with
 * reliable == 1, right ones with reliable == 0, median and
 * 95th-percentile thread CPU time and wall time. With --method exhaustive
 * --budget 4294967295 --pixel-budget 0 the method is the check itself: its
 * failures are objective misses without a second run.
 */
#define _POSIX_C_SOURCE 199309L

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <stb_image.h>
#include <stb_image_resize.h>

#include "../include/evoreg.h"

/* ---- Small helpers ------------------------------------------------------- */

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* CPU time of this thread: unlike the wall clock, not inflated when the
 * machine is busy with other work. */
static double cpu_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void *xmalloc(size_t n) {
    void *p = malloc(n > 0 ? n : 1);
    if (p == NULL) {
        fprintf(stderr, "bench_user: out of memory (%zu bytes)\n", n);
        exit(2);
    }
    return p;
}

/* SplitMix64. */
static uint64_t rng_next(uint64_t *state) {
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in [0, 1). */
static double rng_unit(uint64_t *state) { return (double)(rng_next(state) >> 11) * 0x1.0p-53; }

/* Uniform integer in [lo, hi]. */
static int rng_int(uint64_t *state, int lo, int hi) {
    const uint64_t span = (uint64_t)(hi - lo) + 1u;
    return lo + (int)(rng_next(state) % span);
}

static double rng_range(uint64_t *state, double lo, double hi) {
    return lo + (hi - lo) * rng_unit(state);
}

static int cmp_double(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Percentile q in [0, 1] of v[0..n) by nearest rank (q = 0.5: the median,
 * the mean of the two middle values when n is even). NAN if n == 0. */
static double percentile(const double *v, size_t n, double q) {
    if (n == 0) return NAN;
    double *s = xmalloc(n * sizeof *s);
    memcpy(s, v, n * sizeof *s);
    qsort(s, n, sizeof *s, cmp_double);
    double r;
    if (q == 0.5) {
        r = (n % 2) ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
    } else {
        size_t k = (size_t)ceil(q * (double)n);
        if (k < 1) k = 1;
        if (k > n) k = n;
        r = s[k - 1];
    }
    free(s);
    return r;
}

static double pct(size_t part, size_t whole) {
    return whole > 0 ? 100.0 * (double)part / (double)whole : NAN;
}

/* ---- Images -------------------------------------------------------------- */

typedef struct image {
    uint8_t *px;
    int32_t w, h;
    char name[32];
} image;

static evoreg_image view_of(const image *im) {
    evoreg_image v = {im->px, im->w, im->h, (size_t)im->w};
    return v;
}

static void image_alloc(image *im, int32_t w, int32_t h, const char *name) {
    im->px = xmalloc((size_t)w * (size_t)h);
    im->w = w;
    im->h = h;
    snprintf(im->name, sizeof im->name, "%s", name);
}

static void image_free(image *im) {
    free(im->px);
    im->px = NULL;
}

static void image_load(image *im, const char *dir, const char *name) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s.png", dir, name);
    int w = 0, h = 0, channels = 0;
    unsigned char *px = stbi_load(path, &w, &h, &channels, 1);
    if (px == NULL) {
        fprintf(stderr, "bench_user: cannot read %s: %s\n", path, stbi_failure_reason());
        exit(2);
    }
    image_alloc(im, w, h, name);
    memcpy(im->px, px, (size_t)w * (size_t)h);
    stbi_image_free(px);
}

/* The crop (x, y, w, h) of src resized to tw x th with stb_image_resize. */
static void crop_stbir(const image *src, int x, int y, int w, int h, int tw, int th, image *out) {
    image_alloc(out, tw, th, "template");
    if (!stbir_resize_uint8(src->px + (size_t)y * (size_t)src->w + (size_t)x, w, h, src->w,
                            out->px, tw, th, tw, 1)) {
        fprintf(stderr, "bench_user: stbir_resize_uint8 failed\n");
        exit(2);
    }
}

/* The crop (x, y, w, h) of src as it is. */
static void crop_copy(const image *src, int x, int y, int w, int h, image *out) {
    image_alloc(out, w, h, "template");
    for (int j = 0; j < h; ++j)
        memcpy(out->px + (size_t)j * (size_t)w,
               src->px + (size_t)(y + j) * (size_t)src->w + (size_t)x, (size_t)w);
}

/* The crop resized to tw x th with the library's evoreg_resample(). */
static void crop_evoreg(const image *src, int x, int y, int w, int h, int tw, int th, image *out) {
    image_alloc(out, tw, th, "template");
    evoreg_image crop = {src->px + (size_t)y * (size_t)src->w + (size_t)x, w, h, (size_t)src->w};
    evoreg_status st = evoreg_resample(&crop, out->px, tw, th, (size_t)tw);
    if (st != EVOREG_OK) {
        fprintf(stderr, "bench_user: evoreg_resample: %s\n", evoreg_status_string(st));
        exit(2);
    }
}

/* ---- Options ------------------------------------------------------------- */

enum {
    G_USER = 1,
    G_PAPER = 2,
    G_PAPER_BOUNDS = 4,
    G_SIZES = 8,
    G_SMALL = 16,
    G_ALL = 31, /* the five above: --group all, the default */
    G_KINDS = 32,
    G_KINDS_NATIVE = 64,
    G_WHOLE = 128,
    G_INSTANCES = 256,
    G_OCCLUSION = 512,
    G_OCCLUSION_KINDS = 1024,
    G_ROTATED = 2048,
    G_ROTATED_SMALL = 4096,
    G_ROTATED_KINDS = 8192,
    G_ROTATED_ANY = G_ROTATED | G_ROTATED_SMALL | G_ROTATED_KINDS,
    G_STEREO = 16384
};

static const struct {
    const char *name;
    unsigned bits;
} kGroups[] = {{"user", G_USER},   {"paper", G_PAPER},   {"paper-bounds", G_PAPER_BOUNDS},
               {"sizes", G_SIZES}, {"small", G_SMALL},   {"kinds", G_KINDS},
               {"kinds-native", G_KINDS_NATIVE},        {"whole", G_WHOLE},
               {"instances", G_INSTANCES},              {"occlusion", G_OCCLUSION},
               {"occlusion-kinds", G_OCCLUSION_KINDS},  {"rotated", G_ROTATED},
               {"rotated-small", G_ROTATED_SMALL},      {"rotated-kinds", G_ROTATED_KINDS},
               {"stereo", G_STEREO},                    {"all", G_ALL}};

/* --change (change_template(), below): what another picture does to a
 * template. */
typedef enum { CHANGE_NONE, CHANGE_CONTRAST, CHANGE_GAMMA, CHANGE_NOISE, CHANGE_BLUR } change_kind;
static const char *const kChangeNames[] = {"none", "contrast", "gamma", "noise", "blur"};
#define CHANGE_KINDS (sizeof kChangeNames / sizeof kChangeNames[0])
static change_kind template_change = CHANGE_NONE;

/* --occlude F: the fraction of the template's pixels the occlusion groups
 * replace. */
static double occlude_fraction = 0.3;

/* --stereo-spread D: how far apart (px) the true disparities of a stereo
 * crop may be; 1, the default, is one surface facing the cameras, more lets
 * in slanted ones, whose other view is no longer the crop moved. */
static double stereo_spread = 1.0;

/* The CSV's rotation columns, when a rotated group runs (without one the
 * file is as it was before them). */
static int csv_rotation = 0;

typedef struct options {
    long cases; /* -1: each group's default */
    uint64_t seed;
    int method_set;
    int objective_set;
    evoreg_objective objective;
    evoreg_method method;
    int budget_set;
    uint32_t budget;
    int pixel_budget_set;
    uint64_t pixel_budget;
    uint64_t workspace_limit;
    uint32_t candidates;  /* 0: the default */
    unsigned groups;
    int check_misses;
    int skip_masked_check; /* --skip-masked-check */
    int certify;          /* --certify: cfg.certify = 1 */
    int angles_set;       /* --angles MIN,MAX */
    double angle_min, angle_max;
    double scale_window;  /* --scale-window F; 0: the config's scale range */
    const char *csv;
    int verbose;
    const char *data;
} options;

#define USAGE                                                                               \
    "usage: bench_user [--cases N] [--seed N] [--method NAME] [--budget N] [--pixel-budget N] " \
    "[--workspace-limit BYTES] [--candidates N] " \
    "[--group G[,G...]] [--change C] [--objective O] [--occlude F] [--angles MIN,MAX] " \
    "[--scale-window F] " \
    "[--stereo-spread D] " \
    "[--check-misses] " \
    "[--skip-masked-check] [--certify] [--csv FILE] [--data DIR] [-v]"

/* Bad usage: one line on stderr, exit 2. */
static void usage_exit(const char *msg) {
    fprintf(stderr, "bench_user: %s (%s)\n", msg, USAGE);
    exit(2);
}

static void help_exit(void) {
    printf("%s\n"
           "  --cases N         cases per group (default: user 240, paper 50 seeds per row,\n"
           "                    paper-bounds 100, sizes 40 per scene size, small 240,\n"
           "                    occlusion 240, rotated and rotated-small 240; per image:\n"
           "                    kinds 30, kinds-native 15, whole 7, occlusion-kinds 30,\n"
           "                    rotated-kinds 30, stereo 120 per pair)\n"
           "  --seed N          seed of the cases (SplitMix64; default 1)\n"
           "  --method NAME     override the default method (evoreg_method_name)\n"
           "  --budget N        override cfg.budget; --pixel-budget N: cfg.pixel_budget\n"
           "  --workspace-limit BYTES  cfg.workspace_limit (the same results, more slowly)\n"
           "  --candidates N    cfg.pyramid.candidates (pyramid candidates per band)\n"
           "  --group G[,G...]  user, paper, paper-bounds, sizes, small, kinds, kinds-native,\n"
           "                    whole, instances, occlusion, occlusion-kinds, rotated,\n"
           "                    rotated-small, rotated-kinds, stereo; all (default): the\n"
           "                    first five\n"
           "  --certify         cfg.certify: auto finishes with the proof (result.certified)\n"
           "  --objective O     override the default objective (ssd, zncc)\n"
           "  --change C        the cropping groups' templates changed after the resize, as\n"
           "                    another picture would: none (default), contrast (0.6..0.8 t\n"
           "                    + 20..40), gamma (0.6 or 1.6), noise (sigma 8), blur (sigma 1)\n"
           "  --occlude F       the occlusion groups' fraction of template pixels replaced\n"
           "                    (0 < F < 1; default 0.3)\n"
           "  --stereo-spread D the stereo group's crops' true disparities within D px of\n"
           "                    each other (default 1: a surface facing the cameras)\n"
           "  --angles MIN,MAX  cfg.angle_min, angle_max (degrees) of every group (default:\n"
           "                    rotated, rotated-kinds -180,180; rotated-small -10,10; the\n"
           "                    others 0,0)\n"
           "  --scale-window F  cfg.s_min, s_max = the true scale times 1 - F, 1 + F\n"
           "                    (0 < F < 1; default: the config's range)\n"
           "  --check-misses    run the exhaustive method on each failed case of the groups\n"
           "                    that crop (user, small, kinds, kinds-native, whole,\n"
           "                    occlusion, occlusion-kinds; with the run's objective and mask);\n"
           "                    the rotated groups: evoreg_evaluate_turned() at the truth\n"
           "  --skip-masked-check  with --check-misses, not on the masked runs (with a mask\n"
           "                    the exhaustive has no lower bound: every pose, minutes a case)\n"
           "  --csv FILE        one line per case; --data DIR: the images (tests/data)\n"
           "  -v                one line per case\n",
           USAGE);
    exit(0);
}

static unsigned long long parse_number(const char *opt, const char *s, unsigned long long max) {
    char *end = NULL;
    if (s == NULL || *s == '\0' || *s == '-') {
        fprintf(stderr, "bench_user: %s needs a non-negative integer (%s)\n", opt, USAGE);
        exit(2);
    }
    unsigned long long v = strtoull(s, &end, 10);
    if (*end != '\0' || v > max) {
        fprintf(stderr, "bench_user: bad value for %s: %s (%s)\n", opt, s, USAGE);
        exit(2);
    }
    return v;
}

static void parse_options(int argc, char **argv, options *o) {
    memset(o, 0, sizeof *o);
    o->cases = -1;
    o->seed = 1;
    o->groups = G_ALL;
    o->data = "tests/data";
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "-v") == 0 || strcmp(a, "--verbose") == 0) {
            o->verbose = 1;
        } else if (strcmp(a, "--check-misses") == 0) {
            o->check_misses = 1;
        } else if (strcmp(a, "--skip-masked-check") == 0) {
            o->skip_masked_check = 1;
        } else if (strcmp(a, "--certify") == 0) {
            o->certify = 1;
        } else if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            help_exit();
        } else if (v == NULL) {
            char msg[128];
            snprintf(msg, sizeof msg, "unknown option or missing value: %s", a);
            usage_exit(msg);
        } else if (strcmp(a, "--cases") == 0) {
            o->cases = (long)parse_number(a, v, 1000000), ++i;
            if (o->cases < 1) usage_exit("--cases must be at least 1");
        } else if (strcmp(a, "--seed") == 0) {
            o->seed = (uint64_t)parse_number(a, v, UINT64_MAX), ++i;
        } else if (strcmp(a, "--budget") == 0) {
            o->budget = (uint32_t)parse_number(a, v, UINT32_MAX), o->budget_set = 1, ++i;
        } else if (strcmp(a, "--candidates") == 0) {
            o->candidates = (uint32_t)parse_number(a, v, EVOREG_MAX_CANDIDATES), ++i;
            if (o->candidates < 1) usage_exit("--candidates must be at least 1");
        } else if (strcmp(a, "--workspace-limit") == 0) {
            o->workspace_limit = (uint64_t)parse_number(a, v, UINT64_MAX), ++i;
        } else if (strcmp(a, "--pixel-budget") == 0) {
            o->pixel_budget = (uint64_t)parse_number(a, v, UINT64_MAX), o->pixel_budget_set = 1, ++i;
        } else if (strcmp(a, "--csv") == 0) {
            o->csv = v, ++i;
        } else if (strcmp(a, "--change") == 0) {
            size_t k = 0;
            while (k < CHANGE_KINDS && (v == NULL || strcmp(kChangeNames[k], v) != 0)) ++k;
            if (k == CHANGE_KINDS) usage_exit("--change takes none, contrast, gamma, noise or blur");
            template_change = (change_kind)k, ++i;
        } else if (strcmp(a, "--occlude") == 0) {
            char *end = NULL;
            occlude_fraction = strtod(v, &end);
            if (end == v || *end != '\0' || !(occlude_fraction > 0 && occlude_fraction < 1))
                usage_exit("--occlude takes a fraction F, 0 < F < 1");
            ++i;
        } else if (strcmp(a, "--stereo-spread") == 0) {
            char *end = NULL;
            stereo_spread = strtod(v, &end);
            if (end == v || *end != '\0' || !(stereo_spread >= 0 && stereo_spread <= 63))
                usage_exit("--stereo-spread takes pixels D, 0 <= D <= 63");
            ++i;
        } else if (strcmp(a, "--scale-window") == 0) {
            char *end = NULL;
            o->scale_window = strtod(v, &end);
            if (end == v || *end != '\0' || !(o->scale_window > 0 && o->scale_window < 1))
                usage_exit("--scale-window takes F, 0 < F < 1");
            ++i;
        } else if (strcmp(a, "--angles") == 0) {
            char *end = NULL, *end2 = NULL;
            o->angle_min = strtod(v, &end);
            if (end != v && *end == ',') o->angle_max = strtod(end + 1, &end2);
            if (end == v || *end != ',' || end2 == end + 1 || *end2 != '\0' ||
                !(o->angle_min >= -180 && o->angle_min <= o->angle_max && o->angle_max <= 180))
                usage_exit("--angles takes MIN,MAX in degrees, -180 <= MIN <= MAX <= 180");
            o->angles_set = 1, ++i;
        } else if (strcmp(a, "--data") == 0) {
            o->data = v, ++i;
        } else if (strcmp(a, "--objective") == 0) {
            int k = 0;
            while (k < EVOREG_OBJECTIVE_COUNT_ && strcmp(evoreg_objective_name((evoreg_objective)k), v) != 0) ++k;
            if (k == EVOREG_OBJECTIVE_COUNT_) usage_exit("--objective takes ssd or zncc");
            o->objective = (evoreg_objective)k, o->objective_set = 1, ++i;
        } else if (strcmp(a, "--method") == 0) {
            int k;
            for (k = 0; k < 16; ++k) {
                const char *name = evoreg_method_name((evoreg_method)k);
                if (name != NULL && strcmp(name, v) == 0) break;
            }
            if (k == 16) {
                char msg[256];
                int len = snprintf(msg, sizeof msg, "unknown method %s; known:", v);
                for (int j = 0; j < 16 && len > 0 && (size_t)len < sizeof msg; ++j) {
                    const char *name = evoreg_method_name((evoreg_method)j);
                    if (name != NULL) len += snprintf(msg + len, sizeof msg - (size_t)len, " %s", name);
                }
                usage_exit(msg);
            }
            o->method = (evoreg_method)k, o->method_set = 1, ++i;
        } else if (strcmp(a, "--group") == 0) {
            o->groups = 0;
            for (const char *g = v; *g != '\0';) {
                const size_t len = strcspn(g, ",");
                size_t k = 0;
                while (k < sizeof kGroups / sizeof *kGroups &&
                       (strlen(kGroups[k].name) != len || strncmp(kGroups[k].name, g, len) != 0))
                    ++k;
                if (k == sizeof kGroups / sizeof *kGroups)
                    usage_exit("--group takes user, paper, paper-bounds, sizes, small, kinds, "
                               "kinds-native, whole, instances, occlusion, occlusion-kinds, "
                               "rotated, rotated-small, rotated-kinds, stereo or all, or a "
                               "comma-separated list of them");
                o->groups |= kGroups[k].bits;
                g += len + (g[len] == ',');
            }
            if (o->groups == 0) usage_exit("--group needs a group");
            ++i;
        } else {
            char msg[128];
            snprintf(msg, sizeof msg, "unknown option: %s", a);
            usage_exit(msg);
        }
    }
}

/* ---- Cases and their results --------------------------------------------- */

typedef struct bench_case {
    const image *scene;
    const char *image_name;
    int cx, cy, cw, ch; /* the crop: the true corner and footprint */
    double factor;      /* template size / crop size */
    image tmpl;         /* owned */
    int paper_bounds;   /* register within x, y in [0, 255], s in [0.2, 1.5] */
    int set_seed;       /* cfg.seed = seed */
    uint64_t seed;
    int exhaustive_check; /* --check-misses applies (user group) */
    const image *mask;    /* cfg.mask (not owned); NULL: none */
    /* The rotated groups: the template drawn turned by `angle` degrees
     * about the true footprint's centre, (cx, cy) moved by (moved_x,
     * moved_y) from where the crop was cut; registered with the angles
     * [angle_lo, angle_hi]. */
    int turned;
    double angle, angle_lo, angle_hi;
    int moved_x, moved_y;
} bench_case;

typedef struct record {
    evoreg_status status;
    int ok;
    double ms, cpu_ms; /* wall and thread CPU time of evoreg_register() */
    double pixels, evals;
    double score, rival; /* NAN if the header has no verdict */
    int reliable;        /* -1 if the header has no verdict */
    int settled;         /* -1 if the header has no result.settled */
    int certified;       /* result.certified */
    /* Failures only: 1 if the found pose's error is below the truth's (the
     * objective prefers the wrong pose), 0 if not, -1 unknown. */
    int found_below_truth;
    /* --check-misses, failures only: 1 if the exhaustive minimum is off the
     * truth (an objective miss), 0 if on it, -1 not run or failed. */
    int objective_miss;
    /* Failures only: 1 if the found pose's error equals the truth's (within
     * 1e-5 of it: the objective cannot tell them apart, as on a periodic
     * image), 0 if not, -1 unknown. */
    int found_tie;
    /* Wrong poses only: 1 if far from the truth (separated from it as the
     * pyramid separates candidates: footprint centres more than half the
     * smaller footprint's short side apart, or sizes differing by more than
     * a quarter), 0 if near (off by a little). */
    int far;
    double own_score; /* the harness's own ZNCC at the found pose, NAN if none */
    int x, y, fw, fh; /* the found pose's corner and footprint (status ok) */
    double error;     /* its error, NAN if none */
    /* Status ok: the result's angle, centre_x and centre_y as it writes
     * them; the distance of (x + fw/2, y + fh/2) from the true centre, and
     * the angle's from the true one (degrees, modulo 360). */
    double angle, centre_x, centre_y, centre_off, angle_off;
    int off; /* status ok: what is off the truth, OFF_* bits */
} record;

enum { OFF_CENTRE = 1, OFF_SIZE = 2, OFF_ANGLE = 4 };

typedef struct rowset {
    char label[48];
    record *r;
    size_t n, cap;
} rowset;

static void rowset_init(rowset *s, const char *label) {
    memset(s, 0, sizeof *s);
    snprintf(s->label, sizeof s->label, "%s", label);
}

static void rowset_push(rowset *s, const record *r) {
    if (s->n == s->cap) {
        s->cap = s->cap ? 2 * s->cap : 64;
        record *grown = realloc(s->r, s->cap * sizeof *grown);
        if (grown == NULL) {
            fprintf(stderr, "bench_user: out of memory\n");
            exit(2);
        }
        s->r = grown;
    }
    s->r[s->n++] = *r;
}

static void rowset_free(rowset *s) { free(s->r); }

/* The scale whose footprint of a tw x th template is w x h, if there is one
 * (else the nearest compromise); writes its footprint. */
static evoreg_real truth_scale(int tw, int th, int w, int h, int32_t *fw, int32_t *fh) {
    const double lo_w = (w - 0.5) / tw, hi_w = (w + 0.5) / tw;
    const double lo_h = (h - 0.5) / th, hi_h = (h + 0.5) / th;
    const double lo = lo_w > lo_h ? lo_w : lo_h, hi = hi_w < hi_h ? hi_w : hi_h;
    double s = lo < hi ? 0.5 * (lo + hi) : 0.5 * ((double)w / tw + (double)h / th);
    evoreg_real rs = EVOREG_REAL(s);
    if (evoreg_footprint(tw, th, rs, fw, fh) != EVOREG_OK) *fw = *fh = -1;
    return rs;
}

/* The source pixels evoreg_resample() weighs for destination index i of
 * dst_len along an axis of src_len (its documented bilinear rule, in its
 * 8 fractional bits: the position round(256 (i + 1/2) src_len / dst_len) -
 * 128, clamped to [0, 256 (src_len - 1)]): *i0, and *i1 = *i0 + 1 when the
 * second weighs anything, else *i0. */
static void resample_taps(int src_len, int dst_len, int i, int *i0, int *i1) {
    const uint64_t m8 = (uint64_t)src_len << 8, d = (uint64_t)dst_len;
    const uint64_t q = (m8 * (2u * (uint64_t)i + 1u) + d) / (2u * d);
    uint64_t u = q < 128u ? 0u : q - 128u;
    if (u > ((uint64_t)(src_len - 1) << 8)) u = (uint64_t)(src_len - 1) << 8;
    *i0 = (int)(u >> 8);
    *i1 = *i0 + ((u & 255u) != 0 && *i0 + 1 < src_len);
}

/* The template mask at a fw x fh footprint, as the header defines it: a
 * footprint pixel counts when every template pixel its sample weighs
 * counts. */
static uint8_t *footprint_mask(const image *mask, int fw, int fh) {
    uint8_t *m = xmalloc((size_t)fw * (size_t)fh);
    for (int j = 0; j < fh; ++j) {
        int j0, j1;
        resample_taps(mask->h, fh, j, &j0, &j1);
        const uint8_t *r0 = mask->px + (size_t)j0 * (size_t)mask->w;
        const uint8_t *r1 = mask->px + (size_t)j1 * (size_t)mask->w;
        for (int i = 0; i < fw; ++i) {
            int i0, i1;
            resample_taps(mask->w, fw, i, &i0, &i1);
            m[(size_t)j * (size_t)fw + (size_t)i] = r0[i0] && r0[i1] && r1[i0] && r1[i1];
        }
    }
    return m;
}

/* The sums of a zero-mean normalised cross-correlation of scene pixels a
 * with template samples b. */
typedef struct zncc_sums {
    double sa, sb, saa, sbb, sab, n;
} zncc_sums;

static void zncc_add(zncc_sums *z, double a, double b) {
    z->sa += a, z->sb += b, z->saa += a * a, z->sbb += b * b, z->sab += a * b, z->n += 1;
}

/* 0 with no pixel or either side flat, as the library's score. */
static double zncc_of(const zncc_sums *z) {
    if (z->n == 0) return 0;
    const double n = z->n;
    const double va = z->saa - z->sa * z->sa / n, vb = z->sbb - z->sb * z->sb / n,
                 cov = z->sab - z->sa * z->sb / n;
    if (va <= 0 || vb <= 0) return 0;
    return cov / sqrt(va * vb);
}

/* The zero-mean normalised cross-correlation of the scene under the
 * footprint (pixels inside the scene; with a mask, those that count) with
 * the template resampled by evoreg_resample(): the harness's own reading of
 * result.score. */
static double own_zncc(const image *scene, const image *tmpl, const image *mask, int x, int y,
                       int fw, int fh) {
    if (fw < 1 || fh < 1) return NAN;
    uint8_t *t = xmalloc((size_t)fw * (size_t)fh);
    evoreg_image tv = view_of(tmpl);
    if (evoreg_resample(&tv, t, fw, fh, (size_t)fw) != EVOREG_OK) {
        free(t);
        return NAN;
    }
    uint8_t *m = mask != NULL ? footprint_mask(mask, fw, fh) : NULL;
    zncc_sums z = {0, 0, 0, 0, 0, 0};
    for (int j = 0; j < fh; ++j) {
        const int yy = y + j;
        if (yy < 0 || yy >= scene->h) continue;
        for (int i = 0; i < fw; ++i) {
            const int xx = x + i;
            if (xx < 0 || xx >= scene->w) continue;
            if (m != NULL && !m[(size_t)j * (size_t)fw + (size_t)i]) continue;
            zncc_add(&z, scene->px[(size_t)yy * (size_t)scene->w + (size_t)xx],
                     t[(size_t)j * (size_t)fw + (size_t)i]);
        }
    }
    free(t);
    free(m);
    return zncc_of(&z);
}

/* ---- Turned footprints (evoreg_turned_pose's convention) ----------------- */

/* The map from a scene point to the template point it shows, for a fw x fh
 * footprint with corner (x, y) turned by an angle about its centre;
 * continuous coordinates, pixel i spanning [i, i + 1). In double: the
 * harness's own reading, not the library's Q30 one. */
typedef struct turn {
    double cx, cy;       /* the footprint's centre in the scene */
    double cos_a, sin_a;
    double fw, fh;       /* the unturned footprint */
    double kx, ky;       /* template pixels per footprint pixel on each axis */
} turn;

static turn turn_of(double x, double y, int fw, int fh, int tw, int th, double angle) {
    const double a = angle * (3.14159265358979323846 / 180);
    turn t = {x + 0.5 * fw, y + 0.5 * fh, cos(a), sin(a), fw, fh, (double)tw / fw, (double)th / fh};
    return t;
}

/* The template point (tx, ty) that scene point (px, py) shows: the offset
 * from the centre turned back, R(-angle), into the footprint's axes, then
 * scaled. 1 if the point lies in the turned footprint (half-open). */
static int turn_point(const turn *t, double px, double py, double *tx, double *ty) {
    const double dx = px - t->cx, dy = py - t->cy;
    const double u = t->cos_a * dx + t->sin_a * dy + 0.5 * t->fw;
    const double v = -t->sin_a * dx + t->cos_a * dy + 0.5 * t->fh;
    *tx = u * t->kx, *ty = v * t->ky;
    return u >= 0 && u < t->fw && v >= 0 && v < t->fh;
}

/* Half the sides of the turned footprint's bounding box. */
static void turn_extent(const turn *t, double *ex, double *ey) {
    const double c = fabs(t->cos_a), s = fabs(t->sin_a);
    *ex = 0.5 * (t->fw * c + t->fh * s), *ey = 0.5 * (t->fw * s + t->fh * c);
}

/* The scene pixels [*x0, *x1) x [*y0, *y1) that hold every pixel of the
 * turned footprint inside a w x h scene. */
static void turn_box(const turn *t, int w, int h, int *x0, int *x1, int *y0, int *y1) {
    double ex, ey;
    turn_extent(t, &ex, &ey);
    *x0 = (int)floor(t->cx - ex), *x1 = (int)ceil(t->cx + ex) + 1;
    *y0 = (int)floor(t->cy - ey), *y1 = (int)ceil(t->cy + ey) + 1;
    if (*x0 < 0) *x0 = 0;
    if (*y0 < 0) *y0 = 0;
    if (*x1 > w) *x1 = w;
    if (*y1 > h) *y1 = h;
}

/* The template's bilinear sample at continuous point (tx, ty), pixel
 * centres clamped to the template (evoreg_resample()'s rule, in double). */
static double bilinear_at(const image *im, double tx, double ty) {
    double x = tx - 0.5, y = ty - 0.5;
    x = x < 0 ? 0 : (x > im->w - 1 ? im->w - 1 : x);
    y = y < 0 ? 0 : (y > im->h - 1 ? im->h - 1 : y);
    const int x0 = (int)x, y0 = (int)y;
    const int x1 = x0 + 1 < im->w ? x0 + 1 : x0, y1 = y0 + 1 < im->h ? y0 + 1 : y0;
    const double fx = x - x0, fy = y - y0;
    const uint8_t *r0 = im->px + (size_t)y0 * (size_t)im->w, *r1 = im->px + (size_t)y1 * (size_t)im->w;
    return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x1]);
}

/* own_zncc() at a turned pose (no mask: the rotated groups have none): the
 * scene pixels whose centres lie in the turned footprint, each with the
 * template's bilinear sample at its place rounded to a pixel, as the
 * library's footprint holds it (and evoreg_resample()'s, which own_zncc()
 * reads): on a nearly flat footprint the rounding moves the ZNCC by
 * hundredths. */
static double own_zncc_turned(const image *scene, const image *tmpl, int x, int y, int fw, int fh,
                              double angle) {
    if (fw < 1 || fh < 1) return NAN;
    const turn t = turn_of(x, y, fw, fh, tmpl->w, tmpl->h, angle);
    int x0, x1, y0, y1;
    turn_box(&t, scene->w, scene->h, &x0, &x1, &y0, &y1);
    zncc_sums z = {0, 0, 0, 0, 0, 0};
    for (int yy = y0; yy < y1; ++yy)
        for (int xx = x0; xx < x1; ++xx) {
            double tx, ty;
            if (turn_point(&t, xx + 0.5, yy + 0.5, &tx, &ty))
                zncc_add(&z, scene->px[(size_t)yy * (size_t)scene->w + (size_t)xx],
                         floor(bilinear_at(tmpl, tx, ty) + 0.5));
        }
    return zncc_of(&z);
}

/* |a - b| in degrees, modulo 360: in [0, 180]. */
static double angle_apart(double a, double b) {
    double d = fmod(a - b, 360.0);
    if (d > 180) d -= 360;
    else if (d < -180) d += 360;
    return fabs(d);
}

/* The distance of a footprint's centre from the truth's. */
static double centre_apart(const bench_case *c, int x, int y, int fw, int fh) {
    const double dx = (x + 0.5 * fw) - (c->cx + 0.5 * c->cw), dy = (y + 0.5 * fh) - (c->cy + 0.5 * c->ch);
    return sqrt(dx * dx + dy * dy);
}

/* What of a pose is off the truth (the top of the file), OFF_* bits: a
 * turned footprint's corner moves with its size and angle, so the rotated
 * groups judge its centre. */
static int pose_off(const bench_case *c, int x, int y, int fw, int fh, double angle) {
    const int centre = c->turned ? centre_apart(c, x, y, fw, fh) > 1
                                 : abs(x - c->cx) > 1 || abs(y - c->cy) > 1;
    return (centre ? OFF_CENTRE : 0) | (abs(fw - c->cw) > 1 || abs(fh - c->ch) > 1 ? OFF_SIZE : 0) |
           (angle_apart(angle, c->angle) > 1 ? OFF_ANGLE : 0);
}

static int pose_ok(const bench_case *c, int x, int y, int fw, int fh, double angle) {
    return pose_off(c, x, y, fw, fh, angle) == 0;
}

/* Two footprints are well separated (evoreg_pyramid_config's rule). */
static int separated(int ax, int ay, int aw, int ah, int bx, int by, int bw, int bh) {
    const double dx = (ax + 0.5 * aw) - (bx + 0.5 * bw), dy = (ay + 0.5 * ah) - (by + 0.5 * bh);
    const int short_a = aw < ah ? aw : ah, short_b = bw < bh ? bw : bh;
    const double half = 0.5 * (short_a < short_b ? short_a : short_b);
    /* Sizes differing by more than a quarter (of the larger) on either axis. */
    const int w_far = 4 * abs(aw - bw) > (aw > bw ? aw : bw);
    const int h_far = 4 * abs(ah - bh) > (ah > bh ? ah : bh);
    return sqrt(dx * dx + dy * dy) > half || w_far || h_far;
}

/* The paper's protocol: its bounds and its objective. */
static void paper_bounds(evoreg_config *cfg) {
    cfg->objective = EVOREG_OBJECTIVE_SSD;
    cfg->x_min = cfg->y_min = 0;
    cfg->x_max = cfg->y_max = 255;
    cfg->s_min = EVOREG_REAL(0.2);
    cfg->s_max = EVOREG_REAL(1.5);
}

static evoreg_status make_config(const options *o, const bench_case *c, evoreg_config *cfg) {
    memset(cfg, 0, sizeof *cfg);
    evoreg_status st =
        evoreg_config_init(cfg, c->scene->w, c->scene->h, c->tmpl.w, c->tmpl.h);
    if (st != EVOREG_OK) return st;
    if (o->method_set) cfg->method = o->method;
    if (o->objective_set) cfg->objective = o->objective;
    if (o->budget_set) cfg->budget = o->budget;
    if (o->pixel_budget_set) cfg->pixel_budget = o->pixel_budget;
    cfg->workspace_limit = o->workspace_limit;
    if (o->candidates != 0) cfg->pyramid.candidates = o->candidates;
    if (c->paper_bounds) paper_bounds(cfg);
    if (c->set_seed) cfg->seed = c->seed;
    if (o->certify) cfg->certify = 1;
    if (c->mask != NULL) cfg->mask = view_of(c->mask);
    if (c->turned) cfg->angle_min = EVOREG_REAL(c->angle_lo), cfg->angle_max = EVOREG_REAL(c->angle_hi);
    if (o->angles_set)
        cfg->angle_min = EVOREG_REAL(o->angle_min), cfg->angle_max = EVOREG_REAL(o->angle_max);
    if (o->scale_window > 0) {
        const double truth = (double)c->cw / c->tmpl.w;
        cfg->s_min = EVOREG_REAL(truth * (1 - o->scale_window));
        cfg->s_max = EVOREG_REAL(truth * (1 + o->scale_window));
    }
    return EVOREG_OK;
}

/* Register the case; the exhaustive objective-miss check if asked. */
static void run_case(const options *o, const char *group, bench_case *c, record *r, FILE *csv) {
    memset(r, 0, sizeof *r);
    r->score = r->rival = r->own_score = r->error = NAN;
    r->reliable = -1;
    r->settled = -1;
    r->found_below_truth = -1;
    r->objective_miss = -1;
    r->found_tie = -1;
    r->angle = r->centre_x = r->centre_y = r->centre_off = r->angle_off = NAN;

    const evoreg_image scene = view_of(c->scene), tmpl = view_of(&c->tmpl);
    evoreg_config cfg;
    evoreg_result res;
    memset(&res, 0, sizeof res);
    size_t need = 0;
    void *ws = NULL;
    evoreg_status st = make_config(o, c, &cfg);
    if (st == EVOREG_OK)
        st = evoreg_workspace_size(&cfg, scene.width, scene.height, tmpl.width, tmpl.height, &need);
    if (st == EVOREG_OK) {
        ws = xmalloc(need);
        const double c0 = cpu_s(), t0 = now_s();
        st = evoreg_register(&scene, &tmpl, &cfg, ws, need, &res);
        r->ms = 1e3 * (now_s() - t0);
        r->cpu_ms = 1e3 * (cpu_s() - c0);
    }
    r->status = st;
    if (st == EVOREG_OK) {
        r->angle = EVOREG_REAL_TO_DOUBLE(res.angle);
        r->centre_x = EVOREG_REAL_TO_DOUBLE(res.centre_x);
        r->centre_y = EVOREG_REAL_TO_DOUBLE(res.centre_y);
        r->centre_off = centre_apart(c, res.pose.x, res.pose.y, res.fw, res.fh);
        r->angle_off = angle_apart(r->angle, c->angle);
        r->off = pose_off(c, res.pose.x, res.pose.y, res.fw, res.fh, r->angle);
        r->ok = r->off == 0;
        if (!r->ok) r->far = separated(res.pose.x, res.pose.y, res.fw, res.fh, c->cx, c->cy, c->cw, c->ch);
        r->pixels = (double)res.pixel_comparisons;
        r->evals = (double)res.evaluations;
        r->x = res.pose.x, r->y = res.pose.y, r->fw = res.fw, r->fh = res.fh;
        r->error = EVOREG_ERROR_TO_DOUBLE(res.error);
#ifdef EVOREG_RELIABLE_SCORE
        r->score = EVOREG_REAL_TO_DOUBLE(res.score);
        r->rival = EVOREG_REAL_TO_DOUBLE(res.rival_score);
        r->reliable = res.reliable != 0;
        r->certified = res.certified != 0;
#endif
#ifdef EVOREG_RELIABLE_RIVAL_RATIO /* came with result.settled */
        r->settled = res.settled != 0;
#endif
        r->own_score =
            c->turned ? own_zncc_turned(c->scene, &c->tmpl, res.pose.x, res.pose.y, res.fw, res.fh, r->angle)
                      : own_zncc(c->scene, &c->tmpl, c->mask, res.pose.x, res.pose.y, res.fw, res.fh);
    }

    /* A failure: does the objective itself prefer the found pose? */
    double truth_error = NAN;
    int32_t tfw = -1, tfh = -1;
    evoreg_real ts = truth_scale(c->tmpl.w, c->tmpl.h, c->cw, c->ch, &tfw, &tfh);
    /* A footprint the size of the scene may lie past s_max in the middle of
     * its interval: evaluate it at the end of the box if that gives it. */
    if (st == EVOREG_OK && tfw > 0 && (ts > cfg.s_max || ts < cfg.s_min)) {
        const evoreg_real end = ts > cfg.s_max ? cfg.s_max : cfg.s_min;
        int32_t ew = -1, eh = -1;
        if (evoreg_footprint(c->tmpl.w, c->tmpl.h, end, &ew, &eh) == EVOREG_OK && ew == tfw &&
            eh == tfh)
            ts = end;
    }
    if (st == EVOREG_OK && !r->ok && tfw > 0 && ts >= cfg.s_min && ts <= cfg.s_max) {
        evoreg_pose tp = {c->cx, c->cy, ts};
        const evoreg_turned_pose turned = {c->cx, c->cy, ts, EVOREG_REAL(c->angle)};
        evoreg_evaluation ev;
        /* The truth's angle outside the run's range (--angles) is refused:
         * not evaluated. */
        const evoreg_status es =
            c->turned ? evoreg_evaluate_turned(&scene, &tmpl, &cfg, turned, ws, need, &ev)
                      : evoreg_evaluate(&scene, &tmpl, &cfg, tp, ws, need, &ev);
        if (es == EVOREG_OK) {
            truth_error = EVOREG_ERROR_TO_DOUBLE(ev.error);
            const double found_error = EVOREG_ERROR_TO_DOUBLE(res.error);
            r->found_below_truth = found_error < truth_error;
            r->found_tie = fabs(found_error - truth_error) <=
                           1e-5 * (found_error > truth_error ? found_error : truth_error);
        }
    }
    free(ws);

    /* --check-misses: the exhaustive minimum over the default box, every
     * footprint size (a scale step of at most half a pixel on the long side). */
    evoreg_result ex;
    memset(&ex, 0, sizeof ex);
    double ex_ms = NAN;
    /* The method is that exhaustive already (the same box and footprints,
     * no budget): its result is the minimum. */
    const int exact = cfg.method == EVOREG_METHOD_EXHAUSTIVE && cfg.budget == UINT32_MAX &&
                      cfg.pixel_budget == 0 && cfg.grid_stride == 1 && !c->paper_bounds;
    if (c->turned) {
        /* The exhaustive's turned walk covers an angle grid, not the
         * truth's angle (and costs minutes a case): the truth's own error
         * decides. Not below the found pose's, the objective's minimum is
         * elsewhere. */
        if (o->check_misses && c->exhaustive_check && r->found_below_truth >= 0)
            r->objective_miss = !(truth_error < r->error);
    } else if (o->check_misses && c->exhaustive_check && st == EVOREG_OK && !r->ok && exact) {
        ex = res;
        ex_ms = r->ms;
        r->objective_miss = 1;
    } else if (o->check_misses && c->exhaustive_check && st == EVOREG_OK && !r->ok) {
        evoreg_config ec;
        memset(&ec, 0, sizeof ec);
        evoreg_status es = evoreg_config_init(&ec, scene.width, scene.height, tmpl.width, tmpl.height);
        if (es == EVOREG_OK) {
            ec.method = EVOREG_METHOD_EXHAUSTIVE;
            /* The run's objective and mask: the minimum of the objective
             * the run was asked to minimise. */
            ec.objective = cfg.objective;
            ec.mask = cfg.mask;
            ec.budget = UINT32_MAX;
            ec.pixel_budget = 0;
            const int long_side = tmpl.width > tmpl.height ? tmpl.width : tmpl.height;
            const evoreg_real fine = EVOREG_REAL(0.5 / long_side);
            if (fine < ec.scale_step) ec.scale_step = fine;
            size_t eneed = 0;
            es = evoreg_workspace_size(&ec, scene.width, scene.height, tmpl.width, tmpl.height, &eneed);
            if (es == EVOREG_OK) {
                void *ews = xmalloc(eneed);
                const double t0 = now_s();
                es = evoreg_register(&scene, &tmpl, &ec, ews, eneed, &ex);
                ex_ms = 1e3 * (now_s() - t0);
                free(ews);
            }
        }
        if (es == EVOREG_OK)
            r->objective_miss = !pose_ok(c, ex.pose.x, ex.pose.y, ex.fw, ex.fh, EVOREG_REAL_TO_DOUBLE(ex.angle));
        else
            fprintf(stderr, "bench_user: exhaustive check failed: %s\n", evoreg_status_string(es));
    }

    const char *mname = evoreg_method_name(o->method_set ? o->method : cfg.method);
    if (mname == NULL) mname = "?";
    if (o->verbose) {
        char turn_text[96] = "";
        if (c->turned)
            snprintf(turn_text, sizeof turn_text, " angle %.2f (truth %.2f, off %.2f; centre off %.2f px)",
                     r->angle, c->angle, r->angle_off, r->centre_off);
        if (st == EVOREG_OK)
            printf("  %-14s %-9s crop %3dx%-3d at (%3d,%3d) f %.3f tmpl %3dx%-3d truth (%d,%d) %dx%d"
                   "  found (%d,%d) %dx%d s %.4f%s  %s  score %.3f rival %.3f%s  %.2f ms%s",
                   group, c->image_name, c->cw, c->ch, c->cx, c->cy, c->factor, c->tmpl.w,
                   c->tmpl.h, c->cx, c->cy, c->cw, c->ch, res.pose.x, res.pose.y, res.fw, res.fh,
                   EVOREG_REAL_TO_DOUBLE(res.pose.s), turn_text, r->ok ? "ok  " : "MISS", r->score, r->rival,
                   r->reliable == 1   ? " reliable"
                   : r->reliable == 0 ? (r->settled == 0 ? " unreliable (unsettled)" : " unreliable")
                                      : "",
                   r->ms,
                   r->objective_miss == 1   ? "  [objective miss:"
                   : r->objective_miss == 0 ? "  [search miss:"
                                            : "");
        if (st == EVOREG_OK && r->objective_miss >= 0 && c->turned)
            printf(" the truth's error %g, the found pose's %g]\n", truth_error, r->error);
        else if (st == EVOREG_OK && r->objective_miss >= 0)
            printf(" exhaustive finds (%d,%d) %dx%d in %.0f ms]\n", ex.pose.x, ex.pose.y, ex.fw,
                   ex.fh, ex_ms);
        else if (st == EVOREG_OK)
            printf("\n");
        else
            printf("  %-14s %-9s crop %3dx%-3d at (%3d,%3d) f %.3f tmpl %3dx%-3d  status: %s\n",
                   group, c->image_name, c->cw, c->ch, c->cx, c->cy, c->factor, c->tmpl.w,
                   c->tmpl.h, evoreg_status_string(st));
        fflush(stdout);
    }
    if (csv != NULL) {
        fprintf(csv,
                "%s,%s,%d,%d,%d,%d,%d,%d,%.6f,%d,%d,%llu,%s,%d,%d,%d,%.6f,%d,%d,%d,%.4f,%.0f,%.0f,"
                "%.6f,%.6f,%d,%.6f,%.6f,%.6f,%d,%d,%d,%d,%.6f,%.1f,%.4f,%d,%d",
                group, c->image_name, c->scene->w, c->scene->h, c->cx, c->cy, c->cw, c->ch,
                c->factor, c->tmpl.w, c->tmpl.h,
                (unsigned long long)(c->set_seed ? c->seed : cfg.seed), mname, (int)st,
                st == EVOREG_OK ? res.pose.x : 0, st == EVOREG_OK ? res.pose.y : 0,
                st == EVOREG_OK ? EVOREG_REAL_TO_DOUBLE(res.pose.s) : 0.0,
                st == EVOREG_OK ? res.fw : 0, st == EVOREG_OK ? res.fh : 0, r->ok, r->ms, r->evals,
                r->pixels, r->score, r->rival, r->reliable, r->own_score,
                st == EVOREG_OK ? EVOREG_ERROR_TO_DOUBLE(res.error) : NAN, truth_error,
                r->found_below_truth, r->objective_miss, r->objective_miss >= 0 ? ex.pose.x : 0,
                r->objective_miss >= 0 ? ex.pose.y : 0,
                r->objective_miss >= 0 ? EVOREG_REAL_TO_DOUBLE(ex.pose.s) : 0.0, ex_ms, r->cpu_ms,
                r->settled, r->found_tie);
        if (csv_rotation)
            fprintf(csv, ",%.4f,%.4f,%.1f,%.1f,%.4f,%.4f,%.4f,%.4f,%d,%d", c->angle, r->angle,
                    c->cx + 0.5 * c->cw, c->cy + 0.5 * c->ch, r->centre_x, r->centre_y,
                    r->centre_off, r->angle_off, c->moved_x, c->moved_y);
        fputc('\n', csv);
    }
}

/* ---- Reports ------------------------------------------------------------- */

static void print_header(void) {
    printf("%-32s %5s %4s %7s %8s %8s %8s %10s %10s %7s %8s %8s\n", "group", "cases", "err",
           "success", "med ms", "p95 ms", "med cpu", "med pixels", "p95 pixels", "med ev", "wrong",
           "right");
    printf("%-32s %5s %4s %7s %8s %8s %8s %10s %10s %7s %8s %8s\n", "", "", "", "", "", "", "ms",
           "", "", "", "flagged", "rejected");
}

typedef struct summary {
    size_t n, errors, ok, wrong, wrong_flagged, wrong_reliable, right_rejected, verdicts;
    size_t objective_misses, search_misses; /* --check-misses */
    size_t ties; /* wrong poses whose error equals the truth's */
    size_t certified, certified_wrong; /* result.certified, and of wrong poses */
    double med_ms, p95_ms, med_cpu, p95_cpu, med_px, p95_px, med_ev;
} summary;

static summary summarise(const rowset *s) {
    summary m;
    memset(&m, 0, sizeof m);
    m.n = s->n;
    double *ms = xmalloc(s->n * sizeof *ms), *px = xmalloc(s->n * sizeof *px),
           *ev = xmalloc(s->n * sizeof *ev), *cpu = xmalloc(s->n * sizeof *cpu);
    size_t k = 0;
    for (size_t i = 0; i < s->n; ++i) {
        const record *r = &s->r[i];
        if (r->status != EVOREG_OK) {
            ++m.errors;
            continue;
        }
        ms[k] = r->ms, cpu[k] = r->cpu_ms, px[k] = r->pixels, ev[k] = r->evals, ++k;
        if (r->ok) ++m.ok;
        else ++m.wrong;
        m.objective_misses += r->objective_miss == 1;
        m.ties += r->found_tie == 1;
        m.certified += r->certified == 1;
        m.certified_wrong += r->certified == 1 && !r->ok;
        m.search_misses += r->objective_miss == 0;
        if (r->reliable >= 0) {
            ++m.verdicts;
            if (!r->ok && r->reliable == 0) ++m.wrong_flagged;
            if (!r->ok && r->reliable == 1) ++m.wrong_reliable;
            if (r->ok && r->reliable == 0) ++m.right_rejected;
        }
    }
    m.med_ms = percentile(ms, k, 0.5);
    m.p95_ms = percentile(ms, k, 0.95);
    m.med_cpu = percentile(cpu, k, 0.5);
    m.p95_cpu = percentile(cpu, k, 0.95);
    m.med_px = percentile(px, k, 0.5);
    m.p95_px = percentile(px, k, 0.95);
    m.med_ev = percentile(ev, k, 0.5);
    free(ms), free(px), free(ev), free(cpu);
    return m;
}

static void print_row(const rowset *s) {
    if (s->n == 0) return;
    const summary m = summarise(s);
    char flagged[16] = "n/a", rejected[16] = "n/a";
    if (m.verdicts > 0 && m.wrong > 0) snprintf(flagged, sizeof flagged, "%.1f%%", pct(m.wrong_flagged, m.wrong));
    if (m.verdicts > 0 && m.ok > 0) snprintf(rejected, sizeof rejected, "%.1f%%", pct(m.right_rejected, m.ok));
    if (m.verdicts > 0 && m.wrong == 0) snprintf(flagged, sizeof flagged, "-");
    if (m.verdicts > 0 && m.ok == 0) snprintf(rejected, sizeof rejected, "-");
    printf("%-32s %5zu %4zu %6.1f%% %8.2f %8.2f %8.2f %10.3g %10.3g %7.0f %8s %8s\n", s->label,
           m.n, m.errors, pct(m.ok, m.n), m.med_ms, m.p95_ms, m.med_cpu, m.med_px, m.p95_px,
           m.med_ev, flagged, rejected);
}

/* Statuses other than OK, once per distinct status. */
static void print_errors(rowset *sets, size_t nsets) {
    int seen[64] = {0};
    for (size_t g = 0; g < nsets; ++g)
        for (size_t i = 0; i < sets[g].n; ++i) {
            const evoreg_status st = sets[g].r[i].status;
            if (st == EVOREG_OK || (int)st < 0 || (int)st >= 64 || seen[st]) continue;
            seen[st] = 1;
            size_t count = 0;
            for (size_t h = 0; h < nsets; ++h)
                for (size_t j = 0; j < sets[h].n; ++j) count += sets[h].r[j].status == st;
            printf("  errors: %zu x status %d (%s)\n", count, (int)st, evoreg_status_string(st));
        }
}

/* The verdict's rule with other thresholds: settled (when the header has
 * it), score >= t, and the rival test with parameter p, either the margin
 * score - rival >= p or the ratio 1 - rival >= p * (1 - score). */
enum { RIVAL_MARGIN, RIVAL_RATIO };

static int passes(const record *r, double t, int kind, double p) {
    if (r->settled == 0) return 0;
    if (!(r->score >= t)) return 0;
    return kind == RIVAL_MARGIN ? r->score - r->rival >= p : 1.0 - r->rival >= p * (1.0 - r->score);
}

/* One table: score thresholds x rival parameters, each cell
 * flagged-wrong% (flagged-far%) / rejected-right%. */
static void threshold_table(rowset *sets, size_t nsets, int kind, const double *params,
                            size_t nparams, size_t wrong, size_t far, size_t right) {
    static const double scores[] = {0.5, 0.6, 0.7, 0.8, 0.9};
    printf("    %-8s", "score");
    for (size_t k = 0; k < nparams; ++k)
        printf("  %-6s %-13.2f", kind == RIVAL_MARGIN ? "margin" : "ratio", params[k]);
    printf("\n");
    for (size_t si = 0; si < sizeof scores / sizeof *scores; ++si) {
        printf("    >= %-4.2f", scores[si]);
        for (size_t k = 0; k < nparams; ++k) {
            size_t fw = 0, ff = 0, rr = 0;
            for (size_t g = 0; g < nsets; ++g)
                for (size_t i = 0; i < sets[g].n; ++i) {
                    const record *r = &sets[g].r[i];
                    if (r->status != EVOREG_OK) continue;
                    const int pass = passes(r, scores[si], kind, params[k]);
                    if (!pass && !r->ok) ++fw, ff += r->far;
                    if (!pass && r->ok) ++rr;
                }
            char a[16] = "    -", f[16] = "(-)", b[16] = "-", cell[64];
            if (wrong) snprintf(a, sizeof a, "%5.1f", pct(fw, wrong));
            if (far) snprintf(f, sizeof f, "(%.0f)", pct(ff, far));
            if (right) snprintf(b, sizeof b, "%.1f", pct(rr, right));
            snprintf(cell, sizeof cell, "%s %-5s / %s", a, f, b);
            printf("  %-20s", cell);
        }
        printf("\n");
    }
}

/* The library's rule, as the header documents it, from the record's fields
 * (in float, as the library computes): -1 if the header documents none. */
static int documented_rule(const record *r) {
#if defined(EVOREG_RELIABLE_RIVAL_RATIO)
    const float score = (float)r->score, rival = (float)r->rival;
    return r->settled == 1 && score >= (float)EVOREG_RELIABLE_SCORE &&
           1.0f - rival >= (float)EVOREG_RELIABLE_RIVAL_RATIO * (1.0f - score);
#elif defined(EVOREG_RELIABLE_MARGIN)
    const float score = (float)r->score, rival = (float)r->rival;
    return score >= (float)EVOREG_RELIABLE_SCORE && score - rival >= (float)EVOREG_RELIABLE_MARGIN;
#else
    (void)r;
    return -1;
#endif
}

/* The verdict over the pooled rowsets: what the library's flag catches,
 * and the same rule with other thresholds, so that they can be chosen. */
static void print_thresholds(const char *label, rowset *sets, size_t nsets) {
#ifdef EVOREG_RELIABLE_SCORE
    static const double margins[] = {0, 0.02, 0.05, 0.1};
    static const double ratios[] = {1.0, 1.5, 2.0, 3.0};
    size_t wrong = 0, right = 0, far = 0, far_flagged = 0, near_flagged = 0;
    size_t unsettled_wrong = 0, unsettled_right = 0, have_settled = 0;
    for (size_t g = 0; g < nsets; ++g)
        for (size_t i = 0; i < sets[g].n; ++i) {
            const record *r = &sets[g].r[i];
            if (r->status != EVOREG_OK) continue;
            have_settled += r->settled >= 0;
            if (r->ok) {
                ++right;
                unsettled_right += r->settled == 0;
                continue;
            }
            ++wrong;
            far += r->far;
            unsettled_wrong += r->settled == 0;
            if (r->reliable == 0) far_flagged += r->far, near_flagged += !r->far;
        }
    if (wrong + right == 0) return;
    printf("  verdict, %s: %zu wrong poses, %zu right; the library's thresholds: score >= %.2f",
           label, wrong, right, (double)EVOREG_RELIABLE_SCORE);
#if defined(EVOREG_RELIABLE_RIVAL_RATIO)
    printf(", settled, 1 - rival >= %.2f (1 - score)\n", (double)EVOREG_RELIABLE_RIVAL_RATIO);
#elif defined(EVOREG_RELIABLE_MARGIN)
    printf(", score - rival >= %.2f\n", (double)EVOREG_RELIABLE_MARGIN);
#else
    printf("\n");
#endif
    if (wrong > 0)
        printf("    wrong poses: %zu far from the truth (well separated from it), %zu near it (off "
               "by a little); reliable == 0 for %zu far (%.1f%%) and %zu near (%.1f%%)\n",
               far, wrong - far, far_flagged, far ? pct(far_flagged, far) : 0.0, near_flagged,
               wrong - far ? pct(near_flagged, wrong - far) : 0.0);
    if (have_settled > 0)
        printf("    settled == 0 alone: %zu of the wrong poses (%.1f%%), %zu of the right (%.1f%%)\n",
               unsettled_wrong, wrong ? pct(unsettled_wrong, wrong) : 0.0, unsettled_right,
               right ? pct(unsettled_right, right) : 0.0);
    printf("    other thresholds%s: flagged-wrong%% (flagged-far%%) / rejected-right%%\n",
           have_settled > 0 ? " (settled required throughout)" : "");
    threshold_table(sets, nsets, RIVAL_MARGIN, margins, sizeof margins / sizeof *margins, wrong,
                    far, right);
    threshold_table(sets, nsets, RIVAL_RATIO, ratios, sizeof ratios / sizeof *ratios, wrong, far,
                    right);

    /* The harness's own ZNCC at the found pose against result.score, and
     * reliable against the documented rule applied to the fields. */
    double worst = 0;
    size_t n = 0, agree = 0, in_range = 0, ruled = 0;
    for (size_t g = 0; g < nsets; ++g)
        for (size_t i = 0; i < sets[g].n; ++i) {
            const record *r = &sets[g].r[i];
            if (r->status != EVOREG_OK) continue;
            ++n;
            if (!isnan(r->own_score) && fabs(r->own_score - r->score) > worst)
                worst = fabs(r->own_score - r->score);
            in_range += r->score >= -1.0 && r->score <= 1.0 && r->rival >= -1.0 && r->rival <= 1.0;
            const int rule = documented_rule(r);
            if (rule >= 0) ++ruled, agree += rule == r->reliable;
        }
    printf("    verdict check: max |result.score - harness ZNCC at the found pose| = %.4f over %zu "
           "results; scores in [-1, 1] in %zu",
           worst, n, in_range);
    if (ruled > 0) printf("; reliable agrees with the documented rule in %zu of %zu", agree, ruled);
    printf("\n");
    if (worst > 0.02 || in_range != n || agree != ruled)
        printf("    WARNING: the library's verdict does not look filled in as documented; "
               "the verdict figures above may not be meaningful\n");
#else
    (void)sets, (void)nsets;
    printf("  verdict, %s: n/a (the header has no EVOREG_RELIABLE_SCORE)\n", label);
#endif
}

/* What --check-misses runs on a group's failures: nothing, the exhaustive
 * method, or (the rotated groups) the truth's own evaluation. */
enum { CHECK_NONE, CHECK_EXHAUSTIVE, CHECK_TRUTH };

/* Failures: the cheap check (found error below the truth's) and, with
 * --check-misses, the exhaustive one (or the truth's). */
static void print_misses(const options *o, const char *label, rowset *sets, size_t nsets,
                         int check) {
    size_t n = 0, ok = 0, failed = 0, below = 0, known = 0, checked = 0, misses = 0;
    for (size_t g = 0; g < nsets; ++g)
        for (size_t i = 0; i < sets[g].n; ++i) {
            const record *r = &sets[g].r[i];
            ++n;
            if (r->ok) ++ok;
            if (r->status != EVOREG_OK || r->ok) continue;
            ++failed;
            if (r->found_below_truth >= 0) ++known, below += r->found_below_truth == 1;
            if (r->objective_miss >= 0) ++checked, misses += r->objective_miss == 1;
        }
    if (failed == 0) return;
    printf("  misses, %s: %zu wrong poses; %zu of %zu evaluated have an error below the truth's "
           "(the objective prefers them)\n",
           label, failed, below, known);
    if (check == CHECK_TRUTH && o->check_misses) {
        printf("    the truth (evoreg_evaluate_turned at its corner, scale and angle): %zu of %zu "
               "checked are objective misses (its error not below the found pose's: the "
               "objective's minimum is elsewhere), %zu search misses\n",
               misses, checked, checked - misses);
        if (checked == failed)
            printf("    success where the objective's minimum is not elsewhere: %zu / %zu = %.1f%%\n",
                   ok, n - misses, pct(ok, n - misses));
    } else if (check == CHECK_EXHAUSTIVE && o->check_misses) {
        printf("    exhaustive (every footprint, default box): %zu of %zu checked are objective "
               "misses (its minimum is off the truth), %zu search misses\n",
               misses, checked, checked - misses);
        if (checked == failed)
            printf("    success where the objective's minimum is on the truth: %zu / %zu = %.1f%%\n",
                   ok, n - misses, pct(ok, n - misses));
    } else if (check != CHECK_NONE) {
        printf("    (--check-misses runs %s on each to separate objective misses from search "
               "misses)\n",
               check == CHECK_TRUTH ? "evoreg_evaluate_turned at the truth" : "the exhaustive method");
    }
}

/* One row of the table per image. */
static void print_kind_row(const options *o, const char *name, const image *scene,
                           const rowset *s) {
    if (s->n == 0) return;
    const summary m = summarise(s);
    char size[24] = "", obj[16] = "-", search[16] = "-", wrong_rel[16] = "n/a",
         right_rej[16] = "n/a";
    if (scene != NULL) snprintf(size, sizeof size, "%dx%d", scene->w, scene->h);
    if (o->check_misses) {
        snprintf(obj, sizeof obj, "%zu", m.objective_misses);
        snprintf(search, sizeof search, "%zu", m.search_misses);
    }
    if (m.verdicts > 0) {
        snprintf(wrong_rel, sizeof wrong_rel, "%zu", m.wrong_reliable);
        snprintf(right_rej, sizeof right_rej, "%zu", m.right_rejected);
    }
    char cert[24];
    snprintf(cert, sizeof cert, "%zu (%zu)", m.certified, m.certified_wrong);
    printf("  %-16s %-9s %5zu %5zu %6.1f%% %6s %6s %5zu %8s %8s %8.2f %8.2f %8.2f %8.2f %9s\n", name,
           size, m.n, m.ok, pct(m.ok, m.n), obj, search, m.ties, wrong_rel, right_rej, m.med_cpu,
           m.p95_cpu, m.med_ms, m.p95_ms, cert);
}

/* Per image: cases, found, objective and search misses, the verdict on the
 * wrong and the right poses, times; then the total. */
static void print_kinds(const options *o, const char *group, const image *const *scene,
                        const rowset *per, size_t nper, const rowset *all, int check) {
    printf("\n  %s, per image: found = success; objective miss: %s%s; tie: a wrong pose whose error equals the truth's "
           "(within 1e-5; the objective cannot tell them apart); wrong reliable: wrong poses "
           "with reliable == 1; right rejected: right poses with reliable == 0; times of "
           "evoreg_register() in ms\n",
           group,
           check == CHECK_TRUTH ? "the truth's error is not below the found pose's, search "
                                  "miss: it is"
                                : "the exhaustive minimum is off the truth, search miss: on it",
           o->check_misses ? "" : " (--check-misses to count them)");
    printf("  %-16s %-9s %5s %5s %7s %6s %6s %5s %8s %8s %8s %8s %8s %8s %9s\n", "image", "size",
           "cases", "found", "found%", "obj", "search", "tie", "wrong", "right", "cpu med",
           "cpu p95", "wall med", "wall p95", "certified");
    printf("  %-16s %-9s %5s %5s %7s %6s %6s %5s %8s %8s %8s %8s %8s %8s %9s\n", "", "", "", "", "",
           "miss", "miss", "", "reliable", "rejected", "", "", "", "", "(wrong)");
    for (size_t k = 0; k < nper; ++k) print_kind_row(o, scene[k]->name, scene[k], &per[k]);
    print_kind_row(o, "total", NULL, all);
}

/* Seconds spent inside evoreg_register() over the rowsets. */
static double registering_s(const rowset *sets, size_t nsets) {
    double ms = 0;
    for (size_t g = 0; g < nsets; ++g)
        for (size_t i = 0; i < sets[g].n; ++i) ms += sets[g].r[i].ms;
    return ms / 1e3;
}

/* ---- Groups -------------------------------------------------------------- */

/* The kinds of image in DATA/kinds/256/ and DATA/kinds/native/ (each
 * folder has every one; color.png is left out: it is colour patches). */
#define N_KINDS 11
static const char *const kKinds[N_KINDS] = {
    "bw_text", "cell", "chessboard_GRAY", "clock_motion", "grass", "gravel",
    "ihc", "logo", "microaneurysms", "phantom", "retina"};

typedef struct scenes {
    image base[4]; /* astronaut, camera, coins, text */
    image big[2];  /* 1024x1024, 1920x1080 (the four tiled 2x2, resized) */
    int have_big;
    image kind[N_KINDS];   /* DATA/kinds/256/ */
    image native[N_KINDS]; /* DATA/kinds/native/ */
    int have_kinds;
} scenes;

static const char *const kNames[4] = {"astronaut", "camera", "coins", "text"};

/* --change: what another picture does to a template, applied after the
 * resize (issue 19's table): none; contrast and brightness, 0.6..0.8 t +
 * 20..40; gamma 0.6 or 1.6; Gaussian noise, sigma 8; Gaussian blur, sigma 1.
 * Its draws come from the crop's own numbers, so that the cases are the
 * crops of the unchanged run (change_kind, above options). */
static uint8_t clamp_gray(double v) { return v <= 0 ? 0 : (v >= 255 ? 255 : (uint8_t)lround(v)); }

/* One pass of the separable Gaussian (sigma 1, radius 3, edges clamped)
 * from src to dst along x (dx 1) or y (dx 0). */
static void blur_pass(const uint8_t *src, uint8_t *dst, int w, int h, int along_x) {
    static const double k[4] = {0.39905, 0.24203, 0.05400, 0.00443}; /* e^(-d^2/2), summing to 1 */
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double sum = k[0] * src[(size_t)y * (size_t)w + (size_t)x];
            for (int d = 1; d <= 3; ++d)
                for (int sgn = -1; sgn <= 1; sgn += 2) {
                    int xx = along_x ? x + sgn * d : x, yy = along_x ? y : y + sgn * d;
                    xx = xx < 0 ? 0 : (xx >= w ? w - 1 : xx);
                    yy = yy < 0 ? 0 : (yy >= h ? h - 1 : yy);
                    sum += k[d] * src[(size_t)yy * (size_t)w + (size_t)xx];
                }
            dst[(size_t)y * (size_t)w + (size_t)x] = clamp_gray(sum);
        }
}

static void change_template(bench_case *c) {
    if (template_change == CHANGE_NONE) return;
    uint64_t rng = ((uint64_t)c->cx << 48) ^ ((uint64_t)c->cy << 32) ^ ((uint64_t)c->cw << 16) ^
                   (uint64_t)c->ch ^ (uint64_t)llround(c->factor * 1e9);
    image *t = &c->tmpl;
    const size_t n = (size_t)t->w * (size_t)t->h;
    if (template_change == CHANGE_CONTRAST) {
        const double a = rng_range(&rng, 0.6, 0.8), b = rng_range(&rng, 20, 40);
        for (size_t i = 0; i < n; ++i) t->px[i] = clamp_gray(a * t->px[i] + b);
    } else if (template_change == CHANGE_GAMMA) {
        const double g = rng_next(&rng) & 1 ? 1.6 : 0.6;
        for (size_t i = 0; i < n; ++i) t->px[i] = clamp_gray(255 * pow(t->px[i] / 255.0, g));
    } else if (template_change == CHANGE_NOISE) {
        for (size_t i = 0; i < n; ++i) { /* Box-Muller */
            const double u = 1 - rng_unit(&rng), v = rng_unit(&rng);
            t->px[i] = clamp_gray(t->px[i] + 8 * sqrt(-2 * log(u)) * cos(6.283185307179586 * v));
        }
    } else {
        uint8_t *tmp = malloc(n);
        if (tmp == NULL) {
            fprintf(stderr, "bench_user: out of memory\n");
            exit(1);
        }
        blur_pass(t->px, tmp, t->w, t->h, 1);
        blur_pass(tmp, t->px, t->w, t->h, 0);
        free(tmp);
    }
}

/* A crop wlo..whi px wide and hlo..hhi px high inside the scene, resized by
 * f in [flo, fhi]; f exactly 1 (flo == fhi == 1): the crop's pixels as
 * they are. */
static void sized_case(bench_case *c, uint64_t *rng, const image *scene, int wlo, int whi,
                       int hlo, int hhi, double flo, double fhi, int with_stbir) {
    memset(c, 0, sizeof *c);
    c->scene = scene;
    c->image_name = scene->name;
    c->cw = rng_int(rng, wlo, whi);
    c->ch = rng_int(rng, hlo, hhi);
    c->cx = rng_int(rng, 0, scene->w - c->cw);
    c->cy = rng_int(rng, 0, scene->h - c->ch);
    c->factor = rng_range(rng, flo, fhi);
    int tw = (int)lround(c->cw * c->factor), th = (int)lround(c->ch * c->factor);
    if (tw < 1) tw = 1;
    if (th < 1) th = 1;
    if (c->factor == 1.0) crop_copy(scene, c->cx, c->cy, c->cw, c->ch, &c->tmpl);
    else if (with_stbir) crop_stbir(scene, c->cx, c->cy, c->cw, c->ch, tw, th, &c->tmpl);
    else crop_evoreg(scene, c->cx, c->cy, c->cw, c->ch, tw, th, &c->tmpl);
    change_template(c);
}

/* A crop of (lo..hi) px a side inside the scene, resized by f in [flo, fhi]. */
static void random_case(bench_case *c, uint64_t *rng, const image *scene, int lo, int hi,
                        double flo, double fhi, int with_stbir) {
    sized_case(c, rng, scene, lo, hi < scene->w ? hi : scene->w, lo, hi < scene->h ? hi : scene->h,
               flo, fhi, with_stbir);
}

static void run_and_push(const options *o, rowset *s, bench_case *c, FILE *csv) {
    record r;
    run_case(o, s->label, c, &r, csv);
    rowset_push(s, &r);
    image_free(&c->tmpl);
}

/* A group whose cases are cut from several scenes: its rowset and one per
 * scene (labelled by the image's name, and its size where two scenes of the
 * group share a name). */
typedef struct per_image {
    const char *name;
    const image *const *scene;
    size_t nscenes;
    rowset all, *per;
    double t0;
    int turned; /* the rotated groups: --check-misses evaluates the truth */
} per_image;

static void per_image_init(per_image *g, const char *name, const image *const *scene,
                           size_t nscenes) {
    g->name = name;
    g->scene = scene;
    g->nscenes = nscenes;
    g->turned = 0;
    rowset_init(&g->all, name);
    g->per = xmalloc(nscenes * sizeof *g->per);
    for (size_t k = 0; k < nscenes; ++k) {
        int shared = 0;
        for (size_t j = 0; j < nscenes; ++j)
            shared |= j != k && strcmp(scene[j]->name, scene[k]->name) == 0;
        char label[48];
        if (shared)
            snprintf(label, sizeof label, "  %s %s %dx%d", name, scene[k]->name, scene[k]->w,
                     scene[k]->h);
        else
            snprintf(label, sizeof label, "  %s %s", name, scene[k]->name);
        rowset_init(&g->per[k], label);
    }
    g->t0 = now_s();
}

/* Register a case of scene k (exhaustive check allowed) and free its template. */
static void per_image_run(const options *o, per_image *g, size_t k, bench_case *c, FILE *csv) {
    c->exhaustive_check = 1;
    record r;
    run_case(o, g->name, c, &r, csv);
    rowset_push(&g->all, &r);
    rowset_push(&g->per[k], &r);
    image_free(&c->tmpl);
}

/* The group's tables (after its "== ..." line), then free it. */
static void per_image_report(const options *o, per_image *g) {
    print_header();
    print_row(&g->all);
    for (size_t k = 0; k < g->nscenes; ++k) print_row(&g->per[k]);
    print_errors(&g->all, 1);
    const int check = g->turned ? CHECK_TRUTH : CHECK_EXHAUSTIVE;
    print_misses(o, g->name, &g->all, 1, check);
    print_thresholds(g->name, &g->all, 1);
    print_kinds(o, g->name, g->scene, g->per, g->nscenes, &g->all, check);
    rowset_free(&g->all);
    for (size_t k = 0; k < g->nscenes; ++k) rowset_free(&g->per[k]);
    free(g->per);
}

/* n crops of lo..hi px a side of the scenes in turn, resized by [0.6, 3.0]
 * with stb_image_resize and registered with the defaults: the user's case,
 * at some scene size or on some kind of image ("what" says which). */
static void group_crops(const options *o, const char *name, const image *const *scene,
                        size_t nscenes, long n, int lo, int hi, uint64_t salt, const char *what,
                        FILE *csv) {
    uint64_t rng = o->seed ^ salt;
    per_image g;
    per_image_init(&g, name, scene, nscenes);
    for (long i = 0; i < n; ++i) {
        bench_case c;
        const size_t k = (size_t)i % nscenes;
        random_case(&c, &rng, scene[k], lo, hi, 0.6, 3.0, 1);
        per_image_run(o, &g, k, &c, csv);
    }
    printf("\n== %s: %ld crops %d..%d px a side of %s, resized by [0.6, 3.0] with "
           "stb_image_resize; config defaults (%.1f s in all, %.1f s of it in evoreg_register)\n",
           name, n, lo, hi, what, now_s() - g.t0, registering_s(&g.all, 1));
    per_image_report(o, &g);
}

static void group_user(const options *o, const scenes *sc, FILE *csv) {
    const image *const scene[4] = {&sc->base[0], &sc->base[1], &sc->base[2], &sc->base[3]};
    group_crops(o, "user", scene, 4, o->cases > 0 ? o->cases : 240, 24, 120,
                0x75736572ull /* "user" */, "the four 256x256 images", csv);
}

static void group_paper(const options *o, const scenes *sc, FILE *csv) {
    const long seeds = o->cases > 0 ? o->cases : 50;
    rowset sets[4];
    const double t0 = now_s();
    for (int b = 0; b < 2; ++b)
        for (int k = 0; k < 2; ++k) {
            rowset *s = &sets[2 * b + k];
            char label[48];
            snprintf(label, sizeof label, "paper %s%s", kNames[k], b ? " bounds" : "");
            rowset_init(s, label);
            for (long seed = 1; seed <= seeds; ++seed) {
                bench_case c;
                memset(&c, 0, sizeof c);
                c.scene = &sc->base[k];
                c.image_name = kNames[k];
                c.cx = 109, c.cy = 117, c.cw = 85, c.ch = 69;
                c.factor = 2.0;
                crop_evoreg(c.scene, 109, 117, 85, 69, 170, 138, &c.tmpl);
                c.paper_bounds = b;
                c.set_seed = 1;
                c.seed = (uint64_t)seed;
                run_and_push(o, s, &c, csv);
            }
        }
    const double elapsed = now_s() - t0;
    printf("\n== paper: 85x69 at (109, 117) upscaled 2.0 (evoreg_resample) to 170x138, truth "
           "(109, 117, 0.5); seeds 1..%ld; defaults, and bounds x, y in [0, 255], s in [0.2, 1.5] "
           "(%.1f s in all, %.1f s of it in evoreg_register)\n",
           seeds, elapsed, registering_s(sets, 4));
    print_header();
    for (int k = 0; k < 4; ++k) print_row(&sets[k]);
    print_errors(sets, 4);
    print_misses(o, "paper", sets, 4, CHECK_NONE);
    print_thresholds("paper, all four rows", sets, 4);
    for (int k = 0; k < 4; ++k) rowset_free(&sets[k]);
}

static void group_paper_bounds(const options *o, const scenes *sc, FILE *csv) {
    const long n = o->cases > 0 ? o->cases : 100;
    uint64_t rng = o->seed ^ 0x7061706572ull; /* "paper" */
    rowset s;
    rowset_init(&s, "paper-bounds");
    const double t0 = now_s();
    for (long i = 0; i < n; ++i) {
        bench_case c;
        random_case(&c, &rng, &sc->base[i % 2], 40, 110, 1.2, 3.0, 0);
        c.paper_bounds = 1;
        run_and_push(o, &s, &c, csv);
    }
    const double elapsed = now_s() - t0;
    printf("\n== paper-bounds: %ld crops 40..110 px a side upscaled by [1.2, 3.0] "
           "(evoreg_resample), astronaut and camera alternately; bounds x, y in [0, 255], s in "
           "[0.2, 1.5] (%.1f s in all, %.1f s of it in evoreg_register)\n",
           n, elapsed, registering_s(&s, 1));
    print_header();
    print_row(&s);
    print_errors(&s, 1);
    print_misses(o, "paper-bounds", &s, 1, CHECK_NONE);
    print_thresholds("paper-bounds", &s, 1);
    rowset_free(&s);
}

/* The four 256x256 images tiled 2x2 (astronaut camera / coins text), resized. */
static void make_big_scenes(scenes *sc) {
    const int w = sc->base[0].w, h = sc->base[0].h;
    for (int k = 1; k < 4; ++k)
        if (sc->base[k].w != w || sc->base[k].h != h) {
            fprintf(stderr, "bench_user: the four images must have one size to be tiled\n");
            exit(2);
        }
    image tile;
    image_alloc(&tile, 2 * w, 2 * h, "tile");
    for (int k = 0; k < 4; ++k)
        for (int y = 0; y < h; ++y)
            memcpy(tile.px + (size_t)(y + (k / 2) * h) * (size_t)tile.w + (size_t)((k % 2) * w),
                   sc->base[k].px + (size_t)y * (size_t)w, (size_t)w);
    static const int sizes[2][2] = {{1024, 1024}, {1920, 1080}};
    for (int b = 0; b < 2; ++b) {
        char name[32];
        snprintf(name, sizeof name, "tile%dx%d", sizes[b][0], sizes[b][1]);
        image_alloc(&sc->big[b], sizes[b][0], sizes[b][1], name);
        if (!stbir_resize_uint8(tile.px, tile.w, tile.h, tile.w, sc->big[b].px, sc->big[b].w,
                                sc->big[b].h, sc->big[b].w, 1)) {
            fprintf(stderr, "bench_user: stbir_resize_uint8 failed\n");
            exit(2);
        }
    }
    image_free(&tile);
    sc->have_big = 1;
}

static void group_sizes(const options *o, scenes *sc, FILE *csv) {
    const long n = o->cases > 0 ? o->cases : 40;
    if (!sc->have_big) make_big_scenes(sc);
    rowset sets[3];
    const char *labels[3] = {"sizes 256x256", "sizes 1024x1024", "sizes 1920x1080"};
    double elapsed[3];
    for (int b = 0; b < 3; ++b) {
        uint64_t rng = o->seed ^ (0x73697a6573ull + (uint64_t)b); /* "sizes" */
        rowset_init(&sets[b], labels[b]);
        const double t0 = now_s();
        for (long i = 0; i < n; ++i) {
            bench_case c;
            const image *scene = b == 0 ? &sc->base[i % 4] : &sc->big[b - 1];
            random_case(&c, &rng, scene, 24, 200, 0.6, 3.0, 1);
            run_and_push(o, &sets[b], &c, csv);
        }
        elapsed[b] = now_s() - t0;
    }
    printf("\n== sizes: crops 24..200 px a side resized by [0.6, 3.0] (stb_image_resize); scenes: "
           "the four 256x256 images, and the four tiled 2x2 (512x512) resized with "
           "stb_image_resize to 1024x1024 and 1920x1080; %ld cases each (%.1f, %.1f, %.1f s in all; %.1f, %.1f, %.1f s of it "
           "in evoreg_register)\n",
           n, elapsed[0], elapsed[1], elapsed[2], registering_s(&sets[0], 1),
           registering_s(&sets[1], 1), registering_s(&sets[2], 1));
    print_header();
    for (int b = 0; b < 3; ++b) print_row(&sets[b]);
    print_errors(sets, 3);
    summary m[3];
    for (int b = 0; b < 3; ++b) m[b] = summarise(&sets[b]);
    printf("\n  %-11s %5s %8s %8s %8s %8s %11s %11s %10s %12s\n", "scene", "cases", "success",
           "med ms", "p95 ms", "med cpu", "med pixels", "time ratio", "cpu ratio", "pixel ratio");
    static const double pixels[3] = {256.0 * 256.0, 1024.0 * 1024.0, 1920.0 * 1080.0};
    static const char *names[3] = {"256x256", "1024x1024", "1920x1080"};
    for (int b = 0; b < 3; ++b)
        printf("  %-11s %5zu %7.1f%% %8.2f %8.2f %8.2f %11.3g %11.2f %10.2f %12.2f\n", names[b],
               m[b].n, pct(m[b].ok, m[b].n), m[b].med_ms, m[b].p95_ms, m[b].med_cpu, m[b].med_px,
               m[b].med_ms / m[0].med_ms, m[b].med_cpu / m[0].med_cpu, pixels[b] / pixels[0]);
    for (int b = 0; b < 3; ++b) {
        print_misses(o, labels[b], &sets[b], 1, CHECK_NONE);
        print_thresholds(labels[b], &sets[b], 1);
    }
    for (int b = 0; b < 3; ++b) rowset_free(&sets[b]);
}

/* QQVGA scenes: each image's middle 256x192 (4:3) resized to 160x120. */
static void make_small_scenes(const scenes *sc, image small[4]) {
    for (int k = 0; k < 4; ++k) {
        const image *b = &sc->base[k];
        const int w = b->w < 256 ? b->w : 256, h = b->h < 192 ? b->h : 192;
        const uint8_t *from = b->px + (size_t)((b->h - h) / 2) * (size_t)b->w + (size_t)((b->w - w) / 2);
        image_alloc(&small[k], 160, 120, kNames[k]);
        if (!stbir_resize_uint8(from, w, h, b->w, small[k].px, 160, 120, 160, 1)) {
            fprintf(stderr, "bench_user: stbir_resize_uint8 failed\n");
            exit(2);
        }
    }
}

static void group_small(const options *o, const scenes *sc, FILE *csv) {
    image small[4];
    make_small_scenes(sc, small);
    const image *const scene[4] = {&small[0], &small[1], &small[2], &small[3]};
    group_crops(o, "small", scene, 4, o->cases > 0 ? o->cases : 240, 12, 60,
                0x736d616c6cull /* "small" */,
                "the four images made QQVGA (middle 256x192 resized to 160x120)", csv);
    for (int k = 0; k < 4; ++k) image_free(&small[k]);
}

static void load_kinds(scenes *sc, const char *data) {
    if (sc->have_kinds) return;
    char dir[4096];
    for (int k = 0; k < N_KINDS; ++k) {
        snprintf(dir, sizeof dir, "%s/kinds/256", data);
        image_load(&sc->kind[k], dir, kKinds[k]);
        snprintf(dir, sizeof dir, "%s/kinds/native", data);
        image_load(&sc->native[k], dir, kKinds[k]);
    }
    sc->have_kinds = 1;
}

static void group_kinds(const options *o, scenes *sc, int native, FILE *csv) {
    load_kinds(sc, o->data);
    const image *scene[N_KINDS];
    for (int k = 0; k < N_KINDS; ++k) scene[k] = native ? &sc->native[k] : &sc->kind[k];
    const long per = o->cases > 0 ? o->cases : native ? 15 : 30;
    if (native)
        group_crops(o, "kinds-native", scene, N_KINDS, per * N_KINDS, 24, 200,
                    0x6e6174697665ull /* "native" */,
                    "the kinds of image at their own sizes (DATA/kinds/native)", csv);
    else
        group_crops(o, "kinds", scene, N_KINDS, per * N_KINDS, 24, 120,
                    0x6b696e6473ull /* "kinds" */, "the 256x256 kinds of image (DATA/kinds/256)",
                    csv);
}

/* Templates the size of the scene, 7 cases per image by default: case 0 the
 * whole scene as it is; then in turn the whole scene resized by [0.6, 3.0],
 * a crop of 90..100% of each side as it is, and such a crop resized. */
static void group_whole(const options *o, scenes *sc, FILE *csv) {
    load_kinds(sc, o->data);
    enum { N_WHOLE = 4 + 2 * N_KINDS };
    const image *scene[N_WHOLE];
    for (int k = 0; k < 4; ++k) scene[k] = &sc->base[k];
    for (int k = 0; k < N_KINDS; ++k) {
        scene[4 + k] = &sc->kind[k];
        scene[4 + N_KINDS + k] = &sc->native[k];
    }
    const long per = o->cases > 0 ? o->cases : 7;
    uint64_t rng = o->seed ^ 0x77686f6c65ull; /* "whole" */
    per_image g;
    per_image_init(&g, "whole", scene, N_WHOLE);
    for (long i = 0; i < per; ++i)
        for (size_t k = 0; k < N_WHOLE; ++k) {
            const image *im = scene[k];
            const int crop = i > 0 && i % 3 != 1, resized = i % 3 != 2;
            const int wlo = crop ? (int)ceil(0.9 * im->w) : im->w;
            const int hlo = crop ? (int)ceil(0.9 * im->h) : im->h;
            const double f = resized && i > 0 ? 0.6 : 1.0, fhi = resized && i > 0 ? 3.0 : 1.0;
            bench_case c;
            sized_case(&c, &rng, im, wlo, im->w, hlo, im->h, f, fhi, 1);
            per_image_run(o, &g, k, &c, csv);
        }
    printf("\n== whole: templates the size of the scene, %ld per image of the four, the 256x256 "
           "kinds and the native kinds: the whole scene as it is (the first), then in turn the "
           "whole scene resized by [0.6, 3.0], a crop of 90..100%% of each side as it is, and one "
           "resized (stb_image_resize); config defaults (%.1f s in all, %.1f s of it in "
           "evoreg_register)\n",
           per, now_s() - g.t0, registering_s(&g.all, 1));
    /* Case 0 of each image: the scene registered into itself. */
    size_t self = 0;
    for (size_t k = 0; k < N_WHOLE; ++k) {
        const record *r = &g.per[k].r[0];
        self += r->status == EVOREG_OK && r->x == 0 && r->y == 0 && r->fw == scene[k]->w &&
                r->fh == scene[k]->h && r->error == 0;
    }
    printf("  the scene as its own template (case 0): %zu of %d at (0, 0) with the scene's "
           "footprint and error 0\n",
           self, (int)N_WHOLE);
    per_image_report(o, &g);
}

/* ---- occlusion: a part of the template replaced, without and with its mask */

/* The occluder's draws come from the crop's own numbers (as --change's), so
 * that the crops are the user's and the kinds' groups' for the same seed. */
static uint64_t crop_hash(const bench_case *c, uint64_t salt) {
    uint64_t h = salt ^ ((uint64_t)c->cx << 48) ^ ((uint64_t)c->cy << 32) ^
                 ((uint64_t)c->cw << 16) ^ (uint64_t)c->ch ^ (uint64_t)llround(c->factor * 1e9);
    (void)rng_next(&h);
    return h;
}

/* Replace round(occlude_fraction * w * h) pixels of c's template (exactly
 * that many) with pixels of source: one rectangle of aspect 0.5..2 at a
 * random place, its first pixels in raster order (from its top or from its
 * bottom), the last row partial; its content a crop of source at a random
 * place, resized with stb_image_resize only where the rectangle is larger
 * than source. Writes the mask that counts the pixels not replaced (255;
 * 0 where replaced) and returns the pixels replaced. */
static size_t occlude_template(bench_case *c, const image *source, uint64_t *rng, image *mask) {
    image *t = &c->tmpl;
    const size_t n = (size_t)t->w * (size_t)t->h;
    long target = lround(occlude_fraction * (double)n);
    if (target < 1) target = 1;
    if ((size_t)target > n - 1) target = (long)n - 1; /* one pixel at least counts */
    image_alloc(mask, t->w, t->h, "mask");
    memset(mask->px, 255, n);
    if (target < 1) return 0;
    const double aspect = exp(rng_range(rng, log(0.5), log(2.0))); /* width / height */
    long rw = lround(sqrt((double)target * aspect));
    if (rw < 1) rw = 1;
    if (rw > t->w) rw = t->w;
    long rh = (target + rw - 1) / rw;
    if (rh > t->h) rh = t->h, rw = (target + rh - 1) / rh; /* rw <= w: target < w h */
    const int x0 = rng_int(rng, 0, t->w - (int)rw), y0 = rng_int(rng, 0, t->h - (int)rh);
    const int from_bottom = (int)(rng_next(rng) & 1);
    const int sw = rw < source->w ? (int)rw : source->w, sh = rh < source->h ? (int)rh : source->h;
    const int sx = rng_int(rng, 0, source->w - sw), sy = rng_int(rng, 0, source->h - sh);
    image patch;
    if (sw == rw && sh == rh) crop_copy(source, sx, sy, sw, sh, &patch);
    else crop_stbir(source, sx, sy, sw, sh, (int)rw, (int)rh, &patch);
    for (long p = 0; p < target; ++p) {
        const long row = from_bottom ? rh - 1 - p / rw : p / rw, col = p % rw;
        const size_t at = (size_t)(y0 + row) * (size_t)t->w + (size_t)(x0 + col);
        t->px[at] = patch.px[(size_t)row * (size_t)rw + (size_t)col];
        mask->px[at] = 0;
    }
    image_free(&patch);
    return (size_t)target;
}

/* The occlusion groups: group_crops()'s n crops (the same rng and salt: the
 * same crops), each occluded by another of the scenes and registered
 * without the mask (group "name") and with it ("name+mask"); the two
 * groups' tables, then the two side by side and the time ratio. */
static void group_occlusion(const options *o, const char *name, const image *const *scene,
                            size_t nscenes, long n, int lo, int hi, uint64_t salt,
                            const char *what, FILE *csv) {
    uint64_t rng = o->seed ^ salt;
    char masked_name[48];
    snprintf(masked_name, sizeof masked_name, "%s+mask", name);
    per_image g[2];
    per_image_init(&g[0], name, scene, nscenes);
    per_image_init(&g[1], masked_name, scene, nscenes);
    double *ratio = xmalloc((size_t)n * sizeof *ratio);
    size_t nratio = 0, replaced = 0, pixels = 0;
    double frac_lo = 1, frac_hi = 0;
    for (long i = 0; i < n; ++i) {
        bench_case c;
        const size_t k = (size_t)i % nscenes;
        random_case(&c, &rng, scene[k], lo, hi, 0.6, 3.0, 1);
        uint64_t orng = crop_hash(&c, o->seed ^ 0x6f63636c756465ull /* "occlude" */);
        const size_t from = (k + (size_t)rng_int(&orng, 1, (int)nscenes - 1)) % nscenes;
        image mask;
        const size_t r = occlude_template(&c, scene[from], &orng, &mask);
        const size_t np = (size_t)c.tmpl.w * (size_t)c.tmpl.h;
        replaced += r, pixels += np;
        const double f = (double)r / (double)np;
        if (f < frac_lo) frac_lo = f;
        if (f > frac_hi) frac_hi = f;
        record rec[2];
        for (int m = 0; m < 2; ++m) {
            c.mask = m ? &mask : NULL;
            c.exhaustive_check = !(m && o->skip_masked_check);
            run_case(o, g[m].name, &c, &rec[m], csv);
            rowset_push(&g[m].all, &rec[m]);
            rowset_push(&g[m].per[k], &rec[m]);
        }
        if (rec[0].status == EVOREG_OK && rec[1].status == EVOREG_OK && rec[0].ms > 0)
            ratio[nratio++] = rec[1].ms / rec[0].ms;
        image_free(&mask);
        image_free(&c.tmpl);
    }
    printf("\n== %s: %ld crops %d..%d px a side of %s, resized by [0.6, 3.0] with "
           "stb_image_resize (the crops of the group without occlusion), %.0f%% of each "
           "template's pixels (%.2f..%.2f%%, %zu of %zu in all) replaced by one rectangle from "
           "another image; registered without the mask (%s) and with the mask of the pixels not "
           "replaced (%s); config defaults otherwise (%.1f s in all, %.1f s of it in "
           "evoreg_register)\n",
           name, n, lo, hi, what, 100 * occlude_fraction, 100 * frac_lo, 100 * frac_hi, replaced,
           pixels, name, masked_name, now_s() - g[0].t0,
           registering_s(&g[0].all, 1) + registering_s(&g[1].all, 1));
    const summary m0 = summarise(&g[0].all), m1 = summarise(&g[1].all);
    /* per_image_report() frees the rowsets: what the side-by-side table needs first. */
    size_t below[2] = {0, 0};
    for (int m = 0; m < 2; ++m)
        for (size_t i = 0; i < g[m].all.n; ++i) below[m] += g[m].all.r[i].found_below_truth == 1;
    const char *label[2] = {"without the mask", "with the mask"};
    /* The masked runs' reports as without --check-misses when it skips them. */
    options checked[2] = {*o, *o};
    if (o->skip_masked_check) checked[1].check_misses = 0;
    for (int m = 0; m < 2; ++m) {
        printf("\n-- %s, %s%s\n", g[m].name, label[m],
               o->check_misses && !checked[m].check_misses
                   ? " (--skip-masked-check: no exhaustive check on its failures)"
                   : "");
        per_image_report(&checked[m], &g[m]);
    }
    printf("\n  %s, without and with the mask: found = success; below truth: wrong poses whose "
           "error is below the truth's (the objective prefers them: objective misses without "
           "the exhaustive); objective / search misses by the exhaustive with the run's "
           "objective and mask%s; times of evoreg_register() in ms\n",
           name, o->check_misses ? "" : " (--check-misses to count them)");
    printf("  %-22s %5s %5s %7s %6s %6s %6s %8s %8s %8s %8s %8s %8s\n", "run", "cases", "found",
           "found%", "below", "obj", "search", "wrong", "right", "wall med", "wall p95",
           "cpu med", "cpu p95");
    printf("  %-22s %5s %5s %7s %6s %6s %6s %8s %8s\n", "", "", "", "", "truth", "miss", "miss",
           "reliable", "rejected");
    for (int m = 0; m < 2; ++m) {
        const summary *s = m ? &m1 : &m0;
        char obj[16] = "-", search[16] = "-";
        if (checked[m].check_misses) {
            snprintf(obj, sizeof obj, "%zu", s->objective_misses);
            snprintf(search, sizeof search, "%zu", s->search_misses);
        }
        printf("  %-22s %5zu %5zu %6.1f%% %6zu %6s %6s %8zu %8zu %8.2f %8.2f %8.2f %8.2f\n",
               m ? masked_name : name, s->n, s->ok, pct(s->ok, s->n), below[m], obj, search, s->wrong_reliable,
               s->right_rejected, s->med_ms, s->p95_ms, s->med_cpu, s->p95_cpu);
    }
    printf("  time with the mask / without: medians %.2f (wall), %.2f (cpu); per case: median "
           "%.2f, p95 %.2f of %zu\n",
           m1.med_ms / m0.med_ms, m1.med_cpu / m0.med_cpu, percentile(ratio, nratio, 0.5),
           percentile(ratio, nratio, 0.95), nratio);
    free(ratio);
}

static void group_occlusion_user(const options *o, const scenes *sc, FILE *csv) {
    const image *const scene[4] = {&sc->base[0], &sc->base[1], &sc->base[2], &sc->base[3]};
    group_occlusion(o, "occlusion", scene, 4, o->cases > 0 ? o->cases : 240, 24, 120,
                    0x75736572ull /* "user": the user group's crops */, "the four 256x256 images",
                    csv);
}

static void group_occlusion_kinds(const options *o, scenes *sc, FILE *csv) {
    load_kinds(sc, o->data);
    const image *scene[N_KINDS];
    for (int k = 0; k < N_KINDS; ++k) scene[k] = &sc->kind[k];
    const long per = o->cases > 0 ? o->cases : 30;
    group_occlusion(o, "occlusion-kinds", scene, N_KINDS, per * N_KINDS, 24, 120,
                    0x6b696e6473ull /* "kinds": the kinds group's crops */,
                    "the 256x256 kinds of image (DATA/kinds/256)", csv);
}

/* ---- rotated: templates turned by an angle -------------------------------- */

/* Keys' cubic convolution weight (a = -1/2, Catmull-Rom) at distance d. */
static double keys_weight(double d) {
    d = fabs(d);
    if (d < 1) return (1.5 * d - 2.5) * d * d + 1;
    if (d < 2) return ((-0.5 * d + 2.5) * d - 4) * d + 2;
    return 0;
}

/* The template's bicubic sample at continuous point (tx, ty), its taps
 * clamped to the template. */
static double bicubic_at(const image *im, double tx, double ty) {
    const double x = tx - 0.5, y = ty - 0.5;
    const int ix = (int)floor(x), iy = (int)floor(y);
    double sum = 0;
    for (int j = -1; j <= 2; ++j) {
        int yy = iy + j;
        yy = yy < 0 ? 0 : (yy >= im->h ? im->h - 1 : yy);
        double row = 0;
        for (int i = -1; i <= 2; ++i) {
            int xx = ix + i;
            xx = xx < 0 ? 0 : (xx >= im->w ? im->w - 1 : xx);
            row += keys_weight(x - (ix + i)) * im->px[(size_t)yy * (size_t)im->w + (size_t)xx];
        }
        sum += keys_weight(y - (iy + j)) * row;
    }
    return sum;
}

/* Draws c's template into *out, a copy of its scene, turned by c->angle
 * about the true footprint's centre: each scene pixel whose centre lies in
 * the turned footprint gets the mean of 4x4 bicubic samples of the template
 * over the pixel (an area average, as a camera's; not the library's one
 * bilinear sample at the pixel's centre), the others keep the scene. The
 * case's scene becomes *out. */
static void draw_turned(bench_case *c, image *out) {
    image_alloc(out, c->scene->w, c->scene->h, c->scene->name);
    memcpy(out->px, c->scene->px, (size_t)out->w * (size_t)out->h);
    const turn t = turn_of(c->cx, c->cy, c->cw, c->ch, c->tmpl.w, c->tmpl.h, c->angle);
    int x0, x1, y0, y1;
    turn_box(&t, out->w, out->h, &x0, &x1, &y0, &y1);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            double tx, ty, sum = 0;
            if (!turn_point(&t, x + 0.5, y + 0.5, &tx, &ty)) continue;
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) {
                    (void)turn_point(&t, x + (i + 0.5) / 4, y + (j + 0.5) / 4, &tx, &ty);
                    sum += bicubic_at(&c->tmpl, tx, ty);
                }
            out->px[(size_t)y * (size_t)out->w + (size_t)x] = clamp_gray(sum / 16);
        }
    c->scene = out;
}

/* Moves c's true corner, where the crop was, inward by the least whole
 * pixels that keep its footprint turned by c->angle inside the scene (a
 * truth past the edge pays the penalty) and the corner at x, y >= 0 (the
 * default bounds); 1 if it had to move. */
static int place_turned(bench_case *c) {
    const turn t = turn_of(c->cx, c->cy, c->cw, c->ch, c->tmpl.w, c->tmpl.h, c->angle);
    double ex, ey;
    turn_extent(&t, &ex, &ey);
    /* 1e-9: a box that just fits, with the rounding of cos and sin. */
    int xlo = (int)ceil(ex - 0.5 * c->cw - 1e-9), ylo = (int)ceil(ey - 0.5 * c->ch - 1e-9);
    const int xhi = (int)floor(c->scene->w - ex - 0.5 * c->cw + 1e-9);
    const int yhi = (int)floor(c->scene->h - ey - 0.5 * c->ch + 1e-9);
    if (xlo < 0) xlo = 0;
    if (ylo < 0) ylo = 0;
    if (xlo > xhi || ylo > yhi) {
        fprintf(stderr, "bench_user: a %dx%d footprint turned by %.2f does not fit the scene\n",
                c->cw, c->ch, c->angle);
        exit(2);
    }
    const int x = c->cx < xlo ? xlo : (c->cx > xhi ? xhi : c->cx);
    const int y = c->cy < ylo ? ylo : (c->cy > yhi ? yhi : c->cy);
    c->moved_x = x - c->cx, c->moved_y = y - c->cy;
    c->cx = x, c->cy = y;
    return c->moved_x != 0 || c->moved_y != 0;
}

/* The rotated groups: group_crops()'s n crops (the same rng and salt: the
 * same crops and templates), each turned by an angle uniform in [lo, hi)
 * (from the crop's own numbers and --seed), drawn into its scene and
 * registered with the angles [lo, hi]; the tables of group_crops(), then
 * what the wrong poses got wrong. */
static void group_turned(const options *o, const char *name, const image *const *scene,
                         size_t nscenes, long n, int lo, int hi, uint64_t salt, double alo,
                         double ahi, const char *what, FILE *csv) {
    uint64_t rng = o->seed ^ salt;
    per_image g;
    per_image_init(&g, name, scene, nscenes);
    g.turned = 1;
    size_t moved = 0;
    int moved_most = 0;
    for (long i = 0; i < n; ++i) {
        bench_case c;
        const size_t k = (size_t)i % nscenes;
        random_case(&c, &rng, scene[k], lo, hi, 0.6, 3.0, 1);
        uint64_t arng = crop_hash(&c, o->seed ^ 0x726f74617465ull /* "rotate" */);
        c.turned = 1;
        c.angle = rng_range(&arng, alo, ahi);
        c.angle_lo = alo, c.angle_hi = ahi;
        moved += (size_t)place_turned(&c);
        const int by = abs(c.moved_x) > abs(c.moved_y) ? abs(c.moved_x) : abs(c.moved_y);
        if (by > moved_most) moved_most = by;
        image placed;
        draw_turned(&c, &placed);
        per_image_run(o, &g, k, &c, csv);
        image_free(&placed);
    }
    printf("\n== %s: %ld crops %d..%d px a side of %s, resized by [0.6, 3.0] with "
           "stb_image_resize (the crops of the group without rotation), each turned by an angle "
           "uniform in [%g, %g) about the true footprint's centre and drawn into the scene (4x4 "
           "supersampled bicubic; the scene kept outside the turned footprint), %zu moved "
           "inward (by %d px at most) to keep it in the scene; cfg angles [%g, %g]%s (%.1f s in "
           "all, %.1f s of it in evoreg_register)\n",
           name, n, lo, hi, what, alo, ahi, moved, moved_most,
           o->angles_set ? o->angle_min : alo, o->angles_set ? o->angle_max : ahi,
           o->angles_set ? " (--angles)" : "", now_s() - g.t0, registering_s(&g.all, 1));
    /* What the wrong poses got wrong, and the result's centre against its
     * definition, before per_image_report() frees the rowsets. */
    size_t off[OFF_ANGLE + 1] = {0}, quarter = 0, half = 0, results = 0, agree = 0, nfound = 0;
    double *found_off = xmalloc((g.all.n + 1) * sizeof *found_off);
    for (size_t i = 0; i < g.all.n; ++i) {
        const record *r = &g.all.r[i];
        if (r->status != EVOREG_OK) continue;
        ++results;
        agree += r->centre_x == r->x + 0.5 * r->fw && r->centre_y == r->y + 0.5 * r->fh;
        if (r->ok) found_off[nfound++] = r->angle_off;
        if (r->ok) continue;
        /* The first of centre, footprint, angle that is off. */
        const int what_off = r->off & OFF_CENTRE ? OFF_CENTRE : r->off & OFF_SIZE ? OFF_SIZE : OFF_ANGLE;
        ++off[what_off];
        if (what_off == OFF_ANGLE) quarter += fabs(r->angle_off - 90) <= 1, half += r->angle_off >= 179;
    }
    printf("  wrong poses: %zu with the centre off (more than 1 px), %zu with the centre right and "
           "the footprint off, %zu with the angle alone off (%zu by a half turn, %zu by a quarter, "
           "within 1 degree: a symmetry of the template)\n",
           off[OFF_CENTRE], off[OFF_SIZE], off[OFF_ANGLE], half, quarter);
    printf("  angle error of the poses found: median %.3f, p95 %.3f degrees; result.centre_x, "
           "centre_y equal (x + fw/2, y + fh/2) in %zu of %zu results\n",
           percentile(found_off, nfound, 0.5), percentile(found_off, nfound, 0.95), agree, results);
    if (agree != results)
        printf("  WARNING: the result's centre does not look filled in as documented\n");
    free(found_off);
    per_image_report(o, &g);
}

/* rotated and rotated-small on the user group's crops, rotated-kinds on
 * the kinds group's (their salts: the same crops). */
static void group_rotated(const options *o, scenes *sc, unsigned which, FILE *csv) {
    const int kinds = which == G_ROTATED_KINDS;
    const size_t nscenes = kinds ? N_KINDS : 4;
    const image *scene[N_KINDS];
    if (kinds) load_kinds(sc, o->data);
    for (size_t k = 0; k < nscenes; ++k) scene[k] = kinds ? &sc->kind[k] : &sc->base[k];
    const long n = kinds ? (o->cases > 0 ? o->cases : 30) * N_KINDS : o->cases > 0 ? o->cases : 240;
    const double a = which == G_ROTATED_SMALL ? 10 : 180;
    group_turned(o, kinds ? "rotated-kinds" : a < 180 ? "rotated-small" : "rotated", scene, nscenes,
                 n, 24, 120, kinds ? 0x6b696e6473ull /* "kinds" */ : 0x75736572ull /* "user" */,
                 -a, a, kinds ? "the 256x256 kinds of image (DATA/kinds/256)" : "the four 256x256 images",
                 csv);
}

/* ---- Main ---------------------------------------------------------------- */

/* ---- instances: every copy of an object (evoreg_register_all) ------------ */

/* Whether rectangles [x, x + w) x [y, y + h), grown by 4 px, meet. */
static int rects_near(int ax, int ay, int aw, int ah, int bx, int by, int bw, int bh) {
    return ax < bx + bw + 4 && bx < ax + aw + 4 && ay < by + bh + 4 && by < ay + ah + 4;
}

enum { MAX_COPIES = 5 };

/* Whether a match is copy (x, y, w, h) within the success tolerance. */
static int on_copy(const evoreg_result *m, int x, int y, int w, int h) {
    return abs(m->pose.x - x) <= 1 && abs(m->pose.y - y) <= 1 && abs(m->fw - w) <= 1 &&
           abs(m->fh - h) <= 1;
}

/* What became of a missed copy: a match whose footprint lies inside it
 * (its centre in the copy, smaller on both sides: a part of the copy), one
 * that overlaps it otherwise, or none on it. */
enum miss_kind { MISS_INSIDE, MISS_OVERLAP, MISS_NONE, MISS_KINDS };
static const char *const kMissNames[MISS_KINDS] = {"a smaller match inside it",
                                                   "a match overlapping it", "no match on it"};

static enum miss_kind miss_of(const evoreg_result *res, uint32_t count, int x, int y, int w, int h,
                              uint32_t *which) {
    enum miss_kind kind = MISS_NONE;
    for (uint32_t m = 0; m < count; ++m) {
        const int cx2 = 2 * res[m].pose.x + res[m].fw, cy2 = 2 * res[m].pose.y + res[m].fh;
        const int inside = cx2 > 2 * x && cx2 < 2 * (x + w) && cy2 > 2 * y && cy2 < 2 * (y + h) &&
                           res[m].fw <= w && res[m].fh <= h;
        const int overlaps = res[m].pose.x < x + w && x < res[m].pose.x + res[m].fw &&
                             res[m].pose.y < y + h && y < res[m].pose.y + res[m].fh;
        if (inside) {
            *which = m;
            return MISS_INSIDE;
        }
        if (overlaps && kind == MISS_NONE) kind = MISS_OVERLAP, *which = m;
    }
    return kind;
}

/* n cases: a crop of 24..48 px a side of one image (the template, as cut,
 * or as --change makes it) pasted 2..5 times into another, each copy
 * resized with stb_image_resize to g * u of the crop, g in [0.7, 1.0] and u
 * in [1, 1.5] a copy (so the copies are 0.67..1.5 of each other), 4 px
 * apart at least; evoreg_register_all with capacity K = the copies pasted
 * (the pyramid carrying at least K). All found: each copy within 1 px of
 * corner and footprint of one of the K matches. */
static void group_instances(const options *o, const scenes *sc) {
    const long n = o->cases > 0 ? o->cases : 120;
    uint64_t rng = o->seed ^ 0x696e7374ull; /* "inst" */
    long all_found[MAX_COPIES + 1] = {0}, cases[MAX_COPIES + 1] = {0};
    long copies_found = 0, copies_pasted = 0, errors = 0, first_reliable = 0;
    long misses[MISS_KINDS] = {0};
    double *ms = xmalloc((size_t)n * sizeof *ms);
    const double t0 = now_s();
    for (long i = 0; i < n; ++i) {
        const int from = rng_int(&rng, 0, 3), into = (from + rng_int(&rng, 1, 3)) % 4;
        const image *obj = &sc->base[from];
        image scene;
        image_alloc(&scene, sc->base[into].w, sc->base[into].h, sc->base[into].name);
        memcpy(scene.px, sc->base[into].px, (size_t)scene.w * (size_t)scene.h);
        bench_case c;
        memset(&c, 0, sizeof c);
        c.scene = &scene;
        c.cw = rng_int(&rng, 24, 48), c.ch = rng_int(&rng, 24, 48);
        c.cx = rng_int(&rng, 0, obj->w - c.cw), c.cy = rng_int(&rng, 0, obj->h - c.ch);
        c.factor = 1.0;
        crop_copy(obj, c.cx, c.cy, c.cw, c.ch, &c.tmpl);
        change_template(&c);
        const int k_copies = rng_int(&rng, 2, MAX_COPIES);
        const double g = rng_range(&rng, 0.7, 1.0);
        int x[MAX_COPIES], y[MAX_COPIES], w[MAX_COPIES], h[MAX_COPIES];
        double scale[MAX_COPIES];
        for (int k = 0; k < k_copies; ++k) {
            const double f = g * rng_range(&rng, 1.0, 1.5);
            scale[k] = f;
            w[k] = (int)lround(c.cw * f), h[k] = (int)lround(c.ch * f);
            for (int tries = 0;; ++tries) {
                x[k] = rng_int(&rng, 0, scene.w - w[k]), y[k] = rng_int(&rng, 0, scene.h - h[k]);
                int clear = 1;
                for (int j = 0; j < k && clear; ++j)
                    clear = !rects_near(x[k], y[k], w[k], h[k], x[j], y[j], w[j], h[j]);
                if (clear) break;
                if (tries == 10000) {
                    fprintf(stderr, "bench_user: no room for copy %d\n", k);
                    exit(1);
                }
            }
            image copy;
            crop_stbir(obj, c.cx, c.cy, c.cw, c.ch, w[k], h[k], &copy);
            for (int j = 0; j < h[k]; ++j)
                memcpy(scene.px + (size_t)(y[k] + j) * (size_t)scene.w + (size_t)x[k],
                       copy.px + (size_t)j * (size_t)w[k], (size_t)w[k]);
            image_free(&copy);
        }
        evoreg_config cfg;
        evoreg_result res[MAX_COPIES];
        uint32_t count = 0;
        const evoreg_image sv = view_of(&scene), tv = view_of(&c.tmpl);
        size_t need = 0;
        evoreg_status st = make_config(o, &c, &cfg);
        if (st == EVOREG_OK && o->candidates == 0 && cfg.pyramid.candidates < (uint32_t)k_copies)
            cfg.pyramid.candidates = (uint32_t)k_copies;
        if (st == EVOREG_OK) st = evoreg_workspace_size(&cfg, sv.width, sv.height, tv.width, tv.height, &need);
        ms[i] = NAN;
        if (st == EVOREG_OK) {
            void *ws = xmalloc(need);
            const double t = now_s();
            st = evoreg_register_all(&sv, &tv, &cfg, ws, need, res, (uint32_t)k_copies, &count);
            ms[i] = 1e3 * (now_s() - t);
            free(ws);
        }
        int found = 0, hit[MAX_COPIES] = {0};
        for (int k = 0; k < k_copies && st == EVOREG_OK; ++k) {
            for (uint32_t m = 0; m < count && !hit[k]; ++m) hit[k] = on_copy(&res[m], x[k], y[k], w[k], h[k]);
            found += hit[k];
        }
        errors += st != EVOREG_OK;
        first_reliable += st == EVOREG_OK && count > 0 && res[0].reliable;
        cases[k_copies]++, all_found[k_copies] += found == k_copies;
        copies_found += found, copies_pasted += k_copies;
        if (o->verbose)
            printf("  case %ld: %s %dx%d at (%d, %d) into %s, %d copies, %d found, %u matches, "
                   "%.1f ms\n", i, obj->name, c.cw, c.ch, c.cx, c.cy, scene.name, k_copies, found,
                   count, ms[i]);
        if (o->verbose) {
            printf("    copies:");
            for (int k = 0; k < k_copies; ++k) printf(" (%d, %d) %dx%d", x[k], y[k], w[k], h[k]);
            printf("\n");
        }
        /* Each missed copy: the objective at it (one evoreg_evaluate at
         * its pose), and the match on it, if any. */
        for (int k = 0; k < k_copies && st == EVOREG_OK && found < k_copies; ++k) {
            if (hit[k]) continue;
            uint32_t which = 0;
            const enum miss_kind kind = miss_of(res, count, x[k], y[k], w[k], h[k], &which);
            misses[kind]++;
            if (!o->verbose) continue;
            evoreg_evaluation ev;
            const evoreg_pose pose = {x[k], y[k], (evoreg_real)scale[k]};
            void *ws = xmalloc(need);
            const evoreg_status es = evoreg_evaluate(&sv, &tv, &cfg, pose, ws, need, &ev);
            free(ws);
            printf("    missed copy %d at (%d, %d) %dx%d, error there %s%g", k, x[k], y[k], w[k], h[k],
                   es == EVOREG_OK ? "" : "(not evaluated) ",
                   es == EVOREG_OK ? EVOREG_ERROR_TO_DOUBLE(ev.error) : 0.0);
            if (es == EVOREG_OK && (ev.fw != w[k] || ev.fh != h[k])) printf(" (as %dx%d)", ev.fw, ev.fh);
            printf(": %s", kMissNames[kind]);
            if (kind != MISS_NONE)
                printf(" (match %u: (%d, %d) %dx%d, error %g, score %.4f)", which, res[which].pose.x,
                       res[which].pose.y, res[which].fw, res[which].fh,
                       EVOREG_ERROR_TO_DOUBLE(res[which].error), EVOREG_REAL_TO_DOUBLE(res[which].score));
            printf("\n");
        }
        image_free(&c.tmpl);
        image_free(&scene);
    }
    long total_all = 0;
    for (int k = 2; k <= MAX_COPIES; ++k) total_all += all_found[k];
    printf("\n== instances: %ld scenes, a crop of 24..48 px a side of one of the four images "
           "pasted 2..5 times into another, each copy resized with stb_image_resize to "
           "[0.7, 1.5] of the crop (0.67..1.5 of each other); evoreg_register_all with K = the "
           "copies pasted (%.1f s in all)\n", n, now_s() - t0);
    printf("  all copies in the top K: %ld of %ld (%.1f%%); copies found %ld of %ld (%.1f%%); "
           "err %ld; first match reliable %ld\n", total_all, n, pct((size_t)total_all, (size_t)n),
           copies_found, copies_pasted, pct((size_t)copies_found, (size_t)copies_pasted), errors,
           first_reliable);
    for (int k = 2; k <= MAX_COPIES; ++k)
        printf("  K = %d: all found %ld of %ld (%.1f%%)\n", k, all_found[k], cases[k],
               pct((size_t)all_found[k], (size_t)cases[k]));
    printf("  copies missed: %ld with %s, %ld with %s, %ld with %s (-v: each)\n", misses[MISS_INSIDE],
           kMissNames[MISS_INSIDE], misses[MISS_OVERLAP], kMissNames[MISS_OVERLAP], misses[MISS_NONE],
           kMissNames[MISS_NONE]);
    printf("  time per call: median %.2f ms, p95 %.2f ms\n", percentile(ms, (size_t)n, 0.5),
           percentile(ms, (size_t)n, 0.95));
    free(ms);
}

/* ---- A real second picture: rectified stereo pairs ------------------------ */

enum { N_STEREO = 2 };
static const char *const kStereo[N_STEREO] = {"teddy", "cones"};

typedef struct stereo_pair {
    image left, right;           /* the two views; the right one is the scene */
    image disp_left, disp_right; /* true disparities, quarter pixels, 0 unknown */
} stereo_pair;

static uint8_t pixel_at(const image *im, int x, int y) {
    return im->px[(size_t)y * (size_t)im->w + (size_t)x];
}

/* Whether the crop (x, y, w, h) of the left view lies on one surface facing
 * the cameras, seen in both views: every pixel's disparity known, the right
 * view's disparity at the same point within a pixel of it (not occluded
 * there), and all of them within one pixel of each other (--stereo-spread),
 * so that the whole crop moves by the same whole pixel give or take half of
 * one. Then
 * *shift is the mean disparity rounded and the moved crop is in the scene. */
static int stereo_surface(const stereo_pair *p, int x, int y, int w, int h, int *shift) {
    int lo = 255, hi = 0;
    double sum = 0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const int d = pixel_at(&p->disp_left, x + i, y + j);
            const int xr = x + i - (d + 2) / 4;
            if (d == 0 || xr < 0) return 0;
            const int dr = pixel_at(&p->disp_right, xr, y + j);
            if (dr == 0 || abs(dr - d) > 4) return 0;
            lo = d < lo ? d : lo;
            hi = d > hi ? d : hi;
            sum += d;
        }
    if (hi - lo > (int)lround(4 * stereo_spread)) return 0;
    *shift = (int)lround(sum / (4.0 * w * h));
    return x - *shift >= 0;
}

/* A crop of the left view lo..hi px a side on one surface (stereo_surface),
 * resized by [0.6, 3.0] with stb_image_resize: its size drawn first, then
 * up to 400 places for it; a size with none is drawn again. 0 if no crop
 * of any size was found in 1000 sizes. */
static int stereo_case(bench_case *c, uint64_t *rng, const stereo_pair *p, int lo, int hi) {
    for (int sizes = 0; sizes < 1000; ++sizes) {
        const int w = rng_int(rng, lo, hi), h = rng_int(rng, lo, hi);
        for (int tries = 0; tries < 400; ++tries) {
            const int x = rng_int(rng, 0, p->left.w - w), y = rng_int(rng, 0, p->left.h - h);
            int shift = 0;
            if (!stereo_surface(p, x, y, w, h, &shift)) continue;
            memset(c, 0, sizeof *c);
            c->scene = &p->right;
            c->image_name = p->right.name;
            c->cx = x - shift, c->cy = y, c->cw = w, c->ch = h;
            c->factor = rng_range(rng, 0.6, 3.0);
            int tw = (int)lround(w * c->factor), th = (int)lround(h * c->factor);
            crop_stbir(&p->left, x, y, w, h, tw < 1 ? 1 : tw, th < 1 ? 1 : th, &c->tmpl);
            change_template(c);
            return 1;
        }
    }
    return 0;
}

static void stereo_load(stereo_pair *p, const char *data, const char *name) {
    char dir[4096], file[64];
    snprintf(dir, sizeof dir, "%s/stereo", data);
    snprintf(file, sizeof file, "%s-left", name);
    image_load(&p->left, dir, file);
    snprintf(file, sizeof file, "%s-right", name);
    image_load(&p->right, dir, file);
    snprintf(file, sizeof file, "%s-disp-left", name);
    image_load(&p->disp_left, dir, file);
    snprintf(file, sizeof file, "%s-disp-right", name);
    image_load(&p->disp_right, dir, file);
    snprintf(p->right.name, sizeof p->right.name, "%s", name);
}

static void group_stereo(const options *o, FILE *csv) {
    stereo_pair pair[N_STEREO];
    const image *scene[N_STEREO];
    for (int k = 0; k < N_STEREO; ++k) {
        stereo_load(&pair[k], o->data, kStereo[k]);
        scene[k] = &pair[k].right;
    }
    const long per = o->cases > 0 ? o->cases : 120;
    uint64_t rng = o->seed ^ 0x73746572656full; /* "stereo" */
    per_image g;
    per_image_init(&g, "stereo", scene, N_STEREO);
    long made = 0, side_sum = 0;
    for (long i = 0; i < per * N_STEREO; ++i) {
        bench_case c;
        const size_t k = (size_t)i % N_STEREO;
        if (!stereo_case(&c, &rng, &pair[k], 24, 120)) continue;
        ++made, side_sum += c.cw + c.ch;
        per_image_run(o, &g, k, &c, csv);
    }
    printf("\n== stereo: %ld crops 24..120 px a side of the left views of %s and %s on one "
           "surface (mean side %.0f px), resized by [0.6, 3.0] with stb_image_resize, looked "
           "for in the right views; config defaults (%.1f s in all, %.1f s of it in "
           "evoreg_register)\n",
           made, kStereo[0], kStereo[1], made > 0 ? (double)side_sum / (2.0 * (double)made) : 0.0,
           now_s() - g.t0, registering_s(&g.all, 1));
    per_image_report(o, &g);
    for (int k = 0; k < N_STEREO; ++k) {
        image_free(&pair[k].left), image_free(&pair[k].right);
        image_free(&pair[k].disp_left), image_free(&pair[k].disp_right);
    }
}

int main(int argc, char **argv) {
    options o;
    parse_options(argc, argv, &o);

    scenes sc;
    memset(&sc, 0, sizeof sc);
    for (int k = 0; k < 4; ++k) image_load(&sc.base[k], o.data, kNames[k]);

    FILE *csv = NULL;
    if (o.csv != NULL) {
        csv = fopen(o.csv, "w");
        if (csv == NULL) {
            fprintf(stderr, "bench_user: cannot write %s\n", o.csv);
            return 2;
        }
        fprintf(csv, "group,image,scene_w,scene_h,crop_x,crop_y,crop_w,crop_h,factor,tmpl_w,"
                     "tmpl_h,seed,method,status,x,y,s,fw,fh,ok,ms,evaluations,pixel_comparisons,"
                     "score,rival_score,reliable,own_score,error,truth_error,found_below_truth,"
                     "objective_miss,exhaustive_x,exhaustive_y,exhaustive_s,exhaustive_ms,cpu_ms,"
                     "settled,found_tie");
        /* crop_x, crop_y: the true corner (in the rotated groups moved by
         * moved_x, moved_y from where the crop was cut). */
        csv_rotation = (o.groups & G_ROTATED_ANY) != 0;
        if (csv_rotation)
            fprintf(csv, ",true_angle,angle,true_centre_x,true_centre_y,centre_x,centre_y,"
                         "centre_off,angle_off,moved_x,moved_y");
        fputc('\n', csv);
    }

    /* What the defaults are, for the record. */
    evoreg_config probe;
    memset(&probe, 0, sizeof probe);
    evoreg_config_init(&probe, 256, 256, 64, 64);
    const evoreg_method method = o.method_set ? o.method : probe.method;
    const char *mname = evoreg_method_name(method);
    printf("bench_user: method %s%s, budget %s, pixel budget %s, seed %llu, library %d\n",
           mname ? mname : "?", o.method_set ? "" : " (the default)",
           o.budget_set ? "set" : "default", o.pixel_budget_set ? "set" : "default",
           (unsigned long long)o.seed, evoreg_version());
    if (o.budget_set) printf("  budget %u evaluations\n", o.budget);
    if (o.pixel_budget_set)
        printf("  pixel budget %llu comparisons\n", (unsigned long long)o.pixel_budget);
    if (o.workspace_limit != 0)
        printf("  workspace limit %llu bytes\n", (unsigned long long)o.workspace_limit);
    if (template_change != CHANGE_NONE)
        printf("  templates changed after the resize: %s\n", kChangeNames[template_change]);
    if (o.groups & (G_OCCLUSION | G_OCCLUSION_KINDS))
        printf("  occlusion groups: %.0f%% of each template's pixels replaced\n",
               100 * occlude_fraction);
    if (o.candidates != 0) printf("  pyramid candidates %u per band\n", o.candidates);
    if (o.certify) printf("  certify: auto finishes with the proof\n");
    if (o.angles_set) printf("  angles [%g, %g] (--angles)\n", o.angle_min, o.angle_max);
    if (method == EVOREG_METHOD_EXHAUSTIVE && !o.budget_set)
        printf("note: the exhaustive method stops at the default budget (1000 evaluations); "
               "--budget 4294967295 covers its whole grid\n");
    printf("times: wall clock of each evoreg_register() call alone (CLOCK_MONOTONIC, in process); "
           "image loading, template resizing and workspace allocation are excluded; med cpu: the "
           "median thread CPU time of the same calls (a check on a busy machine)\n");
    printf("success: |x - cx| <= 1, |y - cy| <= 1, |fw - w| <= 1, |fh - h| <= 1; err = calls "
           "that returned a status other than ok (counted as failures)\n");
    printf("wrong flagged: wrong poses with reliable == 0; right rejected: right poses with "
           "reliable == 0\n");
    if (o.groups & G_ROTATED_ANY)
        printf("rotated groups: success is the footprint's centre within 1 px (Euclidean) of the "
               "truth's, the angle within 1 degree, |fw - w| <= 1, |fh - h| <= 1\n");

    const double t0 = now_s();
    if (o.groups & G_USER) group_user(&o, &sc, csv);
    if (o.groups & G_PAPER) group_paper(&o, &sc, csv);
    if (o.groups & G_PAPER_BOUNDS) group_paper_bounds(&o, &sc, csv);
    if (o.groups & G_SIZES) group_sizes(&o, &sc, csv);
    if (o.groups & G_SMALL) group_small(&o, &sc, csv);
    if (o.groups & G_KINDS) group_kinds(&o, &sc, 0, csv);
    if (o.groups & G_KINDS_NATIVE) group_kinds(&o, &sc, 1, csv);
    if (o.groups & G_WHOLE) group_whole(&o, &sc, csv);
    if (o.groups & G_INSTANCES) group_instances(&o, &sc);
    if (o.groups & G_OCCLUSION) group_occlusion_user(&o, &sc, csv);
    if (o.groups & G_OCCLUSION_KINDS) group_occlusion_kinds(&o, &sc, csv);
    if (o.groups & G_ROTATED) group_rotated(&o, &sc, G_ROTATED, csv);
    if (o.groups & G_ROTATED_SMALL) group_rotated(&o, &sc, G_ROTATED_SMALL, csv);
    if (o.groups & G_ROTATED_KINDS) group_rotated(&o, &sc, G_ROTATED_KINDS, csv);
    if (o.groups & G_STEREO) group_stereo(&o, csv);
    printf("\nbench_user: %.1f s in all\n", now_s() - t0);

    if (csv != NULL && fclose(csv) != 0) {
        fprintf(stderr, "bench_user: cannot write %s\n", o.csv);
        return 2;
    }
    for (int k = 0; k < 4; ++k) image_free(&sc.base[k]);
    for (int b = 0; b < 2; ++b)
        if (sc.have_big) image_free(&sc.big[b]);
    for (int k = 0; k < N_KINDS; ++k)
        if (sc.have_kinds) image_free(&sc.kind[k]), image_free(&sc.native[k]);
    return 0;
}
