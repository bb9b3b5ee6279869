/* The score map's numbers (score_map.h): for each pair of footprint sizes
 * one complex transform carries both zero-mean templates (one the real
 * part, the other the imaginary), so that the scene's correlation with
 * each is one product and one inverse transform; the scene's sums under
 * each footprint come from integral images, exact in integers. */
#include "score_map.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fft.h"

/* The scene and template at a level, and the transforms' sizes. */
typedef struct level_images {
    gray_image scene, tmpl;
    size_t p, q; /* the padded width and height: powers of two >= the scene's */
} level_images;

/* A footprint size and the template resampled to it, zero mean. */
typedef struct size_entry {
    int32_t fw, fh;
} size_entry;

static size_t pow2_at_least(int32_t v) {
    size_t p = 2;
    while (p < (size_t)v) p <<= 1;
    return p;
}

/* image halved, level times, by evoreg_resample() from its even part: the
 * bilinear pixel-centre rule at a factor of exactly 2 is the 2x2 mean. 0,
 * or -1 (no memory, or a side would go below 1). */
static int halve(const gray_image *src, gray_image *dst) {
    const int32_t w = src->width / 2, h = src->height / 2;
    if (w < 1 || h < 1 || gray_image_alloc(dst, w, h) != 0) return -1;
    const evoreg_image even = {src->pixels, 2 * w, 2 * h, (size_t)src->width};
    if (evoreg_resample(&even, dst->pixels, w, h, (size_t)w) != EVOREG_OK) {
        gray_image_free(dst);
        return -1;
    }
    return 0;
}

static int copy_image(const gray_image *src, gray_image *dst) {
    if (gray_image_alloc(dst, src->width, src->height) != 0) return -1;
    memcpy(dst->pixels, src->pixels, (size_t)src->width * (size_t)src->height);
    return 0;
}

static void level_free(level_images *l) {
    gray_image_free(&l->scene);
    gray_image_free(&l->tmpl);
}

/* Every footprint size of a tw x th template between s_min and s_max
 * (evoreg_footprint()'s rounding: a side changes where tw s or th s
 * crosses a half), ascending, those that fit a w x h scene, into sizes
 * (NULL: only counted); their count. Each size is asked at the middle of
 * its interval of scales (the first at s_min), never at a crossing, where
 * float rounding would decide. */
static uint32_t footprint_sizes(int32_t tw, int32_t th, double s_min, double s_max, int32_t w,
                                int32_t h, size_entry *sizes) {
    uint32_t n = 0;
    int32_t last_w = 0, last_h = 0;
    /* The next whole sides to reach: the crossings at (k - 1/2) / side. */
    double kw = floor(tw * s_min + 0.5) + 1, kh = floor(th * s_min + 0.5) + 1;
    for (double s = s_min;;) {
        int32_t fw, fh;
        if (evoreg_footprint(tw, th, (evoreg_real)s, &fw, &fh) == EVOREG_OK &&
            (fw != last_w || fh != last_h)) {
            last_w = fw, last_h = fh;
            if (fw <= w && fh <= h) {
                if (sizes != NULL) sizes[n].fw = fw, sizes[n].fh = fh;
                ++n;
            }
        }
        const double cw = (kw - 0.5) / tw, ch = (kh - 0.5) / th, next = fmin(cw, ch);
        if (next > s_max) break;
        if (cw == next) ++kw;
        if (ch == next) ++kh;
        const double after = fmin(fmin((kw - 0.5) / tw, (kh - 0.5) / th), s_max);
        s = next + 0.5 * (after - next);
    }
    return n;
}

/* log2 of a power of two. */
static uint64_t log2_size(size_t n) {
    uint64_t k = 0;
    while (((size_t)1 << k) < n) ++k;
    return k;
}

/* The butterflies a map of `sizes` sizes takes on a p x q padding: the
 * scene's transform, then for each pair one forward and one inverse. */
static uint64_t map_work(uint32_t sizes, size_t p, size_t q) {
    const uint64_t one = (uint64_t)p * q / 2 * log2_size(p * q);
    return one * (1 + 2 * (uint64_t)((sizes + 1) / 2));
}

/* Inclusive integral images of a and a^2: (w + 1) x (h + 1), row 0 and
 * column 0 zero. */
