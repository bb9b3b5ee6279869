#include "evaluation_memo.h"

namespace evoreg {

void EvaluationMemo::attach(void *region, size_t bytes) {
    uint32_t n = kMaxEntries;
    while (n >= kMinEntries && size_t(n) * sizeof(MemoEntry) > bytes) n >>= 1;
    if (region == nullptr || n < kMinEntries) {
        entries_ = nullptr, mask_ = 0, count_ = 0;
        return;
    }
    entries_ = static_cast<MemoEntry *>(region);
    mask_ = n - 1;
    clear();
}

void EvaluationMemo::clear() {
    count_ = 0;
    for (uint32_t i = 0; entries_ != nullptr && i <= mask_; ++i) entries_[i].fw = 0;
}

uint32_t EvaluationMemo::home(int32_t x, int32_t y, int32_t fw, int32_t fh) const {
    // Neighbouring poses differ by one in a coordinate: odd multipliers
    // spread them, and the high bits folded down mix the whole word.
    uint32_t h = uint32_t(x) * 0x9E3779B1u + uint32_t(y) * 0x85EBCA77u +
                 uint32_t(fw) * 0xC2B2AE3Du + uint32_t(fh) * 0x27D4EB2Fu;
    h ^= h >> 16;
    return h & mask_;
}

uint32_t EvaluationMemo::slot(int32_t x, int32_t y, int32_t fw, int32_t fh) const {
    // At most three quarters full: an empty entry ends every probe.
    uint32_t i = home(x, y, fw, fh);
    for (;; i = (i + 1) & mask_) {
        const MemoEntry &e = entries_[i];
        if (e.fw == 0 || (e.x == x && e.y == y && e.fw == fw && e.fh == fh)) return i;
    }
}

bool EvaluationMemo::find(int32_t x, int32_t y, int32_t fw, int32_t fh, value *error) const {
    if (mask_ == 0) return false;
    const MemoEntry &e = entries_[slot(x, y, fw, fh)];
    if (e.fw == 0) return false;
    *error = e.error;
    return true;
}

void EvaluationMemo::insert(int32_t x, int32_t y, int32_t fw, int32_t fh, value error) {
    if (mask_ == 0 || fw <= 0) return;
    if (4 * (count_ + 1) > 3 * (mask_ + 1)) clear();
    MemoEntry &e = entries_[slot(x, y, fw, fh)];
    if (e.fw != 0) return;  // known already
    e = MemoEntry{x, y, fw, fh, error};
    ++count_;
}

}  // namespace evoreg
