/* The binary PGM/PPM check: header fields and the samples present. */
#include <stdio.h>
#include <string.h>

#include "image_formats.h"

int pnm_space(uint8_t c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

/* Whitespace and # comments, as stb_image skips them; pos is at c's byte. */
static void pnm_skip(const uint8_t *d, size_t n, size_t *pos) {
    for (;;) {
        while (*pos < n && pnm_space(d[*pos])) ++*pos;
        if (*pos >= n || d[*pos] != '#') return;
        while (*pos < n && d[*pos] != '\n' && d[*pos] != '\r') ++*pos;
    }
}

/* A decimal field; -1 when there is none, -2 when it is too long for stb_image's int. */
static int64_t pnm_number(const uint8_t *d, size_t n, size_t *pos) {
    int64_t value = -1;
    int digits = 0;
    while (*pos < n && d[*pos] >= '0' && d[*pos] <= '9') {
        value = (value < 0 ? 0 : value) * 10 + (d[(*pos)++] - '0');
        if (++digits > 9) return -2;
    }
    return value;
}

image_verdict pnm_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
                               const report *r) {
    const int channels = d[1] == '6' ? 3 : 1;
    snprintf(f->kind, sizeof f->kind, "%s", channels == 3 ? "PPM" : "PGM");
    size_t pos = 2;
    int64_t field[3];
    static const char *const names[3] = {"width", "height", "maximum value"};
    for (int k = 0; k < 3; ++k) {
        pnm_skip(d, n, &pos);
        field[k] = pnm_number(d, n, &pos);
        if (field[k] < 0)
            return say(r, IMAGE_CORRUPT, "the %s header's %s is %s", f->kind, names[k],
                       field[k] == -2 ? "too long"
                       : pos >= n     ? "missing"
                                      : "not a number");
    }
    /* One whitespace byte, then the samples. */
    if (pos >= n || !pnm_space(d[pos]))
        return say(r, IMAGE_CORRUPT, "the %s header does not end in whitespace", f->kind);
    ++pos;
    f->width = field[0], f->height = field[1];
    if (field[2] == 0 || field[2] > 65535)
        return say(r, IMAGE_CORRUPT, "the %s's maximum value is %lld", f->kind,
                   (long long)field[2]);
    if (field[2] != 255)
        return say(r, IMAGE_UNSUPPORTED,
                   "a %s with maximum value %lld (only 255 is read: "
                   "stb_image 2.27 misreads 16-bit samples and does not rescale others)",
                   f->kind, (long long)field[2]);
    if (f->width == 0 || f->height == 0) return IMAGE_EMPTY;
    image_verdict v = gate_size(f, lim);
    if (v != IMAGE_OK) return v;
    const uint64_t samples = (uint64_t)f->width * (uint64_t)f->height * (uint64_t)channels;
    if (n - pos < samples)
        return say(r, IMAGE_CORRUPT,
                   "the file ends before its pixels do (%llu of %llu sample "
                   "bytes)",
                   (unsigned long long)(n - pos), (unsigned long long)samples);
    /* The samples, then (PPM) the conversion to one channel. */
    return gate_memory(f, n, lim, samples + (channels == 3 ? samples / 3 : 0));
}

