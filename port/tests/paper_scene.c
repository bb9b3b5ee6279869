/* Host helper of the port's build: decodes the paper case's scene (a
 * 256x256 8-bit gray PNG, tests/data/astronaut.png) to its raw bytes, which
 * the whole-registration benchmark includes (target_register.cpp), on the
 * board and on the host alike.  paper_scene IN.png OUT.raw */
#include <stdio.h>

#include <stb_image.h> /* Debian's libstb-dev: -I/usr/include/stb -lstb */

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: paper_scene IN.png OUT.raw\n");
        return 2;
    }
    int w = 0, h = 0, channels = 0;
    unsigned char *px = stbi_load(argv[1], &w, &h, &channels, 1);
    if (px == NULL || w != 256 || h != 256 || channels != 1) {
        fprintf(stderr, "%s: not a 256x256 gray PNG\n", argv[1]);
        return 1;
    }
    FILE *out = fopen(argv[2], "wb");
    if (out == NULL || fwrite(px, 1, 65536, out) != 65536 || fclose(out) != 0) {
        fprintf(stderr, "%s: cannot write\n", argv[2]);
        return 1;
    }
    stbi_image_free(px);
    return 0;
}
