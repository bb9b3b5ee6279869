#include "turned_search.h"

#include "../common/footprint_sizes.h"
#include "../common/invariant.h"
#include "../objective/error.h"

namespace evoreg {

namespace {

// A footprint's rings are at most kMaxRings - 1 (ring_map()); a pixel
// outside them adds to the slot kNoRing, which nothing reads.
constexpr int32_t kMaxRings = 32;
constexpr uint8_t kNoRing = kMaxRings;
// A descent's steps at a level: a candidate from the level above is within
// about a pixel, a size and an angle step of its minimum there.
constexpr int kClimbSteps = 6;
// Below the home level, the best kCoupled of a band's candidates also
// descend over all 80 neighbours (a turn with a shift or a size: the
// valleys an axis at a time stalls in).
constexpr uint32_t kCoupled = 2;
// A step's nine corners at one size and angle are evaluated at once
// (step_corners(): best_around()) where at least this many of them are new
// to the step: the nine at once cost about what three or four evaluated
// alone do (callgrind, the rotated group); c itself and the last step's
// poses, which err no less than c, move nothing when evaluated again.
constexpr int32_t kFreshBatch = 4;
// 360 / pi degrees in Q16.16: the turn (degrees) that moves the rim of a
// footprint of diagonal d a pixel is this over d.
constexpr int64_t kRimTurnQ16 = 7509932;

void sort_by_error(TurnedCandidate *list, uint32_t n) {
    for (uint32_t k = 1; k < n; ++k)
        for (uint32_t j = k; j > 0 && list[j].error < list[j - 1].error; --j) {
            const TurnedCandidate t = list[j];
            list[j] = list[j - 1];
            list[j - 1] = t;
        }
}

// The ring of each pixel of a w x h footprint (rows w apart): floor(d / 2g)
// for d its centre's distance from the footprint's centre in half pixels,
// inside the inscribed circle (d < the short side), g the rings' width
// (more than one pixel only for a footprint of more than kMaxRings rings);
// kNoRing outside. Returns the rings' count.
int32_t ring_map(int32_t w, int32_t h, uint8_t *rings) {
    const int64_t r = w < h ? w : h;
    const int64_t g = (r + 2 * kMaxRings - 1) / (2 * kMaxRings);
    for (int32_t j = 0; j < h; ++j)
        for (int32_t i = 0; i < w; ++i) {
            const int64_t dx = 2 * int64_t(i) + 1 - w, dy = 2 * int64_t(j) + 1 - h;
            const uint64_t d2 = uint64_t(dx * dx + dy * dy);
            rings[size_t(j) * size_t(w) + size_t(i)] =
                d2 < uint64_t(r * r) ? uint8_t(isqrt64(d2) / uint32_t(2 * g)) : kNoRing;
        }
    return int32_t((r - 1) / (2 * g) + 1);
}

// The rings' sums and sums of squares of a w x h patch (rows stride
// apart), into sums[2 * ring] and sums[2 * ring + 1].
void ring_sums(const uint8_t *p, size_t stride, const uint8_t *rings, int32_t w, int32_t h,
               uint64_t *sums) {
    for (int32_t j = 0; j < h; ++j, p += stride) {
        const uint8_t *rr = rings + size_t(j) * size_t(w);
        for (int32_t i = 0; i < w; ++i) {
            uint64_t *at = sums + 2 * size_t(rr[i]);
            at[0] += p[i], at[1] += uint32_t(p[i]) * p[i];
        }
    }
}

}  // namespace

// The rank's comparison of the scene with the template by their rings: each
// ring's mean m and spread (standard deviation) d, in Q8, a ring's sums
// times its count's Q24 reciprocal. A turn about the centre moves pixels
// along their rings, and any pairing of a ring's n pixels with another set
// of n differs by at least n ((m - m')^2 + (d - d')^2) in squares: so
//   SSD: sum_k n_k ((m_k - m'_k)^2 + (d_k - d'_k)^2) / n
// is at most the turned footprint's SSD over the rings' pixels, and for the
// zero-mean objective, with m centred on the disc's mean,
//   rho = sum_k n_k (m_k m'_k + d_k d'_k) / sqrt(sum_k n_k (m_k^2 + d_k^2) ...)
// is at least its correlation (the scene's and template's centred sums of
// squares are the sums under the root): the objective's error at rho is a
// bound no turn beats, up to resampling. The template's side is made once
// a footprint size (set()).
// In the workspace (1.6 KB: no firmware's stack need hold it).
struct RingProfile {
    int32_t n;
    uint32_t counts[kMaxRings + 1];
    uint32_t inverse[kMaxRings];  // round(2^24 / count)
    int64_t mt[kMaxRings];        // the template's means (Q8), centred when zero-mean
    int64_t dt[kMaxRings];        // its spreads (Q8)
    uint64_t total, tt;
    uint64_t tsums[2 * (kMaxRings + 1)];  // the template's rings' sums (ring_sums())
    int64_t ms[kMaxRings], ds[kMaxRings];  // error()'s of the scene

