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
// level's own scan, and the best well-separated ones kept (more while
// their errors are within the band's margin of its best). A size the home
// level cannot resolve is scanned one level finer, and a crowded band is
// searched again one level finer when the best is not sure (crowded()).
// At level 0 the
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

#include "../../include/evoreg.h"
#include "../objective/footprint_cache.h"
#include "../kernels/image_pyramid.h"
#include "../common/image_view.h"
#include "../common/numeric.h"
#include "../optim/optimiser.h"
#include "../kernels/resample.h"
#include "../kernels/scan_moments.h"
#include "../common/workspace.h"

namespace evoreg {

// 16 bytes in either build: a firmware's bands hold many (positions within
// +-EVOREG_MAX_DIMENSION, fewer than 2^16 sizes: fw_max + fh_max).
struct Candidate {
    int16_t x, y;   // at the candidate's current level
    uint16_t size;  // index into the footprint table (full resolution)
    value error;    // at the current level
};

inline Candidate candidate_at(int32_t x, int32_t y, int32_t size, value error) {
    return Candidate{int16_t(x), int16_t(y), uint16_t(size), error};
}

// The plan of a search: how many levels, and how many footprint sizes.
struct PyramidPlan {
    int32_t levels;       // pyramid levels above 0 that hold images
    uint32_t sizes;       // distinct full-resolution footprints
};

// Which levels a search stores and whether it streams footprints the cache
// cannot hold (a run with a workspace limit); by default it stores every
// level and the cache holds every footprint.
struct PyramidStorage {
    int scene_from = 1;   // first stored scene level (above the last: none)
    int tmpl_from = 1;    // first stored template level
    bool streams = false; // carve the rows that streaming needs
    bool zero_mean = false;  // the zero-mean objective's prefix rows (ScanMoments)
    bool masked = false;     // the template levels' masks (a masked run stores every level)
};

// What a search with some storage takes (PyramidSearch::needs()).
struct PyramidNeeds {
    PyramidPlan plan;
    int32_t tmpl_levels;
    size_t scan_area;                     // largest scanned footprint: the cache must hold it
    int32_t scan_rows[kMaxLevels + 1];    // tallest scanned footprint at each level
    size_t bytes(const PyramidStorage &storage) const;  // exactly what carve() takes
    size_t band_bytes(const PyramidStorage &storage) const;  // a scan's band of streamed rows
    int32_t scene_w, scene_h, tmpl_w, tmpl_h, fw_max;
    uint32_t candidates;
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
    // (The zero-mean objective adds EVOREG_ZNCC_BYTES(scene_w): its caller.)
    static size_t bytes(int32_t scene_w, int32_t scene_h, int32_t tmpl_w, int32_t tmpl_h,
                        int32_t fw_max, int32_t fh_max, uint32_t candidates);

    // The plan and the workspace of a search (a valid config), for any
    // storage.
    static PyramidNeeds needs(int32_t scene_w, int32_t scene_h, int32_t tmpl_w, int32_t tmpl_h,
                              real s_min, real s_max, const evoreg_pyramid_config &cfg,
                              int32_t x_min, int32_t x_max, int32_t y_min, int32_t y_max);

    // Builds the pyramids and the size table in the arena; false if it is
    // too small.
    // taps: room for column taps when storage streams.
    bool carve(Arena &arena, const ImageProblem &images, FootprintCache &cache, ColumnTaps *taps,
               const evoreg_pyramid_config &cfg, const PyramidStorage &storage, real s_min,
               real s_max, int32_t x_min, int32_t x_max, int32_t y_min, int32_t y_max);

    // Runs the search; the final candidates (level 0, exact errors, best
    // first, well separated) are in candidates(). False if the run stopped.
    bool search(Run &run, bool widen = false);
    // evoreg_register_all()'s search for every instance of the template:
    // search()'s scans, but each band carries its whole list (its
    // EVOREG_PYRAMID_BAND_ local minima, well separated) to level 0, where
    // the objective's exact errors rank them, and the final list holds up
    // to EVOREG_MAX_CANDIDATES. search() keeps only the best few a band
    // from the coarse levels on, whose errors rank one match well but not
    // several: a copy at a size between the scanned ones errs there as
    // much as clutter does. Called only by registration_instances.cpp: a
    // firmware that does not call evoreg_register_all() drops it.
    bool search_every(Run &run);
    // Whether the last search found a band crowded: its home level's list
    // full of candidates within the band's margin (a flat or repeated
    // landscape at that level). search(run, true) then scans those bands'
    // sizes again one level down and adds their candidates to the first
    // search's.
    bool crowded() const;

