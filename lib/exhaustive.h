// The exhaustive method's scratch memory (the method itself is declared in
// optimiser.h with the others).
#ifndef EVOREG_EXHAUSTIVE_H
#define EVOREG_EXHAUSTIVE_H

#include <stddef.h>
#include <stdint.h>

namespace evoreg {

// Bytes the exhaustive method takes from its scratch arena for a registration
// of a scene_w x scene_h scene whose largest footprint is fw_max x fh_max;
// SIZE_MAX on overflow. Scratch layout, each part rounded up to 16 bytes:
//
//   [ the scene's integral image: (scene_w + 1) * (scene_h + 1) uint32_t ]
//   [ the template's block sums: 260 uint32_t                           ]
//
// that is round_up(4 (scene_w + 1)(scene_h + 1)) + 1040 (exhaustive.cpp
// checks the constant at compile time). The footprint does not enter: the
// block grids have a fixed most blocks per level; it is a parameter so that
// the layout may come to depend on it without changing callers. With less
// scratch the method still finds the exact minimum, evaluating every
// position (no lower bound).
size_t exhaustive_scratch_bytes(int32_t scene_w, int32_t scene_h, int32_t fw_max, int32_t fh_max);

}  // namespace evoreg

#endif
