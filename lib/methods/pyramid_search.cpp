#include "pyramid_search.h"

#include "../kernels/mask.h"

#include "../common/footprint_sizes.h"
#include "../common/invariant.h"
#include "../objective/objective.h"
#include "../kernels/resample.h"
#include "../kernels/scan_moments.h"
#include "../kernels/sums.h"

namespace evoreg {

namespace {

int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }
int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }

static_assert(sizeof(Candidate) <= 16, "EVOREG_PYRAMID_BYTES counts 16 bytes a candidate");
static_assert(sizeof(Footprint) + sizeof(real) <= 12, "EVOREG_PYRAMID_BYTES counts 12 bytes a size");
static_assert(kMaxLevels == 10, "EVOREG_PYRAMID_LISTS_ counts up to 10 levels; EVOREG_PYRAMID_BYTES 320 bytes of rounding");

// Cache keys of the template levels (0 is the caller's template, 1 the
// simplex grid's coarse one).
constexpr uint32_t kCoarseTemplateId = 16;

// Levels at and below kThinLevel carry at most kThinCount candidates a band.
constexpr int kThinLevel = 0;
constexpr uint32_t kThinCount = 2;

// A candidate carried down a level is re-searched over this many coarse
// sizes either side and this many pixels either side of its centre.
constexpr int32_t kShift = 2;
constexpr int kDescendRuns = 2;
// At full resolution, where footprints are largest, +-1 of each: the
// polish that follows walks on from there.
constexpr int32_t kShiftFull = 1;
constexpr int kDescendRunsFull = 0;
// A level's scan visits sizes whose scales are this ratio apart (three an
// octave); the local search then tries those in between.
constexpr real kScanRatio = real(1.26);

// Where template level t's mask starts in a masked run's room: levels 1 ..
// t - 1 before it, each rounded up to 16 bytes (t = levels + 1: the room).
size_t mask_offset(int32_t tmpl_w, int32_t tmpl_h, int t) {
    size_t at = 0;
    for (int k = 1; k < t; ++k)
        at += round_up(size_t(ImagePyramid::side(tmpl_w, k)) * size_t(ImagePyramid::side(tmpl_h, k)));
    return at;
}

// A length at level k: halves round up, at least 1 (the footprint rule).
int32_t at_level(int32_t len, int level) {
    const int32_t v = level == 0 ? len : (len + (1 << (level - 1))) >> level;
    return v < 1 ? 1 : v;
}

// Enough pixels to tell a match: the area of a min_side square, and at
// least 3 px across (an elongated footprint may be narrower than min_side).
bool discriminates(Footprint f, uint32_t min_side) {
    return uint64_t(f.w) * uint64_t(f.h) >= uint64_t(min_side) * min_side && f.w >= 3 && f.h >= 3;
}

// Levels above 0 that the scene and the largest footprint both allow.
int32_t level_count(int32_t scene_w, int32_t scene_h, Footprint largest, uint32_t min_side) {
    const int32_t m = int32_t(min_side);
    const int32_t scene_short = min32(scene_w, scene_h);
    int32_t levels = 0;
    while (levels < kMaxLevels && (scene_short >> (levels + 1)) >= m &&
           discriminates(Footprint{at_level(largest.w, levels + 1), at_level(largest.h, levels + 1)},
                         min_side))
        ++levels;
    return levels;
}

// Template levels: halve while both sides keep at least 2 pixels.
int32_t template_levels(int32_t tmpl_w, int32_t tmpl_h) {
    int32_t t = 0;
    while (t < kMaxLevels && (tmpl_w >> (t + 1)) >= 1 && (tmpl_h >> (t + 1)) >= 1) ++t;
    return t;
}

// The error half a pixel's shift in each axis adds to a perfect match at a
// level: (gx / 2)^2 + (gy / 2)^2 on average, gx and gy the template's
// differences between neighbours. A level's scan lands within half a pixel
// of the truth, so a candidate whose error is within this of the best
// cannot be told from it there.
// With a mask m (f's, rows f.w apart; nullptr: none), over the neighbours
// that both count.
value misalignment(const uint8_t *t, Footprint f, const uint8_t *m = nullptr) {
    uint64_t gx = 0, gy = 0, nx = 0, ny = 0;
    const auto both = [&](size_t a, size_t b) {
        return !kMaskBuilt || m == nullptr || (m[a] != 0 && m[b] != 0);
    };
    for (int32_t j = 0; j < f.h; ++j) {
        const size_t r = size_t(j) * size_t(f.w);
        for (int32_t i = 0; i + 1 < f.w; ++i) {
            if (!both(r + i, r + i + 1)) continue;
            const int32_t d = int32_t(t[r + i + 1]) - int32_t(t[r + i]);
            gx += uint64_t(d * d), ++nx;
        }
        if (j + 1 < f.h)
            for (int32_t i = 0; i < f.w; ++i) {
                if (!both(r + i, r + i + size_t(f.w))) continue;
                const int32_t d = int32_t(t[r + i + size_t(f.w)]) - int32_t(t[r + i]);
                gy += uint64_t(d * d), ++ny;
            }
    }
    value v = value(0);
    if (nx != 0) v = v + value_ratio(gx, 4 * nx);
    if (ny != 0) v = v + value_ratio(gy, 4 * ny);
    return v;
}

// Whether a level can locate a footprint's template: half a pixel's shift
// must cost at most half its variance (misalignment() = variance x (1 -
// the mean correlation of neighbours), so: neighbours correlate at least
// 1/2). Below that the template is closer to noise than to a smooth image
// at this level, and its scan ranks positions by chance. With a mask m,
// over the pixels it counts.
bool resolvable(const uint8_t *t, Footprint f, const uint8_t *m = nullptr) {
    // template_sums()'s loop, written here: calling it would link
    // moments.cpp into an SSD-only firmware (+48 B).
    uint64_t sum = 0, squares = 0, n = 0;
    for (size_t i = 0; i < size_t(f.w) * size_t(f.h); ++i) {
        if (kMaskBuilt && m != nullptr && m[i] == 0) continue;
        sum += t[i];
        squares += uint64_t(t[i]) * t[i];
        ++n;
    }
    if (n == 0) return false;
    // n^2 variance = n squares - sum^2 (exact in 64 bits: n <= 2^20 at a
    // coarse level, squares < 2^36).
    const uint64_t n2_var = n * squares - sum * sum;
    const value v = misalignment(t, f, m);
    return !(value_ratio(2 * n2_var, n * n) < v + v);
}

// A scan's zero-mean errors made before they are walked, 64 bytes of them
// at a time (zero_mean_row()).
constexpr int32_t kErrorChunk = int32_t(64 / sizeof(value));

