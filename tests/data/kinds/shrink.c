/*
 * shrink - how tests/data/kinds/native/{grass,gravel,retina}.png were made
 * (see PROVENANCE.md): a gray PNG resized with stb_image_resize's default
 * filter and written with stb_image_write, whose deflate is zlib's at level 9
 * (stb's own stores noise-like textures almost uncompressed). Not built by
 * the Makefile:
 *
 *   cc -std=c99 -O2 -I/usr/include/stb tests/data/kinds/shrink.c -lstb -lz -lm -o /tmp/shrink
 *   /tmp/shrink IN.png OUT.png W H
 */
#include <stdio.h>
#include <stdlib.h>

#include <zlib.h>

#include <stb_image.h>
#include <stb_image_resize.h>

static unsigned char *zlib_compress(unsigned char *data, int len, int *out_len, int quality) {
    (void)quality;
    uLongf n = compressBound((uLong)len);
    unsigned char *out = malloc(n);
    if (out == NULL || compress2(out, &n, data, (uLong)len, 9) != Z_OK) {
        free(out);
        return NULL;
    }
    *out_len = (int)n;
    return out;
}

#define STBIW_ZLIB_COMPRESS zlib_compress
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: shrink IN.png OUT.png W H\n");
        return 2;
    }
    const int ow = atoi(argv[3]), oh = atoi(argv[4]);
    int w = 0, h = 0, n = 0;
    unsigned char *in = stbi_load(argv[1], &w, &h, &n, 1);
    if (in == NULL || ow < 1 || oh < 1) {
        fprintf(stderr, "shrink: cannot read %s or bad size\n", argv[1]);
        return 2;
    }
    unsigned char *out = malloc((size_t)ow * (size_t)oh);
    if (out == NULL || !stbir_resize_uint8(in, w, h, w, out, ow, oh, ow, 1) ||
        !stbi_write_png(argv[2], ow, oh, 1, out, ow)) {
        fprintf(stderr, "shrink: cannot resize or write %s\n", argv[2]);
        return 2;
    }
    stbi_image_free(in);
    free(out);
    return 0;
}
