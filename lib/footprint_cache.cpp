#include "footprint_cache.h"

#include "resample.h"

namespace evoreg {

size_t FootprintCache::bytes(uint32_t slots, size_t max_area) {
    const size_t records = checked_area(slots, sizeof(CacheSlot));
    const size_t pixels = checked_area(slots, round_up(max_area));
    if (records == SIZE_MAX || pixels == SIZE_MAX || round_up(max_area) < max_area)
        return SIZE_MAX;
    return records > SIZE_MAX - pixels ? SIZE_MAX : records + pixels;
}

bool FootprintCache::carve(Arena &arena, uint32_t slots, size_t max_area) {
    slots_ = arena.take_array<CacheSlot>(slots);
    slot_bytes_ = round_up(max_area);
    pixels_ = slots_ == nullptr ? nullptr : arena.take_array<uint8_t>(checked_area(slots, slot_bytes_));
    if (pixels_ == nullptr) return false;
    count_ = slots;
    clock_ = 0;
    for (uint32_t k = 0; k < slots; ++k) slots_[k] = CacheSlot{0, 0, 0, 0};
    return true;
}

const uint8_t *FootprintCache::get(const ImageView &tmpl, uint32_t tmpl_id, int32_t fw,
                                   int32_t fh) {
    ++clock_;
    uint32_t victim = 0;
    for (uint32_t k = 0; k < count_; ++k) {
        if (slots_[k].fw == fw && slots_[k].fh == fh && slots_[k].tmpl_id == tmpl_id) {
            slots_[k].last_use = clock_;
            return pixels_ + k * slot_bytes_;
        }
        // Unsigned distance from the clock survives wrap-around.
        if (clock_ - slots_[k].last_use > clock_ - slots_[victim].last_use) victim = k;
    }
    uint8_t *dst = pixels_ + victim * slot_bytes_;
    resample(tmpl, dst, fw, fh, static_cast<size_t>(fw));
    slots_[victim] = CacheSlot{fw, fh, clock_, tmpl_id};
    return dst;
}

}  // namespace evoreg
