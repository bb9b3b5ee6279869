// The pyramid search with rotation (cfg.angle_min, angle_max): auto's
// search, and every method's pre-processing, over (x, y, s, angle).
//
// It reads the pyramid search's levels and size table (pyramid_search.h:
// each footprint size has a home level, the coarsest at which it keeps
// min_side pixels) and works band by band, a band the sizes of one home:
//  1. Rank. At the home level every position at which the footprint lies
//     inside the scene is compared with the template by rings one pixel
//     wide about the footprint's centre, within its inscribed circle: a
//     turn about the centre moves pixels along their rings, so the
//     comparison needs no angle. Each ring's mean and spread bound what any
//     turn can do (the SSD of two sets of n values is at least n times the
//     squared differences of their means and of their spreads), and the
//     objective's error at that bound ranks the positions (RingProfile in
//     the .cpp). The local minima over positions, the best kRanked of the
//     band, go on. (The means alone found 21 points fewer of the user set
//     turned; ranking every other position, 9 fewer.)
//  2. Turn. Each ranked position is evaluated with the footprint turned by
//     every angle of the range a step apart that moves the footprint's rim
//     about a pixel at that level (360 / pi over its diagonal, degrees),
//     at its corner and the eight a pixel around it, the least of the nine
//     (the rings' best centre may lie a level pixel from the turned
//     footprint's: at a footprint of a few pixels that pixel costs the
//     truth more than a wrong angle or blob elsewhere does; the sweep at
//     the ranked corner alone lost the truth the rank had found in more
//     than a third of the turned sets' misses), and each of those offered
//     to the band's list of kKept, in which two are the same candidate
//     only at the same place, size and angle (offer()): a place keeps up
//     to kAnglesAPlace angles or sizes (sides more than an eighth apart),
//     for at the home level a footprint of a few pixels often errs less at
//     a wrong angle than at its own, and the descents below move the angle
//     a step at a time.
//     Then around each kept candidate the corners a pixel away, at its
//     angle and a step either way (each angle's best offered).
//  3. Descend. At the home level a descent over each candidate's 80
//     neighbours (a pixel, the next footprint size at that level and the
//     level's angle step either way); then level by level to the scene
//     itself, each candidate's corner doubled and refined an axis at a
//     time, the angle step halving with each level as the footprint's rim
//     doubles. After each level the list, best first, drops the later of
//     two at the same place and angle (descents from near candidates meet)
//     and carries a quarter on, at least kCarried: the next level's
//     errors cost four times the pixels, so each level evaluates about
//     what the one above did, and the coarser levels, whose errors are the
//     less sure, carry the more.
// At level 0 the errors are the objective's own (turned_error()); the
// bands' candidates meet there, best first, well separated. Every
// evaluation is charged to the run's pixel budget as a coarse one, as the
// pyramid's are.
#ifndef EVOREG_TURNED_SEARCH_H
#define EVOREG_TURNED_SEARCH_H

#include <stddef.h>
#include <stdint.h>

#include "../../include/evoreg.h"
#include "../objective/turned_objective.h"
#include "../optim/method_spec.h"
#include "../optim/optimiser.h"
#include "pyramid_search.h"

