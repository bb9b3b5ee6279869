/* libFuzzer target: evoreg_register() and evoreg_evaluate() on images,
 * configs, workspaces and poses decoded from the input, checking the
 * header's contract and abort()ing on any breach. One source for both
 * builds: fuzz.mk compiles it as fuzz_register (float) and, with
 * -DEVOREG_FIXED_POINT, as fuzz_register_q16.
 *
 * Input layout (every read past the end yields 0, so any input decodes):
 *   flags (2 bytes), scene w/h, template w/h, each stride, method,
 *   pre-processing, budget, then one selector byte per config field (below
 *   160: keep the default; else a near value, an edge value or raw bits),
 *   callback, workspace slack, misalignment and overlap, up to 3 poses, and the
 *   pixels from whatever remains (repeated, or a generator if none). Flag
 *   bits 0x0400 and 0x0800 add runs with one cache slot and within a
 *   workspace limit, each checked to give the same result; bit 0x1000 a
 *   template mask (a selector byte after the poses: none counting, a wrong
 *   size or stride, else one of that density of zeros).
 * fuzz/seeds_register.c writes the seed corpus in this layout. */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../include/evoreg.h"

#define SENTINEL 0xA5
#define MAX_SIDE 64          /* image sides 1..64: an input runs in milliseconds */
#define MAX_BUDGET 63        /* evaluations; 0 appears too (the library's choice) */
#define MAX_WORKSPACE (32u << 20)
#define MAX_ORACLE_PIXELS (1u << 20)

