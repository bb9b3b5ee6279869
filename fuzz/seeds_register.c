/* Writes the register fuzzers' seed corpus (fuzz/corpus/register/) in the
 * layout fuzz_register.c decodes: each seed a small valid case for one
 * method or one hostile argument, from which the fuzzer mutates.
 * Run by `make fuzz-seeds`; the seeds are committed. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define FIELDS 37 /* fuzz_register.c's kFields */

/* Indices into kFields, for the seeds that set one. */
enum { S_MIN, S_MAX, X_MIN, X_MAX, Y_MIN, Y_MAX, PENALTY, SEED, CACHE_SLOTS, PIXEL_BUDGET };

typedef struct seed {
    const char *name;
    uint8_t flags_lo, flags_hi;
    uint8_t sw, sh, s_stride, tw, th, t_stride; /* sides are stored minus one */
    uint8_t method, preprocess, budget;
    uint8_t field_op[FIELDS];  /* 0: keep the default */
    uint8_t field_arg[FIELDS]; /* its one argument byte (k/32, edge index, ...) */
    uint8_t stop_at, slack, misalign, overlap_at;
    uint8_t poses;
    uint8_t pose[3][16]; /* per axis x, y, s: an op byte and its argument bytes */
    uint8_t mask_sel;    /* with flags_hi 0x10: the template mask's selector */
} seed;

static void write_seed(const char *dir, const seed *s) {
    uint8_t buf[512];
    size_t n = 0;
#define PUT(v) (buf[n++] = (uint8_t)(v))
    PUT(s->flags_lo), PUT(s->flags_hi);
    PUT(s->sw), PUT(s->sh), PUT(s->s_stride), PUT(s->tw), PUT(s->th), PUT(s->t_stride);
    PUT(s->method), PUT(s->preprocess), PUT(s->budget);
    for (int k = 0; k < FIELDS; ++k) {
        PUT(s->field_op[k]);
        if (s->field_op[k] >= 160) PUT(s->field_arg[k]);
        /* U64 near values take a shift byte too */
        if ((k == SEED || k == PIXEL_BUDGET) && s->field_op[k] >= 160 && s->field_op[k] < 208)
            PUT(s->field_arg[k] >> 4);
    }
    PUT(s->stop_at), PUT(s->slack), PUT(s->misalign), PUT(s->overlap_at), PUT(s->poses);
    for (int k = 0; k < s->poses; ++k) {
        for (int b = 0; b < 16; ++b) PUT(s->pose[k][b]);
    }
    if (s->flags_hi & 0x10) PUT(s->mask_sel);
    /* Pixels: a smooth ramp with a bright square, so that the scene has
     * structure for the template (read from the same bytes) to match. */
    for (int k = 0; k < 256; ++k) PUT((k * 7 + (k / 16 > 4 && k / 16 < 9 && k % 16 > 4 && k % 16 < 9) * 120) & 0xff);
#undef PUT
    char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, s->name);
    FILE *f = fopen(path, "wb");
    if (f == NULL || fwrite(buf, 1, n, f) != n || fclose(f) != 0) {
        perror(path);
        return;
    }
}