    void reset() {
        for (uint32_t &c : counts) c = 0;
        for (uint64_t &t : tsums) t = 0;
    }

    // A ring's mean and spread (Q8) from its sum and sum of squares.
    void moments(int32_t k, uint64_t sum, uint64_t sum_sq, int64_t *m, int64_t *d) const {
        // Sums below 2^42 (a ring of at most 2^26 pixels): the products fit.
        *m = (int64_t(sum) * inverse[k]) >> 16;
        const int64_t squares = int64_t((sum_sq >> 4) * inverse[k] >> 4);  // Q16
        const int64_t v = squares - *m * *m;
        *d = v > 0 ? int64_t(isqrt64(uint64_t(v))) : 0;
    }

    // From counts and tsums.
    void set(int32_t rings, bool zero_mean) {
        n = rings, total = 0, tt = 0;
        int64_t sum_t = 0;
        for (int32_t k = 0; k < n; ++k) {
            const uint32_t c = counts[k] == 0 ? 1 : counts[k];
            inverse[k] = uint32_t(((uint64_t(1) << 24) + c / 2) / c);
            moments(k, tsums[2 * k], tsums[2 * k + 1], &mt[k], &dt[k]);
            total += counts[k], sum_t += mt[k] * counts[k];
        }
        if (!zero_mean || total == 0) return;
        const int64_t mean_t = sum_t / int64_t(total);
        for (int32_t k = 0; k < n; ++k)
            mt[k] -= mean_t, tt += uint64_t(mt[k] * mt[k] + dt[k] * dt[k]) * counts[k];
    }

