// The registration objective (defined at the top of evoreg.h) at one pose:
//     error = SSD(scene, resampled template) / n_in + c * n_out
// over the footprint's pixels inside (n_in) and outside (n_out) the scene.
#ifndef EVOREG_OBJECTIVE_H
#define EVOREG_OBJECTIVE_H

#include <stdint.h>

#include "footprint_cache.h"
#include "image_view.h"
#include "numeric.h"

namespace evoreg {

struct Evaluation {
    value error;
    int32_t fw, fh;
    uint64_t n_in, n_out;
};

// The objective's error for a footprint fw x fh at (x, y) of scene, the
// template already resampled to it in t (rows fw apart; not read when the
// footprint misses the scene): the one formula every level and method uses.
Evaluation footprint_error(const ImageView &scene, const uint8_t *t, int32_t fw, int32_t fh,
                           int32_t x, int32_t y, real penalty);

// True if a fw x fh footprint at (x, y) overlaps the scene.
inline bool overlaps(const ImageView &scene, int32_t fw, int32_t fh, int32_t x, int32_t y) {
    return x < scene.width && y < scene.height && x + fw > 0 && y + fh > 0;
}

class Objective {
public:
    // tmpl_id tells this objective's template from others in a shared cache.
    Objective(const ImageView &scene, const ImageView &tmpl, uint32_t tmpl_id, real penalty,
              FootprintCache &cache)
        : scene_(scene), tmpl_(tmpl), tmpl_id_(tmpl_id), penalty_(penalty), cache_(cache) {}

    void set_images(const ImageView &scene, const ImageView &tmpl) {
        scene_ = scene;
        tmpl_ = tmpl;
    }

    // |x|, |y| <= EVOREG_MAX_DIMENSION; the footprint fits the cache.
    Evaluation at(int32_t x, int32_t y, int32_t fw, int32_t fh);

    const ImageView &tmpl() const { return tmpl_; }

private:
    ImageView scene_;
    ImageView tmpl_;
    uint32_t tmpl_id_;
    real penalty_;
    FootprintCache &cache_;
};

}  // namespace evoreg

#endif
