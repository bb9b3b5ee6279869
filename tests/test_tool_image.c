/* The tool's image loader (tools/image_io.h, tools/image_check.h) against
 * the files in data/hostile/ (made by its make_files.py): every accepted
 * format and variant loads, as stb_image decodes it; every other format is
 * refused by its signature; every truncation of every valid file is
 * refused; zero-size images, the JPEG Huffman overflow, 16-bit PPMs and
 * zlib bombs are refused with their reasons; the memory limit is told in
 * MiB; a PNG's alpha, asked for, is kept beside the same gray, and goes
 * through the same checks. stb_image's implementation is compiled into
 * this test (from Debian's header, fuzz/stb_image_impl.c) so that `make
 * sanitize` runs an instrumented decoder on every prefix and bit flip of
 * the valid files. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "../fuzz/stb_image_impl.c"
#include "../tools/image_io.h"
#include "support.h"

static char tool[512];   /* the binary: ../evoreg beside this test's folder */
static char scratch[64]; /* a temporary folder for this run's files */

/* A hang (the HDR file's, in stb_image) fails the test instead of stalling it. */
#define NO_HANG() alarm(60)

static const char accepted[] = "the tool accepts PNG, JPEG, BMP and binary PGM/PPM (P5, P6)";

typedef struct valid_file {
    const char *name;
    int32_t width, height;
} valid_file;

static const valid_file valid[] = {
    {"gray8.png", 13, 7},        {"gray1.png", 13, 7},
    {"gray16.png", 9, 5},        {"gray_alpha8.png", 9, 5},
    {"rgb8.png", 11, 6},         {"rgba8.png", 11, 6},
    {"rgba16.png", 7, 5},        {"palette4.png", 13, 7},
    {"interlaced.png", 13, 11},  {"interlaced2.png", 5, 3},
    {"trns_gray.png", 9, 5},     {"split_idat.png", 16, 16},
    {"baseline.jpg", 21, 13},    {"gray.jpg", 17, 9},
    {"progressive.jpg", 21, 13}, {"progressive_gray.jpg", 19, 11},
    {"restart.jpg", 40, 24},     {"444.jpg", 16, 8},
    {"pal1.bmp", 13, 5},         {"pal4.bmp", 13, 5},
    {"pal8.bmp", 7, 5},          {"rgb16.bmp", 7, 5},
    {"rgb24.bmp", 7, 5},         {"top_down24.bmp", 7, 5},
    {"rgb32.bmp", 5, 4},         {"fields565.bmp", 7, 5},
    {"v5_32.bmp", 5, 4},         {"gray.pgm", 13, 7},
    {"comment.pgm", 5, 3},       {"rgb.ppm", 7, 5},
};
#define VALID_COUNT (sizeof valid / sizeof valid[0])

/* The valid files with alpha: PNG colour types 4 and 6, and tRNS. */
static int has_alpha(const char *name) {
    static const char *const names[] = {"gray_alpha8.png", "rgba8.png", "rgba16.png",
                                        "palette4.png", "trns_gray.png"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; ++k)
        if (strcmp(name, names[k]) == 0) return 1;
    return 0;
}

static uint8_t *read_all(const char *path, size_t *size) {
    FILE *f = fopen(path, "rb");
    if (f == NULL) fail_msg("cannot open %s", path);
    uint8_t *buf = malloc(1 << 20);
    assert_non_null(buf);
    *size = fread(buf, 1, 1 << 20, f);
    fclose(f);
    return buf;
}

static void write_file(const char *path, const void *data, size_t n) {
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    fclose(f);
}

/* Fails unless loading path is refused with a message naming it that contains want. */
static void assert_refused(const char *path, const char *want) {
    gray_image img = {NULL, 0, 0};
    char err[512] = "";
    if (gray_image_load(path, &img, err, sizeof err) == 0)
        fail_msg("%s loaded as %dx%d; want it refused with '%s'", path, img.width, img.height,
                 want);
    assert_null(img.pixels);
    if (strncmp(err, path, strlen(path)) != 0 || strstr(err, want) == NULL || strchr(err, '\n'))
        fail_msg("%s: message '%s'; want one line naming the file with '%s'", path, err, want);
}

