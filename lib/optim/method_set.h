// The methods this build of the library holds, as compile-time facts: the
// set, whether a method is in it, the default method. Read where a build
// with fewer methods must leave code out (if constexpr), so that a firmware
// links only what it uses.
#ifndef EVOREG_METHOD_SET_H
#define EVOREG_METHOD_SET_H

#include "../../include/evoreg.h"
#include "../common/build_set.h"

namespace evoreg {

// The methods this build of the library holds (evoreg.h, "Link what you
// use"): EVOREG_METHODS, a comma-separated list of evoreg_method constants
// given when the library is compiled, or every method. Only method_spec()
// names a method's spec, so a method outside the set, and all it alone
// calls, is left out of a firmware linked with --gc-sections. The port's
// build (port/port.mk) recompiles, per method set, the library sources that
// name EVOREG_METHODS, method_built or default_method.
#ifdef EVOREG_METHODS
inline constexpr evoreg_method kBuiltMethods[] = {EVOREG_METHODS};
#else
#define EVOREG_METHOD_BUILT_(name, number, text) name,
inline constexpr evoreg_method kBuiltMethods[] = {EVOREG_METHOD_LIST(EVOREG_METHOD_BUILT_)};
#undef EVOREG_METHOD_BUILT_
#endif

consteval bool method_built(int32_t method) { return set_holds(kBuiltMethods, method); }

// Every method built runs the pyramid search (auto alone): a registration
// then always has the pyramid's size table.
consteval bool only_pyramid_methods() {
    for (const evoreg_method m : kBuiltMethods)
        if (m != EVOREG_METHOD_AUTO) return false;
    return true;
}

// Whether a method that reads the grid pre-processing is built (the
// simplex alone): without one, a firmware leaves out the grid's images and
// the coarse twin of the problem.
consteval bool grid_method_built() { return method_built(EVOREG_METHOD_SIMPLEX); }

static_assert(set_within(kBuiltMethods, EVOREG_METHOD_COUNT_),
              "EVOREG_METHODS lists evoreg_method constants only");

// evoreg_config_init()'s method: auto if built, else the lowest-numbered
// method built.
consteval evoreg_method default_method() {
    if (method_built(EVOREG_METHOD_AUTO)) return EVOREG_METHOD_AUTO;
    for (int32_t m = 0;; ++m)
        if (method_built(m)) return static_cast<evoreg_method>(m);
}

}  // namespace evoreg

#endif