    // The workspace that served the search alone (levels, bands, rows),
    // free once it has run: the registration's memo (and, under a
    // workspace limit, its cache) takes it over.
    void *reusable(Arena &arena, size_t *bytes) const;

    uint32_t count() const { return final_.count; }
    const Candidate &candidate(uint32_t i) const { return final_.items[i]; }
    // The pose of a footprint size: its scale.
    real scale_of(int32_t size) const { return scales_[size]; }
    Footprint footprint_of_size(int32_t size) const { return sizes_[size]; }
    uint32_t size_count() const { return plan_.sizes; }
    const real *scales() const { return scales_; }

    // True if two full-resolution poses are the same match (see evoreg.h).
    bool near(int32_t xa, int32_t ya, int32_t sa, int32_t xb, int32_t yb, int32_t sb) const;
    // Candidate c of `level` into l, best error first and well separated:
    // dropped if a near one is as good, else in place of every near one
    // (and of the worst when l is full). Every list of the search is kept
    // so, and evoreg_register_all()'s merge of two searches' lists.
    void offer(CandidateList &l, const Candidate &c, int level) const;

private:
    // The turned search (turned_search.h) reads the same levels, size
    // table and bands.
    friend class TurnedSearch;
    Footprint level_size(int32_t size, int level) const;
    int home_level(int32_t size) const;
    // The level a size is scanned at: its home level (finer for a template
    // nearly as large as the scene, which leaves a coarse level few
    // positions), or the one below (never level 0) when its template there
    // is not resolvable (a texture, a document: neighbours correlate less
    // than 1/2), into *level. The test reads the size's template at its
    // home level, charged to the run (Run::charge_reads()): false, nothing
    // tested, once the run refuses it.
    bool scan_level(Run &run, int32_t size, int *level);
    // The level at which a size that leaves its home level few positions
    // inside the scene is scanned too (placed_level() in the .cpp); its
    // home level otherwise.
    int placed_level(int32_t size) const;
    // The template resampled to a level's footprint, cached; nullptr if the
    // cache cannot hold it (then streamed: template_row()).
    const uint8_t *level_template(int level, Footprint f);
    // The template level a level's footprint is resampled from.
    int template_level(int level, Footprint f) const;
    void template_row(int t, Footprint f, int32_t j, uint8_t *out);
    // Rows [first, first + count) of a streamed scene level, as an image.
    ImageView band(int level, int32_t first, int32_t count);
    // A local search's errors at [xa, xb] x [ya, yb] (at most 5 x 5) where
    // the scene level or the template is streamed: each row made once.
    template <bool kMoments>
    void streamed_errors(int level, Footprint f, const uint8_t *t, int32_t xa, int32_t xb,
                         int32_t ya, int32_t yb, value *errors);
    // Scans the sizes whose home level is `home` and whose scan_level() is
    // `level` into l (placed: those whose placed_level() is, at every size
    // and at the positions inside the scene), counting them in *scanned.
    bool scan(Run &run, int level, int home, bool placed, CandidateList &l, uint32_t *scanned);
    // scan() and local_search() for the run's objective (kMoments: the
    // zero-mean one), each loop holding its own formula alone.
    template <bool kMoments>
    bool scan_with(Run &run, int level, int home, bool placed, CandidateList &l, uint32_t *scanned);
    // A zero-mean scan's row of positions xa .. xb at level row y (the
    // scene's rows from `top`), those at xi0 .. xi1 swept (the sweep's SSDs
    // in sums_), with the prefix sums (prefixed) or the kernels' moments;
    // its local minima offered to l as scan_with()'s walk offers them.
    void zero_mean_row(CandidateList &l, int level, int32_t size, const ImageView &scene,
                       const uint8_t *t, Footprint f, int32_t y, int32_t top, int32_t xa, int32_t xb,
                       int32_t xi0, int32_t xi1, bool prefixed);
    // Its error at a position it does not take inline: clipped, or without
    // the prefix sums (swept: the sweep's SSD, else nullptr).
    __attribute__((noinline)) value zero_mean_error_at(const ImageView &scene, const uint8_t *t,
                                                       Footprint f, int32_t x, int32_t y,
                                                       const uint32_t *swept, bool prefixed) const;
    template <bool kMoments>
    bool local_search_with(Run &run, int level, int32_t cx2, int32_t cy2, int32_t first,
                           int32_t last, int32_t shift, Candidate &c);
    bool local_search(Run &run, int level, int32_t cx2, int32_t cy2, int32_t first,
                      int32_t last, int32_t shift, Candidate &c);
    template <bool kEvery>
    bool search_as(Run &run, bool widen);
    bool descend(Run &run, int level, Candidate &c);
    bool settle(Run &run, int level, Candidate &c);
    int32_t run_middle(int32_t size, int level, int runs) const;
    // How many of l's first candidates to carry on: at least `floor`, and
    // up to `cap` while within the band's margin of its best.
    uint32_t within_margin(const CandidateList &l, int band, uint32_t floor, uint32_t cap) const;