    // The scene's rings' sums and sums of squares, ring k's at [k * stride].
    value error(const uint32_t *sums, const uint64_t *squares, size_t stride, const ErrorTerms &terms) {
        if (total == 0) return value_unmatched();
        int64_t sum_s = 0;
        for (int32_t k = 0; k < n; ++k) {
            moments(k, sums[size_t(k) * stride], squares[size_t(k) * stride], &ms[k], &ds[k]);
            sum_s += ms[k] * counts[k];
        }
        if (!Error::moments(terms)) {
            uint64_t ssd = 0;
            for (int32_t k = 0; k < n; ++k) {
                const int64_t a = ms[k] - mt[k], b = ds[k] - dt[k];
                ssd += uint64_t(a * a + b * b) * counts[k];
            }
            return value_ratio(ssd, total << 16);
        }
        const int64_t mean_s = sum_s / int64_t(total);
        uint64_t aa = 0;
        int64_t at = 0;
        for (int32_t k = 0; k < n; ++k) {
            const int64_t a = ms[k] - mean_s;
            aa += uint64_t(a * a + ds[k] * ds[k]) * counts[k];
            at += (a * mt[k] + ds[k] * dt[k]) * int64_t(counts[k]);
        }
        return value_mismatch(terms.scale, at, aa, tt);
    }
};

static_assert(sizeof(RingProfile) <= 1856 && TurnedSearch::kBatch == 16 && kMaxRings == 32 &&
                  sizeof(TurnedCandidate) <= 24 && sizeof(value) == sizeof(evoreg_error) &&
                  TurnedSearch::kRanked == 256 &&
                  TurnedSearch::kKept + EVOREG_MAX_CANDIDATES == 128 + 16 &&
                  TurnedSearch::kRooms == 8 + 1,
              "EVOREG_TURNED_SEARCH_BYTES (evoreg.h) counts these");

size_t TurnedSearch::room_bytes(int32_t fw_max, int32_t fh_max) {
    return EVOREG_TURNED_BYTES((fw_max + 1) / 2, (fh_max + 1) / 2);
}

size_t TurnedSearch::bytes(int32_t scene_w, int32_t fw_max, int32_t fh_max) {
    return EVOREG_TURNED_SEARCH_BYTES(scene_w, fw_max, fh_max);
}

bool TurnedSearch::carve(Arena &arena, PyramidSearch &pyramid, const ImageProblem &images,
                         TurnedRoom &room, real angle_min, real angle_max, uint32_t capacity) {
    pyramid_ = &pyramid;
    images_ = &images;
    room_ = &room;
    angle_min_ = angle_q16(angle_min), angle_max_ = angle_q16(angle_max);
    full_turn_ = int64_t(angle_max_) - angle_min_ >= kFullTurnQ16;
    capacity_ = capacity < EVOREG_MAX_CANDIDATES ? capacity : EVOREG_MAX_CANDIDATES;
    const Footprint largest = pyramid.footprint_of_size(int32_t(pyramid.size_count()) - 1);
    const size_t from = arena.used();
    rings_ = arena.take_array<uint8_t>(size_t(largest.w) * size_t(largest.h));
    offsets_ = arena.take_array<size_t>(size_t(largest.w) * size_t(largest.h));
    ring_starts_ = arena.take_array<uint32_t>(kMaxRings + 1);
    batch_ = arena.take_array<uint32_t>(size_t(kMaxRings) * kBatch);
    batch_squares_ = arena.take_array<uint64_t>(size_t(kMaxRings) * kBatch);
    profile_ = arena.take_array<RingProfile>(1);
    if (profile_ == nullptr) return false;
    if (offsets_ == nullptr || ring_starts_ == nullptr || batch_ == nullptr || batch_squares_ == nullptr)
        return false;
    scores_width_ = images.scene.width;
    scores_ = arena.take_array<value>(3 * size_t(scores_width_));
    ranked_ = arena.take_array<TurnedCandidate>(kRanked);
    // What search() alone reads, from the ring map to the ranked list.
    scratch_ = static_cast<uint8_t *>(arena.at(from));
    scratch_bytes_ = arena.used() - from;
    kept_ = arena.take_array<TurnedCandidate>(kKept + EVOREG_MAX_CANDIDATES);
    final_ = kept_ + kKept;
    return rings_ != nullptr && scores_ != nullptr && ranked_ != nullptr && kept_ != nullptr;
}

int32_t TurnedSearch::angle_step(int level, int32_t size) const {
    const Footprint f = pyramid_->level_size(size, level);
    const uint64_t d = isqrt64(uint64_t(f.w) * uint64_t(f.w) + uint64_t(f.h) * uint64_t(f.h)) + 1;
    const int64_t step = kRimTurnQ16 / int64_t(d);
    return int32_t(step < 1 ? 1 : step);
}

int32_t TurnedSearch::within_range(int64_t a) const {
    return int32_t(angle_within<int64_t>(a, angle_min_, angle_max_, kFullTurnQ16));
}

int TurnedSearch::same_place(const TurnedCandidate &a, Footprint f, const TurnedCandidate &b,
                             int level, int32_t apart) const {
    const auto abs32 = [](int32_t v) { return v < 0 ? -v : v; };
    const auto max32 = [](int32_t p, int32_t q) { return p > q ? p : q; };
    // Sides within a quarter of the longer put g.w within f.w / 3 of f.w,
    // and the centres within `apart` then put the corners within apart +
    // f.w / 6: farther corners are another place, whatever b's size (most
    // of a list, told apart without its footprint).
    if (apart > 0 && (6 * int64_t(abs32(a.x - b.x)) > 6 * int64_t(apart) + f.w ||
                      6 * int64_t(abs32(a.y - b.y)) > 6 * int64_t(apart) + f.h))
        return 0;
    const Footprint g = pyramid_->level_size(b.size, level);
    if (apart == 0) return same_match(f, a.x, a.y, g, b.x, b.y) ? 2 : 0;
    // Centres (doubled) within `apart` pixels, sides within a quarter.
    if (!(abs32((2 * a.x + f.w) - (2 * b.x + g.w)) <= 2 * apart &&
          abs32((2 * a.y + f.h) - (2 * b.y + g.h)) <= 2 * apart &&
          4 * abs32(f.w - g.w) <= max32(f.w, g.w) && 4 * abs32(f.h - g.h) <= max32(f.h, g.h)))
        return 0;
    // Angles within `apart` of a's steps at the level (round a full turn).
    int64_t d = int64_t(a.angle) - b.angle;
    if (d < 0) d = -d;
    if (full_turn_ && d > kFullTurnQ16 / 2) d = kFullTurnQ16 - d;
    // The same size: sides within an eighth.
    const bool sized = 8 * abs32(f.w - g.w) <= max32(f.w, g.w) && 8 * abs32(f.h - g.h) <= max32(f.h, g.h);
    return d <= int64_t(apart) * angle_step(level, a.size) && sized ? 2 : 1;
}

void TurnedSearch::offer(TurnedCandidate *list, uint32_t *count, uint32_t capacity,
                         const TurnedCandidate &c, int level, int32_t apart) const {
    // A full list's last is better than c: c enters nowhere, nor displaces
    // a match of its own (which errs less).
    if (*count == capacity && !(c.error < list[capacity - 1].error)) return;
    // The same place, size and angle as one listed: the better stays. A place's
    // other angles and sizes: at most kAnglesAPlace, the best.
    const Footprint f = pyramid_->level_size(c.size, level);  // c's, once
    // same_place()'s first test, here where the list is scanned: corners
    // farther than these are another place.
    // (Corners and sides below 2^16 at a level, apart at most 2: in 32 bits.)
    const int32_t reach_x = 6 * apart + f.w, reach_y = 6 * apart + f.h;
    uint32_t at_place = 0, worst = 0;
    bool twin = false;
    for (uint32_t k = 0; k < *count; ++k) {
        const int32_t dx = c.x - list[k].x, dy = c.y - list[k].y;
        if (apart > 0 && (6 * (dx < 0 ? -dx : dx) > reach_x || 6 * (dy < 0 ? -dy : dy) > reach_y)) continue;
        const int same = same_place(c, f, list[k], level, apart);
        if (same == 0) continue;
        if (same == 2) {
            twin = true, worst = k;
            break;
        }
        ++at_place, worst = k;  // best first: the last is the worst
    }
    if (twin || at_place >= kAnglesAPlace) {
        if (!(c.error < list[worst].error)) return;
        for (uint32_t j = worst; j + 1 < *count; ++j) list[j] = list[j + 1];
        --*count;
    }
    if (*count == capacity && !(c.error < list[capacity - 1].error)) return;
    uint32_t at = *count < capacity ? (*count)++ : capacity - 1;
    while (at > 0 && c.error < list[at - 1].error) {
        list[at] = list[at - 1];
        --at;
    }
    list[at] = c;
}

uint32_t TurnedSearch::separate(TurnedCandidate *list, uint32_t count, int level) const {
    uint32_t n = 0;
    for (uint32_t k = 0; k < count; ++k) {
        const Footprint f = pyramid_->level_size(list[k].size, level);
        bool twin = false;
        for (uint32_t j = 0; j < n && !twin; ++j)
            twin = same_place(list[k], f, list[j], level, kKeptApart) == 2;
        if (!twin) list[n++] = list[k];
    }
    return n;
}

template <int32_t kWidth, typename Square>
void TurnedSearch::batch_sums(const uint8_t *at, int32_t rings, const uint32_t *starts, int32_t count) {
    // kWidth positions at once (the compiler's vectors), or one at a time
    // for a row's last few; a ring's squares in Square (32 bits where no
    // ring has more than 2^32 / 255^2 pixels: twice the lanes a vector).
    for (int32_t k = 0; k < rings; ++k) {
        uint32_t *sum = batch_ + size_t(k) * kBatch;
        uint64_t *sq = batch_squares_ + size_t(k) * kBatch;
        for (int32_t t0 = 0; t0 < count; t0 += kWidth) {
            uint32_t s[kWidth] = {};
            Square q[kWidth] = {};
            for (uint32_t o = starts[k]; o < starts[k + 1]; ++o) {
                const uint8_t *p = at + offsets_[o] + size_t(t0);
                for (int32_t t = 0; t < kWidth; ++t) {
                    const uint32_t v = p[t];
                    s[t] += v, q[t] += v * v;
                }
            }
            for (int32_t t = 0; t < kWidth; ++t) sum[t0 + t] = s[t], sq[t0 + t] = q[t];
        }
    }
}

bool TurnedSearch::rank(Run &run, int level, int32_t first, int32_t last) {
    const ImageView &scene = pyramid_->scene_.view(level);
    const ErrorTerms &terms = *images_->terms;
    ranked_count_ = 0;
    Footprint previous = {0, 0};
    for (int32_t size = first; size <= last; ++size) {
        const Footprint f = pyramid_->level_size(size, level);
        // Consecutive sizes that coincide at the level are one there.
        if (f == previous) continue;
        previous = f;
        const int32_t x0 = pyramid_->x_min_ >> level < 0 ? 0 : pyramid_->x_min_ >> level;
        const int32_t y0 = pyramid_->y_min_ >> level < 0 ? 0 : pyramid_->y_min_ >> level;
        const int32_t x1 = (pyramid_->x_max_ >> level) < scene.width - f.w ? pyramid_->x_max_ >> level
                                                                           : scene.width - f.w;
        const int32_t y1 = (pyramid_->y_max_ >> level) < scene.height - f.h ? pyramid_->y_max_ >> level
                                                                             : scene.height - f.h;
        if (x1 < x0 || y1 < y0) continue;
        // The template's rings, unturned.
        const int32_t n = ring_map(f.w, f.h, rings_);
        const int t = pyramid_->template_level(level, f);
        const ImageView mask = terms.masked() ? pyramid_->mask_view(t) : ImageView{};
        const TurnedFootprint *turned =
            room_->get(pyramid_->tmpl_.view(t), terms.masked() ? &mask : nullptr, f.w, f.h, 0);
        EVOREG_ASSERT(turned != nullptr && turned->box.w == f.w && turned->box.h == f.h);
        if (turned == nullptr) return false;
        const uint8_t *tp = turned->pixels;
        RingProfile &profile = *profile_;
        profile.reset();
        ring_sums(tp, size_t(f.w), rings_, f.w, f.h, profile.tsums);
        for (size_t k = 0; k < size_t(f.w) * size_t(f.h); ++k) ++profile.counts[rings_[k]];
        profile.set(n, Error::moments(terms));
        // Every position, its local minima over them.
        const int32_t width = x1 - x0 + 1, rows = y1 - y0 + 1;
        EVOREG_ASSERT(width <= scores_width_);
        const auto row_of = [&](int32_t r) { return scores_ + size_t(r % 3) * size_t(scores_width_); };
        // Grid row r - 1's local minima (no neighbour lower), once row r is
        // known (r == rows: none below).
        const auto offer_minima = [&](int32_t r) {
            const value *mid = row_of(r - 1);
            for (int32_t i = 0; i < width; ++i) {
                if (ranked_count_ == kRanked && !(mid[i] < ranked_[kRanked - 1].error)) continue;
                bool minimum = true;
                for (int32_t q = r - 2; q <= r && minimum; ++q) {
                    if (q < 0 || q >= rows) continue;
                    const value *row = row_of(q);
                    for (int32_t k = i - 1; k <= i + 1 && minimum; ++k)
                        if (k >= 0 && k < width && (q != r - 1 || k != i) && row[k] < mid[i]) minimum = false;
                }
                if (minimum)
                    offer(ranked_, &ranked_count_, kRanked,
                          {x0 + i, y0 + r - 1, size, 0, mid[i]}, level, 1);
            }
        };
        // The disc's pixels as offsets in the scene, ring by ring, so that
        // kBatch positions of a row add each pixel at once.
        uint32_t *starts = ring_starts_;
        for (int32_t k = 0; k <= n; ++k) starts[k] = 0;
        for (int32_t k = 0; k < n; ++k) starts[k + 1] = starts[k] + profile.counts[k];
        for (int32_t j = 0; j < f.h; ++j)
            for (int32_t i = 0; i < f.w; ++i) {
                const uint8_t ring = rings_[size_t(j) * size_t(f.w) + size_t(i)];
                if (ring != kNoRing) offsets_[starts[ring]++] = size_t(j) * scene.stride + size_t(i);
            }
        for (int32_t k = n; k > 0; --k) starts[k] = starts[k - 1];
        starts[0] = 0;
        const uint64_t area = uint64_t(f.w) * uint64_t(f.h);
        uint32_t most = 0;  // the largest ring's pixels
        for (int32_t k = 0; k < n; ++k) most = profile.counts[k] > most ? profile.counts[k] : most;
        const bool narrow_squares = uint64_t(most) * 255u * 255u < (uint64_t(1) << 32);
        for (int32_t r = 0; r < rows; ++r) {
            if (!run.charge(uint64_t(width) * area)) return false;
            run.count_coarse(uint64_t(width));
            value *row = row_of(r);
            const uint8_t *line = scene.row(y0 + r) + x0;
            for (int32_t i0 = 0; i0 < width; i0 += kBatch) {
                const int32_t nb = width - i0 < kBatch ? width - i0 : kBatch;
                const uint8_t *at = line + i0;
                if (nb == kBatch && narrow_squares)
                    batch_sums<kBatch, uint32_t>(at, n, starts, kBatch);
                else if (nb == kBatch)
                    batch_sums<kBatch, uint64_t>(at, n, starts, kBatch);
                else
                    batch_sums<1, uint64_t>(at, n, starts, nb);
                for (int32_t b = 0; b < nb; ++b)
                    row[i0 + b] = profile.error(batch_ + b, batch_squares_ + b, kBatch, terms);
            }
            if (r > 0) offer_minima(r);
        }
        offer_minima(rows);
    }
    return true;
}

const TurnedFootprint *TurnedSearch::turned_at(int level, int32_t size, int32_t angle) {
    const ErrorTerms &terms = *images_->terms;
    const Footprint f = pyramid_->level_size(size, level);
    const int t = pyramid_->template_level(level, f);
    const ImageView mask = terms.masked() ? pyramid_->mask_view(t) : ImageView{};
    const TurnedFootprint *tp =
        room_->get(pyramid_->tmpl_.view(t), terms.masked() ? &mask : nullptr, f.w, f.h, angle);
    EVOREG_ASSERT(tp != nullptr);
    return tp;
}

bool TurnedSearch::error_with(Run &run, int level, const TurnedFootprint *tp, int32_t x, int32_t y,
                              value *error) {
    if (tp == nullptr) return false;
    const ErrorTerms &terms = *images_->terms;
    const TurnedBox &box = tp->box;
    if (!run.charge(uint64_t(box.w) * uint64_t(box.h))) return false;
    run.count_coarse(1);
    const FootprintSums s =
        turned_sums(pyramid_->scene_.view(level), *tp, x + box.ox, y + box.oy, Error::moments(terms));
    *error = Error::error(s, terms);
    return true;
}

bool TurnedSearch::best_around(Run &run, int level, const TurnedFootprint *tp, TurnedCandidate *c) {
    if (tp == nullptr) return false;
    const ErrorTerms &terms = *images_->terms;
    const TurnedBox &box = tp->box;
    if (!run.charge(9 * uint64_t(box.w) * uint64_t(box.h))) return false;
    run.count_coarse(9);
    FootprintSums sums[9];
    turned_sums_around(pyramid_->scene_.view(level), *tp, c->x + box.ox, c->y + box.oy,
                       Error::moments(terms), sums);
    // The least error; of equal ones the first in rows, top left first.
    const int32_t x = c->x, y = c->y;
    c->error = value_worst();
    for (int32_t k = 0; k < 9; ++k) {
        const value e = Error::error(sums[k], terms);
        if (e < c->error) c->error = e, c->x = x + k % 3 - 1, c->y = y + k / 3 - 1;
    }
    return true;
}

bool TurnedSearch::error_at(Run &run, int level, const TurnedCandidate &c, value *error) {
    return error_with(run, level, turned_at(level, c.size, c.angle), c.x, c.y, error);
}

bool TurnedSearch::turn(Run &run, int level, TurnedCandidate *kept, uint32_t *kept_count) {
    // By size, so that each size's turned templates are made once an angle.
    for (uint32_t k = 1; k < ranked_count_; ++k)
        for (uint32_t j = k; j > 0 && ranked_[j].size < ranked_[j - 1].size; --j) {
            const TurnedCandidate t = ranked_[j];
            ranked_[j] = ranked_[j - 1];
            ranked_[j - 1] = t;
        }
    // Every ranked position at every angle is offered, not only each
    // position's best angle: at the home level a footprint of a few pixels
    // often errs less at a wrong angle than at its own, and the descents
    // below move the angle a step at a time, so one angle a place lost the
    // truth where the place itself was ranked (in 9 of the user set's
    // turned misses). The list tells apart the angles of a place
    // (same_place()), at most kAnglesAPlace of them. Each at the best of
    // its corner and the eight around it (best_around()): the nine are one
    // place to the list, which would keep the best of them anyway.
    for (uint32_t a = 0; a < ranked_count_;) {
        uint32_t b = a;
        while (b < ranked_count_ && ranked_[b].size == ranked_[a].size) ++b;
        const int64_t step = angle_step(level, ranked_[a].size);
        const int64_t range = full_turn_ ? kFullTurnQ16 : int64_t(angle_max_) - angle_min_;
        // Angles a step or less apart over the range, its ends included
        // (one end of a full turn: the other is the same angle).
        const int64_t gaps = (range + step - 1) / step;
        const int64_t count = full_turn_ ? gaps : gaps + 1;
        for (int64_t i = 0; i < count; ++i) {
            TurnedCandidate c = ranked_[a];
            c.angle = within_range(angle_min_ + (gaps == 0 ? 0 : range * i / gaps));
            // One turned template for the size's positions (offer() asks
            // the room for none).
            const TurnedFootprint *tp = turned_at(level, c.size, c.angle);
            for (uint32_t k = a; k < b; ++k) {
                c.x = ranked_[k].x, c.y = ranked_[k].y;
                if (!best_around(run, level, tp, &c)) return false;
                offer(kept, kept_count, kKept, c, level, kKeptApart);
            }
        }
        a = b;
    }
    // The sweep's best corner may lie a pixel off the turned footprint's
    // at the angle between two of its steps: around each kept candidate
    // (the ranked list, done with, holds them meanwhile), the corners a
    // pixel away at its angle and a step either way, each angle's best
    // offered (best_around(), as the sweep's).
    const uint32_t seeds = *kept_count;
    static_assert(kKept <= kRanked, "the ranked list holds the kept candidates");
    for (uint32_t k = 0; k < seeds; ++k) ranked_[k] = kept[k];
    for (uint32_t k = 0; k < seeds; ++k) {
        const int64_t step = angle_step(level, ranked_[k].size);
        for (int32_t turn = -1; turn <= 1; ++turn) {
            TurnedCandidate c = ranked_[k];
            c.angle = within_range(int64_t(ranked_[k].angle) + turn * step);
            if (!best_around(run, level, turned_at(level, c.size, c.angle), &c)) return false;
            offer(kept, kept_count, kKept, c, level, kKeptApart);
        }
    }
    return true;
}

int32_t TurnedSearch::next_size(int level, int32_t size, int32_t dir) const {
    const int32_t sizes = int32_t(pyramid_->size_count());
    const Footprint f = pyramid_->level_size(size, level);
    int32_t s = size + dir;
    while (s >= 0 && s < sizes && pyramid_->level_size(s, level) == f) s += dir;
    return s < 0 || s >= sizes ? -1 : s;
}

// The poses a step of refine() or descend() evaluates around a centre:
// the next sizes either way that differ at the level, at the corners that
// keep the centre, the angle a step either way, and the corners a pixel
// from those, every combination (descend()) or an axis at a time
// (refine()). Each that a step evaluated erred at least as much as the
// best of them, the next step's centre, so none can be better than it:
// the next step skips them, and moves as it would have.
struct TurnedSearch::Around {
    int32_t sizes[3];      // smaller, the centre's, larger (-1: none)
    int32_t cx[3], cy[3];  // their corners
    int32_t angles[3];     // a step less, the centre's, a step more
    bool every;

