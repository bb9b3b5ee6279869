#include "paper_case.h"

#include <stdio.h>

const crop_spec paper_crop = {109, 117, 85, 69, 2.0};

int synth_template(const gray_image *scene, const crop_spec *spec, gray_image *tmpl,
                   evoreg_pose *truth, char *err, size_t err_size) {
    if (spec->x < 0 || spec->y < 0 || spec->width < 1 || spec->height < 1 ||
        spec->x > scene->width - spec->width || spec->y > scene->height - spec->height) {
        snprintf(err, err_size, "crop %d,%d,%d,%d is not inside the %dx%d scene", spec->x, spec->y,
                 spec->width, spec->height, scene->width, scene->height);
        return -1;
    }
    if (!(spec->upscale > 0) || spec->width * spec->upscale > EVOREG_MAX_DIMENSION ||
        spec->height * spec->upscale > EVOREG_MAX_DIMENSION) {
        snprintf(err, err_size, "upscale %g is out of range", spec->upscale);
        return -1;
    }
    const evoreg_image region = {scene->pixels + (size_t)spec->y * (size_t)scene->width + (size_t)spec->x,
                                 spec->width, spec->height, (size_t)scene->width};
    const int32_t w = (int32_t)(spec->width * spec->upscale + 0.5);
    const int32_t h = (int32_t)(spec->height * spec->upscale + 0.5);
    if (gray_image_alloc(tmpl, w < 1 ? 1 : w, h < 1 ? 1 : h) != 0) {
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    const evoreg_status st = evoreg_resample(&region, tmpl->pixels, tmpl->width, tmpl->height,
                                             (size_t)tmpl->width);
    if (st != EVOREG_OK) {
        snprintf(err, err_size, "resampling failed: %s", evoreg_status_string(st));
        gray_image_free(tmpl);
        return -1;
    }
    truth->x = spec->x;
    truth->y = spec->y;
    truth->s = (evoreg_real)(1.0 / spec->upscale);
    return 0;
}