// known_error() out of line, for the positions off the sweeps' path
// (clipped footprints, streamed rows): one copy, not one a caller.
template <bool kMoments>
__attribute__((noinline)) value error_of(const FootprintSums &s, const ErrorTerms &terms) {
    return known_error<kMoments>(s, terms);
}

// The zero-mean error of a swept position from its sums, its record made
// here (not in the local search's frame: a firmware's stack).
__attribute__((noinline)) value swept_moments_error(uint64_t area, uint32_t ssd, uint32_t sa, uint32_t saa,
                                                    const uint64_t tsums[2], const ErrorTerms &terms) {
    FootprintSums s;
    s.n_in = area, s.ssd = ssd, s.sa = sa, s.saa = saa, s.st = tsums[0], s.stt = tsums[1];
    return ZeroMeanError::error(s, terms);
}

// A band's margin for the run's objective: misalignment() for SSD; for the
// zero-mean objective the same shift's cost in its units, scale (1 - r)
// with 1 - r = misalignment / (2 variance) of the level's template (the
// correlation of a template with itself half a pixel off), at most 2.
value band_margin(const uint8_t *t, Footprint f, const ErrorTerms &terms) {
    // A masked run's template: over the pixels its mask counts.
    const uint8_t *m = terms.masked() ? t + size_t(f.w) * size_t(f.h) : nullptr;
    if (!terms.zero_mean()) return misalignment(t, f, m);
    // Both below 2 * 255^2 / 4: reals hold them.
    const real half = real_from_value(misalignment(t, f, m));
    const ImageView mask{m, f.w, f.h, size_t(f.w)};
    const real twice_variance =
        real_from_value(template_scale(ImageView{t, f.w, f.h, size_t(f.w)}, m != nullptr ? &mask : nullptr));
    const real fraction = twice_variance > real(0) ? half / twice_variance : real(2);
    return value_times(terms.scale, fraction < real(2) ? fraction : real(2));
}

}  // namespace

PyramidPlan PyramidSearch::plan(int32_t scene_w, int32_t scene_h, int32_t tmpl_w,
                                int32_t tmpl_h, real s_min, real s_max, uint32_t min_side) {
    PyramidPlan p = {0, 0};
    FootprintSizes sizes(tmpl_w, tmpl_h, s_min, s_max);
    Footprint f, largest = {1, 1};
    real s;
    while (sizes.next(&f, &s)) {
        ++p.sizes;
        largest = f;
    }
    p.levels = level_count(scene_w, scene_h, largest, min_side);
    return p;
}

namespace {

// The coarsest level at which a footprint keeps min_side. Level 0 is never
// scanned whole when there is a level above it: the smallest footprints
// are scanned at level 1 with fewer pixels, and their candidates
// re-searched at full resolution like the others.
int home_of(Footprint f, int32_t levels, uint32_t min_side) {
    int k = 0;
    while (k < levels && discriminates(Footprint{at_level(f.w, k + 1), at_level(f.h, k + 1)}, min_side))
        ++k;
    return k == 0 && levels > 0 ? 1 : k;
}

// With fewer positions than a 2 x 2 square a level cannot place a
// footprint: every position lies at an end of its range, and a local search
// from it reaches little of what the level below can tell apart.
constexpr uint64_t kFewPositions = 4;

// The level a footprint of home level `home` is placed at: finer while its
// home level leaves it fewer than kFewPositions positions inside the scene
// and the bounds (a template nearly as large as the scene: a position that
// leaves pixels outside pays the penalty for each) and the finer scan costs
// no more than two scene-sized passes; never level 0 when there is a level
// above.
int placed_level_of(Footprint f, int home, int32_t scene_w, int32_t scene_h, int32_t x_min,
                    int32_t x_max, int32_t y_min, int32_t y_max) {
    const uint64_t cap = 2 * uint64_t(scene_w) * uint64_t(scene_h);
    const int32_t x_hi = min32(x_max, scene_w - f.w), y_hi = min32(y_max, scene_h - f.h);
    const auto positions = [&](int k) {
        const int32_t nx = x_hi >= x_min ? (x_hi >> k) - (x_min >> k) + 1 : 1;
        const int32_t ny = y_hi >= y_min ? (y_hi >> k) - (y_min >> k) + 1 : 1;
        return uint64_t(nx) * uint64_t(ny);
    };
    int k = home;
    while (k > 1 && positions(k) < kFewPositions &&
           positions(k - 1) * uint64_t(at_level(f.w, k - 1)) * uint64_t(at_level(f.h, k - 1)) <= cap)
        --k;
    return k;
}

// A local search's positions a side: +-kShift.
constexpr int32_t kSpan = 2 * kShift + 1;

// A local search's streamed rows: a ring of kSpan template rows and a scene
// segment (+-kShift px around the footprint), at most fw_max wide.
size_t local_rows_bytes(int32_t fw_max) {
    return kSpan * round_up(size_t(fw_max)) + size_t(fw_max) + kSpan;
}

// The widest level a scan sweeps: level 1's when there are levels above 0
// (home_level()).
int32_t scan_width(int32_t scene_w, int32_t levels) { return levels > 0 ? scene_w >> 1 : scene_w; }

}  // namespace

PyramidNeeds PyramidSearch::needs(int32_t scene_w, int32_t scene_h, int32_t tmpl_w,
                                  int32_t tmpl_h, real s_min, real s_max,
                                  const evoreg_pyramid_config &cfg, int32_t x_min, int32_t x_max,
                                  int32_t y_min, int32_t y_max) {
    PyramidNeeds n = {};
    n.plan = plan(scene_w, scene_h, tmpl_w, tmpl_h, s_min, s_max, cfg.min_side);
    n.tmpl_levels = template_levels(tmpl_w, tmpl_h);
    n.scene_w = scene_w, n.scene_h = scene_h, n.tmpl_w = tmpl_w, n.tmpl_h = tmpl_h;
    n.candidates = cfg.candidates;
    FootprintSizes sizes(tmpl_w, tmpl_h, s_min, s_max);
    Footprint f;
    real s;
    while (sizes.next(&f, &s)) {
        const int home = home_of(f, n.plan.levels, cfg.min_side);
        const int placed = placed_level_of(f, home, scene_w, scene_h, x_min, x_max, y_min, y_max);
        // Scanned at its home level, one below (scan_level(), a crowded
        // band) and at its placed level, which may lie further below.
        const auto reserve = [&](int k) {
            const Footprint at = {at_level(f.w, k), at_level(f.h, k)};
            const size_t area = size_t(at.w) * size_t(at.h);
            if (area > n.scan_area) n.scan_area = area;
            if (at.h > n.scan_rows[k]) n.scan_rows[k] = at.h;
        };
        reserve(home);
        if (home > 1) reserve(home - 1);
        reserve(placed);
        n.fw_max = f.w;
    }
    return n;
}

