/* Test cases made from a scene: a region upscaled with the objective's own
 * bilinear rule, optionally distorted, and the pose at which it truly sits;
 * the paper's case (the manual, "bench --paper-case"). */
#ifndef EVOREG_TOOL_PAPER_CASE_H
#define EVOREG_TOOL_PAPER_CASE_H

#include "../include/evoreg.h"
#include "distort.h"
#include "image_io.h"

typedef struct crop_spec {
    int32_t x, y, width, height;  /* the region of the scene */
    double upscale;               /* template = region * upscale */
    /* The region turned about its centre by this many degrees
     * (evoreg_turned_pose's convention: positive clockwise on screen); 0:
     * the region as it is. */
    double angle;
} crop_spec;

/* The paper's case: the 85x69 region at (109, 117), upscaled by 2. */
extern const crop_spec paper_crop;

/* Make the template of spec from scene, apply the distortions (seeded by
 * seed) and write the pose at which it truly sits, turned by spec->angle
 * (a turned region's template is the scene's bilinear sample at each of its
 * pixel centres' places in the turned region, which must lie inside the
 * scene). Without a change of size that is (x, y, 1 / upscale). A distortion that changes the template's size
 * to W' x H' (stretch) makes the truth the uniform scale closest to the
 * region's w x h, s = sqrt((w / W') * (h / H')) (geometric mean of the two
 * axes' scales), placed so that its footprint's centre is the region's
 * centre. 0 on success; -1 with a reason in err. */
int synth_case(const gray_image *scene, const crop_spec *spec, const distortion_list *distortions,
               uint64_t seed, gray_image *tmpl, evoreg_pose *truth, char *err, size_t err_size);

#endif
