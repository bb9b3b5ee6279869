// The exact exhaustive with rotation (issue 20): a walk over every
// footprint size between the scale limits, every angle of a grid over the
// angle range, and every stride-th position of the bounds, that returns
// the least (error, walk index) of those poses, or proves the run's best
// no worse.
//
// The angle grid of a footprint f, in Q16.16 degrees (integers, the same in
// both builds): step = max(1, floor(3754936 / diagonal_of(f))), 180 / pi *
// 65536 over the diagonal, the turn that moves the rim (at most half the
// diagonal from the centre) at most half a pixel; angles lo + k step while
// <= hi, and hi itself if not hit, lo and hi the range's ends (the least
// and greatest Q16.16 angles inside it). A full turn (hi - lo = 360
// degrees) leaves hi out: it is lo's turn. The proof is of this grid, not
// of the continuous angle.
//
// Walk order: size ascending, angle ascending, y, x; ties go to the least
// walk index. Each pose's error is turned_error()'s (what the
// registration's evaluation gives, bit for bit). A pose the run's best
// (off the grid, or not) beats, or ties while coming after it in walk
// order, is skipped where a lower bound shows it; every other pose is
// evaluated, and each new best through the run (Run::evaluate_preferred()),
// so that the run's best is the answer: the grid's least, unless the run
// already held a pose off the grid with a strictly lower error.
//
// The bound (the SSD objective without a mask; the zero-mean objective and
// a template mask have none, and every pose is evaluated): per size and
// angle the turned footprint is made once; its box is tiled by square
// blocks at up to three levels (sides c, c/2, c/4, at least 2), keeping
// the blocks whose every pixel lies in the footprint, their template sums
// exact. At a position, over the blocks wholly inside the scene, sum_B
// (A_B - T_B)^2 / |B| <= SSD (Cauchy-Schwarz; A_B from the scene's
// integral image), floored, is an integer lower bound of the SSD; the
// error is non-decreasing in the SSD for the pose's own n_in, n_out (exact
// from the spans), so the bound's error, in the build's own arithmetic,
// never passes the error evaluate() computes.
//
// Before the bound, the penalty, a map and two gates (exact too): from the
// turned footprint's spans alone (no pixels), a pose whose rows or columns
// inside the scene leave out more pixels than the best's error allows for
// the penalty alone is skipped (an angle with none left is not made, and
// one whose box is wider or taller than the scene by more lines than each
// end may lose is skipped before its spans, from those lines'); a pose
// partly outside takes the least of its rows' and columns' pixels inside
// as n_in (its SSD's ratio only falls and its penalty only rises from the
// true counts); a pose wholly inside first meets two blocks each alone,
// the first level's first block and the footprint's centred square
// (|A - T| at least the least integer whose square reaches the pruned SSD
// times the block's area skips it); and before those, for each group of
// 16 angles, a map of the positions whose box is inside the scene at all
// of them: the scene's sum over the square about the footprint's centre
// (the same scene pixels at each angle) at least that reach (for the
// group's most pixels) from every angle's template sum skips the position
// at all 16. Blocks are laid from the spans and each one's template sum
// read from its own samples when first needed (turned_block_sum(), the
// made pixels bit for bit); the footprint itself is made only for an exact
// evaluation.
//
// Cost, charged to the run as pre-processing before the work (a meter of
// kMeterChunk units): the integral image, its area; the lines read to
// skip an angle before its spans, one each; each footprint's spans and
// counts, its box's sides; its blocks' places, a unit a row a level and a
// unit a block; a block's or a gate's template sum, its pixels; a
// group's map, its angles' rows and squares' pixels and its positions;
// a level's bound at a pose, a unit a block; a footprint made, its box;
// an exact evaluation, its footprint's pixels (and one pre-processing
// evaluation). A refused charge ends the walk with the run's stop reason.
#ifndef EVOREG_TURNED_PROOF_H
#define EVOREG_TURNED_PROOF_H

#include <stddef.h>
#include <stdint.h>

#include "../common/numeric.h"
#include "../common/workspace.h"
#include "../optim/optimiser.h"

namespace evoreg {

// The angle grid of one footprint size over [lo, hi] (Q16.16 degrees).
struct AngleGrid {
    int32_t lo, hi, step;
    uint32_t count;
    int32_t at(uint32_t k) const {
        const int64_t a = int64_t(lo) + int64_t(k) * step;
        return a > hi ? hi : int32_t(a);
    }
};
AngleGrid angle_grid(int32_t lo, int32_t hi, Footprint f);
// The range's ends as Q16.16 angles inside it (the run's box snaps no
// angle of the grid).
void angle_range_q16(real lower, real upper, int32_t *lo, int32_t *hi);

// The scratch the walk takes (EVOREG_EXHAUSTIVE_TURNED_BYTES): the whole
// scene's integral image ((scene_w + 1)(scene_h + 1) uint32_t), one turned
// footprint of the largest size (turned_room_bytes()), its blocks (16
// bytes each, fewer than a third of the largest box's pixels) and its
// geometry before it is made (spans, row and column counts: fw + fh + 5
// lines of 8, 4 and 4 bytes) and a byte a scene pixel (the map of what a
// group of angles keeps; without it the same poses, more slowly), each
// part rounded up to 16 bytes.
size_t turned_proof_bytes(int32_t scene_w, int32_t scene_h, int32_t fw_max, int32_t fh_max);

// What the walk did.
struct TurnedProofCount {
    uint64_t poses;      // poses walked
    uint64_t pruned;     // skipped by a bound (the blocks' or the penalty's)
    uint64_t evaluated;  // evaluated exactly
    uint64_t unmade;     // sizes' angles whose every pose the penalty skipped, the footprint not made
};

// Walks run.problem()'s box (x, y, s, angle; images = its ImageProblem)
// from the run's best (if any) as the incumbent. True if the walk
// completed: the run's best is then no worse than any pose of the grid
// (and the first in walk order among equal errors if it is one). False if
// the run stopped (its stop reason set) or the scratch is short of
// turned_proof_bytes() for the footprint room (then nothing was walked).
bool prove_turned(Run &run, const ImageProblem &images, Arena &scratch, int32_t stride,
                  TurnedProofCount *count = nullptr);

}  // namespace evoreg

#endif