namespace evoreg {

struct RingProfile;  // the rank's template rings (turned_search.cpp)

struct TurnedCandidate {
    int32_t x, y;   // the unturned footprint's corner at the current level
    int32_t size;   // index into the pyramid's footprint table
    int32_t angle;  // Q16.16 degrees
    value error;    // at the current level
};

class TurnedSearch {
public:
    // Ranked positions a band turns, and candidates a band keeps: half of
    // them, for at the home level a footprint of min_side pixels turned
    // scores blobs about as well as the truth (16 kept found 9 fewer of the
    // user set turned than 64, 206 -> 197 of 240; with several angles a
    // place, 128 found 223 where 64 found 213). One band's list at a time:
    // its candidates are in the final list before the next band turns.
    static constexpr uint32_t kRanked = 256;
    static constexpr uint32_t kKept = 128;
    // The turn's kept candidates are 2 level pixels apart at least.
    static constexpr int32_t kKeptApart = 2;
    // Variants of one place a list keeps (angles more than kKeptApart angle
    // steps apart, or sides more than an eighth apart).
    static constexpr uint32_t kAnglesAPlace = 3;
    // Candidates a band carries on below its home level, each level, at
    // least (a quarter of the level's, if more).
    static constexpr uint32_t kCarried = 8;
    // Turned templates the registration's room keeps for the search: a
    // descent's step asks for three sizes at three angles. All but the
    // first hold footprints up to half the largest, rounded up
    // (room_bytes(): EVOREG_TURNED_BYTES of those).
    static constexpr uint32_t kRooms = 9;
    static size_t room_bytes(int32_t fw_max, int32_t fh_max);

    // Scratch beyond the pyramid's (EVOREG_TURNED_SEARCH_BYTES): the rank's
    // ring map and rows of scores, the ranked list, the band's candidates
    // and the final ones; and kRooms - 1 turned footprints more, which
    // the registration's room holds (carve() takes none of them).
    static size_t bytes(int32_t scene_w, int32_t fw_max, int32_t fh_max);
    static size_t bytes(const evoreg_config &, const ImageSizes &sizes) {
        return bytes(sizes.scene_w, sizes.fw_max, sizes.fh_max);
    }

    // After the pyramid's carve(): its levels and sizes, the registration's
    // room for turned footprints, the angle range (degrees), the final
    // list's capacity. False if the arena is too small.
    bool carve(Arena &arena, PyramidSearch &pyramid, const ImageProblem &images, TurnedRoom &room,
               real angle_min, real angle_max, uint32_t capacity);

