#include "image_pyramid.h"

#include "box_filter.h"

namespace evoreg {

size_t ImagePyramid::bytes(int32_t width, int32_t height, int levels, int first_stored) {
    size_t total = 0;
    for (int k = 1; k <= levels; ++k) {
        const size_t w = size_t(side(width, k)), h = size_t(side(height, k));
        // The first stored level above a streamed one is made from its
        // rows too.
        const size_t rows = 2 * round_up(size_t(side(width, k - 1)));
        const size_t part = k < first_stored    ? rows
                            : k == first_stored && k > 1 ? add_sizes(checked_area(w, h), rows)
                                                         : checked_area(w, h);
        if (part == SIZE_MAX || total > SIZE_MAX - part) return SIZE_MAX;
        total += part;
    }
    return total;
}

bool ImagePyramid::carve(Arena &arena, const ImageView &base, int levels, int first_stored) {
    levels_ = levels;
    first_stored_ = first_stored < 1 ? 1 : first_stored;
    level_[0] = base;
    for (int k = 1; k <= levels_; ++k) {
        const int32_t w = side(base.width, k), h = side(base.height, k);
        level_[k] = ImageView{nullptr, w, h, size_t(w)};
        below_[k] = nullptr;
        if (!stored(k) || (k == first_stored_ && k > 1)) {
            below_[k] = arena.take_array<uint8_t>(2 * round_up(size_t(level_[k - 1].width)));
            if (below_[k] == nullptr) return false;
            if (!stored(k)) continue;
        }
        uint8_t *p = arena.take_array<uint8_t>(size_t(w) * size_t(h));
        if (p == nullptr) return false;
        if (stored(k - 1)) {
            box_halve(level_[k - 1], p);
        } else {
            for (int32_t r = 0; r < h; ++r) copy_row(k, r, p + size_t(r) * size_t(w));
        }
        level_[k].pixels = p;
    }
    return true;
}

const uint8_t *ImagePyramid::row(int level, int32_t r, int32_t c0, int32_t n, uint8_t *out) {
    if (level_[level].pixels != nullptr) return level_[level].row(r) + c0;
    // The means of two rows of the level below, as box_filter() rounds them.
    uint8_t *room = below_[level];
    const size_t half = round_up(size_t(level_[level - 1].width));
    const uint8_t *a = row(level - 1, 2 * r, 2 * c0, 2 * n, room);
    const uint8_t *b = row(level - 1, 2 * r + 1, 2 * c0, 2 * n, room + half);
    box_halve_row(a, b, out, n);
    return out;
}

void ImagePyramid::copy_row(int level, int32_t r, uint8_t *out) {
    const int32_t w = level_[level].width;
    const uint8_t *made = row(level, r, 0, w, out);
    if (made != out) __builtin_memcpy(out, made, size_t(w));
}

}  // namespace evoreg
