#include "validate.h"

#include "../objective/footprint_cache.h"
#include "../kernels/mask.h"
#include "../common/numeric.h"
#include "../optim/method_spec.h"
#include "../methods/pyramid_search.h"
#include "../methods/turned_search.h"
#include "../objective/turned_objective.h"
#include "../common/workspace.h"
#include "workspace_plan.h"

namespace evoreg {

namespace {

bool coordinate_ok(int32_t v) { return v >= -EVOREG_MAX_DIMENSION && v <= EVOREG_MAX_DIMENSION; }

// The config's numbers as the library's: float, or Q16.16 raw integers.
real R(evoreg_real v) { return real_from_api(v); }

// One row of the header's table of ranges (EVOREG_CONFIG_LIMITS): whether
// the config's method reads the field, then whether its value lies in the
// row's range. The ends are template arguments, constants converted at
// compile time (in the fixed build real(double) is consteval): no floating
// point reaches the code. A row of a method outside the build's set
// compiles to nothing.
// Built: method_built(Method), asked where the row is expanded (a
// consteval call on a template argument trips some compilers).
template <int32_t Method, int Flags, bool Built>
bool row_read(const evoreg_config &c, bool pyramid) {
    if constexpr ((Flags & EVOREG_LIMIT_EVERY) != 0) {
        return true;
    } else if constexpr ((Flags & EVOREG_LIMIT_PYRAMID) != 0) {
        return pyramid;
    } else if constexpr (!Built) {
        return false;
    } else {
        return enum_value(c.method) == Method;
    }
}

// Ends: a class whose static low() and high() give the row's ends (a class,
// not double template arguments, which not every compiler takes).
template <int Kind, int Flags, typename Ends, typename Field>
bool row_holds(const Field &field) {
    if constexpr (Kind == EVOREG_LIMIT_REAL) {
        constexpr real lo = real(Ends::low()), hi = real(Ends::high());
        return api_real_in(field, lo, hi, Flags & (EVOREG_LIMIT_OPEN_LO | EVOREG_LIMIT_OPEN_HI));
    } else {
        static_assert(Ends::low() >= 0 && Ends::high() <= 4294967295.0 &&
                          (Flags & (EVOREG_LIMIT_OPEN_LO | EVOREG_LIMIT_OPEN_HI)) == 0,
                      "an int row is a closed range of uint32_t");
        const uint32_t v = uint32_t(field);  // an int32_t below 0: above every hi
        if ((Flags & EVOREG_LIMIT_OR_ZERO) != 0 && v == 0) return true;
        return count_in(v, uint32_t(Ends::low()), uint32_t(Ends::high()));
    }
}

// Whether the row of the field at this offset is checked: in a build
// without rotation the angles' are not, for check_config() refuses any
// range but [0, 0] there, with the status the rows give (EVOREG_ERR_CONFIG,
// as does every row after them and every check between).
constexpr bool row_checked(size_t offset) {
    return kRotationBuilt || (offset != offsetof(evoreg_config, angle_min) &&
                              offset != offsetof(evoreg_config, angle_max));
}

// Every row, in the table's order: EVOREG_ERR_BUDGET for the budget, else
// EVOREG_ERR_CONFIG.
evoreg_status check_limits(const evoreg_config &c) {
    const bool pyramid = uses_pyramid(c);
#define EVOREG_LIMIT_CHECK_(field, method, kind, lo, hi, flags)                              \
    {                                                                                        \
        struct Ends {                                                                        \
            static constexpr double low() { return lo; }                                     \
            static constexpr double high() { return hi; }                                    \
        };                                                                                   \
        if (row_checked(offsetof(evoreg_config, field)) &&                                   \
            row_read<method, flags, method_built(method)>(c, pyramid) &&                     \
            !row_holds<kind, flags, Ends>(c.field))                                          \
            return offsetof(evoreg_config, field) == offsetof(evoreg_config, budget)         \
                       ? EVOREG_ERR_BUDGET                                                   \
                       : EVOREG_ERR_CONFIG;                                                  \
    }
    EVOREG_CONFIG_LIMITS(EVOREG_LIMIT_CHECK_)
#undef EVOREG_LIMIT_CHECK_
    return EVOREG_OK;
}

// The pre-processing the method reads, if it reads one, then the method's
// own rules (its MethodSpec's check).
evoreg_status check_method(const evoreg_config &c, const MethodSpec &spec, const ImageSizes &sizes) {
    const int32_t preprocess = enum_value(c.preprocess);
    if (spec.reads_preprocess() &&
        (preprocess < EVOREG_PREPROCESS_NONE || preprocess > EVOREG_PREPROCESS_PYRAMID ||
         (spec.preprocessings & preprocessing_bit(preprocess)) == 0))
        return EVOREG_ERR_CONFIG;
    return spec.check(c, sizes);
}

}  // namespace

bool position_ok(int32_t x, int32_t y) { return coordinate_ok(x) && coordinate_ok(y); }

evoreg_status check_dimensions(int32_t width, int32_t height) {
    if (width <= 0 || height <= 0) return EVOREG_ERR_IMAGE_SIZE;
    if (width > EVOREG_MAX_DIMENSION || height > EVOREG_MAX_DIMENSION) return EVOREG_ERR_TOO_LARGE;
    return EVOREG_OK;
}

evoreg_status check_mask(const evoreg_image &mask, int32_t tmpl_w, int32_t tmpl_h) {
    if (mask.pixels == nullptr) return EVOREG_OK;
    if (!kMaskBuilt) return EVOREG_ERR_CONFIG;
    if (mask.width != tmpl_w || mask.height != tmpl_h || mask.stride < size_t(mask.width) ||
        mask.stride > (SIZE_MAX - size_t(mask.width)) / size_t(mask.height))
        return EVOREG_ERR_MASK;
    return mask_count(mask.pixels, mask.stride, mask.width, mask.height) == 0 ? EVOREG_ERR_MASK
                                                                              : EVOREG_OK;
}

bool masks_pixels(const evoreg_config &cfg) {
    const evoreg_image &m = cfg.mask;
    if (!kMaskBuilt || m.pixels == nullptr) return false;
    return mask_count(m.pixels, m.stride, m.width, m.height) < uint64_t(m.width) * uint64_t(m.height);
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

void config_over_defaults(const evoreg_config *cfg, size_t size, int32_t scene_w, int32_t scene_h,
                          int32_t tmpl_w, int32_t tmpl_h, evoreg_config *out) {
    // What evoreg_config_init() sets for these images, the fields past the
    // caller's size included (whether or not the defaults fit: the
    // caller's own scale limits may), under the caller's bytes.
    evoreg_config c;
    config_defaults(scene_w, scene_h, tmpl_w, tmpl_h, &c);
    // But the objective: a caller built before it was a field gets what its
    // library computed, the paper's (and its workspace, without ZNCC's rows).
    if (size < offsetof(evoreg_config, objective) + sizeof c.objective) c.objective = EVOREG_OBJECTIVE_SSD;
    const evoreg_image no_mask = c.mask;
    __builtin_memcpy(&c, cfg, size);
    // A size that ends inside the mask would leave part of a pointer the
    // caller's: none unless the caller's holds the whole of it.
    if (size < offsetof(evoreg_config, mask) + sizeof c.mask) c.mask = no_mask;
    // Budget 0: the library's, once here, so that every reader of the copy
    // (the run, the methods' sizes, the coarse work's allowance) sees it.
    c.budget = budget_of(c);
    *out = c;
}

uint32_t budget_of(const evoreg_config &cfg) {
    if (cfg.budget != 0) return cfg.budget;
    // (A build without rotation refuses an angle range: its budget is moot.)
    return kRotationBuilt && asks_rotation(cfg) ? EVOREG_TURNED_BUDGET : EVOREG_BUDGET;
}

evoreg_status config_size(const evoreg_config *cfg, uint32_t *size) {
    if (cfg == nullptr) return EVOREG_ERR_NULL;
    __builtin_memcpy(size, &cfg->size, sizeof *size);
    if (*size < EVOREG_CONFIG_SIZE_MIN || *size > sizeof(evoreg_config)) return EVOREG_ERR_CONFIG_SIZE;
    return EVOREG_OK;
}

evoreg_status copy_config(const evoreg_config *cfg, int32_t scene_w, int32_t scene_h,
                          int32_t tmpl_w, int32_t tmpl_h, evoreg_config *out) {
    uint32_t size;
    evoreg_status st = config_size(cfg, &size);
    if (st == EVOREG_OK) st = check_dimensions(scene_w, scene_h);
    if (st == EVOREG_OK) st = check_dimensions(tmpl_w, tmpl_h);
    if (st != EVOREG_OK) return st;
    config_over_defaults(cfg, size, scene_w, scene_h, tmpl_w, tmpl_h, out);
    return EVOREG_OK;
}

evoreg_status copy_config(const evoreg_config *cfg, const evoreg_image *scene,
                          const evoreg_image *tmpl, evoreg_config *out) {
    uint32_t size;
    evoreg_status st = config_size(cfg, &size);
    if (st == EVOREG_OK) st = check_image(scene);
    if (st == EVOREG_OK) st = check_image(tmpl);
    if (st != EVOREG_OK) return st;
    config_over_defaults(cfg, size, scene->width, scene->height, tmpl->width, tmpl->height, out);
    return EVOREG_OK;
}

namespace {

// With rotation: the turned footprint's room, and with the pyramid the
// turned search's scratch.
size_t turned_bytes(const evoreg_config &cfg, const ImageSizes &z) {
    const size_t room = round_up(turned_room_bytes(z.fw_max, z.fh_max));
    return uses_pyramid(cfg) ? room + TurnedSearch::bytes(cfg, z) : room;
}

}  // namespace

evoreg_status check_config(const evoreg_config *cfg, int32_t scene_w, int32_t scene_h,
                           int32_t tmpl_w, int32_t tmpl_h, Geometry *g) {
    if (cfg == nullptr) return EVOREG_ERR_NULL;
    const MethodSpec *spec = method_spec(cfg->method);
    if (spec == nullptr) return EVOREG_ERR_METHOD;
    if (!api_positive(cfg->s_min) || !real_is_finite(R(cfg->s_max)) || R(cfg->s_min) > R(cfg->s_max))
        return EVOREG_ERR_SCALE;
    if (cfg->x_min > cfg->x_max || cfg->y_min > cfg->y_max || !position_ok(cfg->x_min, cfg->y_min) ||
        !position_ok(cfg->x_max, cfg->y_max) ||
        cfg->x_max - cfg->x_min > EVOREG_MAX_DIMENSION || cfg->y_max - cfg->y_min > EVOREG_MAX_DIMENSION)
        return EVOREG_ERR_BOUNDS;
    // The ranges of the numbers (the header's table), then a proof asked of
    // a method set without a prover (the exhaustive's walk).
    const evoreg_status limits = check_limits(*cfg);
    if (limits != EVOREG_OK) return limits;
    if (cfg->certify != 0 && prover_spec() == nullptr) return EVOREG_ERR_CONFIG;
    if (!objective_in_build(enum_value(cfg->objective))) return EVOREG_ERR_CONFIG;
    // Rotation: a range, in a build that has it, for a method that searches
    // the angle, with a prover that does if a proof is asked, and without
    // the grid (its walk is of unturned footprints). Without rotation, any
    // range but [0, 0] (check_limits() has not read the angles); one that
    // is not a range is not [0, 0].
    if (kRotationBuilt && R(cfg->angle_min) > R(cfg->angle_max)) return EVOREG_ERR_CONFIG;
    if (asks_rotation(*cfg) &&
        (!kRotationBuilt || !spec->turns || (wants_proof(*cfg) && !prover_spec()->turns) ||
         (grid_method_built() && uses_grid(*cfg))))
        return EVOREG_ERR_CONFIG;
    const evoreg_status mask = check_mask(cfg->mask, tmpl_w, tmpl_h);
    if (mask != EVOREG_OK) return mask;
    const bool masked = masks_pixels(*cfg);

    Geometry out;
    const Footprint smallest = footprint_of(tmpl_w, tmpl_h, R(cfg->s_min));
    const Footprint largest = footprint_of(tmpl_w, tmpl_h, R(cfg->s_max));
    out.fw_min = smallest.w, out.fh_min = smallest.h;
    out.fw_max = largest.w, out.fh_max = largest.h;
    const ImageSizes sizes = {scene_w, scene_h, tmpl_w, tmpl_h, largest.w, largest.h, masked};
    const evoreg_status st = check_method(*cfg, *spec, sizes);
    if (st != EVOREG_OK) return st;
    if (out.fw_max > EVOREG_MAX_DIMENSION || out.fh_max > EVOREG_MAX_DIMENSION)
        return EVOREG_ERR_TOO_LARGE;
    if (out.fw_min > scene_w || out.fh_min > scene_h) return EVOREG_ERR_NO_FIT;

    out.cache_area = size_t(out.fw_max) * size_t(out.fh_max);
    out.cache_pool = FootprintCache::pool_for(cfg->cache_slots, out.cache_area, masked ? 2 : 1);
    const size_t cache = FootprintCache::bytes(cfg->cache_slots, out.cache_pool);
    out.preprocess_bytes = 0;
    if (grid_method_built() && uses_grid(*cfg))
        out.preprocess_bytes = EVOREG_PREPROCESS_BYTES(scene_w, scene_h, tmpl_w, tmpl_h,
                                                       int32_t(cfg->simplex.preprocess_factor)) +
                               (masked ? EVOREG_MASK_GRID_BYTES(tmpl_w, tmpl_h,
                                                                int32_t(cfg->simplex.preprocess_factor))
                                       : 0);
    if (uses_pyramid(*cfg))
        out.preprocess_bytes = PyramidSearch::bytes(scene_w, scene_h, tmpl_w, tmpl_h, out.fw_max,
                                                    out.fh_max, cfg->pyramid.candidates) +
                               (zero_mean_objective(*cfg) ? EVOREG_ZNCC_BYTES(scene_w) : 0) +
                               (masked ? EVOREG_MASK_LEVEL_BYTES(tmpl_w, tmpl_h) : 0);
    out.optimiser_bytes = spec->scratch_bytes(*cfg, sizes);
    out.turned_bytes = turns(*cfg) ? turned_bytes(*cfg, sizes) : 0;
    // The proof's scratch (the prover's own), after the method's
    // (Registration::run()).
    if (wants_proof(*cfg)) {
        const size_t proof = prover_spec()->scratch_bytes(*cfg, sizes);
        if (proof > SIZE_MAX / 4) return EVOREG_ERR_TOO_LARGE;
        out.optimiser_bytes += proof;
    }
    // Each term is below 2^32 * 48 or checked; only the cache and the
    // exhaustive's integral image can be huge.
    if (cache > SIZE_MAX / 2 || out.optimiser_bytes > SIZE_MAX / 4) return EVOREG_ERR_TOO_LARGE;
    out.workspace_bytes =
        EVOREG_WORKSPACE_SIZE(cache, out.preprocess_bytes + out.optimiser_bytes + out.turned_bytes);
    out.scene_from = out.tmpl_from = 1;
    out.streams = false;
    if (cfg->workspace_limit != 0) {
        const evoreg_status fit = plan_within_limit(*cfg, sizes, &out);
        if (fit != EVOREG_OK) return fit;
    }
    *g = out;
    return EVOREG_OK;
}

}  // namespace evoreg
