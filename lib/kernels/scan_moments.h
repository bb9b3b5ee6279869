// The zero-mean objective's sums for a pyramid scan: at every position of
// a row, the scene's sum a and sum a^2 under the footprint and the
// template's sum t and sum t^2 over the part inside the scene, each in
// O(1) from prefix sums (a scan's SSDs come from the sweep as for SSD).
#ifndef EVOREG_SCAN_MOMENTS_H
#define EVOREG_SCAN_MOMENTS_H

#include <stddef.h>
#include <stdint.h>

#include "../common/image_view.h"
#include "sums.h"

namespace evoreg {

// Placed in the workspace (EVOREG_ZNCC_BYTES counts it: at most 64 bytes).
class ScanMoments {
public:
    // The uint32_t entries room must hold for a scene level width w.
    // The scene's four rows of width + 1, the template's two of width + 2
    // (a level's footprint may be one pixel wider than the level).
    static size_t entries_of(int32_t width) { return 6 * size_t(width) + 8; }
    // The local searches' streamed positions' moments, kPatches of them,
    // in the workspace too (a frame of them would pass a firmware's stack);
    // carved by a run that streams (a workspace limit's plan counts them).
    static constexpr size_t kPatches = 25;
    void attach(uint32_t *room, int32_t width, PatchMoments *patches) {
        room_ = room, capacity_ = width, patches_ = patches;
    }
    PatchMoments *patches() const { return patches_; }
    // Whether its template rows hold a footprint fw wide (at most one pixel
    // wider than the level: a wider one, of a scale beyond the scene's, is
    // taken position by position).
    bool holds(int32_t fw) const { return fw <= capacity_ + 1; }

    // A footprint's template t (fw x fh, rows fw apart; fw * fh <=
    // kMaxSweepArea, so that every sum below fits 32 bits: they are kept
    // modulo 2^32 and their differences are exact).
    void start(const uint8_t *t, int32_t fw, int32_t fh);

    // The row of positions at y over a scene level `width` x `height`
    // (width <= the attached width) whose rows r are view.row(r - top).
    // follows: the view holds row y - 1 too and the last call was for
    // y - 1 at this footprint, so that the column sums move by a row.
    void row(const ImageView &view, int32_t top, int32_t width, int32_t height, int32_t y,
             bool follows);

    // The sums at (x, y of the last row()) added to s: the scene's over the
    // footprint's columns inside the scene, the template's likewise.
    void add_at(int32_t x, FootprintSums *s) const {
        const int32_t i0 = x < 0 ? -x : 0, i1 = fw_ < width_ - x ? fw_ : width_ - x;
        if (i1 <= i0 || r1_ <= r0_) return;
        const uint32_t *pa = part(kPrefix), *paa = part(kPrefix2), *ta = part(kTemplate), *taa = part(kTemplate2);
        s->sa += pa[x + i1] - pa[x + i0], s->saa += paa[x + i1] - paa[x + i0];
        s->st += ta[i1] - ta[i0], s->stt += taa[i1] - taa[i0];
    }
    // add_at() of a position whose footprint lies wholly inside the rows
    // and the columns of the last row() (0 <= x, x + fw <= width, the
    // rows fh): the scene's sums alone, the template's being whole_template().
    __attribute__((always_inline)) void scene_at(int32_t x, uint32_t *sa, uint32_t *saa) const {
        const uint32_t *pa = part(kPrefix), *paa = part(kPrefix2);
        *sa = pa[x + fw_] - pa[x], *saa = paa[x + fw_] - paa[x];
    }
    // The template's sums over all its rows and columns (after a row()
    // whose rows are all inside).
    void whole_template(uint64_t *st, uint64_t *stt) const {
        const uint32_t *ta = part(kTemplate), *taa = part(kTemplate2);
        *st = ta[fw_] - ta[0], *stt = taa[fw_] - taa[0];
    }
    // The room, free between scans (a local search's scratch).
    uint32_t *room(size_t *entries) const {
        *entries = entries_of(capacity_);
        return room_;
    }

private:
    // The room's rows: the scene's columns of a and a^2 and their prefix
    // sums (width + 1 each), the template's prefix sums of t and t^2
    // (width + 2 each: entries_of()).
    enum Part { kColumns, kColumns2, kPrefix, kPrefix2, kTemplate, kTemplate2 };
    uint32_t *part(Part p) const {
        const size_t n = size_t(capacity_) + 1;
        return room_ + size_t(p) * n + (p == kTemplate2 ? 1 : 0);
    }
    void add_row(const ImageView &view, int32_t r, bool add);
    void template_rows(int32_t j0, int32_t j1);

    uint32_t *room_ = nullptr;
    PatchMoments *patches_ = nullptr;
    int32_t capacity_ = 0;
    const uint8_t *t_ = nullptr;
    int32_t fw_ = 0, fh_ = 0, width_ = 0;
    int32_t r0_ = 0, r1_ = 0;    // the scene rows the column sums cover
    int32_t j0_ = -1, j1_ = -1;  // the template rows its prefix covers
    int32_t last_y_ = 0;
};
static_assert(sizeof(ScanMoments) <= 64, "EVOREG_ZNCC_BYTES counts 64 bytes for it");

}  // namespace evoreg

#endif
