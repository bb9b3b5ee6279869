// The registration objective (defined at the top of evoreg.h) at one pose:
// the footprint clipped to the scene, the kernels' sums over it
// (kernels/sums.h), and the error from those (error.h: Error::error(), for
// SSD  SSD(scene, resampled template) / n_in + c * n_out  over the
// footprint's pixels inside (n_in) and outside (n_out) the scene).
#ifndef EVOREG_OBJECTIVE_H
#define EVOREG_OBJECTIVE_H

#include <stdint.h>

#include "error.h"
#include "evaluation_memo.h"
#include "footprint_cache.h"
#include "../common/image_view.h"
#include "../common/numeric.h"
#include "../kernels/resample.h"

namespace evoreg {

struct Evaluation {
    value error;
    int32_t fw, fh;
    uint64_t n_in, n_out;
};

// The objective's error for a footprint fw x fh at (x, y) of scene, the
// template already resampled to it in t (rows fw apart; not read when the
// footprint misses the scene): Error::error() on footprint_sums().
// With terms.masked(), t's mask follows its pixels (footprint_sums()).
Evaluation footprint_error(const ImageView &scene, const uint8_t *t, int32_t fw, int32_t fh,
                           int32_t x, int32_t y, const ErrorTerms &terms);

// Where a fw x fh footprint at (x, y) meets the scene: footprint columns
// [i0, i1) and rows [j0, j1), and its pixels inside and outside.
struct Clip {
    int32_t i0, i1, j0, j1;
    uint64_t n_in, n_out;
};
Clip clip(int32_t scene_w, int32_t scene_h, int32_t fw, int32_t fh, int32_t x, int32_t y);

// The clip's counts, its sums still zero (for the kernels to add to).
__attribute__((always_inline)) inline FootprintSums sums_of(const Clip &c) {
    FootprintSums s;
    s.n_in = c.n_in;
    s.n_out = c.n_out;
    return s;
}

// A footprint's sums: the clip's counts and the kernels' sums over the
// pixels inside (t as in footprint_error()), the moments too if asked.
// masked: t's mask follows its pixels (footprint_cache.h), and the counts
// and sums are over the pixels it counts; t is read
// even when the footprint misses the scene (its mask's count).
FootprintSums footprint_sums(const ImageView &scene, const uint8_t *t, int32_t fw, int32_t fh,
                             int32_t x, int32_t y, bool moments, bool masked = false);

// A footprint's resampled template a row at a time: from the cache (rows fw
// apart), or, for a footprint too large for it, each row resampled into
// `room` (fw bytes) when asked for.
class FootprintRows {
public:
    FootprintRows(const uint8_t *cached, const ImageView &tmpl, int32_t fw, int32_t fh,
                  uint8_t *room, ColumnTaps *taps)
        : cached_(cached), tmpl_(tmpl), fw_(fw), fh_(fh), room_(room), taps_(taps) {}

    // Row j, valid at columns [i0, i1) until the next call.
    const uint8_t *row(int32_t j, int32_t i0, int32_t i1);
    // Row j of the footprint's mask (1: the pixel counts), or nullptr when
    // the template has none (every pixel counts). A masked run's
    // footprints are always cached (it streams nothing).
    const uint8_t *mask_row(int32_t j) const {
        return !kMaskedSumsBuilt || mask_ == nullptr ? nullptr : mask_ + size_t(j) * size_t(fw_);
    }
    void set_mask(const uint8_t *mask) { mask_ = mask; }

private:
    const uint8_t *cached_;
    ImageView tmpl_;
    int32_t fw_, fh_;
    uint8_t *room_;
    ColumnTaps *taps_;
    const uint8_t *mask_ = nullptr;
};

// footprint_error() on a template given a row at a time.
Evaluation footprint_error_rows(const ImageView &scene, FootprintRows &t, int32_t fw, int32_t fh,
                                int32_t x, int32_t y, const ErrorTerms &terms);

// True if a fw x fh footprint at (x, y) overlaps the scene.
inline bool overlaps(const ImageView &scene, int32_t fw, int32_t fh, int32_t x, int32_t y) {
    return x < scene.width && y < scene.height && x + fw > 0 && y + fh > 0;
}

// A resampled template's own sums, remembered for the size they are of
// (fw 0: none); empty in a build without the zero-mean objective.
template <bool kBuilt> struct TemplateSums {
    int32_t fw = 0, fh = 0;
    uint64_t st = 0, stt = 0;
    bool of(int32_t w, int32_t h) const { return fw == w && fh == h; }
    void set(int32_t w, int32_t h, uint64_t s, uint64_t ss) { fw = w, fh = h, st = s, stt = ss; }
    void clear() { fw = 0; }
};
template <> struct TemplateSums<false> {
    bool of(int32_t, int32_t) const { return false; }
    void set(int32_t, int32_t, uint64_t, uint64_t) {}
    void clear() {}
    static constexpr uint64_t st = 0, stt = 0;
};

class Objective {
public:
    // tmpl_id tells this objective's template from others in a shared
    // cache; terms must outlive the objective.
    Objective(const ImageView &scene, const ImageView &tmpl, uint32_t tmpl_id,
              const ErrorTerms &terms, FootprintCache &cache)
        : scene_(scene), tmpl_(tmpl), tmpl_id_(tmpl_id), terms_(terms), cache_(cache) {}

    // The template's mask (terms.masked(); it must outlive the objective).
    void set_mask(const ImageView *mask) { mask_ = mask; }

    void set_images(const ImageView &scene, const ImageView &tmpl) {
        scene_ = scene;
        tmpl_ = tmpl;
        tmpl_sums_.clear();
        if (memo_ != nullptr) memo_->clear();
    }

    // Remembers the errors it computes there, and answers repeated poses
    // from it (evaluation_memo.h); nullptr: none.
    void set_memo(EvaluationMemo *memo) { memo_ = memo; }

    // fw_max bytes for the rows of footprints the cache cannot hold, and
    // their column taps.
    void set_row_room(uint8_t *room, ColumnTaps *taps) { row_room_ = room, taps_ = taps; }

    // |x|, |y| <= EVOREG_MAX_DIMENSION; the footprint within the one at
    // s_max (cached, or streamed a row at a time when the cache is smaller).
    Evaluation at(int32_t x, int32_t y, int32_t fw, int32_t fh);

    // The footprint's template rows, cached or streamed.
    FootprintRows rows(int32_t fw, int32_t fh);

    const ImageView &tmpl() const { return tmpl_; }

private:
    // The zero-mean objective's footprint wholly inside: the scene's sums
    // with the resampled template's own, remembered for the last size.
    Evaluation inside_moments(const uint8_t *t, int32_t x, int32_t y, int32_t fw, int32_t fh);

    ImageView scene_;
    ImageView tmpl_;
    uint32_t tmpl_id_;
    [[no_unique_address]] TemplateSums<kZeroMeanBuilt> tmpl_sums_;
    const ErrorTerms &terms_;  // the registration's (it outlives this)
    FootprintCache &cache_;
    uint8_t *row_room_ = nullptr;
    ColumnTaps *taps_ = nullptr;
    EvaluationMemo *memo_ = nullptr;
    const ImageView *mask_ = nullptr;
};

}  // namespace evoreg

#endif
