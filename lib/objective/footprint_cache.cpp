#include "footprint_cache.h"

#include "../common/invariant.h"

#include "../kernels/mask.h"
#include "../kernels/resample.h"

namespace evoreg {

size_t FootprintCache::pool_for(uint32_t slots, size_t max_area, uint32_t planes) {
    const size_t entry = checked_area(planes, max_area);
    const size_t pixels = checked_area(slots, round_up(entry));
    return entry == SIZE_MAX || round_up(entry) < entry ? SIZE_MAX : pixels;
}

size_t FootprintCache::bytes(uint32_t slots, size_t pool_bytes) {
    const size_t records = checked_area(size_t(slots) * kRecordsPerSlot, sizeof(CacheRecord));
    return add_sizes(records, pool_bytes);
}

bool FootprintCache::carve(Arena &arena, uint32_t slots, size_t max_area, size_t pool_bytes) {
    count_ = slots * kRecordsPerSlot;
    records_ = arena.take_array<CacheRecord>(count_);
    uint8_t *pool = records_ == nullptr ? nullptr : arena.take_array<uint8_t>(pool_bytes);
    if (pool == nullptr) return false;
    rebase(pool, pool_bytes, max_area);
    return true;
}

void FootprintCache::rebase(uint8_t *pool, size_t pool_bytes, size_t max_area) {
    pool_ = pool;
    // Offsets are 32-bit units: a larger pool keeps only its first 64 GiB.
    pool_units_ = pool_bytes / kAlign > UINT32_MAX ? UINT32_MAX : pool_bytes / kAlign;
    max_area_ = max_area;
    next_record_ = 0;
    head_ = 0;
    last_hit_ = 0;
    for (uint32_t k = 0; k < count_; ++k) records_[k] = CacheRecord{0, 0, 0, 0};
}

uint8_t *FootprintCache::find_or_place(uint32_t tmpl_id, int32_t fw, int32_t fh, bool *fill) {
    *fill = false;
    const auto hit = [&](const CacheRecord &r) {
        return r.fw == fw && r.fh == fh && r.tmpl_id == tmpl_id;
    };
    // Searches mostly evaluate the same size again: try the last hit first.
    if (hit(records_[last_hit_])) return pool_ + size_t(records_[last_hit_].offset) * kAlign;
    for (uint32_t k = 0; k < count_; ++k)
        if (hit(records_[k])) {
            last_hit_ = k;
            return pool_ + size_t(records_[k].offset) * kAlign;
        }
    if (size_t(fw) * size_t(fh) > max_area_) return nullptr;
    // A miss: the next units of the ring (from the start if they would run
    // past its end), evicting every entry they overlap.
    const size_t units = round_up(size_t(planes_) * size_t(fw) * size_t(fh)) / kAlign;
    EVOREG_ASSERT(units <= pool_units_);
    if (head_ + units > pool_units_) head_ = 0;
    for (uint32_t k = 0; k < count_; ++k) {
        CacheRecord &r = records_[k];
        if (r.fw == 0) continue;
        const size_t start = r.offset,
                     end = start + round_up(size_t(planes_) * size_t(r.fw) * size_t(r.fh)) / kAlign;
        if (start < head_ + units && head_ < end) r = CacheRecord{0, 0, 0, 0};
    }
    const uint32_t k = next_record_;
    next_record_ = (next_record_ + 1) % count_;
    records_[k] = CacheRecord{fw, fh, tmpl_id, static_cast<uint32_t>(head_)};
    uint8_t *dst = pool_ + head_ * kAlign;
    head_ += units;
    last_hit_ = k;
    *fill = true;
    return dst;
}

const uint8_t *FootprintCache::get(const ImageView &tmpl, uint32_t tmpl_id, int32_t fw,
                                   int32_t fh, const ImageView *mask) {
    EVOREG_ASSERT((mask != nullptr) == (planes_ == 2));
    bool fill;
    uint8_t *p = find_or_place(tmpl_id, fw, fh, &fill);
    if (fill) {
        resample(tmpl, p, fw, fh, static_cast<size_t>(fw));
        if (kMaskBuilt && mask != nullptr)
            resample_mask(*mask, p + size_t(fw) * size_t(fh), fw, fh, static_cast<size_t>(fw));
    }
    return p;
}

}  // namespace evoreg
