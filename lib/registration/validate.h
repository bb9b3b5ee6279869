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

// Copies the caller's config into *out, reading no more than its size
// field says (evoreg.h, the ABI rule): EVOREG_ERR_NULL, or
// EVOREG_ERR_CONFIG_SIZE for a size this library does not take. Read once:
// the run uses the copy, whatever the callback does to the caller's.
evoreg_status copy_config(const evoreg_config *cfg, evoreg_config *out);

// Checks cfg against the image sizes (which must already be valid) and
// fills *geometry.
evoreg_status check_config(const evoreg_config *cfg, int32_t scene_w, int32_t scene_h,
                           int32_t tmpl_w, int32_t tmpl_h, Geometry *geometry);

}  // namespace evoreg

#endif
