// Input checks shared by every entry point, and the sizes derived from a
// valid config. Each returns the status that names the first problem found.
#ifndef EVOREG_VALIDATE_H
#define EVOREG_VALIDATE_H

#include <stddef.h>
#include <stdint.h>

#include "../../include/evoreg.h"
#include "../common/numeric.h"
#include "../optim/settings.h"

namespace evoreg {

// What a valid config implies for given image sizes.
struct Geometry {
    int32_t fw_min, fh_min;    // footprint at s_min
    int32_t fw_max, fh_max;    // footprint at s_max
    size_t preprocess_bytes;   // the pyramid, or the simplex's box-filtered images
    size_t optimiser_bytes;    // genetic, swarm: the population
    size_t turned_bytes;       // with rotation: a turned footprint's room (and auto's search)
    size_t workspace_bytes;    // what evoreg_workspace_size() reports
    // The workspace's plan (workspace_plan.h): the cache's largest entry
    // and its pool's bytes, the first stored pyramid levels, whether
    // anything is streamed.
    size_t cache_area, cache_pool;
    int scene_from, tmpl_from;
    bool streams;
};

evoreg_status check_dimensions(int32_t width, int32_t height);
// A footprint corner within +-EVOREG_MAX_DIMENSION on both axes.
bool position_ok(int32_t x, int32_t y);
evoreg_status check_image(const evoreg_image *image);
// A config's mask (evoreg_config's mask): none, or the template's size with
// a stride at least its width and a pixel that counts; else
// EVOREG_ERR_MASK (EVOREG_ERR_CONFIG for any mask in a build without masks,
// EVOREG_MASKS 0). Reads its pixels.
evoreg_status check_mask(const evoreg_image &mask, int32_t tmpl_w, int32_t tmpl_h);
// Whether a (checked) config's mask leaves some template pixel out: a mask
// that counts every pixel runs, and is sized, as none. Reads its pixels.
bool masks_pixels(const evoreg_config &cfg);

// Copies the caller's config into *out, reading no more than its size
// field says (evoreg.h, the ABI rule): EVOREG_ERR_NULL, or
// EVOREG_ERR_CONFIG_SIZE for a size this library does not take, checked
// first; then the image sizes' own statuses (check_dimensions(), or
// check_image() of scene then template). The fields past the caller's size
// (those a later header appended) are what evoreg_config_init() sets for
// these images. Read once: the run uses the copy, whatever the callback
// does to the caller's.
evoreg_status copy_config(const evoreg_config *cfg, int32_t scene_w, int32_t scene_h,
                          int32_t tmpl_w, int32_t tmpl_h, evoreg_config *out);
evoreg_status copy_config(const evoreg_config *cfg, const evoreg_image *scene,
                          const evoreg_image *tmpl, evoreg_config *out);

// The caller's size field, if this library takes it (evoreg.h, the ABI
// rule): EVOREG_ERR_NULL, EVOREG_ERR_CONFIG_SIZE or EVOREG_OK.
evoreg_status config_size(const evoreg_config *cfg, uint32_t *size);

// The evaluation budget a run of cfg uses (evoreg_budget()): its own, or
// for 0 the library's choice, EVOREG_TURNED_BUDGET with an angle range,
// else EVOREG_BUDGET. The copy above has it in its budget.
uint32_t budget_of(const evoreg_config &cfg);

// The copy itself, for any size up to sizeof(evoreg_config) and valid image
// sizes: *out is config_defaults() for them with the first `size` bytes of
// *cfg over it.
void config_over_defaults(const evoreg_config *cfg, size_t size, int32_t scene_w, int32_t scene_h,
                          int32_t tmpl_w, int32_t tmpl_h, evoreg_config *out);

// evoreg_config_init()'s defaults for valid image sizes (api.cpp), the one
// source of them: true if the smallest default footprint fits the scene
// (else evoreg_config_init() refuses them with EVOREG_ERR_NO_FIT, and *cfg
// still holds every default, the bounds then empty).
bool config_defaults(int32_t scene_w, int32_t scene_h, int32_t tmpl_w, int32_t tmpl_h,
                     evoreg_config *cfg);

// Checks cfg against the image sizes (which must already be valid) and
// fills *geometry.
evoreg_status check_config(const evoreg_config *cfg, int32_t scene_w, int32_t scene_h,
                           int32_t tmpl_w, int32_t tmpl_h, Geometry *geometry);

}  // namespace evoreg

#endif
