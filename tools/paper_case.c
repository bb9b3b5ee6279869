#include "paper_case.h"

#include <math.h>
#include <stdio.h>

const crop_spec paper_crop = {109, 117, 85, 69, 2.0, 0.0};

/* The template's size for spec, round(W*F) x round(H*F): 0, or -1 with the
 * reason in err. */
static int template_size(const crop_spec *spec, int32_t *w, int32_t *h, char *err,
                         size_t err_size) {
    const double tw = floor(spec->width * spec->upscale + 0.5);
    const double th = floor(spec->height * spec->upscale + 0.5);
    if (!(spec->upscale > 0) || tw < 1 || th < 1 || tw > EVOREG_MAX_DIMENSION ||
        th > EVOREG_MAX_DIMENSION || tw * th > TOOL_MAX_PIXELS) {
        snprintf(err, err_size, "--upscale: %g makes a %.0fx%.0f template, outside 1..%d a side "
                 "and %ld pixels", spec->upscale, tw, th, EVOREG_MAX_DIMENSION, TOOL_MAX_PIXELS);
        return -1;
    }
    *w = (int32_t)tw, *h = (int32_t)th;
    return 0;
}

/* The scene's bilinear sample at (px, py) in pixel-edge coordinates (pixel
 * centres at half-integers), neighbours clamped to the scene, rounded. */
static uint8_t bilinear(const gray_image *scene, double px, double py) {
    const double fx = px - 0.5, fy = py - 0.5, x0 = floor(fx), y0 = floor(fy);
    const double wx = fx - x0, wy = fy - y0;
    double sum = 0;
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
            double xi = x0 + dx, yi = y0 + dy;
            xi = xi < 0 ? 0 : xi > scene->width - 1 ? scene->width - 1 : xi;
            yi = yi < 0 ? 0 : yi > scene->height - 1 ? scene->height - 1 : yi;
            const double weight = (dx ? wx : 1 - wx) * (dy ? wy : 1 - wy);
            sum += weight * scene->pixels[(size_t)yi * (size_t)scene->width + (size_t)xi];
        }
    const double v = floor(sum + 0.5);
    return (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
}

/* The template of spec's region turned by spec->angle about its centre
 * (evoreg_turned_pose's convention): template pixel (i, j) lies at
 * ((i + 0.5) w / W', (j + 0.5) h / H') in the unturned region, as the
 * library resamples a template into its footprint, and takes the scene's
 * sample at that place turned. The turned region must lie inside the
 * scene. */
static int crop_turned(const gray_image *scene, const crop_spec *spec, gray_image *tmpl, char *err,
                       size_t err_size) {
    static const double pi = 3.14159265358979323846;
    const double a = spec->angle * pi / 180, c = cos(a), s = sin(a);
    const double hw = 0.5 * spec->width, hh = 0.5 * spec->height;
    const double cx = spec->x + hw, cy = spec->y + hh;
    /* The turned region's corners: its extent about the centre. */
    const double ex = fabs(c) * hw + fabs(s) * hh, ey = fabs(s) * hw + fabs(c) * hh;
    if (cx - ex < -1e-9 || cy - ey < -1e-9 || cx + ex > scene->width + 1e-9 ||
        cy + ey > scene->height + 1e-9) {
        snprintf(err, err_size, "--crop: %d,%d,%d,%d turned by %g degrees (--angle) reaches "
                 "[%.1f, %.1f] x [%.1f, %.1f], not inside the %dx%d scene", spec->x, spec->y,
                 spec->width, spec->height, spec->angle, cx - ex, cx + ex, cy - ey, cy + ey,
                 scene->width, scene->height);
        return -1;
    }
    int32_t w, h;
    if (template_size(spec, &w, &h, err, err_size) != 0) return -1;
    if (gray_image_alloc(tmpl, w, h) != 0) {
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    for (int32_t j = 0; j < h; ++j)
        for (int32_t i = 0; i < w; ++i) {
            const double u = (i + 0.5) * spec->width / w - hw, v = (j + 0.5) * spec->height / h - hh;
            tmpl->pixels[(size_t)j * (size_t)w + (size_t)i] =
                bilinear(scene, cx + c * u - s * v, cy + s * u + c * v);
        }
    return 0;
}

static int crop_upscaled(const gray_image *scene, const crop_spec *spec, gray_image *tmpl,
                         char *err, size_t err_size) {
    if (spec->x < 0 || spec->y < 0 || spec->width < 1 || spec->height < 1 ||
        spec->x > scene->width - spec->width || spec->y > scene->height - spec->height) {
        snprintf(err, err_size, "--crop: %d,%d,%d,%d is not inside the %dx%d scene", spec->x,
                 spec->y, spec->width, spec->height, scene->width, scene->height);
        return -1;
    }
    if (spec->angle != 0) return crop_turned(scene, spec, tmpl, err, err_size);
    int32_t w, h;
    if (template_size(spec, &w, &h, err, err_size) != 0) return -1;
    const evoreg_image region = {scene->pixels + (size_t)spec->y * (size_t)scene->width + (size_t)spec->x,
                                 spec->width, spec->height, (size_t)scene->width};
    if (gray_image_alloc(tmpl, w, h) != 0) {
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