/* gray_image_load_alpha() of valid file `name`: the gray gray_image_load()
 * gave (gray), and for a PNG with alpha that alpha, stb_image's second
 * channel of two, transparent somewhere; none for any other file (a BMP's
 * alpha too: the template mask is a PNG's). */
static void assert_alpha_beside(const char *path, const char *name, const gray_image *gray) {
    gray_image img, alpha;
    char err[512];
    if (gray_image_load_alpha(path, &img, &alpha, err, sizeof err) != 0) fail_msg("%s", err);
    const size_t n = (size_t)gray->width * (size_t)gray->height;
    assert_int_equal(img.width, gray->width);
    assert_int_equal(img.height, gray->height);
    assert_memory_equal(img.pixels, gray->pixels, n);
    if (!has_alpha(name)) {
        if (alpha.pixels != NULL) fail_msg("%s: an alpha it does not have", name);
    } else {
        if (alpha.pixels == NULL) fail_msg("%s: its alpha is lost", name);
        assert_int_equal(alpha.width, img.width);
        assert_int_equal(alpha.height, img.height);
        int w, h, c;
        unsigned char *ga = stbi_load(path, &w, &h, &c, 2);
        assert_non_null(ga);
        size_t transparent = 0;
        for (size_t k = 0; k < n; ++k) {
            assert_int_equal(alpha.pixels[k], ga[2 * k + 1]);
            transparent += alpha.pixels[k] < 255;
        }
        assert_true(transparent > 0);
        stbi_image_free(ga);
    }
    gray_image_free(&alpha);
    gray_image_free(&img);
}

/* Each accepted format and variant loads at its size, pixel for pixel what
 * stb_image makes of it; with its alpha (a PNG's) as well. */
static void accepted_formats_load(void **state) {
    (void)state;
    NO_HANG();
    for (size_t k = 0; k < VALID_COUNT; ++k) {
        char path[128], err[512];
        snprintf(path, sizeof path, "data/hostile/%s", valid[k].name);
        gray_image img;
        if (gray_image_load(path, &img, err, sizeof err) != 0) fail_msg("%s", err);
        assert_int_equal(img.width, valid[k].width);
        assert_int_equal(img.height, valid[k].height);
        int w, h, n;
        unsigned char *ref = stbi_load(path, &w, &h, &n, 1);
        assert_non_null(ref);
        assert_memory_equal(ref, img.pixels, (size_t)w * (size_t)h);
        stbi_image_free(ref);
        assert_alpha_beside(path, valid[k].name, &img);
        gray_image_free(&img);
    }
    gray_image img;
    char err[512];
    if (gray_image_load("data/astronaut.png", &img, err, sizeof err) != 0) fail_msg("%s", err);
    gray_image_free(&img);
}

/* Other formats are refused by their first bytes, before stb_image: the
 * truncated Radiance file that hangs stb_image's HDR loader, and header-only
 * GIF, TGA and PSD files that it reads as all black. */