    // Runs the search; the final candidates (level 0, exact errors, best
    // first, well separated) are candidate(0 .. count()). False if the run
    // stopped.
    bool search(Run &run);
    uint32_t count() const { return count_; }
    // The scratch search() makes anew each time (its rank's ring map and
    // offsets, rows of scores and ranked list): free outside it, for the
    // turned room's slots while the starts are polished (TurnedRoom::lend()),
    // as search() lends it (but the ranked list) between a band's rank and
    // the next's. The final candidates are not in it.
    uint8_t *scratch(size_t *bytes) const {
        *bytes = scratch_bytes_;
        return scratch_;
    }
    const TurnedCandidate &candidate(uint32_t i) const { return final_[i]; }

private:
    // Ranks band b's sizes at its home level into ranked_.
    bool rank(Run &run, int level, int32_t first, int32_t last);
    // Turns ranked_ into the band's kept candidates.
    bool turn(Run &run, int level, TurnedCandidate *kept, uint32_t *kept_count);
    // One descent at a level from c (in place): over its 80 neighbours
    // (descend()), or an axis at a time (refine(): the corners a pixel
    // away, the next sizes, the angle a step either way).
    bool descend(Run &run, int level, TurnedCandidate &c);
    bool refine(Run &run, int level, TurnedCandidate &c);
    // The rank's scratch lent to the room, as slots for turned templates of
    // the sizes up to `largest` at a level (given back before the next
    // band's rank, and however search() ends).
    void lend_room(int level, int32_t largest);
    // The first count kept candidates' indices by size, then angle (ties
    // in their order).
    const uint8_t *visit_order(uint32_t count);
    // The poses a step of either evaluates around c (turned_search.cpp).
    struct Around;
    Around around(int level, const TurnedCandidate &c, bool every) const;
    // The next size from `size` in direction dir (-1, 1) whose footprint
    // differs at the level; -1 if none.
    int32_t next_size(int level, int32_t size, int32_t dir) const;
    // The error of candidate c's pose at a level; false if the run stopped.
    bool error_at(Run &run, int level, const TurnedCandidate &c, value *error);
    // Its two halves: the turned template of a size and angle at a level
    // (valid until the room is asked for kRooms others), and its error
    // with the unturned corner at (x, y).
    const TurnedFootprint *turned_at(int level, int32_t size, int32_t angle);
    bool error_with(Run &run, int level, const TurnedFootprint *tp, int32_t x, int32_t y, value *error);
    // Moves c (of tp's size and angle) to the corner of least error among
    // its own and the eight a pixel around it (of equal ones the first in
    // rows), with that error; the nine charged as nine evaluations. False
    // if the run stopped.
    bool best_around(Run &run, int level, const TurnedFootprint *tp, TurnedCandidate *c);
    // A step's corners around (x, y) at q's size and angle, but c's own and
    // those the last step evaluated (done), into *best where one errs less
    // than it: the nine at once (best_around()) where kFreshBatch or more
    // of them are new, else one by one. False if the run stopped.
    bool step_corners(Run &run, int level, TurnedCandidate q, int32_t x, int32_t y,
                      const TurnedCandidate &c, const Around &done, TurnedCandidate *best);
    // The angle step at a level for a size (Q16.16 degrees, >= 1).
    int32_t angle_step(int level, int32_t size) const;
    // The angle moved into the range (wrapped round on a full turn).
    int32_t within_range(int64_t angle) const;
    // Offers c to a best-first list in which no two are the same: apart 0,
    // the same match (well separated, evoreg.h); else centres within
    // `apart` pixels of the level, sides within an eighth and angles within
    // `apart` angle steps (the rank's and the turn's lists, where a better
    // blob nearby must not hide a match), and at most kAnglesAPlace
    // variants of one place (sides within a quarter: other angles and
    // sizes; the best).
    void offer(TurnedCandidate *list, uint32_t *count, uint32_t capacity, const TurnedCandidate &c,
               int level, int32_t apart) const;
    // A best-first list without the later of each two that are the same
    // place and angle (same_place() 2, kKeptApart): descents from two
    // near candidates meet, and two copies of one would take a carried
    // place from another. Returns the count left.
    uint32_t separate(TurnedCandidate *list, uint32_t count, int level) const;
    // 0: another place; 1: the same place at another angle (more than
    // `apart` angle steps away) or size (sides more than an eighth apart,
    // within a quarter: at a coarse level an error tells such sizes apart
    // no better than it does a smaller footprint inside a larger one); 2:
    // the same. (f: a's footprint at the level.)
    int same_place(const TurnedCandidate &a, Footprint f, const TurnedCandidate &b, int level,
                   int32_t apart) const;

    PyramidSearch *pyramid_ = nullptr;
    const ImageProblem *images_ = nullptr;
    TurnedRoom *room_ = nullptr;
    int32_t angle_min_ = 0, angle_max_ = 0;  // Q16.16 degrees
    bool full_turn_ = false;
    // The rank's: kBatch positions of a row compared at once.
public:
    static constexpr int32_t kBatch = 16;

private:
    template <int32_t kWidth, typename Square>
    void batch_sums(const uint8_t *at, int32_t rings, const uint32_t *starts, int32_t count);
    uint8_t *rings_ = nullptr;    // a footprint's ring of each pixel (kNoRing: none)
    size_t *offsets_ = nullptr;   // its disc's pixels in the scene, ring by ring
    uint32_t *ring_starts_ = nullptr;
    uint32_t *batch_ = nullptr;          // kBatch sums a ring
    uint64_t *batch_squares_ = nullptr;  // and sums of squares
    RingProfile *profile_ = nullptr;
    value *scores_ = nullptr;   // three rows of rank scores
    int32_t scores_width_ = 0;
    TurnedCandidate *ranked_ = nullptr;
    uint32_t ranked_count_ = 0;
    TurnedCandidate *kept_ = nullptr;   // kKept: the list of the band being searched
    TurnedCandidate *final_ = nullptr;  // capacity_
    uint8_t *scratch_ = nullptr;
    size_t scratch_bytes_ = 0;
    uint32_t count_ = 0;
    uint32_t capacity_ = 1;
};

}  // namespace evoreg

#endif
