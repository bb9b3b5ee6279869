// The exhaustive method's scratch memory (the method itself is declared in
// optimiser.h with the others).
#ifndef EVOREG_EXHAUSTIVE_H
#define EVOREG_EXHAUSTIVE_H

#include <stddef.h>
#include <stdint.h>

namespace evoreg {

// The scene region a registration's footprints can cover: columns
// [clamp(x_min), clamp(x_max + fw_max)) and the same for rows, clamped to
// the scene; the exact exhaustive's integral image spans only it, so that a
// search over a small window of a large frame needs little memory.
struct Cover {
    int32_t x0, y0, w, h;
};
Cover exhaustive_cover(int32_t scene_w, int32_t scene_h, int32_t x_min, int32_t x_max,
                       int32_t y_min, int32_t y_max, int32_t fw_max, int32_t fh_max);

// Bytes the exhaustive method takes from its scratch arena for a cover of
// cover_w x cover_h (EVOREG_EXHAUSTIVE_BYTES); SIZE_MAX on overflow.
// Scratch layout, each part rounded up to 16 bytes:
//
//   [ the cover's integral image: (cover_w + 1) * (cover_h + 1) uint32_t ]
//   [ the template's block sums: 260 uint32_t                           ]
//
// that is round_up(4 (cover_w + 1)(cover_h + 1)) + 1040 (exhaustive.cpp
// checks the constant at compile time). With less scratch the method still
// finds the exact minimum, evaluating every position (no lower bound).
size_t exhaustive_scratch_bytes(int32_t cover_w, int32_t cover_h);

}  // namespace evoreg

#endif