static void other_formats_are_refused_by_signature(void **state) {
    (void)state;
    NO_HANG();
    const struct {
        const char *name, *what;
    } cases[] = {
        {"hang.hdr", "a Radiance HDR image"},
        {"header_only.gif", "a GIF image"},
        {"header_only.psd", "a Photoshop (PSD) image"},
        {"header_only.tga", "not an image stb_image can read (unknown signature)"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        char path[128];
        snprintf(path, sizeof path, "data/hostile/%s", cases[k].name);
        assert_refused(path, cases[k].what);
        assert_refused(path, accepted);
    }
    /* In memory too: ASCII and bitmap PNM (stb_image reads neither), TIFF, WebP. */
    static const char p2[] = "P2\n1 1\n255\n9\n", p4[] = "P4\n8 1\n\xff",
                      tiff[] = "II*\0\x08\0\0\0", webp[] = "RIFF\0\0\0\0WEBPVP8 ";
    const struct {
        const char *data;
        size_t size;
        const char *what;
    } others[] = {{p2, sizeof p2 - 1, "an ASCII PGM image"},
                  {p4, sizeof p4 - 1, "a PBM (1-bit) image"},
                  {tiff, sizeof tiff - 1, "a TIFF image"},
                  {webp, sizeof webp - 1, "a WebP image"}};
    for (size_t k = 0; k < sizeof others / sizeof others[0]; ++k) {
        gray_image img;
        char err[512];
        assert_int_equal(gray_image_load_memory((const uint8_t *)others[k].data, others[k].size,
                                                "x", &img, err, sizeof err),
                         -1);
        assert_non_null(strstr(err, others[k].what));
        assert_non_null(strstr(err, accepted));
    }
}

/* Every prefix of every valid file is refused, with its alpha asked for
 * too: the payload its header declares must be there, chunk by chunk,
 * segment by segment, row by row.
 * The reviewer's cases: a 54-byte BMP header claiming 64x64, and an
 * 8192x8192 PNG header without data (refused before any allocation). */
static void truncated_files_are_refused(void **state) {
    (void)state;
    NO_HANG();
    for (size_t k = 0; k < VALID_COUNT; ++k) {
        char path[128], err[512];
        snprintf(path, sizeof path, "data/hostile/%s", valid[k].name);
        size_t n;
        uint8_t *data = read_all(path, &n);
        for (size_t cut = 0; cut < n; ++cut) {
            gray_image img, alpha;
            if (gray_image_load_memory(data, cut, valid[k].name, &img, err, sizeof err) == 0 ||
                gray_image_load_memory_alpha(data, cut, valid[k].name, &img, &alpha, err,
                                             sizeof err) == 0)
                fail_msg("%s cut to %zu of %zu bytes loaded", valid[k].name, cut, n);
            assert_true(strncmp(err, valid[k].name, strlen(valid[k].name)) == 0);
        }
        /* and as a file cut just before its end */
        snprintf(path, sizeof path, "%s/%s", scratch, valid[k].name);
        write_file(path, data, n - 1);
        assert_refused(path, "corrupt or truncated image");
        free(data);
    }
    assert_refused("data/hostile/header_only.bmp",
                   "corrupt or truncated image: the file ends before its pixels do");
    assert_refused("data/hostile/header_only.png",
                   "corrupt or truncated image: the PNG has no image data");
}

/* A zero-size image is refused naming its own file, not blamed on the
 * other one (it used to load as 20x0 and fail the template's fit). */
static void zero_size_images_name_their_file(void **state) {
    (void)state;
    NO_HANG();
    assert_refused("data/hostile/zero_height.pgm", "image 20x0 has no pixels");
    assert_refused("data/hostile/zero_width.png", "image 0x16 has no pixels");
    char command[1024], path[128];
    snprintf(path, sizeof path, "%s/err", scratch);
    snprintf(command, sizeof command,
             "%s register data/camera.png data/hostile/zero_height.pgm >/dev/null 2>%s", tool,
             path);
    const int status = system(command);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 2);
    size_t n;
    uint8_t *text = read_all(path, &n);
    text[n] = '\0';
    if (strstr((char *)text, "zero_height.pgm: image 20x0 has no pixels") == NULL ||
        strstr((char *)text, "camera.png") != NULL)
        fail_msg("evoreg register: '%s'", (char *)text);
    free(text);
}

/* A DHT segment whose 16 counts sum to 4080: stb_image 2.27 writes its code
 * lengths past a 257-entry table (inside stbi_info already). */
