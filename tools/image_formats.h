/* What the image checks of each format share (tools/image_check_*.c), and
 * their entry points; image_check.c dispatches by signature. Internal to
 * the tool: image_check.h is the interface. */
#ifndef EVOREG_TOOL_IMAGE_FORMATS_H
#define EVOREG_TOOL_IMAGE_FORMATS_H

#include <stddef.h>
#include <stdint.h>

#include "image_check.h"

static inline uint32_t be16(const uint8_t *p) {
    return (uint32_t)p[0] << 8 | p[1];
}
static inline uint32_t be32(const uint8_t *p) {
    return be16(p) << 16 | be16(p + 2);
}
static inline uint32_t le16(const uint8_t *p) {
    return (uint32_t)p[1] << 8 | p[0];
}
static inline uint32_t le32(const uint8_t *p) {
    return le16(p + 2) << 16 | le16(p);
}
static inline uint64_t max_u64(uint64_t a, uint64_t b) {
    return a > b ? a : b;
}

typedef struct report {
    char *why;
    size_t size;
} report;

/* Writes the reason to r and returns v. */
image_verdict say(const report *r, image_verdict v, const char *format, ...)
    __attribute__((format(printf, 3, 4)));
/* The pixel limits, from the header alone. */
image_verdict gate_size(const image_facts *f, const image_limits *lim);
/* The memory limit: the file's bytes are held during the whole decode;
 * sets f->decode_bytes. */
image_verdict gate_memory(image_facts *f, size_t size, const image_limits *lim,
                          uint64_t decode_bytes);

/* Each format's check: the header, the structure and the data, then the
 * limits; facts filled as far as they go. */
image_verdict png_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
                        const report *r);
image_verdict jpeg_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
                         const report *r);
image_verdict bmp_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
                        const report *r);
image_verdict pnm_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
                        const report *r);
/* PNM's whitespace, which must follow its magic number. */
int pnm_space(uint8_t c);

#endif