size_t PyramidNeeds::band_bytes(const PyramidStorage &st) const {
    size_t band = 0;
    for (int k = 1; k <= plan.levels && k < st.scene_from; ++k) {
        const size_t b = size_t(scan_rows[k]) * size_t(ImagePyramid::side(scene_w, k));
        if (b > band) band = b;
    }
    return band;
}

size_t PyramidNeeds::bytes(const PyramidStorage &st) const {
    const size_t scene = ImagePyramid::bytes(scene_w, scene_h, plan.levels, st.scene_from);
    const size_t tmpl = ImagePyramid::bytes(tmpl_w, tmpl_h, tmpl_levels, st.tmpl_from);
    if (scene == SIZE_MAX || tmpl == SIZE_MAX) return SIZE_MAX;
    size_t total = scene + tmpl +
                   size_t(plan.levels + 2) *
                       round_up(EVOREG_PYRAMID_BAND_(candidates) * sizeof(Candidate)) +
                   round_up(size_t(plan.sizes) * sizeof(Footprint)) + round_up(size_t(plan.sizes) * sizeof(real)) +
                   round_up(size_t(scan_width(scene_w, plan.levels)) * sizeof(uint32_t));
    if (kZeroMeanBuilt && st.zero_mean)
        total += round_up(sizeof(ScanMoments)) +
                 round_up(ScanMoments::entries_of(scan_width(scene_w, plan.levels)) * sizeof(uint32_t)) +
                 (st.streams ? round_up(ScanMoments::kPatches * sizeof(PatchMoments)) : 0);
    if (kMaskBuilt && st.masked) total += mask_offset(tmpl_w, tmpl_h, tmpl_levels + 1);
    if (!st.streams) return total;
    const size_t rows = local_rows_bytes(fw_max);
    const size_t band = band_bytes(st);
    return total + round_up(band > rows ? band : rows) + 2 * round_up(size_t(tmpl_w));
}

size_t PyramidSearch::bytes(int32_t scene_w, int32_t scene_h, int32_t tmpl_w, int32_t tmpl_h,
                            int32_t fw_max, int32_t fh_max, uint32_t candidates) {
    // The header's bound, so that its macro and evoreg_workspace_size()
    // agree; carve() takes at most this (see the header's terms).
    return EVOREG_PYRAMID_BYTES(scene_w, scene_h, tmpl_w, tmpl_h, fw_max, fh_max, candidates);
}

bool PyramidSearch::carve(Arena &arena, const ImageProblem &images, FootprintCache &cache,
                          ColumnTaps *taps, const evoreg_pyramid_config &cfg,
                          const PyramidStorage &storage, real s_min, real s_max, int32_t x_min,
                          int32_t x_max, int32_t y_min, int32_t y_max) {
    images_ = &images;
    cache_ = &cache;
    taps_ = taps;
    min_side_ = cfg.min_side;
    capacity_ = cfg.candidates;
    x_min_ = x_min, x_max_ = x_max, y_min_ = y_min, y_max_ = y_max;
    plan_ = plan(images.scene.width, images.scene.height, images.tmpl.width, images.tmpl.height,
                 s_min, s_max, min_side_);
    tmpl_levels_ = template_levels(images.tmpl.width, images.tmpl.height);
    // The size table first: it outlives the search (the polish and the
    // verdict read it); what follows serves the search alone (reusable()).
    sizes_ = arena.take_array<Footprint>(plan_.sizes);
    scales_ = arena.take_array<real>(plan_.sizes);
    if (sizes_ == nullptr || scales_ == nullptr) return false;
    FootprintSizes sizes(images.tmpl.width, images.tmpl.height, s_min, s_max);
    for (int b = 0; b <= kMaxLevels; ++b) sizes_first_[b] = int32_t(plan_.sizes), sizes_last_[b] = -1;
    for (uint32_t i = 0; i < plan_.sizes; ++i) {
        sizes.next(&sizes_[i], &scales_[i]);
        const int b = home_of(sizes_[i], plan_.levels, min_side_);
        EVOREG_ASSERT(i == 0 || b >= home_of(sizes_[i - 1], plan_.levels, min_side_));
        if (sizes_first_[b] > int32_t(i)) sizes_first_[b] = int32_t(i);
        sizes_last_[b] = int32_t(i);
    }
    // Empty bands below a band end where it starts (home_level()).
    for (int b = 1; b <= plan_.levels; ++b)
        if (sizes_last_[b] < 0) sizes_last_[b] = sizes_last_[b - 1];
    reuse_from_ = arena.used();
    if (!scene_.carve(arena, images.scene, plan_.levels, storage.scene_from) ||
        !tmpl_.carve(arena, images.tmpl, tmpl_levels_, storage.tmpl_from))
        return false;
    if (images.terms->masked()) {
        // Each level's mask, and its pixels the means of those that count.
        EVOREG_ASSERT(storage.masked && storage.tmpl_from <= 1 && storage.scene_from <= 1 && !storage.streams);
        const size_t bytes = mask_offset(images.tmpl.width, images.tmpl.height, tmpl_levels_ + 1);
        masks_ = arena.take_array<uint8_t>(bytes);
        if (masks_ == nullptr && bytes != 0) return false;
        // Levels in turn, each from the one below as remade.
        for (int t = 1; t <= tmpl_levels_; ++t)
            masked_halve(tmpl_.view(t - 1), mask_view(t - 1), tmpl_.stored_pixels(t), mask_level(t));
    }
    const uint32_t wide = uint32_t(EVOREG_PYRAMID_BAND_(capacity_));
    for (int b = 0; b <= plan_.levels; ++b) {
        bands_[b].items = arena.take_array<Candidate>(wide);
        bands_[b].capacity = wide;
        bands_[b].count = 0;
        if (bands_[b].items == nullptr) return false;
    }
    moved_ = arena.take_array<Candidate>(wide);
    if (moved_ == nullptr) return false;
    final_ = CandidateList{final_items_, 0, capacity_};
    sums_count_ = scan_width(images.scene.width, plan_.levels);
    sums_ = arena.take_array<uint32_t>(size_t(sums_count_));
    if (sums_ == nullptr) return false;
    if (kZeroMeanBuilt && storage.zero_mean) {
        // Placed in the workspace, as its rows: a registration's state (an
        // SSD firmware's too) carries a pointer alone.
        void *record = arena.take(sizeof(ScanMoments));
        uint32_t *room = arena.take_array<uint32_t>(ScanMoments::entries_of(sums_count_));
        // A streamed local search's positions' moments (streamed_errors()).
        PatchMoments *patches = storage.streams ? arena.take_array<PatchMoments>(ScanMoments::kPatches) : nullptr;
        if (record == nullptr || room == nullptr || (storage.streams && patches == nullptr)) return false;
        scan_moments_ = new (record, Placement{}) ScanMoments;
        scan_moments_->attach(room, sums_count_, patches);
    }
    band_level_ = -1;
    if (storage.streams) {
        const PyramidNeeds n = needs(images.scene.width, images.scene.height, images.tmpl.width,
                                     images.tmpl.height, s_min, s_max, cfg, x_min, x_max, y_min,
                                     y_max);
        band_bytes_ = n.band_bytes(storage);
        const size_t rows = local_rows_bytes(n.fw_max);
        tmpl_row_bytes_ = round_up(size_t(images.tmpl.width));
        // A scan's band and a local search's rows are never needed at once.
        band_ = arena.take_array<uint8_t>(band_bytes_ > rows ? band_bytes_ : rows);
        ring_ = band_;
        segment_ = band_ == nullptr ? nullptr : band_ + kSpan * round_up(size_t(n.fw_max));
        tmpl_rows_ = arena.take_array<uint8_t>(2 * tmpl_row_bytes_);
        if (band_ == nullptr || tmpl_rows_ == nullptr) return false;
    }
    reuse_to_ = arena.used();
    return true;
}

