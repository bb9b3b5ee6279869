/* Runs the README's C example (readme_example.awk makes it a function) as
 * make check-install builds it against each installed build: a 256x256
 * noise scene and its 85x69 region at (109, 117) upscaled by 2 to 170x138
 * with evoreg_resample(), the sizes the example's static workspace is
 * sized for. The example prints the pose; make check-install reads it. */
#include <stdint.h>

#include <evoreg.h>

void readme_example(const uint8_t *scene_pixels, const uint8_t *tmpl_pixels);

int main(void) {
    static uint8_t scene[256 * 256], tmpl[170 * 138];
    uint32_t state = 2024;
    for (int i = 0; i < 256 * 256; ++i) {
        state = state * 1103515245u + 12345u;
        scene[i] = (uint8_t)(state >> 24);
    }
    const evoreg_image region = {scene + 117 * 256 + 109, 85, 69, 256};
    if (evoreg_resample(&region, tmpl, 170, 138, 170) != EVOREG_OK) return 1;
    readme_example(scene, tmpl);
    return 0;
}
