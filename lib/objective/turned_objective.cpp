#include "turned_objective.h"

#include "../common/invariant.h"

namespace evoreg {

int32_t angle_q16(real degrees) {
#ifdef EVOREG_FIXED_POINT
    return degrees.raw;
#else
    const double q = double(degrees) * 65536.0;
    return int32_t(q < 0 ? q - 0.5 : q + 0.5);
#endif
}

int32_t diagonal_of(Footprint f) {
    const uint64_t d2 = uint64_t(f.w) * uint64_t(f.w) + uint64_t(f.h) * uint64_t(f.h);
    const uint64_t d = isqrt64(d2);
    return int32_t(d * d < d2 ? d + 1 : d);
}

real rim_turn(Footprint f) { return real_ratio(1145916, 10000 * uint64_t(diagonal_of(f))); }

evoreg_real angle_to_api(int32_t q16) {
#ifdef EVOREG_FIXED_POINT
    return q16;
#else
    return evoreg_real(double(q16) / 65536.0);
#endif
}

size_t turned_room_bytes(int32_t fw_max, int32_t fh_max) {
    // Box sides |c| fw + |s| fh and |s| fw + |c| fh, each rounded up and one
    // more pixel either way: the product is at most (fw + fh)^2 / 2 + 3
    // (fw + fh) + 9 (with sin 2a <= 1); two planes, a span a row (fw + fh +
    // 4 rows at most: |s| fw + |c| fh <= fw + fh, rounded up, and its rim),
    // and the slot's record (EVOREG_TURNED_BYTES).
    return EVOREG_TURNED_BYTES(fw_max, fh_max);
}

static_assert(sizeof(TurnedRoom::Slot) <= kTurnedRecordBytes && kTurnedRecordBytes % 16 == 0,
              "EVOREG_TURNED_BYTES (evoreg.h) counts a slot's record in 128 bytes");
static_assert(sizeof(TurnedSpan) == 8, "EVOREG_TURNED_BYTES (evoreg.h) counts 8 bytes a span");

size_t TurnedRoom::need(const TurnedBox &b) {
    // The planes' bytes rounded up to 8 (within EVOREG_TURNED_BYTES' round
    // up to 16), then the spans.
    const size_t planes = 2 * size_t(b.w) * size_t(b.h);
    return ((planes + 7) & ~size_t(7)) + sizeof(TurnedSpan) * size_t(b.h);
}

namespace {

// A slot holding nothing, its bytes at `bytes`.
TurnedRoom::Slot empty_slot(uint8_t *bytes, size_t capacity) {
    return TurnedRoom::Slot{nullptr, bytes, capacity, 0, 0, 0, 0, TurnedFootprint{}};
}

}  // namespace

void TurnedRoom::set(Slot *slots, uint8_t *bytes, size_t first_bytes, size_t other_bytes, uint32_t count) {
    slots_ = slots, count_ = count, clock_ = 0;
    for (uint32_t k = 0; k < count; ++k)
        slots[k] = k == 0 ? empty_slot(bytes, first_bytes)
                          : empty_slot(bytes + first_bytes + (k - 1) * other_bytes, other_bytes);
}

void TurnedRoom::lend(uint8_t *scratch, size_t bytes, size_t slot_bytes) {
    EVOREG_ASSERT(own_ == nullptr);
    if (own_ != nullptr || count_ < 2) return;
    // Every slot's record first (the room's own copied), then the new
    // slots' bytes from the next multiple of 16.
    const size_t other = slot_bytes != 0 ? (slot_bytes + 15) & ~size_t(15) : slots_[1].capacity;
    const size_t head = size_t(count_) * sizeof(Slot) + 15;
    if (bytes < head + sizeof(Slot) + other) return;
    size_t lent = (bytes - head) / (sizeof(Slot) + other);
    // More than kWays: sets of kWays (the few past the last set unused).
    const size_t ways = lent < kWays ? lent : kWays;
    lent -= lent % ways;
    const size_t records = count_ + lent;
    Slot *all = reinterpret_cast<Slot *>(scratch);
    uint8_t *at = scratch + ((records * sizeof(Slot) + 15) & ~size_t(15));
    for (uint32_t k = 0; k < count_; ++k) all[k] = slots_[k];
    for (size_t k = count_; k < records; ++k, at += other) all[k] = empty_slot(at, other);
    own_ = slots_, own_count_ = count_;
    slots_ = all, count_ = uint32_t(records);
}

void TurnedRoom::give_back() {
    if (own_ == nullptr) return;
    for (uint32_t k = 0; k < own_count_; ++k) own_[k] = slots_[k];
    slots_ = own_, count_ = own_count_;
    own_ = nullptr;
}

inline TurnedRoom::Range TurnedRoom::range_of(const uint8_t *tmpl, int32_t fw, int32_t fh, int32_t angle) const {
    // Every slot, or with more than kWays slots lent (a multiple of it)
    // the room's own and the key's set.
    const uint32_t lent = own_ != nullptr ? count_ - own_count_ : 0;
    if (lent <= kWays) return Range{count_, count_, count_};
    uint32_t h = uint32_t(reinterpret_cast<uintptr_t>(tmpl) >> 4) * 0x9E3779B1u + uint32_t(fw) * 0x85EBCA77u +
                 uint32_t(fh) * 0xC2B2AE3Du + uint32_t(angle) * 0x27D4EB2Fu;
    h ^= h >> 15;
    // (Fewer than 2^16 sets: the set's index in 32 bits.)
    const uint32_t first = own_count_ + (((h >> 16) * (lent / kWays)) >> 16) * kWays;
    return Range{own_count_, first, first + kWays};
}

inline TurnedRoom::Slot *TurnedRoom::oldest(const Range &r, size_t bytes) {
    // The least recently used slot large enough: of the set, else of the
    // room's own.
    Slot *slot = nullptr;
    const auto older = [&](Slot &q) {
        if (q.capacity >= bytes && (slot == nullptr || q.used < slot->used)) slot = &q;
    };
    for (uint32_t k = r.first; k < r.end; ++k) older(slots_[k]);
    if (slot == nullptr)
        for (uint32_t k = 0; k < r.own; ++k) older(slots_[k]);
    return slot;
}

const TurnedFootprint *TurnedRoom::get(const ImageView &tmpl, const ImageView *mask, int32_t fw,
                                       int32_t fh, int32_t angle) {
    // The room's own slots, then the key's set (range_of()).
    const Range r = range_of(tmpl.pixels, fw, fh, angle);
    for (uint32_t k = 0; k < r.end; k = k + 1 == r.own ? r.first : k + 1) {
        Slot &q = slots_[k];
        if (q.fw == fw && q.fh == fh && q.angle == angle && q.tmpl == tmpl.pixels) {
            q.used = ++clock_;
            return &q.made;
        }
    }
    const Turn t = turn_of(angle);
    const TurnedBox b = turned_box(fw, fh, t);
    const size_t bytes = need(b);
    Slot *slot = oldest(r, bytes);
    if (slot == nullptr) return nullptr;
    // The spans after the planes, 8-byte aligned (the slot's bytes are 16).
    TurnedSpan *spans =
        reinterpret_cast<TurnedSpan *>(slot->bytes + (bytes - sizeof(TurnedSpan) * size_t(b.h)));
    // (Its totals made in place: the M0's peak stack runs through here.)
    turned_resample(tmpl, mask, fw, fh, t, b, slot->bytes, spans, &slot->made.totals);
    slot->tmpl = tmpl.pixels, slot->fw = fw, slot->fh = fh, slot->angle = angle;
    slot->made.box = b, slot->made.pixels = slot->bytes, slot->made.spans = spans;
    slot->made.masked = mask != nullptr;
    slot->used = ++clock_;
    return &slot->made;
}

Evaluation turned_error(const ImageView &scene, const ImageView &tmpl, const ImageView *mask,
                        int32_t fw, int32_t fh, int32_t x, int32_t y, int32_t angle,
                        const ErrorTerms &terms, TurnedRoom &room) {
    const TurnedFootprint *t = room.get(tmpl, mask, fw, fh, angle);
    // The room is sized for the largest footprint (turned_room_bytes()).
    EVOREG_ASSERT(t != nullptr);
    if (t == nullptr) return Evaluation{value_unmatched(), fw, fh, 0, 0};
    const FootprintSums s =
        turned_sums(scene, *t, x + t->box.ox, y + t->box.oy, Error::moments(terms));
    return Evaluation{Error::error(s, terms), fw, fh, s.n_in, s.n_out};
}

bool turned_errors_around(const ImageView &scene, const ImageView &tmpl, const ImageView *mask,
                          int32_t fw, int32_t fh, int32_t x, int32_t y, int32_t angle,
                          const ErrorTerms &terms, TurnedRoom &room, value *out) {
    const TurnedFootprint *t = room.get(tmpl, mask, fw, fh, angle);
    EVOREG_ASSERT(t != nullptr);
    if (t == nullptr) return false;
    FootprintSums sums[9];
    turned_sums_around(scene, *t, x + t->box.ox, y + t->box.oy, Error::moments(terms), sums);
    for (int32_t k = 0; k < 9; ++k) out[k] = Error::error(sums[k], terms);
    return true;
}

}  // namespace evoreg