void *PyramidSearch::reusable(Arena &arena, size_t *bytes) const {
    *bytes = reuse_to_ - reuse_from_;
    return arena.at(reuse_from_);
}

Footprint PyramidSearch::level_size(int32_t size, int level) const {
    return Footprint{at_level(sizes_[size].w, level), at_level(sizes_[size].h, level)};
}

int PyramidSearch::home_level(int32_t size) const {
    int b = 0;
    while (b < plan_.levels && size > sizes_last_[b]) ++b;
    return b;
}

bool PyramidSearch::scan_level(Run &run, int32_t size, int *level) {
    const int home = home_level(size);
    *level = home;
    if (home <= 1) return true;
    const Footprint f = level_size(size, home);
    // Work outside evaluations, as a scan's: every size of a band is
    // tested, and a footprint far larger than the scene (scales far past
    // the default s_max) is large even at the top level.
    if (!run.charge_reads(uint64_t(f.w) * uint64_t(f.h))) return false;
    const uint8_t *t = level_template(home, f);
    EVOREG_ASSERT(t != nullptr);
    const uint8_t *m = images_->terms->masked() ? t + size_t(f.w) * size_t(f.h) : nullptr;
    if (!resolvable(t, f, m)) *level = home - 1;
    return true;
}

int PyramidSearch::placed_level(int32_t size) const {
    return placed_level_of(sizes_[size], home_level(size), images_->scene.width,
                           images_->scene.height, x_min_, x_max_, y_min_, y_max_);
}

int PyramidSearch::template_level(int level, Footprint f) const {
    // At level 0, the caller's template (the objective's); above, the
    // finest template level no smaller than the footprint: resampling then
    // shrinks by less than 2, which bilinear sampling does without skipping
    // pixels.
    int t = 0;
    while (level > 0 && t < tmpl_levels_ && tmpl_.width(t + 1) >= f.w && tmpl_.height(t + 1) >= f.h)
        ++t;
    return t;
}

void PyramidSearch::template_row(int t, Footprint f, int32_t j, uint8_t *out) {
    const Tap ty = AxisTaps(tmpl_.height(t), f.h, j).next();
    const int32_t w = tmpl_.width(t);
    const uint8_t *r0 = tmpl_.row(t, ty.i0, 0, w, tmpl_rows_);
    const uint8_t *r1 = ty.step ? tmpl_.row(t, ty.i0 + 1, 0, w, tmpl_rows_ + tmpl_row_bytes_) : r0;
    resample_taps(r0, r1, ty, taps_->get(w, f.w), f.w, out);
}

uint8_t *PyramidSearch::mask_level(int t) const {
    return masks_ + mask_offset(tmpl_.width(0), tmpl_.height(0), t);
}

ImageView PyramidSearch::mask_view(int t) const {
    if (t == 0) return *images_->mask;
    return ImageView{mask_level(t), tmpl_.width(t), tmpl_.height(t), size_t(tmpl_.width(t))};
}

const uint8_t *PyramidSearch::level_template(int level, Footprint f) {
    if (level == 0) return images_->resampled(images_->ctx, f.w, f.h);
    const int t = template_level(level, f);
    if (tmpl_.stored(t)) {
        if (!images_->terms->masked())
            return cache_->get(tmpl_.view(t), kCoarseTemplateId + uint32_t(t), f.w, f.h);
        const ImageView m = mask_view(t);
        return cache_->get(tmpl_.view(t), kCoarseTemplateId + uint32_t(t), f.w, f.h, &m);
    }
    bool fill;
    uint8_t *p = cache_->find_or_place(kCoarseTemplateId + uint32_t(t), f.w, f.h, &fill);
    if (fill)
        for (int32_t j = 0; j < f.h; ++j) template_row(t, f, j, p + size_t(j) * size_t(f.w));
    return p;
}

ImageView PyramidSearch::band(int level, int32_t first, int32_t count) {
    const int32_t w = scene_.width(level);
    if (count <= 0) return ImageView{band_, w, 0, size_t(w)};
    // Rows kept from the last band of this level move to the top; only the
    // new ones are made.
    int32_t kept = 0;
    if (band_level_ == level && first >= band_first_ && first < band_first_ + band_count_) {
        kept = min32(band_first_ + band_count_ - first, count);
        if (first > band_first_)
            __builtin_memmove(band_, band_ + size_t(first - band_first_) * size_t(w),
                              size_t(kept) * size_t(w));
    }
    EVOREG_ASSERT(size_t(count) * size_t(w) <= band_bytes_);
    for (int32_t r = kept; r < count; ++r) scene_.copy_row(level, first + r, band_ + size_t(r) * size_t(w));
    band_level_ = level, band_first_ = first, band_count_ = count;
    return ImageView{band_, w, count, size_t(w)};
}