static void integrals(const gray_image *a, uint64_t *s1, uint64_t *s2) {
    const size_t stride = (size_t)a->width + 1;
    memset(s1, 0, stride * sizeof *s1);
    memset(s2, 0, stride * sizeof *s2);
    for (int32_t y = 0; y < a->height; ++y) {
        uint64_t r1 = 0, r2 = 0;
        s1[(size_t)(y + 1) * stride] = 0, s2[(size_t)(y + 1) * stride] = 0;
        for (int32_t x = 0; x < a->width; ++x) {
            const uint64_t v = a->pixels[(size_t)y * (size_t)a->width + (size_t)x];
            r1 += v, r2 += v * v;
            const size_t at = (size_t)(y + 1) * stride + (size_t)x + 1;
            s1[at] = s1[at - stride] + r1, s2[at] = s2[at - stride] + r2;
        }
    }
}

static uint64_t box_sum(const uint64_t *s, size_t stride, int32_t x, int32_t y, int32_t w,
                        int32_t h) {
    const size_t x0 = (size_t)x, y0 = (size_t)y, x1 = x0 + (size_t)w, y1 = y0 + (size_t)h;
    return s[y1 * stride + x1] - s[y0 * stride + x1] - s[y1 * stride + x0] + s[y0 * stride + x0];
}

/* Whether a level pose (x, y, fw, fh) lies, scaled back, more than half
 * the smaller short side from each match's centre on x or y (twice the
 * centres, in integers). */
static int well_separated(const score_map_request *q, int level, int32_t x, int32_t y,
                          int32_t fw, int32_t fh) {
    const int64_t cx = (int64_t)(2 * x + fw) << level, cy = (int64_t)(2 * y + fh) << level;
    const int64_t side = (int64_t)(fw < fh ? fw : fh) << level;
    for (uint32_t k = 0; k < q->match_count; ++k) {
        const evoreg_result *m = &q->matches[k];
        const int64_t mx = 2 * (int64_t)m->pose.x + m->fw, my = 2 * (int64_t)m->pose.y + m->fh;
        int64_t short_side = m->fw < m->fh ? m->fw : m->fh;
        if (side < short_side) short_side = side;
        if (llabs(cx - mx) <= short_side && llabs(cy - my) <= short_side) return 0;
    }
    return 1;
}

/* The work of one map: the scene's transform, integral images, a pair's
 * transform and its templates resampled. */
typedef struct map_work_area {
    fft_table table;
    double *scene_f, *z;
    uint64_t *s1, *s2;
    uint8_t *resampled;
} map_work_area;

static void work_free(map_work_area *w) {
    fft_table_free(&w->table);
    free(w->scene_f), free(w->z);
    free(w->s1), free(w->s2), free(w->resampled);
}

/* The zero-mean template of one size into the real (part 0) or imaginary
 * (part 1) parts of z's first rows; its sum of squares. */
static double place_template(const level_images *l, const size_entry *e, map_work_area *w,
                             int part) {
    const evoreg_image t = gray_image_view(&l->tmpl);
    evoreg_resample(&t, w->resampled, e->fw, e->fh, (size_t)e->fw);
    const size_t n = (size_t)e->fw * (size_t)e->fh;
    double sum = 0, squares = 0;
    for (size_t k = 0; k < n; ++k) sum += w->resampled[k];
    const double mean = sum / (double)n;
    for (int32_t j = 0; j < e->fh; ++j)
        for (int32_t i = 0; i < e->fw; ++i) {
            const double d = w->resampled[(size_t)j * (size_t)e->fw + (size_t)i] - mean;
            w->z[2 * ((size_t)j * l->p + (size_t)i) + (size_t)part] = d;
            squares += d * d;
        }
    return squares;
}

/* One size's scores from its correlation (part 0: the real parts of z,
 * unscaled; part 1: minus the imaginary ones) into the map. */
