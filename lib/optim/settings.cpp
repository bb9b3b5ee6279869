#include "settings.h"

#include "optimiser.h"

namespace evoreg {

// Read as ints: the method may not have been validated yet.
bool uses_pyramid(const evoreg_config &cfg) {
    switch (enum_value(cfg.method)) {
    case EVOREG_METHOD_AUTO: return true;
    case EVOREG_METHOD_SIMPLEX:
    case EVOREG_METHOD_ANNEALING:
    case EVOREG_METHOD_GENETIC:
    case EVOREG_METHOD_SWARM: return enum_value(cfg.preprocess) == EVOREG_PREPROCESS_PYRAMID;
    default: return false;
    }
}

bool wants_proof(const evoreg_config &cfg) {
    return cfg.certify != 0 && enum_value(cfg.method) != EVOREG_METHOD_EXHAUSTIVE;
}

bool uses_grid(const evoreg_config &cfg) {
    return method_built(EVOREG_METHOD_SIMPLEX) && enum_value(cfg.method) == EVOREG_METHOD_SIMPLEX &&
           enum_value(cfg.preprocess) == EVOREG_PREPROCESS_GRID;
}

bool api_finite_in(evoreg_real api, real lo, real hi) {
    const real v = real_from_api(api);
    return real_is_finite(v) && v >= lo && v <= hi;
}
bool api_positive(evoreg_real api) {
    return real_is_finite(real_from_api(api)) && real_from_api(api) > real(0);
}

bool api_positive_to(evoreg_real api, real hi) {
    return api_positive(api) && real_from_api(api) <= hi;
}

}  // namespace evoreg
