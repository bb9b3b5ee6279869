#include "scan_moments.h"

#include "../common/invariant.h"

namespace evoreg {

namespace {

int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }
int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }

}  // namespace

void ScanMoments::start(const uint8_t *t, int32_t fw, int32_t fh) {
    EVOREG_ASSERT(fw <= capacity_ + 1);
    t_ = t, fw_ = fw, fh_ = fh;
    j0_ = j1_ = -1;
    last_y_ = -1;
    width_ = -1;
}

void ScanMoments::add_row(const ImageView &view, int32_t r, bool add) {  // view's row r
    uint32_t *ca = part(kColumns), *caa = part(kColumns2);
    const uint8_t *p = view.row(r);
    if (add)
        for (int32_t c = 0; c < width_; ++c) ca[c] += p[c], caa[c] += uint32_t(p[c]) * p[c];
    else
        for (int32_t c = 0; c < width_; ++c) ca[c] -= p[c], caa[c] -= uint32_t(p[c]) * p[c];
}

void ScanMoments::template_rows(int32_t j0, int32_t j1) {
    uint32_t *ta = part(kTemplate), *taa = part(kTemplate2);
    ta[0] = taa[0] = 0;
    for (int32_t i = 0; i < fw_; ++i) {
        uint32_t s = 0, ss = 0;
        for (int32_t j = j0; j < j1; ++j) {
            const uint32_t v = t_[size_t(j) * size_t(fw_) + size_t(i)];
            s += v, ss += v * v;
        }
        ta[i + 1] = ta[i] + s, taa[i + 1] = taa[i] + ss;
    }
    j0_ = j0, j1_ = j1;
}

void ScanMoments::row(const ImageView &view, int32_t top, int32_t width, int32_t height, int32_t y,
                      bool follows) {
    EVOREG_ASSERT(width <= capacity_);
    const int32_t r0 = min32(max32(y, 0), height), r1 = max32(min32(y + fh_, height), r0);
    uint32_t *ca = part(kColumns), *caa = part(kColumns2);
    if (follows && width == width_ && y == last_y_ + 1) {
        // Each end moves by a row at most.
        for (int32_t r = r0_; r < r0; ++r) add_row(view, r - top, false);
        for (int32_t r = r1_; r < r1; ++r) add_row(view, r - top, true);
    } else {
        width_ = width;
        for (int32_t c = 0; c < width; ++c) ca[c] = caa[c] = 0;
        for (int32_t r = r0; r < r1; ++r) add_row(view, r - top, true);
    }
    r0_ = r0, r1_ = r1, last_y_ = y;
    uint32_t *pa = part(kPrefix), *paa = part(kPrefix2);
    pa[0] = paa[0] = 0;
    for (int32_t c = 0; c < width; ++c) pa[c + 1] = pa[c] + ca[c], paa[c + 1] = paa[c] + caa[c];
    const int32_t j0 = r0 - y, j1 = r1 - y;
    if (j0 != j0_ || j1 != j1_) template_rows(j0, j1);
}

}  // namespace evoreg
