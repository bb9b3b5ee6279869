/* libFuzzer target for the tool's image loader: any bytes through
 * gray_image_load_memory() and gray_image_load_memory_alpha() (a PNG's
 * gray and alpha), the checks and then stb_image's decoder, which
 * fuzz/stb_image_impl.c compiles in with the sanitizers. An input must be
 * refused with a one-line message or load with a size of at least 1x1; the
 * decode limit (TOOL_MAX_DECODE_BYTES) keeps every input under the
 * fuzzer's -rss_limit_mb=2048. Seeds: fuzz/corpus/image/ (one small file of
 * each accepted format and variant, and the reviewer's reproducers). */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <stb_image.h>

#include "../tools/image_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

extern volatile unsigned fuzz_image_sink; /* keeps the pixel sum */
volatile unsigned fuzz_image_sink;

/* Every pixel was written: touch them all (MSan and valgrind see it). */
static void touch(const gray_image *image) {
    unsigned sum = 0;
    for (size_t k = 0; k < (size_t)image->width * (size_t)image->height; ++k)
        sum += image->pixels[k];
    fuzz_image_sink = sum;
    if (image->width < 1 || image->height < 1) abort();
}

/* Loaded as gray, then with its alpha (a PNG's: the decode to two channels). */
static void load(const uint8_t *data, size_t size) {
    gray_image image, alpha;
    char err[512];
    for (int with_alpha = 0; with_alpha < 2; ++with_alpha) {
        const int rc =
            with_alpha
                ? gray_image_load_memory_alpha(data, size, "input", &image, &alpha, err, sizeof err)
                : gray_image_load_memory(data, size, "input", &image, err, sizeof err);
        if (rc == 0) {
            touch(&image);
            gray_image_free(&image);
            if (with_alpha && alpha.pixels != NULL) {
                if (alpha.width != image.width || alpha.height != image.height) abort();
                touch(&alpha);
                gray_image_free(&alpha);
            }
        } else if (err[0] == '\0' || strchr(err, '\n') != NULL) {
            abort(); /* a refusal is one line */
        }
    }
}

static uint32_t be32(const uint8_t *p) {
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static void put32(uint8_t *p, uint32_t v) {
    p[0] = (uint8_t)(v >> 24), p[1] = (uint8_t)(v >> 16), p[2] = (uint8_t)(v >> 8), p[3] = (uint8_t)v;
}

static uint32_t crc32_of(const uint8_t *p, size_t n) {
    uint32_t c = 0xFFFFFFFFu;
    for (size_t k = 0; k < n; ++k) {
        c ^= p[k];
        for (int b = 0; b < 8; ++b) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xFFFFFFFFu;
}

/* Mutations seldom keep a PNG's CRCs and Adler-32 right, so few would
 * reach stb_image's PNG decoder: a copy with them recomputed does. */
static void load_png_fixed(const uint8_t *data, size_t size) {
    if (size < 8 || memcmp(data, "\x89PNG\r\n\x1A\n", 8) != 0) return;
    uint8_t *png = malloc(size), *joined = malloc(size);
    if (png == NULL || joined == NULL) abort();
    memcpy(png, data, size);
    size_t pos = 8, joined_n = 0, last_idat = 0;
    uint32_t last_len = 0;
    while (size - pos >= 12 && be32(png + pos) <= size - pos - 12) {
        const uint32_t len = be32(png + pos);
        if (memcmp(png + pos + 4, "IDAT", 4) == 0) {
            memcpy(joined + joined_n, png + pos + 8, len), joined_n += len;
            last_idat = pos, last_len = len;
        }
        pos += (size_t)len + 12;
    }
    int out_n = 0;
    char *out = joined_n > 0 ? stbi_zlib_decode_malloc((const char *)joined, (int)joined_n, &out_n)
                             : NULL;
    if (out != NULL && last_len >= 4) {
        uint32_t a = 1, b = 0;
        for (int k = 0; k < out_n; ++k) a = (a + (uint8_t)out[k]) % 65521, b = (b + a) % 65521;
        put32(png + last_idat + 8 + last_len - 4, b << 16 | a);
    }
    free(out);
    for (pos = 8; size - pos >= 12 && be32(png + pos) <= size - pos - 12;) {
        const uint32_t len = be32(png + pos);
        put32(png + pos + 8 + len, crc32_of(png + pos + 4, (size_t)len + 4));
        pos += (size_t)len + 12;
    }
    load(png, size);
    free(joined);
    free(png);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    load(data, size);
    load_png_fixed(data, size);
    return 0;
}