    // Plans the search for these sizes and settings (a valid config).
    static PyramidPlan plan(int32_t scene_w, int32_t scene_h, int32_t tmpl_w, int32_t tmpl_h,
                            real s_min, real s_max, uint32_t min_side);

    PyramidPlan plan_ = {0, 0};
    const ImageProblem *images_ = nullptr;
    ImagePyramid scene_;
    ImagePyramid tmpl_;
    int32_t tmpl_levels_ = 0;
    // Streaming's rows: a band of scene rows for a scan, a local search's
    // template rows and scene segment, two template-level rows.
    uint8_t *band_ = nullptr;
    size_t band_bytes_ = 0;
    int band_level_ = -1;
    int32_t band_first_ = 0, band_count_ = 0;
    uint8_t *ring_ = nullptr;
    uint8_t *segment_ = nullptr;
    uint8_t *tmpl_rows_ = nullptr;
    size_t tmpl_row_bytes_ = 0;
    ColumnTaps *taps_ = nullptr;
    size_t reuse_from_ = 0, reuse_to_ = 0;  // arena offsets of reusable()
    Footprint *sizes_ = nullptr;
    real *scales_ = nullptr;
    FootprintCache *cache_ = nullptr;
    uint32_t *sums_ = nullptr;  // a row of swept SSDs, one per scene column
    int32_t sums_count_ = 0;
    ScanMoments *scan_moments_ = nullptr;  // the zero-mean objective's (storage.zero_mean)
    // A masked run's template levels' masks, levels 1.. (each its level's
    // width and height; rows its width apart): every level stored.
    uint8_t *masks_ = nullptr;  // levels 1.. in turn (mask_offset())
    uint8_t *mask_level(int t) const;  // level t >= 1's
    ImageView mask_view(int t) const;  // level t's, 0 the caller's
    uint32_t min_side_ = 8;
    uint32_t capacity_ = 8;
    int32_t x_min_ = 0, x_max_ = 0, y_min_ = 0, y_max_ = 0;
    // Each band (the sizes whose home is one level) keeps its own
    // candidates on the way down, so that small footprints, whose coarse
    // errors run lower, cannot crowd out large ones; they meet at level 0.
    CandidateList bands_[kMaxLevels + 1] = {};
    // The sizes whose home level is b: [sizes_first_[b], sizes_last_[b]]
    // (first > last: none).
    int32_t sizes_first_[kMaxLevels + 1] = {};
    int32_t sizes_last_[kMaxLevels + 1] = {};
    // A band's margin: the most a half pixel's misalignment adds at its
    // home level to any of its scanned footprints (misalignment()).
    value margin_[kMaxLevels + 1] = {};
    Candidate *moved_ = nullptr;  // a band's candidates as they are re-searched
    // A band whose home level's list filled with candidates within its
    // margin (crowded()).
    bool crowded_[kMaxLevels + 1] = {};
    bool widen_ = false;
    Candidate final_items_[EVOREG_MAX_CANDIDATES];  // the first final_.count set
    CandidateList final_ = {final_items_, 0, 0};
};

}  // namespace evoreg

#endif
