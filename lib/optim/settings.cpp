#include "settings.h"

#include "method_spec.h"
#include "../common/objective_set.h"

namespace evoreg {

// Read as ints: the method may not have been validated yet.
bool uses_pyramid(const evoreg_config &cfg) {
    const MethodSpec *spec = method_spec(cfg.method);
    if (spec == nullptr) return false;
    if (spec->pyramid_when_turned && turns(cfg)) return true;
    if (spec->pyramid == PyramidUse::kNever) return false;
    return spec->pyramid == PyramidUse::kAlways ||
           enum_value(cfg.preprocess) == EVOREG_PREPROCESS_PYRAMID;
}

bool wants_proof(const evoreg_config &cfg) {
    const MethodSpec *spec = method_spec(cfg.method);
    return cfg.certify != 0 && spec != nullptr && spec->certified == nullptr;
}

bool uses_grid(const evoreg_config &cfg) {
    const MethodSpec *spec = method_spec(cfg.method);
    return spec != nullptr && spec->grid_images != nullptr && spec->reads_preprocess() &&
           enum_value(cfg.preprocess) == EVOREG_PREPROCESS_GRID;
}

bool api_positive(evoreg_real api) {
    return real_is_finite(real_from_api(api)) && real_from_api(api) > real(0);
}

bool api_positive_to(evoreg_real api, real hi) {
    return api_positive(api) && real_from_api(api) <= hi;
}

bool api_real_in(evoreg_real api, real lo, real hi, int open) {
    const real v = real_from_api(api);
    return real_is_finite(v) && ((open & EVOREG_LIMIT_OPEN_LO) != 0 ? v > lo : v >= lo) &&
           ((open & EVOREG_LIMIT_OPEN_HI) != 0 ? v < hi : v <= hi);
}

bool count_in(uint32_t v, uint32_t lo, uint32_t hi) { return v >= lo && v <= hi; }

}  // namespace evoreg