int main(int argc, char **argv) {
    const char *dir = argc > 1 ? argv[1] : "fuzz/corpus/register";
    /* Scene 32x24 (stride +2), template 8x6, budget 40. */
    const seed base = {.name = "", .sw = 31, .sh = 23, .s_stride = 2, .tw = 7, .th = 5,
                       .method = 5, .preprocess = 2, .budget = 39, .stop_at = 255};
    static const char *const methods[] = {"exhaustive", "simplex", "annealing", "genetic", "swarm",
                                          "auto"};
    char names[16][32];
    seed s;
    for (int m = 0; m < 6; ++m) {
        s = base;
        snprintf(names[m], sizeof names[m], "method-%s", methods[m]);
        s.name = names[m];
        s.method = (uint8_t)m;
        s.preprocess = m == 1 || m == 5 ? 2 : 0; /* pyramid for simplex, none for the rest */
        write_seed(dir, &s);
    }
    s = base, s.name = "simplex-grid", s.method = 1, s.preprocess = 1;
    write_seed(dir, &s);
    /* The callback stops at its first call, then at its fourth. */
    s = base, s.name = "callback-stop-4", s.flags_hi = 0x02, s.stop_at = 3, s.method = 4;
    write_seed(dir, &s);
    /* A workspace one byte short, misaligned by 3; one 40 bytes long. */
    s = base, s.name = "workspace-short", s.slack = 192, s.misalign = 3;
    write_seed(dir, &s);
    s = base, s.name = "workspace-long-cache1", s.slack = 168, s.misalign = 9, s.flags_hi = 0x04;
    write_seed(dir, &s);
    /* The scene inside the workspace (from its middle), then the template
     * right after it (adjacent, valid). */
    s = base, s.name = "workspace-overlaps-scene", s.slack = 240, s.overlap_at = 128;
    write_seed(dir, &s);
    s = base, s.name = "workspace-before-template", s.slack = 241, s.overlap_at = 255, s.flags_hi = 0x01;
    write_seed(dir, &s);
    /* Poses: in the limits, at an edge value of s (NaN in the float
     * build), and at a raw x. */
    s = base, s.name = "evaluate-poses", s.poses = 3;
    const uint8_t p0[16] = {0, 3, 0, 2, 0, 128}, p1[16] = {0, 0, 0, 0, 208, 0},
                  p2[16] = {224, 0xff, 0xff, 0xff, 0x7f, 0, 0, 160, 40};
    memcpy(s.pose[0], p0, 16), memcpy(s.pose[1], p1, 16), memcpy(s.pose[2], p2, 16);
    write_seed(dir, &s);
    /* A one-row scene with a stride near SIZE_MAX (valid with one row). */
    s = base, s.name = "one-row-huge-stride", s.sh = 0, s.s_stride = 232, s.th = 0, s.tw = 3;
    write_seed(dir, &s);
    /* Every method stopped by the callback at its first call. */
    for (int m = 0; m < 6; ++m) {
        s = base;
        snprintf(names[6 + m], sizeof names[6 + m], "callback-first-%s", methods[m]);
        s.name = names[6 + m], s.method = (uint8_t)m, s.flags_hi = 0x02, s.stop_at = 0;
        write_seed(dir, &s);
    }
    /* A pixel budget too small for the first evaluation. */
    s = base, s.name = "pixel-budget-tiny", s.method = 0, s.preprocess = 0;
    s.field_op[PIXEL_BUDGET] = 160, s.field_arg[PIXEL_BUDGET] = 3;
    write_seed(dir, &s);
    /* Scale limits set directly: [0.5, 2]. */
    s = base, s.name = "scales-half-to-two", s.method = 3;
    s.field_op[S_MIN] = 160, s.field_arg[S_MIN] = 16, s.field_op[S_MAX] = 160, s.field_arg[S_MAX] = 64;
    write_seed(dir, &s);
    /* A template mask: every method with a quarter of the pixels left out,
     * one that counts none, one a pixel too wide. */
    static char mask_names[6][32];
    for (int m = 0; m < 6; ++m) {
        s = base;
        snprintf(mask_names[m], sizeof mask_names[m], "mask-%s", methods[m]);
        s.name = mask_names[m], s.method = (uint8_t)m, s.flags_hi = 0x10, s.mask_sel = 64 + 3;
        write_seed(dir, &s);
    }
    s = base, s.name = "mask-counts-none", s.flags_hi = 0x10, s.mask_sel = 16;
    write_seed(dir, &s);
    s = base, s.name = "mask-too-wide", s.flags_hi = 0x10, s.mask_sel = 17;
    write_seed(dir, &s);
    /* Bounds past the scene: the penalty applies. */
    s = base, s.name = "bounds-outside", s.method = 4;
    s.field_op[X_MIN] = 160, s.field_arg[X_MIN] = 0xf0, s.field_op[Y_MAX] = 160, s.field_arg[Y_MAX] = 20;
    write_seed(dir, &s);
    return 0;
}