template <bool kMoments>
void PyramidSearch::streamed_errors(int level, Footprint f, const uint8_t *t, int32_t xa,
                                    int32_t xb, int32_t ya, int32_t yb, value *errors) {
    const int32_t w = scene_.width(level), h = scene_.height(level);
    const int32_t nx = xb - xa + 1, ny = yb - ya + 1;
    EVOREG_ASSERT(nx <= kSpan && ny <= kSpan);
    // Each position's SSD (the sweep's), its sums made at the end: a
    // FootprintSums a position would triple this frame on target. The
    // zero-mean objective's moments (kMoments) are added a row at a time.
    uint64_t sums[kSpan * kSpan] = {};
    static_assert(kSpan * kSpan <= ScanMoments::kPatches, "the positions' moments fit their room");
    PatchMoments *moments = nullptr;
    if constexpr (kMoments) {
        moments = scan_moments_->patches();
        for (int32_t k = 0; k < kSpan * kSpan; ++k) moments[k] = PatchMoments{0, 0, 0, 0, 0};
    }
    band_level_ = -1;  // the ring and the segment take the band's room
    const int tl = template_level(level, f);
    const size_t ring_row = round_up(size_t(f.w));
    // The scene rows any of the footprints covers, each made once; a
    // template row j meets scene row r at y = r - j, so the rows live at r
    // are r - yb .. r - ya: a ring of ny rows, each made once.
    const int32_t r0 = max32(ya, 0), r1 = min32(yb + f.h, h);
    const int32_t c0 = max32(xa, 0), c1 = min32(xb + f.w, w);
    int32_t next_j = max32(0, r0 - yb);
    // Positions whose row lies wholly inside the scene are swept at once
    // (one template row: fw <= EVOREG_MAX_DIMENSION keeps it within
    // kMaxSweepArea), the others by the clipped formula.
    const int32_t xi0 = max32(xa, 0), xi1 = min32(xb, w - f.w);
    for (int32_t r = r0; r < r1 && c1 > c0; ++r) {
        const uint8_t *seg = scene_.row(level, r, c0, c1 - c0, segment_);  // column c0
        for (; t == nullptr && next_j <= min32(r - ya, f.h - 1); ++next_j)
            template_row(tl, f, next_j, ring_ + size_t(next_j % ny) * ring_row);
        for (int32_t y = max32(ya, r - f.h + 1); y <= min32(yb, r); ++y) {
            const int32_t j = r - y;
            const uint8_t *trow = t != nullptr ? t + size_t(j) * size_t(f.w)
                                               : ring_ + size_t(j % ny) * ring_row;
            uint64_t *row_sums = sums + (y - ya) * nx;  // from x = xa
            uint32_t swept[kSpan];
            if constexpr (kMoments) {
                for (int32_t x = xa; x <= xb; ++x) {
                    const int32_t i0 = max32(0, -x), i1 = min32(f.w, w - x);
                    if (i1 > i0)
                        add_moments(seg + (x + i0 - c0), 0, trow + i0, 0, i1 - i0, 1,
                                    &moments[(y - ya) * nx + (x - xa)]);
                }
                continue;
            }
            if (xi1 >= xi0) {
                ssd_sweep(seg + (xi0 - c0), size_t(f.w), trow, f.w, 1, xi1 - xi0 + 1, swept);
                for (int32_t x = xi0; x <= xi1; ++x) row_sums[x - xa] += swept[x - xi0];
            }
            for (int32_t x = xa; x <= xb; ++x) {
                const int32_t i0 = max32(0, -x), i1 = min32(f.w, w - x);
                if (i1 > i0 && (x < xi0 || x > xi1))
                    row_sums[x - xa] += ssd(seg + (x + i0 - c0), 0, trow + i0, 0, i1 - i0, 1);
            }
        }
    }
    for (int32_t y = ya; y <= yb; ++y)
        for (int32_t x = xa; x <= xb; ++x) {
            const int32_t k = (y - ya) * nx + (x - xa);
            FootprintSums s = sums_of(clip(w, h, f.w, f.h, x, y));
            s.ssd = sums[k];
            if constexpr (kMoments) {
                const PatchMoments &m = moments[k];
                s.ssd = m.ssd, s.sa = m.sa, s.saa = m.saa, s.st = m.st, s.stt = m.stt;
            }
            errors[k] = error_of<kMoments>(s, *images_->terms);
        }
}

bool PyramidSearch::near(int32_t xa, int32_t ya, int32_t sa, int32_t xb, int32_t yb,
                         int32_t sb) const {
    return same_match(sizes_[sa], xa, ya, sizes_[sb], xb, yb);
}

void PyramidSearch::offer(CandidateList &l, const Candidate &c, int level) const {
    // Compared at full resolution: a level-k position is x << k.
    if (l.count == l.capacity && !(c.error < l.items[l.count - 1].error)) return;
    const auto near_c = [&](const Candidate &o) {
        return near(c.x << level, c.y << level, c.size, o.x << level, o.y << level, o.size);
    };
    bool near_any = false;
    for (uint32_t i = 0; i < l.count; ++i) {
        if (!near_c(l.items[i])) continue;
        if (!(c.error < l.items[i].error)) return;
        near_any = true;
    }
    if (near_any) {
        uint32_t kept = 0;
        for (uint32_t i = 0; i < l.count; ++i)
            if (!near_c(l.items[i])) l.items[kept++] = l.items[i];
        l.count = kept;
    }
    if (l.count == l.capacity) --l.count;
    uint32_t at = l.count;
    while (at > 0 && c.error < l.items[at - 1].error) {
        l.items[at] = l.items[at - 1];
        --at;
    }
    l.items[at] = c;
    ++l.count;
}

bool PyramidSearch::scan(Run &run, int level, int home, bool placed, CandidateList &l,
                         uint32_t *scanned) {
    if (Error::moments(*images_->terms)) return scan_with<true>(run, level, home, placed, l, scanned);
    return scan_with<false>(run, level, home, placed, l, scanned);
}

value PyramidSearch::zero_mean_error_at(const ImageView &scene, const uint8_t *t, Footprint f,
                                       int32_t x, int32_t y, const uint32_t *swept,
                                       bool prefixed) const {
    const ErrorTerms &terms = *images_->terms;
    if (prefixed) {
        // Clipped (the prefixed row takes its swept positions inline): the
        // SSD as SSD's path has it, the moments added.
        FootprintSums s = footprint_sums(scene, t, f.w, f.h, x, y, false);
        scan_moments_->add_at(x, &s);
        return known_error<true>(s, terms);
    }
    if (swept != nullptr)
        return known_error<true>(inside_sums(uint64_t(f.w) * uint64_t(f.h), *swept), terms);
    return known_error<true>(footprint_sums(scene, t, f.w, f.h, x, y, true, terms.masked()), terms);
}

