/* One registration, run by the same source compiled in the float build
 * (parity_run_float) and in the fixed build (parity_run_fixed), with
 * mode-independent types, so that one test can compare the two. */
#ifndef EVOREG_TEST_PARITY_H
#define EVOREG_TEST_PARITY_H

#include <stdint.h>

typedef struct parity_result {
    int status;           /* evoreg_status */
    int32_t x, y, fw, fh; /* the pose found and its footprint */
    double s, error;
    uint32_t evaluations;
    int32_t saturated;
} parity_result;

/* The method (an evoreg_method number, plus PARITY_PAPER for the paper's
 * pre-processing instead of the pyramid) on the benchmark's bounds: x, y in
 * [0, scene_w - 1] x [0, scene_h - 1], s in [0.2, 1.5], budget 1000. */
#define PARITY_PAPER 0x100
parity_result parity_run_float(const uint8_t *scene, int32_t scene_w, int32_t scene_h,
                               const uint8_t *tmpl, int32_t tmpl_w, int32_t tmpl_h, int method,
                               uint64_t seed);
parity_result parity_run_fixed(const uint8_t *scene, int32_t scene_w, int32_t scene_h,
                               const uint8_t *tmpl, int32_t tmpl_w, int32_t tmpl_h, int method,
                               uint64_t seed);

#endif
