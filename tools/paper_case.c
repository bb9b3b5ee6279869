#include "paper_case.h"

#include <math.h>
#include <stdio.h>

const crop_spec paper_crop = {109, 117, 85, 69, 2.0};

static int crop_upscaled(const gray_image *scene, const crop_spec *spec, gray_image *tmpl,
                         char *err, size_t err_size) {
    if (spec->x < 0 || spec->y < 0 || spec->width < 1 || spec->height < 1 ||
        spec->x > scene->width - spec->width || spec->y > scene->height - spec->height) {
        snprintf(err, err_size, "--crop: %d,%d,%d,%d is not inside the %dx%d scene", spec->x,
                 spec->y, spec->width, spec->height, scene->width, scene->height);
        return -1;
    }
    const double w = floor(spec->width * spec->upscale + 0.5);
    const double h = floor(spec->height * spec->upscale + 0.5);
    if (!(spec->upscale > 0) || w < 1 || h < 1 || w > EVOREG_MAX_DIMENSION ||
        h > EVOREG_MAX_DIMENSION || w * h > TOOL_MAX_PIXELS) {
        snprintf(err, err_size, "--upscale: %g makes a %.0fx%.0f template, outside 1..%d a side "
                 "and %ld pixels", spec->upscale, w, h, EVOREG_MAX_DIMENSION, TOOL_MAX_PIXELS);
        return -1;
    }
    const evoreg_image region = {scene->pixels + (size_t)spec->y * (size_t)scene->width + (size_t)spec->x,
                                 spec->width, spec->height, (size_t)scene->width};
    if (gray_image_alloc(tmpl, (int32_t)w, (int32_t)h) != 0) {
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
    return 0;
}

int synth_case(const gray_image *scene, const crop_spec *spec, const distortion_list *distortions,
               uint64_t seed, gray_image *tmpl, evoreg_pose *truth, char *err, size_t err_size) {
    if (crop_upscaled(scene, spec, tmpl, err, err_size) != 0) return -1;
    const int32_t w0 = tmpl->width, h0 = tmpl->height;
    if (distortions != NULL && distortion_apply_all(distortions, seed, tmpl, err, err_size) != 0) {
        gray_image_free(tmpl);
        return -1;
    }
    truth->x = spec->x;
    truth->y = spec->y;
    truth->s = (evoreg_real)(1.0 / spec->upscale);
    if (tmpl->width == w0 && tmpl->height == h0) return 0;
    const double s = sqrt((double)spec->width / tmpl->width * ((double)spec->height / tmpl->height));
    int32_t fw = 1, fh = 1;
    if (evoreg_footprint(tmpl->width, tmpl->height, (evoreg_real)s, &fw, &fh) != EVOREG_OK) {
        snprintf(err, err_size, "the distorted template has no footprint at scale %g", s);
        gray_image_free(tmpl);
        return -1;
    }
    truth->s = (evoreg_real)s;
    truth->x = (int32_t)floor(spec->x + 0.5 * (spec->width - fw) + 0.5);
    truth->y = (int32_t)floor(spec->y + 0.5 * (spec->height - fh) + 0.5);
    return 0;
}
