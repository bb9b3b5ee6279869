/* Test cases made from a scene: a region upscaled with the objective's own
 * bilinear rule, and the paper's case of DESIGN.md. */
#ifndef EVOREG_TOOL_PAPER_CASE_H
#define EVOREG_TOOL_PAPER_CASE_H

#include "../include/evoreg.h"
#include "image_io.h"

typedef struct crop_spec {
    int32_t x, y, width, height;  /* the region of the scene */
    double upscale;               /* template = region * upscale */
} crop_spec;

/* The paper's case: the 85x69 region at (109, 117), upscaled by 2. */
extern const crop_spec paper_crop;

/* Make the template of spec from scene and write the pose at which it
 * truly sits, (x, y, 1 / upscale). 0 on success; -1 with a reason in err. */
int synth_template(const gray_image *scene, const crop_spec *spec, gray_image *tmpl,
                   evoreg_pose *truth, char *err, size_t err_size);

#endif
