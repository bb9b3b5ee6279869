// The pre-processing's last stage: the pyramid search (pyramid_search.h)
// has evaluated its candidates at full resolution, each within a pixel or
// two and a few footprint sizes of a minimum; the best few are polished by
// the descent of descent.h, through the run's budgeted evaluations, until
// no neighbour is better.
#include "../optim/descent.h"
#include "polish.h"

#include "../kernels/turned.h"
#include "../objective/turned_objective.h"

namespace evoreg {

namespace {

constexpr uint32_t kPolished = 3;
// The coupled moves' turns (coupled_turns()), in the rim's pixels
// (rim_turn()), and the fine moves' (fine_turns()): the sixteenths below
// the coupled moves' finest, a quarter.
constexpr real kCoupledTurns[6] = {real(0.5), real(-0.5), real(0.25), real(-0.25), real(1), real(-1)};
constexpr real kFineTurns[6] = {real(0.0625), real(-0.0625), real(0.125), real(-0.125), real(0.1875), real(-0.1875)};
// The fine moves' walk: a bound on it (each round gains; one beyond the
// first seldom does).
constexpr int kFineRounds = 4;
// A rival's walk: a copy of a repeated pattern aligns within a few steps;
// one that walks on is climbing a valley towards another match (as a
// footprint inside a silhouette grows to the whole), which a rival need not
// reach.
constexpr int kRivalSteps = 4;
// The best turned start's rounds: far more than a polish from the turned
// search takes (a few), a bound on a walk that would not end.
constexpr int kBestRounds = 64;

}  // namespace

void sort_starts(real *starts, value *values, uint32_t n) {
    for (uint32_t k = 1; k < n; ++k)
        for (uint32_t j = k; j > 0 && values[j] < values[j - 1]; --j) {
            for (int d = 0; d < kMaxDim; ++d) {
                const real t = starts[j * kMaxDim + d];
                starts[j * kMaxDim + d] = starts[(j - 1) * kMaxDim + d];
                starts[(j - 1) * kMaxDim + d] = t;
            }
            const value t = values[j];
            values[j] = values[j - 1];
            values[j - 1] = t;
        }
}

namespace {

// The angle a turn of a start moves it to, inside the run's range: round a
// full turn wrapped, else held at the range's end as Run::snap() holds it,
// so that a start keeps the angle its value was evaluated at and its next
// turns start from there (turned from an angle past the end, each was
// held back at the same end and the start could not return).
real turned_to(const Problem &p, real angle) {
    return angle_within(angle, p.lower[kAngle], p.upper[kAngle], real(360));
}

// descent_step() at angle a, one walk for every turned caller: each size's
// corners at once (Run::evaluate_around()) where the nine corners' sums
// have a kernel of their own; elsewhere (the firmware's targets) they
// would be nine passes anyway, and the walk stays as shallow on the stack
// as one pose at a time.
Step turned_step(Run &run, const ImageProblem &im, const int32_t bounds[4], const SizeWindow &w, real a,
                 int32_t *x, int32_t *y, real *s, value *fx) {
    if constexpr (kNineAtOnce) {
        const auto around = [&](int32_t cx, int32_t cy, real qs, uint32_t skip, value *v) {
            real q[kMaxDim] = {real_from_int(cx), real_from_int(cy), qs};
            q[kAngle] = a;
            return run.evaluate_around(q, skip, v);
        };
        return descent_step_around(im.tmpl.width, im.tmpl.height, bounds, w, x, y, s, fx, around);
    } else {
        const auto eval = [&](int32_t qx, int32_t qy, real qs, value *v) {
            real q[kMaxDim] = {real_from_int(qx), real_from_int(qy), qs};
            q[kAngle] = a;
            return run.evaluate(q, v);
        };
        return descent_step(im.tmpl.width, im.tmpl.height, bounds, w, x, y, s, fx, eval);
    }
}

// A turned start's cheap moves, each taken while it is better: the nearest
// poses an axis at a time (the corners a pixel away, the next size either
// way at the corner that keeps the centre, the angle by the turn that moves
// the rim a pixel), then that turn halved twice. *moved: one was better.
// False if the run stopped.
bool near_turns(Run &run, const ImageProblem &im, const int32_t bounds[4], const SizeWindow &w,
                int32_t *x, int32_t *y, real *scale, real *angle, value *fx, bool *moved) {
    const Footprint f = footprint_of(im.tmpl.width, im.tmpl.height, *scale);
    real unit = rim_turn(f);
    int32_t bx = *x, by = *y;
    real bs = *scale, ba = *angle;
    value bv = *fx;
    const auto outside = [&](int32_t qx, int32_t qy) {
        return qx < bounds[0] || qy < bounds[1] || qx > bounds[2] || qy > bounds[3];
    };
    const auto consider = [&](int32_t qx, int32_t qy, real qs, real qa) {
        if (outside(qx, qy)) return true;
        real q[kMaxDim] = {real_from_int(qx), real_from_int(qy), qs};
        q[kAngle] = qa;
        value v;
        if (!run.evaluate(q, &v)) return false;
        if (v < bv) bx = qx, by = qy, bs = qs, ba = qa, bv = v;
        return true;
    };
    // The eight corners, in rows: at once where they have a kernel
    // (turned_step()).
    if constexpr (kNineAtOnce) {
        uint32_t skip = 1u << 4;
        for (int32_t c = 0; c < 9; ++c)
            if (outside(*x + c % 3 - 1, *y + c / 3 - 1)) skip |= 1u << c;
        value corners[9];
        real centre[kMaxDim] = {real_from_int(*x), real_from_int(*y), *scale};
        centre[kAngle] = *angle;
        if (!run.evaluate_around(centre, skip, corners)) return false;
        for (int32_t c = 0; c < 9; ++c)
            if ((skip >> c & 1u) == 0 && corners[c] < bv) bx = *x + c % 3 - 1, by = *y + c / 3 - 1, bv = corners[c];
    } else {
        for (int32_t c = 0; c < 9; ++c)
            if (c != 4 && !consider(*x + c % 3 - 1, *y + c / 3 - 1, *scale, *angle)) return false;
    }
    for (int32_t side = -1; side <= 1; side += 2) {
        if (!w.valid[kSizeSteps + side]) continue;
        const real gs = w.scale[kSizeSteps + side];
        const Footprint g = footprint_of(im.tmpl.width, im.tmpl.height, gs);
        if (!consider(*x + ((f.w - g.w) >> 1), *y + ((f.h - g.h) >> 1), gs, *angle)) return false;
    }
    for (int halving = 0; halving < 3 && !(bv < *fx); ++halving, unit = unit * real(0.5))
        for (int sign = -1; sign <= 1; sign += 2)
            if (!consider(*x, *y, *scale, turned_to(run.problem(), sign < 0 ? *angle - unit : *angle + unit)))
                return false;
    *moved = bv < *fx;
    if (*moved) *x = bx, *y = by, *scale = bs, *angle = ba, *fx = bv;
    return true;
}

// Where the best turned start stays: the angle turned by each of `turns`
// rim pixels (rim_turn(); kCoupledTurns: a half, a quarter and the whole
// either way, the whole as near_turns() tries it alone), each with a step
// of the descent over positions and the nearest `sizes` sizes either way
// at that angle, the best taken if better than *fx.
// An axis at a time (near_turns()) and the descent at a fixed angle both
// stay where the size and the angle are off together: a footprint grown at
// the wrong angle moves its far ends off the pattern, one turned at the
// wrong size too. *moved: one was better. False if the run stopped.
// (Inlined in its two callers: the firmware's peak stack runs through the
// polish's.)
__attribute__((always_inline)) inline bool coupled_turns(Run &run, const ImageProblem &im, const int32_t bounds[4],
                                                         const real (&turns)[6], int32_t sizes, int32_t *x,
                                                         int32_t *y, real *scale, real *angle, value *fx,
                                                         bool *moved) {
    const real unit = rim_turn(footprint_of(im.tmpl.width, im.tmpl.height, *scale));
    int32_t bx = *x, by = *y;
    real bs = *scale, ba = *angle;
    value bv = *fx;
    for (const real turn : turns) {
        const real qa = turned_to(run.problem(), *angle + unit * turn);
        int32_t qx = *x, qy = *y;
        real qs = *scale;
        value qv;
        real q[kMaxDim] = {real_from_int(qx), real_from_int(qy), qs};
        q[kAngle] = qa;
        if (!run.evaluate(q, &qv)) return false;
        SizeWindow w;
        window_from_table(im.scales, im.scale_count, qs, &w);
        for (int32_t k = 0; k <= 2 * kSizeSteps; ++k)
            if (k - kSizeSteps > sizes || kSizeSteps - k > sizes) w.valid[k] = false;
        if (turned_step(run, im, bounds, w, qa, &qx, &qy, &qs, &qv) == Step::kStopped) return false;
        if (qv < bv) bx = qx, by = qy, bs = qs, ba = qa, bv = qv;
    }
    *moved = bv < *fx;
    if (*moved) *x = bx, *y = by, *scale = bs, *angle = ba, *fx = bv;
    return true;
}

// The run's images with their size table (nullptr without them: no polish
// then), and its box's corner bounds {x_min, y_min, x_max, y_max}.
const ImageProblem *polish_images(const Problem &p, int32_t bounds[4]) {
    if (p.images == nullptr || p.images->scales == nullptr || p.images->scale_count == 0) return nullptr;
    bounds[0] = real_round(p.lower[0]), bounds[1] = real_round(p.lower[1]);
    bounds[2] = real_round(p.upper[0]), bounds[3] = real_round(p.upper[1]);
    return p.images;
}

}  // namespace

bool fine_turns(Run &run, real *start, value *fx) {
    const Problem &p = run.problem();
    int32_t bounds[4];
    const ImageProblem *im = polish_images(p, bounds);
    if (!kRotationBuilt || p.dim <= kAngle || im == nullptr) return true;
    int32_t x = real_round(start[0]), y = real_round(start[1]);
    real scale = start[2], angle = start[kAngle];
    bool moved = true;
    for (int round = 0; round < kFineRounds && moved; ++round)
        if (!coupled_turns(run, *im, bounds, kFineTurns, kShiftedSteps, &x, &y, &scale, &angle, fx, &moved))
            return false;
    start[0] = real_from_int(x), start[1] = real_from_int(y), start[2] = scale, start[kAngle] = angle;
    return true;
}

bool polish_starts(Run &run, real *starts, value *values, uint32_t start_count, bool coupled,
                   bool *best_stays) {
    const Problem &p = run.problem();
    int32_t bounds[4];
    const ImageProblem *images = polish_images(p, bounds);
    if (images == nullptr) return true;
    const ImageProblem &im = *images;
    const bool turned = kRotationBuilt && p.dim > kAngle;
    const uint32_t n = start_count < kPolished ? start_count : kPolished;
    bool first_stays = false;
    for (uint32_t k = 0; k < n; ++k) {
        real *start = starts + k * kMaxDim;
        int32_t x = real_round(start[0]), y = real_round(start[1]);
        real scale = start[2], angle = turned ? start[kAngle] : real(0);
        value fx = values[k];
        const auto eval = [&](int32_t qx, int32_t qy, real qs, value *v) {
            real q[kMaxDim] = {real_from_int(qx), real_from_int(qy), qs};
            q[kAngle] = angle;
            return run.evaluate(q, v);
        };
        bool coupled_tried = !coupled;  // coupled_turns() stayed (or not asked)
        // A first start the last polish left where it stays: its cheap moves
        // and its descent would evaluate the same poses and stay again.
        bool stays = turned && k == 0 && best_stays != nullptr && *best_stays;
        // The best start walks until it stays (a turned one at most
        // kBestRounds); the others, which serve the verdict as rivals, a
        // few steps.
        for (int step = 0; k == 0 ? (!turned || step < kBestRounds) : step < kRivalSteps; ++step) {
            // An unturned rival that walks into the best start's match
            // serves nothing more: it stops there.
            if (!turned && k > 0 &&
                same_match(footprint_of(im.tmpl.width, im.tmpl.height, scale), x, y,
                           footprint_of(im.tmpl.width, im.tmpl.height, starts[2]),
                           real_round(starts[0]), real_round(starts[1])))
                break;
            if (!stays) {
                SizeWindow w;
                window_from_table(im.scales, im.scale_count, scale, &w);
                // A turned start's cheap moves first; only where none is
                // better, a step of the descent over positions and sizes (a
                // hundred or so evaluations).
                if (turned) {
                    bool moved = false;
                    if (!near_turns(run, im, bounds, w, &x, &y, &scale, &angle, &fx, &moved)) return false;
                    if (moved) continue;
                }
                // The best start walks wide steps; the others narrow ones.
                if (k > 0) w.shifted = kShiftedSteps;
                const Step st = turned ? turned_step(run, im, bounds, w, angle, &x, &y, &scale, &fx)
                                       : descent_step(im.tmpl.width, im.tmpl.height, bounds, w, &x, &y, &scale, &fx, eval);
                if (st == Step::kStopped) return false;
                if (st != Step::kStayed) continue;
            }
            // It stays: the coupled moves once, walking on if they gain.
            bool moved = false;
            if (turned && k == 0 && !coupled_tried &&
                !coupled_turns(run, im, bounds, kCoupledTurns, kSizeSteps, &x, &y, &scale, &angle, &fx, &moved))
                return false;
            coupled_tried = !moved;
            if (!moved) {
                stays = turned;  // (only a turned polish is asked)
                break;
            }
            stays = false;
        }
        if (k == 0) first_stays = stays;
        start[0] = real_from_int(x);
        start[1] = real_from_int(y);
        start[2] = scale;
        if (turned) start[kAngle] = angle;
        values[k] = fx;
    }
    // The first start stays first unless another now errs less.
    if (best_stays != nullptr) {
        for (uint32_t k = 1; k < n && first_stays; ++k) first_stays = !(values[k] < values[0]);
        *best_stays = first_stays;
    }
    sort_starts(starts, values, n);
    return true;
}

}  // namespace evoreg