void PyramidSearch::zero_mean_row(CandidateList &l, int level, int32_t size, const ImageView &scene,
                                  const uint8_t *t, Footprint f, int32_t y, int32_t top, int32_t xa,
                                  int32_t xb, int32_t xi0, int32_t xi1, bool prefixed) {
    // The errors of a chunk of positions first, then walked in order: their
    // divisions and roots, independent of each other, overlap (a walk's
    // branches on each error would wait for each in turn). With the prefix
    // sums (prefixed), the swept positions (xi0 .. xi1; none when xi0 >
    // xi1) take the sweep's SSD, the scene's prefix sums and the whole
    // template's, inline.
    const ErrorTerms &terms = *images_->terms;
    const uint64_t area = uint64_t(f.w) * uint64_t(f.h);
    uint64_t st = 0, stt = 0;
    if (prefixed && xi0 <= xi1) scan_moments_->whole_template(&st, &stt);
    // The walk: a row's local minima offered, as scan_with()'s walk, each
    // test made whole before its one branch (rarely taken: a minimum the
    // list admits): open, or the error the list's last must beat.
    bool open = l.count < l.capacity;
    value bar = open ? value(0) : l.items[l.count - 1].error;
    const auto admit = [&](int32_t x, value e) {
        offer(l, candidate_at(x, y, size, e), level);
        open = l.count < l.capacity;
        bar = open ? value(0) : l.items[l.count - 1].error;
    };
    value before = value_worst(), here = value_worst();
    value errors[kErrorChunk];
    for (int32_t from = xa; from <= xb; from += kErrorChunk) {
        const int32_t n = min32(kErrorChunk, xb - from + 1);
        for (int32_t k = 0; k < n; ++k) {
            const int32_t x = from + k;
            const bool swept = x >= xi0 && x <= xi1;
            if (prefixed && swept) {
                FootprintSums s = inside_sums(area, sums_[x - xi0]);
                uint32_t sa, saa;
                scan_moments_->scene_at(x, &sa, &saa);
                s.sa = sa, s.saa = saa, s.st = st, s.stt = stt;
                errors[k] = ZeroMeanError::small_inside_error(s, terms);
            } else {
                errors[k] = zero_mean_error_at(scene, t, f, x, y - top,
                                               swept ? &sums_[x - xi0] : nullptr, prefixed);
            }
        }
        for (int32_t k = 0; k < n; ++k) {
            const value e = errors[k];
            // One branch: the tests combined as integers, none skipped.
            const int minimum = int(from + k > xa) & int(!(before < here)) & int(!(e < here)) &
                                (int(open) | int(here < bar));
            if (minimum != 0) admit(from + k - 1, here);
            before = here, here = e;
        }
    }
    if (!(before < here) && (open || here < bar)) admit(xb, here);
}

template <bool kMoments>
bool PyramidSearch::scan_with(Run &run, int level, int home, bool placed, CandidateList &l,
                              uint32_t *scanned) {
    const int32_t x0 = x_min_ >> level, x1 = x_max_ >> level;
    const int32_t y0 = y_min_ >> level, y1 = y_max_ >> level;
    real last_scale = real(0);
    // The band's sizes are consecutive (home levels grow with the size):
    // from the start of the run that holds its first.
    if (sizes_first_[home] > sizes_last_[home]) return true;
    int32_t first = sizes_first_[home];
    while (first > 0 && level_size(first - 1, level) == level_size(first, level)) --first;
    while (first <= sizes_last_[home]) {
        // The run of sizes that coincide at this level; its middle stands
        // for all of them.
        const Footprint f = level_size(first, level);
        int32_t last = first;
        while (last + 1 < int32_t(plan_.sizes) && level_size(last + 1, level) == f) ++last;
        const int32_t size = first + (last - first) / 2;
        first = last + 1;
        if (home_level(size) != home) continue;
        // Sizes on a geometric grid: the local search after the scan tries
        // the ones in between (a placed scan, of few positions, tries
        // every size instead). Skipped before scan_level()'s test, which
        // costs a size's template.
        if (!placed && scales_[size] < last_scale * kScanRatio) continue;
        // Every size of a crowded band again one level down; else those
        // its home level cannot resolve; and at its placed level a size
        // that leaves a coarse level few positions, at those inside the
        // scene (where it is cheap).
        if (placed) {
            if (!(level < home && placed_level(size) == level)) continue;
        } else if (!(widen_ && level < home)) {
            int at;
            if (!scan_level(run, size, &at)) return false;
            if (at != level) continue;
        }
        last_scale = scales_[size];
        // The scan's footprints are small: the planner keeps room for them
        // in the cache.
        const uint8_t *t = level_template(level, f);
        EVOREG_ASSERT(t != nullptr);
        const ErrorTerms &terms = *images_->terms;
        const value m = band_margin(t, f, terms);
        if (margin_[home] < m) margin_[home] = m;
        ++*scanned;
        const uint64_t area = uint64_t(f.w) * uint64_t(f.h);
        const int32_t width = scene_.width(level), height = scene_.height(level);
        // Positions whose footprint lies wholly inside the scene are swept
        // a row at a time; the others take the clipped formula.
        const int32_t xi0 = max32(x0, 0), xi1 = min32(x1, width - f.w);
        // A masked run's footprints take the masked sums position by
        // position.
        const bool masked = terms.masked();
        const bool sweep = !masked && area <= kMaxSweepArea && xi1 >= xi0;
        // The zero-mean objective's sums at each position from prefix sums
        // (ScanMoments), within 32 bits as the sweep's; a larger footprint
        // takes the kernels' moments position by position.
        const bool prefixed = kMoments && !masked && area <= kMaxSweepArea &&
                              scan_moments_ != nullptr && scan_moments_->holds(f.w);
        if (prefixed) scan_moments_->start(t, f.w, f.h);
        const int32_t ya = placed ? max32(y0, 0) : y0;
        const int32_t yb = placed ? min32(y1, height - f.h) : y1;
        const int32_t xa = placed ? xi0 : x0, xb = placed ? xi1 : x1;
        if (xb < xa) continue;
        const uint64_t nx = uint64_t(xb - xa + 1);
        for (int32_t y = ya; y <= yb; ++y) {
            if (!run.charge(nx * area)) return false;
            run.count_coarse(nx);
            // The rows this y covers (a streamed level's made into a band;
            // its row 0 is scene row `top`).
            const int32_t top = scene_.stored(level) ? 0 : min32(max32(y, 0), height);
            const ImageView scene = scene_.stored(level)
                                        ? scene_.view(level)
                                        : band(level, top, min32(y + f.h, height) - top);
            const bool row_inside = sweep && y >= 0 && y + f.h <= height;
            if (row_inside)
                ssd_sweep(scene.row(y - top) + xi0, scene.stride, t, f.w, f.h, xi1 - xi0 + 1, sums_);
            if (prefixed) scan_moments_->row(scene, top, width, height, y, scene_.stored(level));
            // Only a row's local minima are offered: a position with a
            // better neighbour 1 px away is near it, and would lose to it
            // (offer()), at the cost of the list's near() tests. The
            // zero-mean objective's rows: zero_mean_row(), the same walk.
            if constexpr (kMoments) {
                zero_mean_row(l, level, size, scene, t, f, y, top, xa, xb,
                              row_inside ? xi0 : xb + 1, xi1, prefixed);
                continue;
            }
            const auto keep = [&](int32_t x, value e) {
                if (l.count == l.capacity && !(e < l.items[l.count - 1].error)) return;
                offer(l, candidate_at(x, y, size, e), level);
            };
            value before = value_worst(), here = value_worst();
            for (int32_t x = xa; x <= xb; ++x) {
                const bool swept = row_inside && x >= xi0 && x <= xi1;
                value e;
                if (swept) {
                    e = known_error<kMoments>(inside_sums(area, sums_[x - xi0]), terms);
                } else {
                    e = error_of<kMoments>(
                        footprint_sums(scene, t, f.w, f.h, x, y - top, kMoments, masked), terms);
                }
                if (x > xa && !(before < here) && !(e < here)) keep(x - 1, here);
                before = here, here = e;
            }
            if (!(before < here)) keep(xb, here);
        }
    }
    return true;
}

