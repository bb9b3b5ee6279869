#include "validate.h"

#include "footprint_cache.h"
#include "numeric.h"
#include "optimiser.h"
#include "workspace.h"

namespace evoreg {

namespace {

constexpr uint32_t kMaxCacheSlots = 1024;

bool coordinate_ok(int32_t v) { return v >= -EVOREG_MAX_DIMENSION && v <= EVOREG_MAX_DIMENSION; }

}  // namespace

evoreg_status check_dimensions(int32_t width, int32_t height) {
    if (width <= 0 || height <= 0) return EVOREG_ERR_IMAGE_SIZE;
    if (width > EVOREG_MAX_DIMENSION || height > EVOREG_MAX_DIMENSION) return EVOREG_ERR_TOO_LARGE;
    return EVOREG_OK;
}

evoreg_status check_image(const evoreg_image *image) {
    if (image == nullptr || image->pixels == nullptr) return EVOREG_ERR_NULL;
    const evoreg_status st = check_dimensions(image->width, image->height);
    if (st != EVOREG_OK) return st;
    if (image->stride < static_cast<size_t>(image->width)) return EVOREG_ERR_STRIDE;
    // The last pixel's offset, stride * (height - 1) + width - 1, must fit.
    if (image->stride > (SIZE_MAX - size_t(image->width)) / size_t(image->height))
        return EVOREG_ERR_TOO_LARGE;
    return EVOREG_OK;
}

evoreg_status check_config(const evoreg_config *cfg, int32_t scene_w, int32_t scene_h,
                           int32_t tmpl_w, int32_t tmpl_h, Geometry *g) {
    if (cfg == nullptr) return EVOREG_ERR_NULL;
    if (optimiser_for(cfg->method) == nullptr) return EVOREG_ERR_METHOD;
    if (!real_is_finite(cfg->s_min) || !real_is_finite(cfg->s_max) || !(cfg->s_min > 0) ||
        cfg->s_min > cfg->s_max)
        return EVOREG_ERR_SCALE;
    if (cfg->x_min > cfg->x_max || cfg->y_min > cfg->y_max || !coordinate_ok(cfg->x_min) ||
        !coordinate_ok(cfg->x_max) || !coordinate_ok(cfg->y_min) || !coordinate_ok(cfg->y_max))
        return EVOREG_ERR_BOUNDS;
    if (!real_is_finite(cfg->penalty) || cfg->penalty < 0) return EVOREG_ERR_CONFIG;
    if (cfg->budget == 0) return EVOREG_ERR_BUDGET;
    if (cfg->cache_slots == 0 || cfg->cache_slots > kMaxCacheSlots) return EVOREG_ERR_CONFIG;
    if (cfg->grid_stride < 1 || !real_is_finite(cfg->scale_step) || !(cfg->scale_step > 0))
        return EVOREG_ERR_CONFIG;

    Geometry out;
    out.fw_min = real_scaled_len(tmpl_w, cfg->s_min);
    out.fh_min = real_scaled_len(tmpl_h, cfg->s_min);
    out.fw_max = real_scaled_len(tmpl_w, cfg->s_max);
    out.fh_max = real_scaled_len(tmpl_h, cfg->s_max);
    if (out.fw_max > EVOREG_MAX_DIMENSION || out.fh_max > EVOREG_MAX_DIMENSION)
        return EVOREG_ERR_TOO_LARGE;
    if (out.fw_min > scene_w || out.fh_min > scene_h) return EVOREG_ERR_NO_FIT;

    const size_t cache = FootprintCache::bytes(cfg->cache_slots,
                                               size_t(out.fw_max) * size_t(out.fh_max));
    if (cache > SIZE_MAX - kAlign) return EVOREG_ERR_TOO_LARGE;
    out.workspace_bytes = (kAlign - 1) + cache;
    *g = out;
    return EVOREG_OK;
}

}  // namespace evoreg
