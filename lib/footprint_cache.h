// Resampled templates, one per template and footprint size, kept in
// workspace slots.
//
// The resampled template depends on the footprint size (fw, fh) alone, so
// every evaluation with a size already in a slot costs only the SSD pass.
// A miss resamples into the least recently used slot (ties: lowest index),
// which keeps the cache deterministic.
#ifndef EVOREG_FOOTPRINT_CACHE_H
#define EVOREG_FOOTPRINT_CACHE_H

#include <stddef.h>
#include <stdint.h>

#include "image_view.h"
#include "workspace.h"

namespace evoreg {

struct CacheSlot {  // 16 bytes, as EVOREG_CACHE_BYTES() counts them
    int32_t fw, fh;    // 0 x 0 while empty
    uint32_t last_use;
    uint32_t tmpl_id;  // which template: the full one or the coarse one
};

class FootprintCache {
public:
    // Bytes carve() takes for `slots` slots of up to max_area pixels each
    // (SIZE_MAX on overflow).
    static size_t bytes(uint32_t slots, size_t max_area);

    // Takes the slots from the arena; false if it has too little room.
    bool carve(Arena &arena, uint32_t slots, size_t max_area);

    // Template tmpl (known by tmpl_id) resampled to fw x fh (rows fw apart);
    // fw * fh <= max_area.
    const uint8_t *get(const ImageView &tmpl, uint32_t tmpl_id, int32_t fw, int32_t fh);

private:
    CacheSlot *slots_ = nullptr;
    uint8_t *pixels_ = nullptr;
    size_t slot_bytes_ = 0;
    uint32_t count_ = 0;
    uint32_t clock_ = 0;
};

}  // namespace evoreg

#endif