// The middle of the run of sizes that coincide with `size` at this level,
// stepped `runs` runs up (runs > 0) or down; -1 past either end.
int32_t PyramidSearch::run_middle(int32_t size, int level, int runs) const {
    int32_t lo = size, hi = size;
    const int32_t n = int32_t(plan_.sizes);
    for (;;) {
        const Footprint here = level_size(lo, level);
        while (lo > 0 && level_size(lo - 1, level) == here) --lo;
        while (hi + 1 < n && level_size(hi + 1, level) == here) ++hi;
        if (runs == 0) return lo + (hi - lo) / 2;
        if (runs > 0) {
            if (hi + 1 >= n) return -1;
            lo = hi = hi + 1;
            --runs;
        } else {
            if (lo == 0) return -1;
            lo = hi = lo - 1;
            ++runs;
        }
    }
}

bool PyramidSearch::local_search(Run &run, int level, int32_t cx2, int32_t cy2, int32_t first,
                                 int32_t last, int32_t shift, Candidate &c) {
    if (Error::moments(*images_->terms))
        return local_search_with<true>(run, level, cx2, cy2, first, last, shift, c);
    return local_search_with<false>(run, level, cx2, cy2, first, last, shift, c);
}

template <bool kMoments>
bool PyramidSearch::local_search_with(Run &run, int level, int32_t cx2, int32_t cy2, int32_t first,
                                      int32_t last, int32_t shift, Candidate &c) {
    Candidate best = c;
    bool have = false;
    const int32_t x_lo = x_min_ >> level, x_hi = x_max_ >> level;
    const int32_t y_lo = y_min_ >> level, y_hi = y_max_ >> level;
    for (int32_t size = run_middle(first, level, 0); size >= 0 && size <= last;
         size = run_middle(size, level, 1)) {
        const Footprint f = level_size(size, level);
        // The corner that keeps the centre, +-shift px.
        const int32_t x0 = (cx2 - f.w) >> 1, y0 = (cy2 - f.h) >> 1;
        const int32_t xa = max32(x_lo, x0 - shift), xb = min32(x_hi, x0 + shift);
        const int32_t ya = max32(y_lo, y0 - shift), yb = min32(y_hi, y0 + shift);
        if (xb < xa || yb < ya) continue;
        const uint64_t count = uint64_t(xb - xa + 1) * uint64_t(yb - ya + 1);
        if (!run.charge(count * uint64_t(f.w) * uint64_t(f.h))) return false;
        run.count_coarse(count);
        const uint8_t *t = level_template(level, f);
        const bool direct = t != nullptr && scene_.stored(level);
        value streamed[kSpan * kSpan];
        const ErrorTerms &terms = *images_->terms;
        // A masked run streams nothing, and takes the masked sums position
        // by position.
        const bool masked = terms.masked();
        EVOREG_ASSERT(direct || !masked);
        if (!direct) streamed_errors<kMoments>(level, f, t, xa, xb, ya, yb, streamed);
        // A row's positions wholly inside the scene swept at once (the
        // scan's rule; ssd_sweep is the cheapest SSD on target from four
        // positions on), the others by the clipped formula.
        const ImageView sv = direct ? scene_.view(level) : ImageView{};
        const uint64_t area = uint64_t(f.w) * uint64_t(f.h);
        const int32_t xi0 = max32(xa, 0), xi1 = min32(xb, sv.width - f.w);
        // The zero-mean objective's: the template's own sums, and the
        // windows' column sums (moved down a row from the last swept row's)
        // in the scans' prefix rows, free here, when they hold them.
        uint64_t tsums[2] = {0, 0};
        int32_t span = 0, columns = 0, columns_at = ya - 2;
        size_t room_entries = 0;
        uint32_t *room = nullptr;
        if constexpr (kMoments) {
            if (direct) {
                const FootprintSums own = template_sums(t, size_t(f.w) * size_t(f.h));
                tsums[0] = own.st, tsums[1] = own.stt;
            }
            span = xi1 - xi0 + 1, columns = span + f.w - 1;
            if (scan_moments_ != nullptr) room = scan_moments_->room(&room_entries);
        }
        for (int32_t y = ya; y <= yb; ++y) {
            uint32_t sums[kSpan];
            // Within 32 bits: a swept footprint's area is at most kMaxSweepArea.
            uint32_t sa[kMoments ? kSpan : 1], saa[kMoments ? kSpan : 1];
            const bool swept = direct && !masked && area <= kMaxSweepArea && xi1 >= xi0 &&
                               y >= 0 && y + f.h <= sv.height;
            if (swept) ssd_sweep(sv.row(y) + xi0, sv.stride, t, f.w, f.h, xi1 - xi0 + 1, sums);
            if constexpr (kMoments) {
                if (swept && 2 * size_t(columns) <= room_entries) {
                    if (columns_at != y - 1)
                        column_sums(sv.row(y) + xi0, sv.stride, columns, f.h, room, room + columns);
                    else
                        move_columns(sv.row(y - 1) + xi0, sv.row(y - 1 + f.h) + xi0, columns, room,
                                     room + columns);
                    columns_at = y;
                    column_windows(room, room + columns, f.w, span, sa, saa);
                } else if (swept) {
                    for (int32_t x = xi0; x <= xi1; ++x) {
                        uint64_t s = 0, ss = 0;
                        add_box_sums(sv.row(y) + x, sv.stride, f.w, f.h, &s, &ss);
                        sa[x - xi0] = uint32_t(s), saa[x - xi0] = uint32_t(ss);
                    }
                }
            }
            // The zero-mean errors of the swept positions first, each
            // independent of the others (their divisions and roots
            // overlap), then taken in order.
            value swept_errors[kMoments ? kSpan : 1];
            if constexpr (kMoments) {
                if (swept)
                    for (int32_t k = 0; k <= xi1 - xi0; ++k)
                        swept_errors[k] =
                            swept_moments_error(area, sums[k], sa[k], saa[k], tsums, terms);
            }
            for (int32_t x = xa; x <= xb; ++x) {
                const int32_t k = x - xi0;
                value e;
                if (swept && x >= xi0 && x <= xi1) {
                    if constexpr (kMoments)
                        e = swept_errors[k];
                    else
                        e = known_error<false>(inside_sums(area, sums[k]), terms);
                } else {
                    e = direct ? error_of<kMoments>(
                                     footprint_sums(sv, t, f.w, f.h, x, y, kMoments, masked), terms)
                               : streamed[(y - ya) * (xb - xa + 1) + (x - xa)];
                }
                if (!have || e < best.error) best = candidate_at(x, y, size, e), have = true;
            }
        }
    }
    if (have) c = best;
    return true;
}