static void score_size(const level_images *l, const score_map_request *q, const size_entry *e,
                       double vt, const map_work_area *w, int part, score_map *m) {
    const int32_t W = l->scene.width, H = l->scene.height;
    const size_t stride = (size_t)W + 1;
    const double n = (double)e->fw * (double)e->fh, scale = 1.0 / ((double)l->p * (double)l->q);
    const double sign = part == 0 ? scale : -scale;
    /* The level's corners that scale back into the bounds. */
    const int32_t unit = (int32_t)1 << m->level;
    int32_t x0 = q->bounds[0] <= 0 ? 0 : (q->bounds[0] + unit - 1) / unit;
    int32_t y0 = q->bounds[1] <= 0 ? 0 : (q->bounds[1] + unit - 1) / unit;
    int32_t x1 = q->bounds[2] < 0 ? -1 : q->bounds[2] / unit;
    int32_t y1 = q->bounds[3] < 0 ? -1 : q->bounds[3] / unit;
    if (x1 > W - e->fw) x1 = W - e->fw;
    if (y1 > H - e->fh) y1 = H - e->fh;
    const uint64_t count = (uint64_t)e->fw * (uint64_t)e->fh;
    for (int32_t y = y0; y <= y1; ++y)
        for (int32_t x = x0; x <= x1; ++x) {
            const uint64_t a1 = box_sum(w->s1, stride, x, y, e->fw, e->fh);
            const uint64_t a2 = box_sum(w->s2, stride, x, y, e->fw, e->fh);
            /* n^2 times the variance, exact: n <= 2^22 (SCORE_MAP_MAX_CELLS)
             * and a2 <= n 255^2, so n a2 < 2^60. */
            const uint64_t va = count * a2 - a1 * a1;
            double r = 0;
            if (va > 0 && vt > 0) {
                const double corr = sign * w->z[2 * ((size_t)y * l->p + (size_t)x) + (size_t)part];
                r = corr * sqrt(n) / sqrt((double)va * vt);
                r = r > 1 ? 1 : r < -1 ? -1 : r;
            }
            const size_t at = (size_t)(y + e->fh / 2) * (size_t)W + (size_t)(x + e->fw / 2);
            if (!(m->cell[at] >= (float)r)) m->cell[at] = (float)r;
            const score_map_pose p = {x << m->level, y << m->level, e->fw << m->level,
                                      e->fh << m->level, r};
            if (r > m->best.score) m->best = p;
            if (r > m->rival.score && well_separated(q, m->level, x, y, e->fw, e->fh))
                m->rival = p;
        }
}

/* The finest level whose padding and work fit, its images in l, its sizes
 * counted in *sizes; -1 without memory or if none fits. */
static int choose_level(const gray_image *scene, const gray_image *tmpl,
                        const score_map_request *q, level_images *l, int *level,
                        uint32_t *sizes) {
    l->scene.pixels = l->tmpl.pixels = NULL;
    if (copy_image(scene, &l->scene) != 0 || copy_image(tmpl, &l->tmpl) != 0) return -1;
    for (*level = 0;; ++*level) {
        l->p = pow2_at_least(l->scene.width), l->q = pow2_at_least(l->scene.height);
        *sizes = footprint_sizes(l->tmpl.width, l->tmpl.height, q->s_min, q->s_max,
                                 l->scene.width, l->scene.height, NULL);
        if (l->p * l->q <= SCORE_MAP_MAX_CELLS && map_work(*sizes, l->p, l->q) <= q->max_work)
            return 0;
        level_images next;
        if (halve(&l->scene, &next.scene) != 0) return -1;
        if (halve(&l->tmpl, &next.tmpl) != 0) {
            gray_image_free(&next.scene);
            return -1;
        }
        level_free(l);
        *l = next;
    }
}

