// An image's pyramid: level 0 the caller's image, level k + 1 the 2x2 means
// of level k (box_filter()'s rounding, floor of each side). Each level is
// stored, computed once into the workspace, or streamed: its rows made on
// request from the level below, so that a registration fits a workspace
// far smaller than the levels (EVOREG_CONFIG's workspace_limit). Stored
// levels are the coarsest ones: levels first_stored..levels.
#ifndef EVOREG_IMAGE_PYRAMID_H
#define EVOREG_IMAGE_PYRAMID_H

#include <stddef.h>
#include <stdint.h>

#include "../common/image_view.h"
#include "../common/workspace.h"

namespace evoreg {

constexpr int kMaxLevels = 10;

class ImagePyramid {
public:
    // The side of level k of a length-`len` side.
    static int32_t side(int32_t len, int level) { return len >> level; }

    // Bytes carve() takes: the stored levels' pixels, and for each streamed
    // level above 0 room for two rows of the level below. SIZE_MAX on
    // overflow.
    static size_t bytes(int32_t width, int32_t height, int levels, int first_stored);

    // Levels 1..levels (at most kMaxLevels) of base; those from first_stored
    // up are computed now. False if the arena is too small.
    bool carve(Arena &arena, const ImageView &base, int levels, int first_stored);

    int levels() const { return levels_; }
    bool stored(int level) const { return level == 0 || level >= first_stored_; }
    // A stored level's pixels.
    const ImageView &view(int level) const { return level_[level]; }
    // A stored level k >= 1's own bytes, for a masked template's levels,
    // which take the means of the pixels that count (kernels/mask.h).
    uint8_t *stored_pixels(int level) { return const_cast<uint8_t *>(level_[level].pixels); }
    int32_t width(int level) const { return level_[level].width; }
    int32_t height(int level) const { return level_[level].height; }

    // Pixels [c0, c0 + n) of row r of a level (in its bounds, n >= 1): in
    // the stored image, or made into out (n bytes).
    const uint8_t *row(int level, int32_t r, int32_t c0, int32_t n, uint8_t *out);
    // All of row r of a level, written to out (its width in bytes).
    void copy_row(int level, int32_t r, uint8_t *out);

private:
    ImageView level_[kMaxLevels + 1] = {};
    // For a streamed level k: two rows of level k - 1 (its width each).
    uint8_t *below_[kMaxLevels + 1] = {};
    int levels_ = 0;
    int first_stored_ = 1;
};

}  // namespace evoreg

#endif