static void jpeg_huffman_overflow_is_refused(void **state) {
    (void)state;
    NO_HANG();
    assert_refused("data/hostile/dht_overflow.jpg",
                   "a JPEG Huffman table (DHT) whose counts sum to 4080, more than 256");
    /* 257 codes, one past the table, of lengths 9..16. */
    size_t n;
    uint8_t *data = read_all("data/hostile/gray.jpg", &n);
    uint8_t dht[2 + 2 + 17 + 257];
    dht[0] = 0xFF, dht[1] = 0xC4, dht[2] = 0, dht[3] = (uint8_t)(sizeof dht - 2), dht[4] = 0x10;
    static const uint8_t counts[16] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 4, 8, 16, 32, 64, 130};
    memcpy(dht + 5, counts, 16);
    memset(dht + 21, 0, 257);
    uint8_t *bad = malloc(n + sizeof dht);
    memcpy(bad, data, 2), memcpy(bad + 2, dht, sizeof dht),
        memcpy(bad + 2 + sizeof dht, data + 2, n - 2);
    gray_image img;
    char err[512];
    assert_int_equal(gray_image_load_memory(bad, n + sizeof dht, "x.jpg", &img, err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "counts sum to 257, more than 256"));
    free(bad);
    free(data);
}

/* Variants stb_image 2.27 misreads or refuses, and malformed data. */
static void unsupported_and_malformed_are_refused(void **state) {
    (void)state;
    NO_HANG();
    assert_refused("data/hostile/sixteen_bit.ppm",
                   "unsupported image: a PPM with maximum value 65535");
    assert_refused("data/hostile/rle8.bmp", "unsupported image: an RLE-compressed BMP");
    assert_refused("data/hostile/zlib_bomb.png",
                   "the PNG's image data inflates to more than the 20 bytes its header declares");
    /* A flipped bit in each file's data: refused by a CRC, the inflated
     * size or Adler-32, or decoded to a sound image; never a crash. */
    size_t n;
    uint8_t *data = read_all("data/hostile/rgb8.png", &n);
    data[n - 20] ^= 1; /* inside the last IDAT: its CRC catches it */
    gray_image img;
    char err[512];
    assert_int_equal(gray_image_load_memory(data, n, "x.png", &img, err, sizeof err), -1);
    assert_non_null(strstr(err, "PNG chunk IDAT has a bad CRC"));
    free(data);
}