    bool holds(const TurnedCandidate &q) const {
        for (int i = 0; i < 3; ++i) {
            if (sizes[i] < 0 || sizes[i] != q.size) continue;
            const int32_t dx = q.x - cx[i], dy = q.y - cy[i];
            const bool corner = dx == 0 && dy == 0, near = dx >= -1 && dx <= 1 && dy >= -1 && dy <= 1;
            for (int t = 0; t < 3; ++t)
                if (angles[t] == q.angle && (every || (i == 1 && t == 1) ? near : (i == 1 || t == 1) && corner))
                    return true;
        }
        return false;
    }
    static bool own(const TurnedCandidate &q, const TurnedCandidate &c) {
        return q.size == c.size && q.angle == c.angle && q.x == c.x && q.y == c.y;
    }
    // Of the nine corners around (x, y) at q's size and angle, those a step
    // from c still has to evaluate: neither c's own nor held.
    int32_t fresh(TurnedCandidate q, int32_t x, int32_t y, const TurnedCandidate &c) const {
        int32_t count = 0;
        for (int32_t n = 0; n < 9; ++n) {
            q.x = x + n % 3 - 1, q.y = y + n / 3 - 1;
            count += !own(q, c) && !holds(q);
        }
        return count;
    }
};

TurnedSearch::Around TurnedSearch::around(int level, const TurnedCandidate &c, bool every) const {
    Around a;
    const Footprint f = pyramid_->level_size(c.size, level);
    a.sizes[0] = next_size(level, c.size, -1), a.sizes[1] = c.size, a.sizes[2] = next_size(level, c.size, 1);
    for (int i = 0; i < 3; ++i) {
        const Footprint g = a.sizes[i] < 0 ? f : pyramid_->level_size(a.sizes[i], level);
        a.cx[i] = c.x + ((f.w - g.w) >> 1), a.cy[i] = c.y + ((f.h - g.h) >> 1);
    }
    const int32_t da = angle_step(level, c.size);
    for (int t = 0; t < 3; ++t) a.angles[t] = within_range(int64_t(c.angle) + int64_t(t - 1) * da);
    a.every = every;
    return a;
}

bool TurnedSearch::step_corners(Run &run, int level, TurnedCandidate q, int32_t x, int32_t y,
                                const TurnedCandidate &c, const Around &done, TurnedCandidate *best) {
    if (done.fresh(q, x, y, c) >= kFreshBatch) {
        q.x = x, q.y = y;
        if (!best_around(run, level, turned_at(level, q.size, q.angle), &q)) return false;
        if (q.error < best->error) *best = q;
        return true;
    }
    const TurnedFootprint *tp = nullptr;  // asked for at the first pose evaluated
    for (int32_t n = 0; n < 9; ++n) {
        q.x = x + n % 3 - 1, q.y = y + n / 3 - 1;
        if (Around::own(q, c) || done.holds(q)) continue;
        if (tp == nullptr) tp = turned_at(level, q.size, q.angle);
        if (!error_with(run, level, tp, q.x, q.y, &q.error)) return false;
        if (q.error < best->error) *best = q;
    }
    return true;
}

bool TurnedSearch::refine(Run &run, int level, TurnedCandidate &c) {
    if (!error_at(run, level, c, &c.error)) return false;
    Around done = {{-1, -1, -1}, {}, {}, {}, false};  // the last step's poses (none yet)
    for (int step = 0; step < 2 * kClimbSteps; ++step) {
        const Around a = around(level, c, false);
        TurnedCandidate best = c;
        // q, unless the last step evaluated it, with *tp: its turned
        // template, asked of the room at the first pose that needs it.
        const auto consider = [&](TurnedCandidate q, const TurnedFootprint **tp) {
            if (done.holds(q)) return true;
            if (*tp == nullptr) *tp = turned_at(level, q.size, q.angle);
            if (!error_with(run, level, *tp, q.x, q.y, &q.error)) return false;
            if (q.error < best.error) best = q;
            return true;
        };
        // The eight corners a pixel away (one turned template).
        if (!step_corners(run, level, c, c.x, c.y, c, done, &best)) return false;
        // The next size either way that differs at this level, at the
        // corner that keeps the centre, and the angle a step either way
        // (a turned template each).
        for (int i = 0; i < 3; i += 2) {
            TurnedCandidate q = c;
            q.size = a.sizes[i], q.x = a.cx[i], q.y = a.cy[i];
            const TurnedFootprint *own = nullptr;
            if (q.size >= 0 && !consider(q, &own)) return false;
        }
        for (int t = 0; t < 3; t += 2) {
            TurnedCandidate q = c;
            q.angle = a.angles[t];
            const TurnedFootprint *own = nullptr;
            if (q.angle != c.angle && !consider(q, &own)) return false;
        }
        if (!(best.error < c.error)) break;
        c = best, done = a;
    }
    return true;
}

bool TurnedSearch::descend(Run &run, int level, TurnedCandidate &c) {
    // c.error is already its error at this level (turn()'s or refine()'s).
    Around done = {{-1, -1, -1}, {}, {}, {}, false};  // the last step's poses (none yet)
    for (int step = 0; step < kClimbSteps; ++step) {
        const Around a = around(level, c, true);
        TurnedCandidate best = c;
        for (int i = 0; i < 3; ++i) {
            if (a.sizes[i] < 0) continue;
            for (int t = 0; t < 3; ++t) {
                TurnedCandidate q = c;
                q.size = a.sizes[i];
                q.angle = a.angles[t];
                if (t != 1 && q.angle == c.angle) continue;
                if (!step_corners(run, level, q, a.cx[i], a.cy[i], c, done, &best)) return false;
            }
        }
        if (!(best.error < c.error)) break;
        c = best, done = a;
    }
    return true;
}



void TurnedSearch::lend_room(int level, int32_t largest) {
    // The rank's scratch, free until the next band's rank but for the
    // ranked list (which turn() reads): the band's sweep and descents ask
    // for thousands of small turned templates, many of them again, which
    // the room's nine slots would make anew.
    room_->give_back();
    const Footprint f = pyramid_->level_size(largest, level);
    room_->lend(scratch_, size_t(reinterpret_cast<uint8_t *>(ranked_) - scratch_),
                turned_room_bytes(f.w, f.h) - kTurnedRecordBytes);
}

const uint8_t *TurnedSearch::visit_order(uint32_t count) {
    // A byte an index, in the ranked list's bytes (done with once turn()
    // has run).
    static_assert(kKept <= 256 && kKept <= kRanked * sizeof(TurnedCandidate), "the ranked list holds the order");
    uint8_t *order = reinterpret_cast<uint8_t *>(ranked_);
    for (uint32_t k = 0; k < count; ++k) order[k] = uint8_t(k);
    for (uint32_t k = 1; k < count; ++k)
        for (uint32_t j = k; j > 0; --j) {
            const TurnedCandidate &p = kept_[order[j - 1]], &q = kept_[order[j]];
            if (!(q.size < p.size || (q.size == p.size && q.angle < p.angle))) break;
            const uint8_t t = order[j];
            order[j] = order[j - 1], order[j - 1] = t;
        }
    return order;
}

bool TurnedSearch::search(Run &run) {
    struct Lent {
        TurnedRoom *room;
        ~Lent() { room->give_back(); }
    } lent{room_};
    count_ = 0;
    const int levels = pyramid_->plan_.levels;
    for (int b = 0; b <= levels; ++b) {
        const int32_t first = pyramid_->sizes_first_[b], last = pyramid_->sizes_last_[b];
        // One band at a time: its candidates are in the final list before
        // the next band's turn.
        uint32_t kept_count = 0;
        if (first > last) continue;
        if (!rank(run, b, first, last)) return false;
        lend_room(b, last);
        if (!turn(run, b, kept_, &kept_count)) return false;
        // At the home level every neighbour; below, an axis at a time (and
        // the best kCoupled every neighbour again), the candidates best
        // first after each level and the best kCarried carried on (the
        // finer a level, the surer its errors). Each candidate's descents
        // are its own (none reads another), taken by size and angle so that
        // those that start alike share their first steps' turned templates;
        // the list keeps its order.
        const uint8_t *order = visit_order(kept_count);
        for (uint32_t k = 0; k < kept_count; ++k)
            if (!descend(run, b, kept_[order[k]])) return false;
        for (int level = b - 1; level >= 0; --level) {
            lend_room(level, last);
            for (uint32_t k = 0; k < kept_count; ++k) kept_[k].x *= 2, kept_[k].y *= 2;
            order = visit_order(kept_count);
            for (uint32_t k = 0; k < kept_count; ++k)
                if (!refine(run, level, kept_[order[k]])) return false;
            sort_by_error(kept_, kept_count);
            for (uint32_t k = 0; k < kept_count && k < kCoupled; ++k)
                if (!descend(run, level, kept_[k])) return false;
            sort_by_error(kept_, kept_count);
            kept_count = separate(kept_, kept_count, level);
            // A quarter of them go on (the next level's errors cost four
            // times the pixels: each level evaluates about what the one
            // above did), at least kCarried.
            const uint32_t carried = kept_count / 4 > kCarried ? kept_count / 4 : kCarried;
            if (kept_count > carried) kept_count = carried;
        }
        room_->give_back();
        for (uint32_t k = 0; k < kept_count; ++k) offer(final_, &count_, capacity_, kept_[k], 0, 0);
    }
    return true;
}

}  // namespace evoreg
