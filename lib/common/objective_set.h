// The objectives this build of the library holds (evoreg.h, "Objectives"),
// as compile-time facts, and what an objective's error reads besides a
// footprint's sums. Read where a build without an objective must leave its
// code out (if constexpr), so that an SSD-only firmware carries none of the
// zero-mean objective's.
#ifndef EVOREG_OBJECTIVE_SET_H
#define EVOREG_OBJECTIVE_SET_H

#include "build_set.h"
#include "numeric.h"

namespace evoreg {

// EVOREG_OBJECTIVES, a comma-separated list of evoreg_objective constants
// given when the library is compiled, or every objective.
#ifdef EVOREG_OBJECTIVES
inline constexpr evoreg_objective kBuiltObjectives[] = {EVOREG_OBJECTIVES};
#else
#define EVOREG_OBJECTIVE_BUILT_(name, number, text) name,
inline constexpr evoreg_objective kBuiltObjectives[] = {EVOREG_OBJECTIVE_LIST(EVOREG_OBJECTIVE_BUILT_)};
#undef EVOREG_OBJECTIVE_BUILT_
#endif

consteval bool objective_built(int32_t objective) { return set_holds(kBuiltObjectives, objective); }
static_assert(set_within(kBuiltObjectives, EVOREG_OBJECTIVE_COUNT_),
              "EVOREG_OBJECTIVES lists evoreg_objective constants only");

// Whether a config's objective (read as an int) is one this build holds.
inline bool objective_in_build(int32_t objective) { return set_holds(kBuiltObjectives, objective); }

// evoreg_config_init()'s objective: the zero-mean one if built (what found
// more of a user's templates, README "A template from another picture"),
// else the lowest built.
consteval evoreg_objective default_objective() {
    if (objective_built(EVOREG_OBJECTIVE_ZNCC)) return EVOREG_OBJECTIVE_ZNCC;
    for (int32_t o = 0;; ++o)
        if (objective_built(o)) return static_cast<evoreg_objective>(o);
}

// Whether the zero-mean objective's code is built at all.
inline constexpr bool kZeroMeanBuilt = objective_built(EVOREG_OBJECTIVE_ZNCC);

// Whether a (validated) config asks for the zero-mean objective.
inline bool zero_mean_objective(const evoreg_config &cfg) {
    return kZeroMeanBuilt && cfg.objective == EVOREG_OBJECTIVE_ZNCC;
}

// Whether the template mask's code is built (EVOREG_MASKS, 1 unless
// defined 0): a firmware that never masks its template carries none of it,
// and its library refuses a mask with EVOREG_ERR_CONFIG.
#ifndef EVOREG_MASKS
#define EVOREG_MASKS 1
#endif
inline constexpr bool kMaskBuilt = EVOREG_MASKS != 0;

// Whether rotation's code is built (EVOREG_ROTATION, 1 unless defined 0): a
// firmware that never turns its template carries none of it, and its
// library refuses an angle range other than [0, 0] with EVOREG_ERR_CONFIG.
// A turned footprint is a masked one over its box (kernels/turned.h), so
// rotation keeps the masked sums even in a build without template masks.
#ifndef EVOREG_ROTATION
#define EVOREG_ROTATION 1
#endif
inline constexpr bool kRotationBuilt = EVOREG_ROTATION != 0;
inline constexpr bool kMaskedSumsBuilt = kMaskBuilt || kRotationBuilt;

// Whether a config asks for an angle range other than [0, 0] (whatever the
// build), and whether a (validated) config's run turns its footprint.
inline bool asks_rotation(const evoreg_config &cfg) { return cfg.angle_min != 0 || cfg.angle_max != 0; }
inline bool turns(const evoreg_config &cfg) { return kRotationBuilt && asks_rotation(cfg); }

// What an objective's error reads besides a footprint's sums: the penalty
// c, and for the zero-mean objective its scale 2 v_T (twice the template's
// own variance). In a build without it, zero_mean() is a constant false
// and the terms the penalty alone.
template <bool kBuilt> struct ZeroMeanTerms {
    value scale = value(0);
    bool zero_mean_flag = false;
    void set_zero_mean(value s) { scale = s, zero_mean_flag = true; }
};
template <> struct ZeroMeanTerms<false> {
    static constexpr value scale = value(0);
    static constexpr bool zero_mean_flag = false;
    void set_zero_mean(value) {}
};
struct ErrorTerms : ZeroMeanTerms<kZeroMeanBuilt> {
    real penalty = real(0);
    // Whether the template has a mask (evoreg_config's mask): each
    // resampled footprint's mask then follows its pixels, and the sums and
    // counts are over the pixels that count. A constant false in a build
    // without masks.
    bool mask_flag = false;
    bool masked() const { return kMaskedSumsBuilt && mask_flag; }
    bool zero_mean() const { return kZeroMeanBuilt && zero_mean_flag; }
};

inline ErrorTerms ssd_terms(real penalty) {
    ErrorTerms t;
    t.penalty = penalty;
    return t;
}

}  // namespace evoreg

#endif
