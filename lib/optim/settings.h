// Reading the public config as the methods do: the checks of its numbers
// and enums that every method's settings check (MethodSpec::check) and the
// registration's validation share, and what a config asks of the
// pre-processing and the proof.
#ifndef EVOREG_SETTINGS_H
#define EVOREG_SETTINGS_H

#include <stdint.h>

#include "../../include/evoreg.h"
#include "../common/numeric.h"

namespace evoreg {

// Whether a (valid) config's method runs the pyramid search, or the
// simplex's grid.
bool uses_pyramid(const evoreg_config &cfg);
bool uses_grid(const evoreg_config &cfg);
// Whether a (valid) config asks a method that does not prove its own
// answer (MethodSpec::certified) to have it proved (cfg.certify). All three
// ask the method's spec.
bool wants_proof(const evoreg_config &cfg);

// Checks of config numbers, as the library reads them (float, or Q16.16).
bool api_positive(evoreg_real v);                     // finite, > 0
bool api_positive_to(evoreg_real v, real hi);         // finite, in (0, hi]
// finite, in [lo, hi], an end excluded by EVOREG_LIMIT_OPEN_LO / _OPEN_HI
bool api_real_in(evoreg_real v, real lo, real hi, int open);
bool count_in(uint32_t v, uint32_t lo, uint32_t hi);  // in [lo, hi]

// The int stored in one of the header's enums. The header lets a caller
// store any int there, which would be undefined behaviour to load as the
// enum type: read its bytes as an int.
template <typename Enum>
int32_t enum_value(const Enum &e) {
    static_assert(sizeof(Enum) == sizeof(int32_t), "the header's enums are ints");
    int32_t v;
    __builtin_memcpy(&v, &e, sizeof v);
    return v;
}

// Generous caps that keep every count's arithmetic far from overflow.
constexpr uint32_t kMaxCount = 1u << 16;

}  // namespace evoreg

#endif
