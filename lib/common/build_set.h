// A build's set of enum constants, given when the library is compiled
// (EVOREG_METHODS, EVOREG_OBJECTIVES) or every one: whether it holds a
// value, whether it lists known constants only. One text for both sets.
#ifndef EVOREG_BUILD_SET_H
#define EVOREG_BUILD_SET_H

#include <stddef.h>
#include <stdint.h>

namespace evoreg {

// constexpr: asked at compile time (what a firmware leaves out) and at run
// time (a config's value, read as an int).
template <typename E, size_t N>
constexpr bool set_holds(const E (&set)[N], int32_t wanted) {
    for (const E e : set)
        if (int32_t(e) == wanted) return true;
    return false;
}

template <typename E, size_t N>
consteval bool set_within(const E (&set)[N], int32_t count) {
    for (const E e : set)
        if (int32_t(e) < 0 || int32_t(e) >= count) return false;
    return true;
}

}  // namespace evoreg

#endif