bool PyramidSearch::descend(Run &run, int level, Candidate &c) {
    // c is at level + 1. Its centre here, twice over to stay in integers:
    // 2 * (2 x + w) where w is its footprint one level up.
    const Footprint up = level_size(c.size, level + 1);
    const int32_t cx2 = 2 * (2 * c.x + up.w), cy2 = 2 * (2 * c.y + up.h);
    const int runs = level == 0 ? kDescendRunsFull : kDescendRuns;
    const int32_t below = run_middle(c.size, level, -runs), above = run_middle(c.size, level, runs);
    Candidate moved = c;
    // Where it lands if no position here is in the bounds: the worst error.
    moved.x = int16_t(min32(max32(2 * c.x, x_min_ >> level), x_max_ >> level));
    moved.y = int16_t(min32(max32(2 * c.y, y_min_ >> level), y_max_ >> level));
    moved.error = value_worst();
    if (!local_search(run, level, cx2, cy2, below >= 0 ? below : c.size, above >= 0 ? above : c.size,
                      level == 0 ? kShiftFull : kShift, moved))
        return false;
    c = moved;
    return true;
}

bool PyramidSearch::settle(Run &run, int level, Candidate &c) {
    // Every size between the scanned ones around c's, at its centre.
    const Footprint f = level_size(c.size, level);
    const real lo = scales_[c.size] / kScanRatio, hi = scales_[c.size] * kScanRatio;
    int32_t first = c.size, last = c.size;
    while (first > 0 && scales_[first - 1] >= lo) --first;
    while (last + 1 < int32_t(plan_.sizes) && scales_[last + 1] <= hi) ++last;
    return local_search(run, level, 2 * c.x + f.w, 2 * c.y + f.h, first, last, kShift, c);
}

uint32_t PyramidSearch::within_margin(const CandidateList &l, int band, uint32_t floor,
                                      uint32_t cap) const {
    uint32_t n = l.count < floor ? l.count : floor;
    if (n == 0) return 0;
    const value bound = l.items[0].error + margin_[band];
    while (n < l.count && n < cap && !(bound < l.items[n].error)) ++n;
    return n;
}

bool PyramidSearch::crowded() const {
    for (int b = 0; b <= plan_.levels; ++b)
        if (crowded_[b]) return true;
    return false;
}

// Inlined in its two callers, so that search()'s code is what it was
// before search_every().
template <bool kEvery>
__attribute__((always_inline)) inline bool PyramidSearch::search_as(Run &run, bool widen) {
    widen_ = widen;
    for (int b = 0; b <= plan_.levels; ++b) {
        bands_[b].count = 0, margin_[b] = value(0);
        if (!widen) crowded_[b] = false;
    }
    Candidate *moved = moved_;
    for (int level = plan_.levels; level >= 0; --level) {
        // The bands found above: each candidate re-searched here.
        for (int b = level + 1; b <= plan_.levels; ++b) {
            CandidateList &l = bands_[b];
            // Near full resolution, where footprints are largest, a band
            // carries only its best few.
            // Every instance: each band's whole list, to level 0.
            const uint32_t n = kEvery               ? l.count
                               : level <= kThinLevel ? within_margin(l, b, kThinCount, capacity_)
                                                     : within_margin(l, b, capacity_, l.capacity);
            for (uint32_t i = 0; i < n; ++i) {
                moved[i] = l.items[i];
                if (!descend(run, level, moved[i])) return false;
            }
            l.count = 0;
            for (uint32_t i = 0; i < n; ++i) offer(l, moved[i], level);
        }
        // This level's own sizes, and the sizes of the band above that its
        // level could not resolve (scan_level()), each candidate then
        // settled on the best size and position between the scanned sizes.
        for (int b = level; b <= plan_.levels; ++b) {
            // Widening, the crowded bands alone, one level down.
            if (widen && !(b == level + 1 && crowded_[b])) continue;
            CandidateList &l = bands_[b];
            uint32_t scanned = 0;
            if (!scan(run, level, b, false, l, &scanned)) return false;
            const uint32_t n = kEvery ? l.count : within_margin(l, b, capacity_, l.capacity);
            // A band whose list is full of candidates the level cannot
            // tell apart is crowded: a flat or repeated landscape, where
            // the truth may be any of many more.
            if (!kEvery && !widen && b == level) crowded_[b] = level > 1 && n == l.capacity;
            if (b == level || scanned > 0) {
                for (uint32_t i = 0; i < n; ++i) {
                    moved[i] = l.items[i];
                    if (!settle(run, level, moved[i])) return false;
                }
                l.count = 0;
                for (uint32_t i = 0; i < n; ++i) offer(l, moved[i], level);
            }
            // Sizes placed at this level, every one of them: no settling.
            if (!widen && b > level && !scan(run, level, b, true, l, &scanned)) return false;
        }
    }
    // At level 0 every error is the objective's: one list for all bands
    // (widening, the first search's with them).
    if (!widen) final_.count = 0;
    if constexpr (kEvery) final_.capacity = EVOREG_MAX_CANDIDATES;
    for (int b = 0; b <= plan_.levels; ++b)
        for (uint32_t i = 0; i < bands_[b].count; ++i) offer(final_, bands_[b].items[i], 0);
    if constexpr (kEvery) final_.capacity = capacity_;
    return true;
}

bool PyramidSearch::search(Run &run, bool widen) { return search_as<false>(run, widen); }

bool PyramidSearch::search_every(Run &run) { return search_as<true>(run, false); }

}  // namespace evoreg
