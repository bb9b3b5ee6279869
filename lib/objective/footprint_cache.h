// Resampled templates, one per template and footprint size, kept in a pool
// carved from the workspace.
//
// The resampled template depends on the footprint size (fw, fh) alone, so
// every evaluation with a size already in the pool costs only the SSD pass.
// The pool holds cache_slots * round16(fw_max * fh_max) bytes, and entries
// take round16(fw * fh) each, so it keeps many small footprints or a few
// large ones: a search that walks the sizes around a candidate finds them
// still there. Entries are placed first-in first-out, in a ring over the
// pool (a new entry evicts those it overlaps) and a ring of
// kRecordsPerSlot * cache_slots records: deterministic, and no entry is
// ever split.
#ifndef EVOREG_FOOTPRINT_CACHE_H
#define EVOREG_FOOTPRINT_CACHE_H

#include <stddef.h>
#include <stdint.h>

#include "../common/image_view.h"
#include "../common/workspace.h"

namespace evoreg {

// Records per slot of pool: EVOREG_CACHE_BYTES() counts them.
constexpr uint32_t kRecordsPerSlot = 8;

struct CacheRecord {  // 16 bytes, as EVOREG_CACHE_BYTES() counts them
    int32_t fw, fh;    // 0 x 0 while empty
    uint32_t tmpl_id;  // which template: the full one, a coarse one
    uint32_t offset;   // in 16-byte units into the pool
};

class FootprintCache {
public:
    // The default pool: `slots` slots of max_area pixels each, `planes`
    // bytes a pixel (2 with a mask), rounded to 16 (SIZE_MAX on overflow).
    static size_t pool_for(uint32_t slots, size_t max_area, uint32_t planes = 1);

    // Bytes carve() takes: the records of `slots` slots and the pool.
    static size_t bytes(uint32_t slots, size_t pool_bytes);

    // Takes the records and a pool of pool_bytes (a multiple of 16, at
    // least round16(max_area)) from the arena, for entries of up to
    // max_area pixels; false if it has too little room.
    bool carve(Arena &arena, uint32_t slots, size_t max_area, size_t pool_bytes);

    // Template tmpl (known by tmpl_id) resampled to fw x fh (rows fw apart),
    // valid until the next call; nullptr if fw * fh > max_area (a run with
    // a workspace limit streams those a row at a time). With a mask (a
    // cache of two planes) its resampled mask follows the pixels, fw * fh
    // bytes on (kernels/mask.h).
    const uint8_t *get(const ImageView &tmpl, uint32_t tmpl_id, int32_t fw, int32_t fh,
                       const ImageView *mask = nullptr);

    // get() in two steps, for a template whose pixels are made on request:
    // the entry if present, else room for it to be filled (*fill true), or
    // nullptr if it is too large.
    uint8_t *find_or_place(uint32_t tmpl_id, int32_t fw, int32_t fh, bool *fill);

    // Moves the cache to a larger pool (pool_bytes a multiple of 16, at
    // 16-byte alignment), entries up to max_area: what it held is
    // forgotten, and made again when asked for.
    void rebase(uint8_t *pool, size_t pool_bytes, size_t max_area);

    size_t pool_bytes() const { return pool_units_ * kAlign; }
    // Bytes an entry takes a pixel: 1, or 2 when each holds its mask too
    // (set before carve(); a masked run's every template has a mask).
    void set_planes(uint32_t planes) { planes_ = planes; }
    uint32_t planes() const { return planes_; }
    size_t max_area() const { return max_area_; }

private:
    CacheRecord *records_ = nullptr;
    uint8_t *pool_ = nullptr;
    size_t pool_units_ = 0;   // pool size in 16-byte units
    size_t max_area_ = 0;     // the largest entry
    uint32_t planes_ = 1;     // bytes an entry takes a pixel
    uint32_t count_ = 0;      // records
    uint32_t next_record_ = 0;
    size_t head_ = 0;         // next free unit of the pool
    uint32_t last_hit_ = 0;
};

}  // namespace evoreg

#endif