int score_map_compute(const gray_image *scene, const gray_image *tmpl, const score_map_request *q,
                      score_map *m, char *err, size_t err_size) {
    memset(m, 0, sizeof *m);
    level_images l;
    uint32_t count = 0;
    if (choose_level(scene, tmpl, q, &l, &m->level, &count) != 0) {
        level_free(&l);
        snprintf(err, err_size, "no level of the scene fits the map's work or memory");
        return -1;
    }
    const int32_t W = l.scene.width, H = l.scene.height;
    const size_t cells = (size_t)W * (size_t)H, stride1 = (size_t)W + 1;
    map_work_area w;
    memset(&w, 0, sizeof w);
    size_entry *sizes = malloc(((size_t)count + 1) * sizeof *sizes);
    m->cell = malloc(cells * sizeof *m->cell);
    const size_t pq = l.p * l.q;
    w.scene_f = malloc(2 * pq * sizeof *w.scene_f);
    w.z = malloc(2 * pq * sizeof *w.z);
    w.s1 = malloc(stride1 * ((size_t)H + 1) * sizeof *w.s1);
    w.s2 = malloc(stride1 * ((size_t)H + 1) * sizeof *w.s2);
    w.resampled = malloc(cells);
    if (sizes == NULL || m->cell == NULL || w.scene_f == NULL || w.z == NULL ||
w.s1 == NULL || w.s2 == NULL || w.resampled == NULL ||
        fft_table_init(&w.table, l.p > l.q ? l.p : l.q) != 0) {
        free(sizes);
        work_free(&w);
        level_free(&l);
        score_map_free(m);
        snprintf(err, err_size, "out of memory for the score map");
        return -1;
    }
    m->width = W, m->height = H;
    m->scene_w = scene->width, m->scene_h = scene->height;
    m->tmpl_w = l.tmpl.width, m->tmpl_h = l.tmpl.height;
    m->sizes = footprint_sizes(l.tmpl.width, l.tmpl.height, q->s_min, q->s_max, W, H, sizes);
    m->best.score = m->rival.score = SCORE_MAP_NONE;
    for (size_t k = 0; k < cells; ++k) m->cell[k] = NAN;
    if (m->sizes > 0) {
        m->fw_min = sizes[0].fw, m->fh_min = sizes[0].fh;
        m->fw_max = sizes[m->sizes - 1].fw, m->fh_max = sizes[m->sizes - 1].fh;
    }
    /* The scene's transform, once. */
    memset(w.scene_f, 0, 2 * pq * sizeof *w.scene_f);
    for (int32_t y = 0; y < H; ++y)
        for (int32_t x = 0; x < W; ++x)
            w.scene_f[2 * ((size_t)y * l.p + (size_t)x)] = l.scene.pixels[(size_t)y * (size_t)W + (size_t)x];
    for (int32_t y = 0; y < H; ++y) fft(w.scene_f + 2 * (size_t)y * l.p, l.p, 0, &w.table);
    fft_columns(w.scene_f, l.p, l.q, 0, &w.table);
    integrals(&l.scene, w.s1, w.s2);
    m->work = map_work(m->sizes, l.p, l.q);
    for (uint32_t k = 0; k < m->sizes; k += 2) {
        const int pair = k + 1 < m->sizes;
        const size_entry *a = &sizes[k], *b = pair ? &sizes[k + 1] : NULL;
        memset(w.z, 0, 2 * pq * sizeof *w.z);
        const double va = place_template(&l, a, &w, 0);
        const double vb = pair ? place_template(&l, b, &w, 1) : 0;
        /* Rows past the templates' are zero and stay so. */
        const int32_t rows = pair && b->fh > a->fh ? b->fh : a->fh;
        for (int32_t y = 0; y < rows; ++y) fft(w.z + 2 * (size_t)y * l.p, l.p, 0, &w.table);
        fft_columns(w.z, l.p, l.q, 0, &w.table);
        for (size_t i = 0; i < pq; ++i) {
            /* scene times the conjugate: the correlation's transform. */
            const double sr = w.scene_f[2 * i], si = w.scene_f[2 * i + 1];
            const double tr = w.z[2 * i], ti = w.z[2 * i + 1];
            w.z[2 * i] = sr * tr + si * ti, w.z[2 * i + 1] = si * tr - sr * ti;
        }
        fft_columns(w.z, l.p, l.q, 1, &w.table);
        /* Only the rows where a footprint's corner lies are needed. */
        for (int32_t y = 0; y <= H - a->fh; ++y) fft(w.z + 2 * (size_t)y * l.p, l.p, 1, &w.table);
        score_size(&l, q, a, va, &w, 0, m);
        if (pair) score_size(&l, q, b, vb, &w, 1, m);
    }
    free(sizes);
    work_free(&w);
    level_free(&l);
    return 0;
}

void score_map_free(score_map *m) {
    free(m->cell);
    m->cell = NULL;
}