static uint32_t crc32_of(const uint8_t *p, size_t n) {
    uint32_t c = 0xFFFFFFFFu;
    for (size_t k = 0; k < n; ++k) {
        c ^= p[k];
        for (int b = 0; b < 8; ++b) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xFFFFFFFFu;
}

static size_t put_chunk(uint8_t *out, const char *type, const uint8_t *data, uint32_t len) {
    out[0] = (uint8_t)(len >> 24), out[1] = (uint8_t)(len >> 16), out[2] = (uint8_t)(len >> 8),
    out[3] = (uint8_t)len;
    memcpy(out + 4, type, 4);
    if (len > 0) memcpy(out + 8, data, len);
    const uint32_t crc = crc32_of(out + 4, len + 4);
    out[8 + len] = (uint8_t)(crc >> 24), out[9 + len] = (uint8_t)(crc >> 16),
            out[10 + len] = (uint8_t)(crc >> 8), out[11 + len] = (uint8_t)crc;
    return 12 + len;
}

/* The memory bound, told before anything is inflated: an 8192x8192 16-bit
 * RGBA PNG (the reviewer's: 1.05 GB at its peak) with enough image data to
 * pass for one; and a file larger than the limit, refused by its size. */
static void memory_bound_is_told_in_mib(void **state) {
    (void)state;
    NO_HANG();
    const uint32_t idat = 600000;
    uint8_t *png = calloc(1, 8 + 25 + 12 + idat + 12);
    assert_non_null(png);
    memcpy(png, "\x89PNG\r\n\x1A\n", 8);
    const uint8_t ihdr[13] = {0, 0, 0x20, 0, 0, 0, 0x20, 0, 16, 6, 0, 0, 0};
    size_t n = 8 + put_chunk(png + 8, "IHDR", ihdr, 13);
    uint8_t *junk = calloc(1, idat);
    n += put_chunk(png + n, "IDAT", junk, idat);
    n += put_chunk(png + n, "IEND", NULL, 0);
    char path[128];
    snprintf(path, sizeof path, "%s/big16.png", scratch);
    write_file(path, png, n);
    assert_refused(path, "this 8192x8192 16-bit RGBA PNG needs about ");
    assert_refused(path, " MiB to decode, more than the tool's limit of 768 MiB");
    gray_image img;
    char err[512];
    assert_int_equal(gray_image_load(path, &img, err, sizeof err), -1);
    const unsigned long mib = strtoul(strstr(err, "needs about ") + 12, NULL, 10);
    assert_true(mib >= 1024 && mib < 1100);
    free(junk);
    free(png);

    snprintf(path, sizeof path, "%s/huge.pgm", scratch);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs("P5\n30000 30000\n255\n", f);
    fclose(f);
    assert_int_equal(truncate(path, (off_t)TOOL_MAX_DECODE_BYTES + 1), 0); /* sparse */
    assert_refused(path, "MiB, more than the tool's limit of 768 MiB");
}

/* Every prefix and a third of the single-bit flips of every valid file,
 * loaded as gray and (a PNG's decode to two channels) with its alpha:
 * under `make sanitize` stb_image runs instrumented, so any read or write
 * out of bounds, or undefined behaviour, fails here. An input that loads
 * has the size it declares, its alpha too. */
static void flips_never_crash(void **state) {
    (void)state;
    NO_HANG();
    alarm(600);
    for (size_t k = 0; k < VALID_COUNT; ++k) {
        char path[128], err[512];
        snprintf(path, sizeof path, "data/hostile/%s", valid[k].name);
        size_t n;
        uint8_t *data = read_all(path, &n);
        for (size_t at = 0; at < n; ++at)
            for (int bit = at % 3; bit < 8; bit += 3) {
                data[at] ^= (uint8_t)(1 << bit);
                gray_image img, alpha;
                if (gray_image_load_memory(data, n, valid[k].name, &img, err, sizeof err) == 0) {
                    assert_true(img.width >= 1 && img.height >= 1);
                    gray_image_free(&img);
                }
                if (gray_image_load_memory_alpha(data, n, valid[k].name, &img, &alpha, err,
                                                 sizeof err) == 0) {
                    assert_true(img.width >= 1 && img.height >= 1);
                    assert_true(alpha.pixels == NULL ||
                                (alpha.width == img.width && alpha.height == img.height));
                    gray_image_free(&alpha);
                    gray_image_free(&img);
                }
                data[at] ^= (uint8_t)(1 << bit);
            }
        free(data);
    }
}

int main(int argc, char **argv) {
    (void)argc;
    /* build/.../tests/test_tool_image -> build/.../evoreg */
    snprintf(tool, sizeof tool, "%s", argv[0]);
    char *slash = strrchr(tool, '/');
    if (slash == NULL) return fprintf(stderr, "run me by my path\n"), 1;
    strcpy(slash, "/../evoreg");
    strcpy(scratch, "/tmp/evoreg-image-XXXXXX");
    if (mkdtemp(scratch) == NULL) return perror("mkdtemp"), 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(accepted_formats_load),
        cmocka_unit_test(other_formats_are_refused_by_signature),
        cmocka_unit_test(truncated_files_are_refused),
        cmocka_unit_test(zero_size_images_name_their_file),
        cmocka_unit_test(jpeg_huffman_overflow_is_refused),
        cmocka_unit_test(unsupported_and_malformed_are_refused),
        cmocka_unit_test(memory_bound_is_told_in_mib),
        cmocka_unit_test(flips_never_crash),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    char command[128];
    snprintf(command, sizeof command, "rm -rf %s", scratch);
    if (system(command) != 0) fprintf(stderr, "could not remove %s\n", scratch);
    return failed;
}
