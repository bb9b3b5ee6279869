// The coarse-to-fine pyramid search (evoreg_pyramid_config in evoreg.h).
//
// Level 0 is the caller's scene and template, level k + 1 the 2x2 box
// means of level k. A full-resolution footprint (fw, fh) is, at level k,
// ((fw + 2^(k-1)) >> k, (fh + 2^(k-1)) >> k) at position (x >> k, y >> k).
// Each footprint size is scanned over every position of the bounds at its
// home level, the coarsest at which its short side keeps min_side pixels;
// consecutive sizes that coincide at a level are one coarse size there.
// The search then walks down: at each level the candidates from above are
// re-searched over +-2 px and the neighbouring coarse sizes, merged with the
// level's own scan, and the best well-separated ones kept. At level 0 the
// error is the objective itself (the template comes from the registration's
// footprint cache), so the final candidates carry exact errors.
//
// Every level-k evaluation is charged to the run's pixel budget (its
// footprint area) and counted as a coarse evaluation; the run's progress
// callback is polled as it goes, so a stop takes effect within one row of
// positions.
//
// Workspace (carve() takes it from the arena, bytes() sizes it): the scene
// and template levels 1..L, the table of footprint sizes, the bands'
// candidates and a row of sums. Coarse resampled templates share the
// registration's footprint cache.
#ifndef EVOREG_PYRAMID_SEARCH_H
#define EVOREG_PYRAMID_SEARCH_H

#include <stddef.h>
#include <stdint.h>

#include "../include/evoreg.h"
#include "footprint_cache.h"
#include "image_view.h"
#include "numeric.h"
#include "optimiser.h"
#include "workspace.h"

namespace evoreg {

constexpr int kMaxLevels = 10;

struct Candidate {
    int32_t x, y;  // at the candidate's current level
    int32_t size;  // index into the footprint table (full resolution)
    value error;   // at the current level
};

// The plan of a search: how many levels, and how many footprint sizes.
struct PyramidPlan {
    int32_t levels;       // pyramid levels above 0 that hold images
    uint32_t sizes;       // distinct full-resolution footprints
};

// Best first, well separated, at most `capacity`.
struct CandidateList {
    Candidate *items;
    uint32_t count;
    uint32_t capacity;
};

class PyramidSearch {
public:
    // What evoreg_workspace_size() counts (EVOREG_PYRAMID_BYTES): a bound
    // on what carve() takes, term by term (levels, bands, size table, sums).
    // It needs no plan: the sizes enter only through fw_max + fh_max.
    static size_t bytes(int32_t scene_w, int32_t scene_h, int32_t tmpl_w, int32_t tmpl_h,
                        int32_t fw_max, int32_t fh_max, uint32_t candidates);

    // Builds the pyramids and the size table in the arena; false if it is
    // too small.
    bool carve(Arena &arena, const ImageProblem &images, FootprintCache &cache,
               const evoreg_pyramid_config &cfg,
               real s_min, real s_max, int32_t x_min, int32_t x_max, int32_t y_min,
               int32_t y_max);

    // Runs the search; the final candidates (level 0, exact errors, best
    // first, well separated) are in candidates(). False if the run stopped.
    bool search(Run &run);

    uint32_t count() const { return final_.count; }
    const Candidate &candidate(uint32_t i) const { return final_.items[i]; }
    // The pose of a footprint size: its scale.
    real scale_of(int32_t size) const { return scales_[size]; }
    Footprint footprint_of_size(int32_t size) const { return sizes_[size]; }
    uint32_t size_count() const { return plan_.sizes; }
    const real *scales() const { return scales_; }

    // True if two full-resolution poses are the same match (see evoreg.h).
    bool near(int32_t xa, int32_t ya, int32_t sa, int32_t xb, int32_t yb, int32_t sb) const;

private:
    Footprint level_size(int32_t size, int level) const;
    int home_level(int32_t size) const;
    const uint8_t *level_template(int level, Footprint f);
    value level_error(int level, const uint8_t *t, Footprint f, int32_t x, int32_t y) const;
    bool scan(Run &run, int level, CandidateList &l);
    bool local_search(Run &run, int level, int32_t cx2, int32_t cy2, int32_t first,
                      int32_t last, int32_t shift, Candidate &c);
    bool descend(Run &run, int level, Candidate &c);
    bool settle(Run &run, int level, Candidate &c);
    int32_t run_middle(int32_t size, int level, int runs) const;
    void offer(CandidateList &l, const Candidate &c, int level) const;

    // Plans the search for these sizes and settings (a valid config).
    static PyramidPlan plan(int32_t scene_w, int32_t scene_h, int32_t tmpl_w, int32_t tmpl_h,
                            real s_min, real s_max, uint32_t min_side);

    PyramidPlan plan_ = {0, 0};
    const ImageProblem *images_ = nullptr;
    ImageView scene_[kMaxLevels + 1] = {};
    ImageView tmpl_[kMaxLevels + 1] = {};
    int32_t tmpl_levels_ = 0;
    Footprint *sizes_ = nullptr;
    real *scales_ = nullptr;
    FootprintCache *cache_ = nullptr;
    uint32_t *sums_ = nullptr;  // a row of swept SSDs, one per scene column
    uint32_t min_side_ = 8;
    uint32_t capacity_ = 8;
    int32_t x_min_ = 0, x_max_ = 0, y_min_ = 0, y_max_ = 0;
    // Each band (the sizes whose home is one level) keeps its own
    // candidates on the way down, so that small footprints, whose coarse
    // errors run lower, cannot crowd out large ones; they meet at level 0.
    CandidateList bands_[kMaxLevels + 1] = {};
    Candidate final_items_[EVOREG_MAX_CANDIDATES] = {};
    CandidateList final_ = {final_items_, 0, 0};
};

}  // namespace evoreg

#endif
