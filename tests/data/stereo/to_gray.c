/* to_gray SRC OUT.png: SRC (PNG, PPM or PGM) as an 8-bit gray PNG, gray by
 * stb_image's rule (77 R + 150 G + 29 B) >> 8, the evoreg tool's; a gray
 * source's values unchanged. How the files in this folder were made (see
 * PROVENANCE.md): cc -I/usr/include/stb to_gray.c -o to_gray -lm */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

int main(int argc, char **argv) {
    int w, h, n;
    if (argc != 3) return 2;
    unsigned char *p = stbi_load(argv[1], &w, &h, &n, 1);
    if (p == NULL) return 1;
    return stbi_write_png(argv[2], w, h, 1, p, w) ? 0 : 1;
}
