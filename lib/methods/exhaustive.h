// The exhaustive method's scratch memory, and certify(): the proof that a
// pose is the objective's exact minimum (the method itself is declared in
// optimiser.h with the others).
#ifndef EVOREG_EXHAUSTIVE_H
#define EVOREG_EXHAUSTIVE_H

#include <stddef.h>
#include <stdint.h>

#include "../common/numeric.h"

namespace evoreg {

class Arena;
class Run;
struct ImageProblem;

// The scene region a registration's footprints can cover: columns
// [clamp(x_min), clamp(x_max + fw_max)) and the same for rows, clamped to
// the scene; the exact exhaustive's integral image spans only it, so that a
// search over a small window of a large frame needs little memory.
struct Cover {
    int32_t x0, y0, w, h;
};
Cover exhaustive_cover(int32_t scene_w, int32_t scene_h, int32_t x_min, int32_t x_max,
                       int32_t y_min, int32_t y_max, int32_t fw_max, int32_t fh_max);

// Bytes the exhaustive method (and certify()) takes from its scratch arena
// for a cover of cover_w x cover_h (EVOREG_EXHAUSTIVE_BYTES); SIZE_MAX on
// overflow. Scratch layout, each part rounded up to 16 bytes:
//
//   [ the cover's integral image: (cover_w + 1) * (cover_h + 1) uint32_t ]
//   [ the template's block sums: 260 uint32_t                           ]
//
// and the block levels' grids (3 BlockGrid), 2720 bytes with the sums:
// that is round_up(4 (cover_w + 1)(cover_h + 1)) + 2720 (block_bound.cpp
// and exhaustive.cpp check the constant at compile time). Before the
// integral image is built, the exhaustive method's coarse search uses its
// bytes. With less scratch the method still finds the exact minimum,
// evaluating every position the penalty does not exclude (no lower bound).
// The zero-mean objective without a mask takes ZeroMeanBound::bytes() of
// the cover instead (EVOREG_EXHAUSTIVE_ZNCC_BYTES: two integral images and
// 672 bytes of block terms).
size_t exhaustive_scratch_bytes(int32_t cover_w, int32_t cover_h);

// The box a walk covers: a registration's bounds and scale limits (its
// Problem's first three axes).
struct Problem;
struct WalkBox {
    int32_t x_min, x_max, y_min, y_max;
    real s_min, s_max;
};
WalkBox walk_box(const Problem &p);

// A pose of the exhaustive's walk: position, footprint, and the walk's
// scale for that footprint (any scale giving it may be passed in).
struct ExactPose {
    int32_t x, y;
    int32_t fw, fh;
    real s;
};

enum class Certificate {
    kCertified,  // the incumbent is the exact minimum, first in walk order among equals
    kImproved,   // `best` beats it (a lower error, or an equal one earlier in walk order)
    kStopped,    // the budget, the callback or the unit limit stopped the proof
};

struct CertifyOptions {
    int32_t stride = 1;            // every stride-th position (the exhaustive's grid_stride)
    uint64_t unit_limit = 0;       // > 0: stop (kStopped, the run left running) once the
                                   // proof has bought this many units
    value rival_floor = value(0);  // > the incumbent's error: also bound its best rival
};

struct CertifyResult {
    Certificate outcome;
    // The least (error, walk order) the proof met: the incumbent when
    // certified; what beat it when improved (then itself the exact minimum:
    // the walk finished with it); the best so far when stopped.
    ExactPose best;
    value error;
    // Pre-processing units the proof bought (pixel comparisons and bound
    // blocks, charged to the run).
    uint64_t units;
    // When certified with rival_floor above the incumbent's error: the
    // rivals (poses more than 1 px from it, or whose footprint differs by
    // more than 1 px on a side) were bounded. rival_below_floor: one has an
    // error below the floor; then rival_error is the least such error,
    // exactly, and rival its pose; else every rival's error is at least the
    // floor (and rival_error is the floor).
    bool rival_checked;
    bool rival_below_floor;
    value rival_error;
    ExactPose rival;
};

// Whether any pose of the run's box (every footprint size between the
// scale limits, every stride-th position from the lower bounds) has a lower
// error than `incumbent`, or an equal one earlier in the exhaustive's walk
// order (size ascending, then y, then x). `incumbent` must be a pose of
// that walk and `error` its exact objective value (a pose outside the walk
// is taken as no incumbent: the proof then finds the minimum from scratch;
// the outcome is then kImproved). images is the registration's
// (run.problem().images), the scratch at least exhaustive_scratch_bytes()
// of the cover (exhaustive_cover() of the run's box; with less, still
// exact, but it evaluates every position the penalty does not exclude).
// Every pose that becomes the best is evaluated through the run (a budgeted
// evaluation, preferred on ties), so that the run's best is the answer; the
// bounds and the private SSDs are charged as pre-processing. A refused
// charge (the run's budgets, the callback) ends it with kStopped and the
// run's stop reason set.
CertifyResult certify(Run &run, const ImageProblem &images, Arena &scratch,
                      const ExactPose &incumbent, value error,
                      const CertifyOptions &options = CertifyOptions());

}  // namespace evoreg

#endif
