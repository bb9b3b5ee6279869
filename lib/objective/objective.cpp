#include "objective.h"

#include "../common/invariant.h"
#include "../kernels/mask.h"
#include "../kernels/resample.h"
#include "../kernels/sums.h"

namespace evoreg {

namespace {

int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }
int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }

}  // namespace

Clip clip(int32_t scene_w, int32_t scene_h, int32_t fw, int32_t fh, int32_t x, int32_t y) {
    // Inputs are bounded, so no product overflows.
    Clip c;
    c.i0 = max32(0, -x), c.i1 = min32(fw, scene_w - x);
    c.j0 = max32(0, -y), c.j1 = min32(fh, scene_h - y);
    c.n_in = (c.i1 > c.i0 && c.j1 > c.j0) ? uint64_t(c.i1 - c.i0) * uint64_t(c.j1 - c.j0) : 0;
    c.n_out = uint64_t(fw) * uint64_t(fh) - c.n_in;
    return c;
}

FootprintSums footprint_sums(const ImageView &scene, const uint8_t *t, int32_t fw, int32_t fh,
                             int32_t x, int32_t y, bool moments, bool masked) {
    // The part of the footprint [x, x+fw) x [y, y+fh) inside the scene, in
    // footprint coordinates.
    const Clip c = clip(scene.width, scene.height, fw, fh, x, y);
    if (kMaskedSumsBuilt && masked) {
        // The counting pixels inside, and those outside: the mask's count
        // less those inside (none outside when the clip has none).
        FootprintSums s;
        const uint8_t *m = t + size_t(fw) * size_t(fh);
        const size_t at = size_t(c.j0) * size_t(fw) + size_t(c.i0);
        if (c.n_in != 0)
            add_masked_sums(s, scene.row(y + c.j0) + (x + c.i0), scene.stride, t + at, m + at,
                            size_t(fw), c.i1 - c.i0, c.j1 - c.j0, moments);
        if (c.n_out != 0) s.n_out = mask_count(m, size_t(fw), fw, fh) - s.n_in;
        return s;
    }
    FootprintSums s = sums_of(c);
    if (c.n_in != 0)
        add_sums(s, scene.row(y + c.j0) + (x + c.i0), scene.stride,
                 t + static_cast<size_t>(c.j0) * size_t(fw) + c.i0, size_t(fw), c.i1 - c.i0,
                 c.j1 - c.j0, moments);
    return s;
}

Evaluation footprint_error(const ImageView &scene, const uint8_t *t, int32_t fw, int32_t fh,
                           int32_t x, int32_t y, const ErrorTerms &terms) {
    const FootprintSums s = footprint_sums(scene, t, fw, fh, x, y, Error::moments(terms), terms.masked());
    return Evaluation{Error::error(s, terms), fw, fh, s.n_in, s.n_out};
}

const uint8_t *FootprintRows::row(int32_t j, int32_t i0, int32_t i1) {
    if (cached_ != nullptr) return cached_ + size_t(j) * size_t(fw_);
    const Tap ty = AxisTaps(tmpl_.height, fh_, j).next();
    const uint8_t *r0 = tmpl_.row(ty.i0);
    resample_taps(r0, r0 + (ty.step ? tmpl_.stride : 0), ty, taps_->get(tmpl_.width, fw_) + i0,
                  i1 - i0, room_ + i0);
    return room_;
}

Evaluation footprint_error_rows(const ImageView &scene, FootprintRows &t, int32_t fw, int32_t fh,
                                int32_t x, int32_t y, const ErrorTerms &terms) {
    const Clip c = clip(scene.width, scene.height, fw, fh, x, y);
    FootprintSums s = sums_of(c);
    if (c.n_in != 0)
        for (int32_t j = c.j0; j < c.j1; ++j)
            add_sums(s, scene.row(y + j) + (x + c.i0), 0, t.row(j, c.i0, c.i1) + c.i0, 0,
                     c.i1 - c.i0, 1, Error::moments(terms));
    return Evaluation{Error::error(s, terms), fw, fh, s.n_in, s.n_out};
}

FootprintRows Objective::rows(int32_t fw, int32_t fh) {
    const uint8_t *t = cache_.get(tmpl_, tmpl_id_, fw, fh, mask_);
    FootprintRows r(t, tmpl_, fw, fh, row_room_, taps_);
    if (kMaskBuilt && mask_ != nullptr) r.set_mask(t + size_t(fw) * size_t(fh));
    return r;
}

Evaluation Objective::inside_moments(const uint8_t *t, int32_t x, int32_t y, int32_t fw, int32_t fh) {
    if (!tmpl_sums_.of(fw, fh)) {
        const FootprintSums own = template_sums(t, size_t(fw) * size_t(fh));
        tmpl_sums_.set(fw, fh, own.st, own.stt);
    }
    PatchMoments m = {0, 0, tmpl_sums_.st, tmpl_sums_.stt, 0};
    add_scene_moments(scene_.row(y) + x, scene_.stride, t, size_t(fw), fw, fh, &m);
    FootprintSums s;
    s.n_in = uint64_t(fw) * uint64_t(fh);
    s.ssd = m.ssd, s.sa = m.sa, s.saa = m.saa, s.st = m.st, s.stt = m.stt;
    return Evaluation{Error::error(s, terms_), fw, fh, s.n_in, 0};
}

Evaluation Objective::at(int32_t x, int32_t y, int32_t fw, int32_t fh) {
    if (kMaskBuilt && mask_ != nullptr) {
        // Cached always (a masked run streams nothing); its mask counts
        // the pixels outside even when none is inside.
        const uint8_t *t = cache_.get(tmpl_, tmpl_id_, fw, fh, mask_);
        EVOREG_ASSERT(t != nullptr);
        return footprint_error(scene_, t, fw, fh, x, y, terms_);
    }
    if (!overlaps(scene_, fw, fh, x, y)) return footprint_error(scene_, nullptr, fw, fh, x, y, terms_);
    value known;
    if (memo_ != nullptr && memo_->find(x, y, fw, fh, &known)) {
        const Clip c = clip(scene_.width, scene_.height, fw, fh, x, y);
        return Evaluation{known, fw, fh, c.n_in, c.n_out};
    }
    const uint8_t *t = cache_.get(tmpl_, tmpl_id_, fw, fh);
    Evaluation e;
    if (t != nullptr && Error::moments(terms_) && x >= 0 && y >= 0 && x + fw <= scene_.width &&
        y + fh <= scene_.height) {
        e = inside_moments(t, x, y, fw, fh);
    } else if (t != nullptr) {
        e = footprint_error(scene_, t, fw, fh, x, y, terms_);
    } else {
        FootprintRows rows(nullptr, tmpl_, fw, fh, row_room_, taps_);
        e = footprint_error_rows(scene_, rows, fw, fh, x, y, terms_);
    }
    if (memo_ != nullptr) memo_->insert(x, y, fw, fh, e.error);
    return e;
}

}  // namespace evoreg