#define CHECK(cond) \
    do { \
        if (!(cond)) broken(#cond, __LINE__); \
    } while (0)

static void broken(const char *what, int line) {
    fprintf(stderr, "fuzz_register: invariant broken at line %d: %s\n", line, what);
    abort();
}

/* ---- Reading the input -------------------------------------------------- */

typedef struct reader {
    const uint8_t *p;
    size_t n;
} reader;

static uint8_t u8(reader *r) {
    if (r->n == 0) return 0;
    --r->n;
    return *r->p++;
}
static uint32_t u32(reader *r) {
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= (uint32_t)u8(r) << (8 * k);
    return v;
}
static uint64_t u64(reader *r) {
    const uint64_t lo = u32(r);
    return lo | (uint64_t)u32(r) << 32;
}
static int32_t i32_of(uint32_t v) {
    int32_t s;
    memcpy(&s, &v, sizeof s);
    return s;
}

/* Values at and beyond the header's documented ranges. */
static const int64_t kEdgeInts[] = {
    0, 1, -1, 2, 3, 4, 8, 16, 17, 32, 64, 65, 1024, 1025, 65535, 65536, 65537,
    EVOREG_MAX_DIMENSION, EVOREG_MAX_DIMENSION + 1, -EVOREG_MAX_DIMENSION,
    -EVOREG_MAX_DIMENSION - 1, INT32_MAX, INT32_MIN, (int64_t)1 << 22, ((int64_t)1 << 24) + 1,
};
#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

#ifdef EVOREG_FIXED_POINT
/* Q16.16 raw values: the format's ends, its step, and the ranges' ends. */
static const evoreg_real kEdgeReals[] = {
    0, 1, -1, INT32_MAX, INT32_MIN, 65536, -65536, 32768, 1 << 30, 30000 << 16,
    (30000 << 16) + 1, 2 * 65536, 131, 0x7fff0000,
};
static int real_finite(evoreg_real v) { return (void)v, 1; }
#else
static const evoreg_real kEdgeReals[] = {
    NAN, INFINITY, -INFINITY, 0.0f, -0.0f, FLT_MIN, 1e-45f, FLT_MAX, -FLT_MAX, -1.0f, 1.0f,
    0.5f, 1e-7f, 30000.0f, 30000.004f, 1e30f, 2.0f, 1.0000001f,
};
static int real_finite(evoreg_real v) { return isfinite(v); }
#endif

static evoreg_real real_raw(uint32_t bits) {
    evoreg_real v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

/* k/32 for k in 0..255: scales and coefficients a fuzzer can step through. */
static evoreg_real real_k32(uint8_t k) { return EVOREG_REAL(k / 32.0); }

/* lo + (hi - lo) * k / 255, in the build's own arithmetic. */
static evoreg_real real_between(evoreg_real lo, evoreg_real hi, uint8_t k) {
#ifdef EVOREG_FIXED_POINT
    return (evoreg_real)(lo + ((int64_t)hi - lo) * k / 255);
#else
    return lo + (hi - lo) * (float)k / 255.0f;
#endif
}

/* ---- Mutating the config ------------------------------------------------ */

enum kind { K_I32, K_U32, K_U64, K_REAL, K_ENUM };

typedef struct field {
    size_t offset;
    enum kind kind;
} field;

/* Every field but method, preprocess, budget and the callback, which are
 * decoded apart. */
#define F(member, kind) {offsetof(evoreg_config, member), kind}
static const field kFields[] = {
    F(s_min, K_REAL), F(s_max, K_REAL), F(x_min, K_I32), F(x_max, K_I32), F(y_min, K_I32),
    F(y_max, K_I32), F(penalty, K_REAL), F(seed, K_U64), F(cache_slots, K_U32),
    F(pixel_budget, K_U64), F(grid_stride, K_I32), F(scale_step, K_REAL),
    F(pyramid.min_side, K_U32), F(pyramid.candidates, K_U32),
    F(simplex.preprocess_factor, K_U32), F(simplex.preprocess_scales, K_U32),
    F(simplex.starts, K_U32), F(simplex.tolerance_s, K_REAL), F(annealing.t_start, K_REAL),
    F(annealing.t_end, K_REAL), F(annealing.stall_iterations, K_U32),
    F(annealing.restart, K_ENUM), F(annealing.initial_step, K_REAL),
    F(genetic.population, K_U32), F(genetic.crossovers, K_U32), F(genetic.mutations, K_U32),
    F(genetic.q, K_REAL), F(genetic.shape, K_U32), F(swarm.size, K_U32),
    F(swarm.neighbours, K_U32), F(swarm.inertia, K_REAL), F(swarm.c_personal, K_REAL),
    F(swarm.c_neighbour, K_REAL), F(swarm.random_factors, K_I32),
    F(swarm.initial_velocity, K_REAL), F(swarm.tolerance_s, K_REAL), F(size, K_U32),
};
#undef F

static void mutate_field(reader *r, evoreg_config *cfg, const field *f) {
    uint8_t *at = (uint8_t *)cfg + f->offset;
    const uint8_t op = u8(r);
    if (op < 160) return;
    if (f->kind == K_REAL) {
        evoreg_real v;
        if (op < 208)
            v = real_k32(u8(r));
        else if (op < 224)
            v = kEdgeReals[u8(r) % COUNT(kEdgeReals)];
        else
            v = real_raw(u32(r));
        memcpy(at, &v, sizeof v);
        return;
    }
    if (f->kind == K_U64) {
        uint64_t v;
        memcpy(&v, at, sizeof v);
        if (op < 208) {
            const uint64_t m = u8(r);
            v = m << (u8(r) % 40);
        } else if (op < 224)
            v = (uint64_t)kEdgeInts[u8(r) % COUNT(kEdgeInts)];
        else
            v = u64(r);
        memcpy(at, &v, sizeof v);
        return;
    }
    /* Ints, unsigned ints and enums are all 32-bit; enums are stored as raw
     * ints, the header's "any int is a value of the type". */
    int32_t v;
    memcpy(&v, at, sizeof v);
    if (op < 208)
        v = f->kind == K_ENUM ? (int32_t)(u8(r) % 4) : (int32_t)((uint32_t)v + (uint32_t)(int8_t)u8(r));
    else if (op < 224)
        v = (int32_t)(uint32_t)kEdgeInts[u8(r) % COUNT(kEdgeInts)];
    else
        v = i32_of(u32(r));
    memcpy(at, &v, sizeof v);
}

/* An enum field's int, read without loading the enum type. */
static int32_t enum_int(const void *field_address) {
    int32_t v;
    memcpy(&v, field_address, sizeof v);
    return v;
}

static int32_t decode_enum(reader *r, int32_t count) {
    const uint8_t b = u8(r);
    if (b < 224) return b % count;
    const uint8_t k = u8(r);
    return k < 128 ? (int32_t)(uint32_t)kEdgeInts[k % COUNT(kEdgeInts)] : i32_of(u32(r));
}

/* Whether a config's box or largest footprint is past 4 times the scene's
 * sides (the defaults keep both within them). */
static int past_scene_scale(const evoreg_config *cfg, int32_t sw, int32_t sh, int32_t tw, int32_t th) {
    const int64_t w = 4 * (int64_t)sw, h = 4 * (int64_t)sh;
    if ((int64_t)cfg->x_max - cfg->x_min >= w || (int64_t)cfg->y_max - cfg->y_min >= h) return 1;
    int32_t fw, fh;
    return evoreg_footprint(tw, th, cfg->s_max, &fw, &fh) == EVOREG_OK && (fw > w || fh > h);
}

/* ---- Images --------------------------------------------------------------- */

typedef struct image {
    uint8_t *pixels; /* exactly the bytes the view may touch */
    uint8_t *at;     /* where they are: pixels, or inside the workspace */
    size_t bytes;
    evoreg_image view;
    int valid;       /* whether the header's checks must accept the view */
} image;

static const int32_t kBadSides[] = {0, -1, INT32_MIN, EVOREG_MAX_DIMENSION + 1, INT32_MAX};

static image decode_image(reader *r, int bad_side) {
    image im;
    int32_t w = 1 + u8(r) % MAX_SIDE, h = 1 + u8(r) % MAX_SIDE;
    const uint8_t s = u8(r);
    int valid = 1;
    size_t stride = (size_t)w + s % 8;
    size_t bytes = stride * (size_t)(h - 1) + (size_t)w;
    if (s >= 200 && s < 230) {
        /* Short rows: refused with EVOREG_ERR_STRIDE before any read. */
        stride = (size_t)w - 1 - ((int32_t)(s % 4) < w ? s % 4 : 0);
        bytes = (size_t)w * (size_t)h;
        valid = 0;
    } else if (s >= 230) {
        /* Near SIZE_MAX. With one row the stride is never applied, so the
         * header accepts it unless stride * (h - 1) + w overflows; with
         * more rows this buffer has only the first row, so any stride
         * accepted here would be a read outside it. */
        const size_t limit = (SIZE_MAX - (size_t)w) / (size_t)h;
        stride = s % 2 ? SIZE_MAX - s % 7 : limit + 1 - (s % 4 == 0 && h == 1);
        bytes = (size_t)w;
        valid = h == 1 && stride <= limit;
    }
    if (bad_side) {
        const int32_t bad = kBadSides[u8(r) % COUNT(kBadSides)];
        if (bad_side == 1) w = bad;
        else h = bad;
        valid = 0;
    }
    im.bytes = bytes;
    im.pixels = malloc(bytes);
    if (im.pixels == NULL) abort();
    im.view.pixels = im.at = im.pixels;
    im.view.width = w;
    im.view.height = h;
    im.view.stride = stride;
    im.valid = valid;
    return im;
}

static void fill_pixels(image *im, const uint8_t *data, size_t n, uint32_t salt) {
    uint32_t state = 0x9E3779B9u ^ salt;
    for (size_t k = 0; k < im->bytes; ++k) {
        if (n > 0) {
            im->pixels[k] = data[(k + salt) % n];
        } else {
            state = state * 1664525u + 1013904223u;
            im->pixels[k] = (uint8_t)(state >> 24);
        }
    }
}

/* ---- Checking outputs ----------------------------------------------------- */

static int untouched(const void *p, size_t n) {
    const uint8_t *b = p;
    for (size_t k = 0; k < n; ++k)
        if (b[k] != SENTINEL) return 0;
    return 1;
}

/* A status in the header's list; EVOREG_ERR_INTERNAL ("a library invariant
 * failed (a bug)") is a finding too. */
static int documented(evoreg_status st) {
    const int32_t v = enum_int(&st);
    return v >= EVOREG_OK && v < EVOREG_STATUS_COUNT_ && v != EVOREG_ERR_INTERNAL;
}

static int same(const void *a, const void *b, size_t n) { return memcmp(a, b, n) == 0; }

#define SAME_FIELD(a, b, f) same(&(a)->f, &(b)->f, sizeof((a)->f))

static void check_same_result(const evoreg_result *a, const evoreg_result *b) {
    CHECK(SAME_FIELD(a, b, pose.x) && SAME_FIELD(a, b, pose.y) && SAME_FIELD(a, b, pose.s));
    CHECK(SAME_FIELD(a, b, error) && SAME_FIELD(a, b, fw) && SAME_FIELD(a, b, fh));
    CHECK(SAME_FIELD(a, b, evaluations) && SAME_FIELD(a, b, pixel_comparisons));
    CHECK(SAME_FIELD(a, b, preprocess_evaluations) && SAME_FIELD(a, b, preprocess_pixel_comparisons));
    CHECK(SAME_FIELD(a, b, restarts) && SAME_FIELD(a, b, stop) && SAME_FIELD(a, b, saturated));
    CHECK(SAME_FIELD(a, b, score) && SAME_FIELD(a, b, rival_score));
    CHECK(SAME_FIELD(a, b, settled) && SAME_FIELD(a, b, reliable));
}

/* A correlation score within [-1, 1], allowing the build's rounding. */
static int score_ok(evoreg_real v) {
#ifdef EVOREG_FIXED_POINT
    return v >= -65536 - 2 && v <= 65536 + 2;
#else
    return v >= -1.00001f && v <= 1.00001f;
#endif
}

static int error_ok(evoreg_error e) {
#ifdef EVOREG_FIXED_POINT
    return e >= 0;
#else
    return isfinite(e) && e >= 0.0f;
#endif
}

/* The progress callback: checks what it is shown, stops after stop_at calls
 * (255: never). */
typedef struct watch {
    const evoreg_config *cfg;
    uint32_t calls;
    uint32_t stop_at;
    uint32_t evaluations_at_stop; /* what the stopping call was shown */
} watch;

static int on_progress(void *user, const evoreg_progress *p) {
    watch *w = user;
    CHECK(p != NULL);
    CHECK(p->evaluations <= evoreg_budget(w->cfg));
    if (p->evaluations > 0) {
        CHECK(error_ok(p->best_error));
        CHECK(p->best_pose.x >= w->cfg->x_min && p->best_pose.x <= w->cfg->x_max);
        CHECK(p->best_pose.y >= w->cfg->y_min && p->best_pose.y <= w->cfg->y_max);
        CHECK(p->best_pose.s >= w->cfg->s_min && p->best_pose.s <= w->cfg->s_max);
    }
    ++w->calls;
    const int stop = w->stop_at != 255 && w->calls > w->stop_at;
    if (stop) w->evaluations_at_stop = p->evaluations;
    return stop;
}

/* The mask the library reads (the config's when its size holds it and it
 * is valid), NULL if none: the oracle's. */
static const evoreg_image *oracle_mask;

/* One axis of the resampling rule (evoreg.h): destination i of n from m
 * source pixels weighs source *i0, and *i1 (= *i0 + 1) when its fraction is
 * nonzero and there is a next pixel (else *i1 = *i0). */
static void weighed(int32_t i, int32_t n, int32_t m, int32_t *i0, int32_t *i1) {
    int64_t uq = ((int64_t)(2 * i + 1) * m * 256 + n) / (2 * (int64_t)n) - 128;
    if (uq < 0) uq = 0;
    if (uq > (int64_t)(m - 1) * 256) uq = (int64_t)(m - 1) * 256;
    *i0 = (int32_t)(uq >> 8);
    *i1 = (uq & 255) != 0 && *i0 + 1 < m ? *i0 + 1 : *i0;
}

static int mask_at(const evoreg_image *m, int32_t x, int32_t y) {
    return m->pixels[(size_t)y * m->stride + (size_t)x] != 0;
}

/* Whether footprint pixel (i, j) of fw x fh counts: every template pixel
 * its sample weighs counts. */
static int counts(const evoreg_image *m, int32_t i, int32_t j, int32_t fw, int32_t fh) {
    if (m == NULL) return 1;
    int32_t x0, x1, y0, y1;
    weighed(i, fw, m->width, &x0, &x1);
    weighed(j, fh, m->height, &y0, &y1);
    return mask_at(m, x0, y0) && mask_at(m, x1, y0) && mask_at(m, x0, y1) && mask_at(m, x1, y1);
}

/* The objective by its formula (the config's: SSD or ZNCC), from
 * evoreg_resample(), over the pixels the mask counts: error within the
 * build's rounding, the pixel counts exactly. */
static void check_against_formula(const evoreg_image *scene, const evoreg_image *tmpl,
                                  const evoreg_config *cfg, evoreg_pose pose,
                                  const evoreg_evaluation *e) {
    const int32_t fw = e->fw, fh = e->fh;
    if ((uint64_t)fw * (uint64_t)fh > MAX_ORACLE_PIXELS) return;
    const evoreg_image *mask = oracle_mask;
    uint8_t *t = malloc((size_t)fw * (size_t)fh);
    if (t == NULL) abort();
    CHECK(evoreg_resample(tmpl, t, fw, fh, (size_t)fw) == EVOREG_OK);
    uint64_t ssd = 0, n_in = 0, n_out = 0;
    double sa = 0, saa = 0, st = 0, stt = 0, sat = 0;
    for (int32_t j = 0; j < fh; ++j)
        for (int32_t i = 0; i < fw; ++i) {
            if (!counts(mask, i, j, fw, fh)) continue;
            const int64_t sx = (int64_t)pose.x + i, sy = (int64_t)pose.y + j;
            if (sx < 0 || sy < 0 || sx >= scene->width || sy >= scene->height) {
                ++n_out;
                continue;
            }
            const int a = scene->pixels[(size_t)sy * scene->stride + (size_t)sx];
            const int b = t[(size_t)j * (size_t)fw + (size_t)i];
            ssd += (uint64_t)((a - b) * (a - b));
            sa += a, saa += (double)(a * a), st += b, stt += (double)(b * b), sat += (double)(a * b);
            ++n_in;
        }
    free(t);
    CHECK(e->n_in == n_in && e->n_out == n_out);
    const double c = EVOREG_REAL_TO_DOUBLE(cfg->penalty);
    const double got = EVOREG_ERROR_TO_DOUBLE(e->error);
    /* cfg holds only its size's bytes: the library reads the objective as
     * the paper's SSD under the caller's bytes below its size (every field
     * byte by byte but the mask: test_config_size), so a config that ends
     * before the objective gets SSD, and one that ends inside it SSD's
     * high bytes under the caller's low ones. */
    evoreg_objective objective = EVOREG_OBJECTIVE_SSD;
    const size_t objective_at = offsetof(evoreg_config, objective);
    if (cfg->size > objective_at)
        memcpy(&objective, (const unsigned char *)cfg + objective_at,
               cfg->size - objective_at < sizeof objective ? cfg->size - objective_at : sizeof objective);
    const int zncc = objective == EVOREG_OBJECTIVE_ZNCC;
    if (zncc) {
        /* 2 v_T (1 - r) + c n_out: v_T the template's own variance about
         * its rounded mean (as the library takes it), r 0 where a side is
         * flat. The sums are exact in doubles here (below 2^53). */
        size_t tn = 0;
        uint64_t sum = 0, squares = 0;
        for (int32_t j = 0; j < tmpl->height; ++j)
            for (int32_t i = 0; i < tmpl->width; ++i)
                if (mask == NULL || mask_at(mask, i, j)) sum += tmpl->pixels[(size_t)j * tmpl->stride + (size_t)i], ++tn;
        const int64_t mean = (int64_t)((sum + tn / 2) / tn);
        for (int32_t j = 0; j < tmpl->height; ++j)
            for (int32_t i = 0; i < tmpl->width; ++i) {
                if (mask != NULL && !mask_at(mask, i, j)) continue;
                const int64_t d = tmpl->pixels[(size_t)j * tmpl->stride + (size_t)i] - mean;
                squares += (uint64_t)(d * d);
            }
        const double scale = 2.0 * (double)squares / (double)tn, n = (double)n_in;
        const double aa = n * saa - sa * sa, tt = n * stt - st * st, at = n * sat - sa * st;
        double r = aa > 0 && tt > 0 ? at / sqrt(aa * tt) : 0.0;
        if (r > 1) r = 1;
        if (r < -1) r = -1;
        const double want = n_in + n_out == 0 ? -1.0 : (n_in ? scale * (1 - r) : 0.0) + c * (double)n_out;
        /* No pixel counts: the worst error, as SSD's below. */
        if (want < 0) return;
#ifdef EVOREG_FIXED_POINT
        /* r to 2^-28, the scale and the result to 2^-16. */
        CHECK(fabs(got - want) <= 1e-8 * scale + 1e-9 * want + 8.0 / 65536.0);
#else
        /* r in float from exact sums: a few float steps of scale. */
        CHECK(fabs(got - want) <= 1e-5 * scale + 1e-6 * want + 1e-4);
#endif
        return;
    }
    /* A footprint none of whose pixels counts has the worst error. */
    if (n_in + n_out == 0) return;
    const double want = (n_in ? (double)ssd / (double)n_in : 0.0) + c * (double)n_out;
#ifdef EVOREG_FIXED_POINT
    CHECK(fabs(got - want) <= 1e-9 * want + 4.0 / 65536.0);
#else
    CHECK(fabs(got - want) <= 1e-6 * want + 1e-4);
#endif
}

/* ---- The target ------------------------------------------------------------ */

static evoreg_pose decode_pose(reader *r, const evoreg_config *cfg) {
    evoreg_pose p;
    int32_t *xy[2] = {&p.x, &p.y};
    const int32_t lo[2] = {cfg->x_min, cfg->y_min};
    for (int k = 0; k < 2; ++k) {
        const uint8_t op = u8(r);
        if (op < 192)
            *xy[k] = (int32_t)((uint32_t)lo[k] + (uint32_t)(int8_t)u8(r));
        else if (op < 224)
            *xy[k] = (int32_t)(uint32_t)kEdgeInts[u8(r) % COUNT(kEdgeInts)];
        else
            *xy[k] = i32_of(u32(r));
    }
    const uint8_t op = u8(r);
    if (op < 160)
        p.s = real_between(cfg->s_min, cfg->s_max, u8(r));
    else if (op < 208)
        p.s = real_k32(u8(r));
    else if (op < 224)
        p.s = kEdgeReals[u8(r) % COUNT(kEdgeReals)];
    else
        p.s = real_raw(u32(r));
    return p;
}

static int pose_valid(const evoreg_config *cfg, evoreg_pose p) {
    return real_finite(p.s) && p.s >= cfg->s_min && p.s <= cfg->s_max &&
           p.x >= -EVOREG_MAX_DIMENSION && p.x <= EVOREG_MAX_DIMENSION &&
           p.y >= -EVOREG_MAX_DIMENSION && p.y <= EVOREG_MAX_DIMENSION;
}

/* One evaluate call: status, sentinel, and on success the footprint, the
 * counts, the formula and a bit-identical repeat. `ready`: images, config
 * pointer and output valid (config_status is then what
 * evoreg_workspace_size said of the config); ws_status: what the workspace
 * deserves (EVOREG_OK if it is enough). Which of two problems is named
 * first is not the header's business, so either is accepted. */
static void evaluate_once(const evoreg_image *scene, const evoreg_image *tmpl,
                          const evoreg_config *cfg, evoreg_pose pose, void *ws, size_t ws_size,
                          int ready, evoreg_status config_status, evoreg_status ws_status) {
    evoreg_evaluation e, again;
    memset(&e, SENTINEL, sizeof e);
    const evoreg_status st = evoreg_evaluate(scene, tmpl, cfg, pose, ws, ws_size, &e);
    CHECK(documented(st));
    if (st != EVOREG_OK) {
        CHECK(untouched(&e, sizeof e));
        if (!ready) return;
        if (config_status != EVOREG_OK)
            CHECK(st == config_status || st == EVOREG_ERR_POSE);
        else if (!pose_valid(cfg, pose))
            CHECK(st == EVOREG_ERR_POSE || (ws_status != EVOREG_OK && st == ws_status));
        else
            CHECK(ws_status != EVOREG_OK && st == ws_status);
        return;
    }
    CHECK(ready && config_status == EVOREG_OK && ws_status == EVOREG_OK && pose_valid(cfg, pose));
    int32_t fw = -1, fh = -1;
    CHECK(evoreg_footprint(tmpl->width, tmpl->height, pose.s, &fw, &fh) == EVOREG_OK);
    CHECK(e.fw == fw && e.fh == fh);
    CHECK(oracle_mask != NULL ? e.n_in + e.n_out <= (uint64_t)fw * (uint64_t)fh
                              : e.n_in + e.n_out == (uint64_t)fw * (uint64_t)fh);
    CHECK(error_ok(e.error));
    memset(&again, SENTINEL, sizeof again);
    CHECK(evoreg_evaluate(scene, tmpl, cfg, pose, ws, ws_size, &again) == EVOREG_OK);
    CHECK(same(&e.error, &again.error, sizeof e.error) && e.n_in == again.n_in);
    check_against_formula(scene, tmpl, cfg, pose, &e);
}

static void check_result(const evoreg_image *scene, const evoreg_image *tmpl,
                         const evoreg_config *cfg, const evoreg_result *r, void *ws,
                         size_t ws_size) {
    CHECK(r->evaluations <= evoreg_budget(cfg));
    const int32_t stop = enum_int(&r->stop);
    CHECK(stop >= EVOREG_STOP_BUDGET && stop <= EVOREG_STOP_PIXEL_BUDGET);
    if (cfg->pixel_budget != 0) CHECK(r->pixel_comparisons <= cfg->pixel_budget);
    CHECK(r->preprocess_pixel_comparisons <= r->pixel_comparisons);
    CHECK(r->settled == 0 || r->settled == 1);
    CHECK(r->reliable == 0 || r->reliable == 1);
    CHECK(!r->reliable || r->settled);
    CHECK(score_ok(r->score) && score_ok(r->rival_score));
    /* With a pixel budget, the budget bounds the coarse work too. */
    if (cfg->pixel_budget != 0)
        CHECK(r->preprocess_pixel_comparisons <=
              ((uint64_t)1 << 24) + (uint64_t)evoreg_budget(cfg) * 2u * (uint64_t)scene->width * (uint64_t)scene->height);
    if (r->evaluations == 0) {
        /* Only the pixel budget, the budget's allowance for coarse work or
         * the callback can stop a run before its first evaluation; then the
         * result is the box's corner, an error no pose can reach, and no
         * verdict. */
        CHECK(stop == EVOREG_STOP_PIXEL_BUDGET || stop == EVOREG_STOP_CALLBACK ||
              (stop == EVOREG_STOP_BUDGET && cfg->pixel_budget != 0));
        CHECK(r->pose.x == cfg->x_min && r->pose.y == cfg->y_min);
        CHECK(same(&r->pose.s, &cfg->s_min, sizeof r->pose.s));
        CHECK(!r->reliable);
        return;
    }
    CHECK(r->pose.x >= cfg->x_min && r->pose.x <= cfg->x_max);
    CHECK(r->pose.y >= cfg->y_min && r->pose.y <= cfg->y_max);
    CHECK(r->pose.s >= cfg->s_min && r->pose.s <= cfg->s_max);
    CHECK(error_ok(r->error));
    int32_t fw = -1, fh = -1;
    CHECK(evoreg_footprint(tmpl->width, tmpl->height, r->pose.s, &fw, &fh) == EVOREG_OK);
    CHECK(r->fw == fw && r->fh == fh);
    evoreg_evaluation e;
    memset(&e, SENTINEL, sizeof e);
    CHECK(evoreg_evaluate(scene, tmpl, cfg, r->pose, ws, ws_size, &e) == EVOREG_OK);
    CHECK(same(&e.error, &r->error, sizeof e.error));
    CHECK(e.fw == r->fw && e.fh == r->fh);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    reader rd = {data, size};
    const uint16_t flags_lo = u8(&rd);
    const uint16_t flags = (uint16_t)(flags_lo | u8(&rd) << 8);
    /* One hostile argument in 1/32 of the inputs: bits 0-2 say which, bit 8
     * which image. */
    const int hostile = (flags & 0xF8) == 0xA8 ? flags & 7 : 0;
    const int on_tmpl = (flags & 0x0100) != 0;
    const int null_scene = hostile == 1, null_tmpl = hostile == 2, null_cfg = hostile == 3;
    const int null_out = hostile == 4, null_pixels = hostile == 5;
    const int bad_side = hostile >= 6 ? hostile - 5 : 0; /* 1: width, 2: height */
    const int with_callback = (flags & 0x0200) != 0;
    const int third_run = (flags & 0x0400) != 0;
    const int within_limit = (flags & 0x0800) != 0;
    const int with_mask = (flags & 0x1000) != 0;

    image scene = decode_image(&rd, on_tmpl ? 0 : bad_side);
    image tmpl = decode_image(&rd, on_tmpl ? bad_side : 0);
    if (null_pixels) {
        image *im = on_tmpl ? &tmpl : &scene;
        im->view.pixels = NULL;
        im->valid = 0;
    }
    const int32_t sw = scene.view.width, sh = scene.view.height;
    const int32_t tw = tmpl.view.width, th = tmpl.view.height;

    /* The defaults for these sizes, or for a case that fits if none do. */
    evoreg_config cfg;
    memset(&cfg, SENTINEL, sizeof cfg);
    const evoreg_status init = evoreg_config_init(&cfg, sw, sh, tw, th);
    CHECK(documented(init));
    if (init != EVOREG_OK) {
        CHECK(untouched(&cfg, sizeof cfg));
        CHECK(evoreg_config_init(&cfg, 64, 64, 8, 8) == EVOREG_OK);
    }
    int32_t method = decode_enum(&rd, EVOREG_METHOD_COUNT_);
    int32_t preprocess = decode_enum(&rd, 3);
    memcpy(&cfg.method, &method, sizeof method);
    memcpy(&cfg.preprocess, &preprocess, sizeof preprocess);
    const uint8_t b = u8(&rd);
    cfg.budget = b == 255 ? 0 : 1 + b % MAX_BUDGET; /* 0: the library's choice */
    for (size_t k = 0; k < COUNT(kFields); ++k) mutate_field(&rd, &cfg, &kFields[k]);
    /* Without a pixel budget the library bounds no work outside evaluations
     * (evoreg.h, budget: it counts evaluations only), and that work grows
     * with the box and the footprints: such a run is kept to the scene's
     * scale, and past it gets a pixel budget no run reaches, so the
     * budget's allowance bounds it (harness-unbudgeted-past-scene). */
    if (cfg.pixel_budget == 0 && past_scene_scale(&cfg, sw, sh, tw, th)) cfg.pixel_budget = (uint64_t)1 << 40;
    watch w = {&cfg, 0, u8(&rd), 0};
    if (with_callback) {
        cfg.progress = on_progress;
        cfg.progress_user = &w;
    }
    const uint8_t slack = u8(&rd), misalign = u8(&rd) % 16, overlap_at = u8(&rd);
    uint8_t pose_bytes[3][16];
    size_t pose_len[3];
    const int poses = u8(&rd) % 4;
    for (int k = 0; k < poses; ++k) {
        /* Kept raw: decoded once the config is known. */
        pose_len[k] = rd.n < sizeof pose_bytes[k] ? rd.n : sizeof pose_bytes[k];
        memcpy(pose_bytes[k], rd.p, pose_len[k]);
        rd.p += pose_len[k];
        rd.n -= pose_len[k];
    }
    /* The mask: its selector byte, then its bytes from the template's
     * size (a wrong one now and then), zeros as dense as the selector says. */
    const uint8_t mask_sel = with_mask ? u8(&rd) : 0;
    image mask_im = {NULL, NULL, 0, {NULL, 0, 0, 0}, 0};
    int mask_valid = 0;
    if (with_mask && tw >= 1 && th >= 1 && tw <= MAX_SIDE && th <= MAX_SIDE) {
        const int32_t mw = tw + (mask_sel % 16 == 1), mh = th;
        const size_t stride = mask_sel % 16 == 2 && mw > 1 ? (size_t)mw - 1 : (size_t)mw + mask_sel % 3;
        mask_im.bytes = stride * (size_t)(mh - 1) + (size_t)mw;
        mask_im.pixels = mask_im.at = malloc(mask_im.bytes);
        if (mask_im.pixels == NULL) abort();
        uint32_t state = 0x85EBCA6Bu ^ mask_sel;
        int any = 0;
        for (size_t k = 0; k < mask_im.bytes; ++k) {
            state = state * 1664525u + 1013904223u;
            mask_im.pixels[k] = mask_sel % 16 == 0 ? 0 : (uint8_t)((state >> 24) % 8 < mask_sel / 32 ? 0 : 1 + (state >> 16) % 255);
        }
        for (int32_t y = 0; y < mh; ++y)
            for (int32_t x = 0; x < mw; ++x) any |= mask_im.pixels[(size_t)y * stride + (size_t)x] != 0;
        mask_im.view = (evoreg_image){mask_im.pixels, mw, mh, stride};
        mask_valid = mw == tw && stride >= (size_t)mw && any;
        cfg.mask = mask_im.view;
    }
    oracle_mask = mask_valid && cfg.size >= offsetof(evoreg_config, mask) + sizeof cfg.mask ? &mask_im.view : NULL;
    uint8_t *mask_copy = mask_im.bytes ? malloc(mask_im.bytes) : NULL;
    if (mask_im.bytes && mask_copy == NULL) abort();
    if (mask_copy != NULL) memcpy(mask_copy, mask_im.pixels, mask_im.bytes);
    fill_pixels(&scene, rd.p, rd.n, 0);
    fill_pixels(&tmpl, rd.p, rd.n, 7919);
    uint8_t *scene_copy = malloc(scene.bytes), *tmpl_copy = malloc(tmpl.bytes);
    if (scene_copy == NULL || tmpl_copy == NULL) abort();
    memcpy(scene_copy, scene.pixels, scene.bytes);
    memcpy(tmpl_copy, tmpl.pixels, tmpl.bytes);
    const evoreg_config cfg_copy = cfg;

    /* The library gets the config in a buffer of exactly the bytes its
     * size field lets it read (at least the field itself), so that ASan sees
     * a read past them. */
    const size_t cfg_bytes = cfg.size < sizeof cfg.size ? sizeof cfg.size
                             : cfg.size > sizeof cfg ? sizeof cfg : cfg.size;
    evoreg_config *cfg_buf = malloc(cfg_bytes);
    if (cfg_buf == NULL) abort();
    memcpy(cfg_buf, &cfg, cfg_bytes);

    size_t need = 12345;
    const evoreg_status config_status = evoreg_workspace_size(cfg_buf, sw, sh, tw, th, &need);
    CHECK(documented(config_status));
    if (config_status != EVOREG_OK) CHECK(need == 12345);

    /* The workspace: exact, larger, short by 1..16 bytes, empty, NULL, or
     * holding one image (from overlap_at/255 of the way in: 255 is right
     * after it), misaligned by 0..15; a size the harness will not allocate
     * is tried with a small buffer, which must then be refused. ws_status:
     * what it deserves. */
    size_t ws_size = 4096, extra = 0;
    evoreg_status ws_status = EVOREG_ERR_WORKSPACE;
    int ws_null = 0, overlap = 0;
    if (config_status == EVOREG_OK && need <= MAX_WORKSPACE) {
        if (slack < 128) ws_size = need, ws_status = EVOREG_OK;
        else if (slack < 192) ws_size = need + (slack - 128u), ws_status = EVOREG_OK;
        else if (slack < 240) ws_size = need >= 1u + slack % 16 ? need - 1 - slack % 16 : 0;
        else if (slack < 244) ws_size = need, overlap = 1, extra = on_tmpl ? tmpl.bytes : scene.bytes;
        else if (slack < 248) ws_size = 0;
        else ws_size = need, ws_null = 1, ws_status = EVOREG_ERR_NULL;
    }
    uint8_t *ws_block = malloc(ws_size + 16 + extra);
    if (ws_block == NULL) abort();
    void *ws = ws_null ? NULL : ws_block + misalign;
    if (overlap) {
        image *im = on_tmpl ? &tmpl : &scene;
        const size_t off = need * overlap_at / 255;
        im->at = (uint8_t *)ws + off;
        memcpy(im->at, im->pixels, im->bytes);
        if (im->view.pixels != NULL) im->view.pixels = im->at;
        ws_status = off < need ? EVOREG_ERR_OVERLAP : EVOREG_OK;
    }
    if (config_status == EVOREG_OK && need > MAX_WORKSPACE) CHECK(ws_size < need);

    const evoreg_image *scene_arg = null_scene ? NULL : &scene.view;
    const evoreg_image *tmpl_arg = null_tmpl ? NULL : &tmpl.view;
    const evoreg_config *cfg_arg = null_cfg ? NULL : cfg_buf;
    const int images_ok = scene.valid && tmpl.valid && !null_scene && !null_tmpl;
    const int ready = images_ok && !null_cfg;

    evoreg_result res;
    memset(&res, SENTINEL, sizeof res);
    const evoreg_status st =
        evoreg_register(scene_arg, tmpl_arg, cfg_arg, ws, ws_size, null_out ? NULL : &res);
    CHECK(documented(st));
    CHECK(same(cfg_buf, &cfg_copy, cfg_bytes));
    CHECK(same(scene.at, scene_copy, scene.bytes) && same(tmpl.at, tmpl_copy, tmpl.bytes));
    if (st != EVOREG_OK) {
        CHECK(untouched(&res, sizeof res));
        /* Whatever is wrong, a valid call is never refused, and a config
         * is judged as evoreg_workspace_size judged it. */
        if (ready && !null_out)
            CHECK(st == (config_status != EVOREG_OK ? config_status : ws_status));
    } else {
        CHECK(ready && !null_out && config_status == EVOREG_OK && ws_status == EVOREG_OK);
        check_result(&scene.view, &tmpl.view, &cfg, &res, ws, ws_size);
        if (with_callback) {
            /* Asked before any work and after every evaluation; a stop is
             * final, with no evaluation after it, reported as such even when
             * asked after a method's last evaluation, and at the first call
             * it comes before any work. */
            const int32_t stop = enum_int(&res.stop);
            const int asked = w.stop_at != 255 && w.calls > w.stop_at;
            CHECK(w.calls >= 1);
            CHECK(w.stop_at == 255 || w.calls <= w.stop_at + 1);
            CHECK(asked == (stop == EVOREG_STOP_CALLBACK));
            if (asked) CHECK(res.evaluations == w.evaluations_at_stop && res.settled == 0);
            else CHECK(w.calls >= res.evaluations + 1);
            if (w.stop_at == 0) CHECK(res.evaluations == 0 && res.pixel_comparisons == 0);
        }
        /* Determinism: the same call at another address gives the same
         * result, the callback asked the same questions. */
        const uint32_t calls = w.calls;
        w.calls = 0;
        uint8_t *ws2_block = malloc(ws_size + 16);
        if (ws2_block == NULL) abort();
        evoreg_result again;
        memset(&again, SENTINEL, sizeof again);
        CHECK(evoreg_register(&scene.view, &tmpl.view, &cfg, ws2_block + (misalign + 5) % 16,
                              ws_size, &again) == EVOREG_OK);
        check_same_result(&res, &again);
        CHECK(w.calls == calls);
        free(ws2_block);
        if (third_run && cfg.cache_slots != 1) {
            /* The footprint cache only saves work: one slot, same answer. */
            evoreg_config one = cfg;
            one.cache_slots = 1;
            size_t n = 0;
            CHECK(evoreg_workspace_size(&one, sw, sh, tw, th, &n) == EVOREG_OK && n <= need);
            uint8_t *ws3 = malloc(n);
            if (ws3 == NULL) abort();
            w.calls = 0;
            memset(&again, SENTINEL, sizeof again);
            CHECK(evoreg_register(&scene.view, &tmpl.view, &one, ws3, n, &again) == EVOREG_OK);
            check_same_result(&res, &again);
            free(ws3);
        }
        if (within_limit && cfg.size >= offsetof(evoreg_config, workspace_limit) + sizeof(uint64_t)) {
            /* A workspace limit only costs time: at any limit that fits,
             * at most the limit asked for, the same answer. */
            evoreg_config lean = cfg;
            lean.workspace_limit = 1 + (uint64_t)need * overlap_at / 255;
            size_t n = 0;
            const evoreg_status ls = evoreg_workspace_size(&lean, sw, sh, tw, th, &n);
            CHECK(ls == EVOREG_OK || ls == EVOREG_ERR_WORKSPACE);
            if (ls == EVOREG_OK) {
                CHECK(n <= lean.workspace_limit);
                uint8_t *ws4 = malloc(n);
                if (ws4 == NULL) abort();
                w.calls = 0;
                memset(&again, SENTINEL, sizeof again);
                CHECK(evoreg_register(&scene.view, &tmpl.view, &lean, ws4, n, &again) == EVOREG_OK);
                check_same_result(&res, &again);
                CHECK(w.calls == calls);
                free(ws4);
            }
        }
    }

    /* Poses, valid or not, through evaluate. */
    for (int k = 0; k < poses; ++k) {
        reader pr = {pose_bytes[k], pose_len[k]};
        const evoreg_pose p = decode_pose(&pr, &cfg);
        evaluate_once(scene_arg, tmpl_arg, cfg_arg, p, ws, ws_size, ready, config_status, ws_status);
        int32_t fw = 7, fh = 7;
        const evoreg_status fs = evoreg_footprint(tw, th, p.s, &fw, &fh);
        CHECK(documented(fs));
        if (fs != EVOREG_OK) CHECK(fw == 7 && fh == 7);
        evoreg_real d = EVOREG_REAL(3.0);
        const evoreg_pose origin = {0, 0, cfg.s_min};
        const evoreg_status ds = evoreg_distance(tw, th, p, origin, &d);
        CHECK(documented(ds));
        if (ds != EVOREG_OK) CHECK(d == EVOREG_REAL(3.0));
        else CHECK(real_finite(d) && d >= 0);
    }
    CHECK(same(scene.at, scene_copy, scene.bytes) && same(tmpl.at, tmpl_copy, tmpl.bytes));
    if (mask_copy != NULL) CHECK(same(mask_im.pixels, mask_copy, mask_im.bytes));

    free(mask_copy);
    free(mask_im.pixels);
    free(ws_block);
    free(cfg_buf);
    free(scene_copy);
    free(tmpl_copy);
    free(scene.pixels);
    free(tmpl.pixels);
    return 0;
}
