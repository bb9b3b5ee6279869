// The registration as an optimisation problem: the objective over the
// caller's images, the footprint cache carved from the workspace, the
// Problem (x, y discrete; s continuous) that the optimisers minimise, and
// for the simplex its coarse twin over box-filtered images.
#ifndef EVOREG_REGISTRATION_H
#define EVOREG_REGISTRATION_H

#include "../../include/evoreg.h"
#include "../optim/descent.h"
#include "../objective/footprint_cache.h"
#include "../objective/objective.h"
#include "../objective/turned_objective.h"
#include "../optim/method_spec.h"
#include "../methods/pyramid_search.h"
#include "../methods/turned_search.h"
#include "validate.h"
#include "../objective/verdict.h"

namespace evoreg {

// A match's pose: its footprint, as the suppression compares it, and its
// scale, where the run that judges it polishes it again.
struct Placed {
    int32_t x, y;
    Footprint f;
    real s;
};

class Registration {
public:
    // A registration placed at the workspace's start (EVOREG_STATE_BYTES:
    // its state is the caller's memory, not the stack), the rest carved:
    // the cache, and for a registration (`for_run`) the method's coarse
    // images and scratch. EVOREG_ERR_OVERLAP if the workspace overlaps an
    // image, EVOREG_ERR_WORKSPACE if it is smaller than
    // evoreg_workspace_size() says; then nothing is written. Inputs have
    // passed check_image() and check_config() (geometry: its Geometry).
    static evoreg_status place(const evoreg_image &scene, const evoreg_image &tmpl,
                               const evoreg_config &cfg, const Geometry &geometry,
                               void *workspace, size_t workspace_size, bool for_run,
                               Registration **out);

    // The objective at a pose with s inside the config's scale limits (and
    // with rotation the angle, Q16.16 degrees, inside its range; 0: the
    // unturned footprint).
    Evaluation evaluate(int32_t x, int32_t y, real s, int32_t angle = 0);

    // Runs the configured method and fills *result; EVOREG_ERR_INTERNAL
    // (nothing written) if the method's invariants failed.
    evoreg_status run(evoreg_result *result);
    // run() into results[0], then the further matches of
    // evoreg_register_all() (registration_instances.cpp); *count set.
    evoreg_status run_all(evoreg_result *results, uint32_t capacity, uint32_t *count);

private:
    Registration(const evoreg_image &scene, const evoreg_image &tmpl, const evoreg_config &cfg,
                 const Arena &arena);
    evoreg_status carve(const Geometry &geometry, bool for_run);
    static value problem_f(void *ctx, const real *x);
    static value coarse_f(void *ctx, const real *x);
    static bool problem_equivalent(void *ctx, const real *a, const real *b);
    static uint64_t problem_cost(void *ctx, const real *x);
    static bool problem_around(void *ctx, const real *x, value *out);
    static uint64_t coarse_cost(void *ctx, const real *x);
    static const uint8_t *resampled(void *ctx, int32_t fw, int32_t fh);
    static bool progress(void *ctx, uint32_t used, value best_f, const real *best_x);
    // A run's allowance for work outside evaluations and its callback, as
    // run() sets them (run_all()'s search for every instance has the same).
    void budget_run(Run &run);
    evoreg_pose pose_of(const real *x) const;
    // A point's angle, Q16.16 degrees (0 without rotation).
    int32_t angle_of(const real *x) const;
    // x's angle as the API gives it (the result's, the progress's), in
    // degrees; 0 without rotation or with x nullptr.
    evoreg_real api_angle_of(const real *x) const;
    // The result's angle (x's) and footprint centre (its pose and size).
    void set_turn(const real *x, evoreg_result *r) const;
    // r into the caller's result, as far as the caller's header has it
    // (result_bytes()).
    void write_result(const evoreg_result &r, evoreg_result *out) const;
    size_t result_bytes() const;
    // The pyramid search, its candidates evaluated and handed to the method
    // as starts (and, for a method with MethodSpec::near_starts, as the
    // region to search).
    void preprocess(Run &run);
    // With rotation: the turned search's candidates in place of the
    // pyramid's, polished over the angle too.
    void preprocess_turned(Run &run);
    // Whether the angle range lies within kSmallTurn degrees of 0: then the
    // unturned pyramid search finds the places and each is turned.
    bool small_turns() const;
    // The size table's scale of s's footprint (s if the table has none).
    real table_scale(real s) const;
    // Starts from the unturned pyramid (each at its best angle), or from the
    // turned search, added to starts_; false if the run stopped.
    bool unturned_starts(Run &run);
    // The next start's place: corner and the size table's scale.
    real *start_at(int32_t x, int32_t y, int32_t size);
    bool turned_starts(Run &run);
    // The starts sorted and polished over the angle too, then a simplex
    // from the best; false if the run stopped. *best_stays: whether the best
    // start as left stays under the polish's moves (polish_starts()).
    bool polish_turned(Run &run, bool coupled, bool *best_stays);
    // polish_starts() on the first count starts, the turned room lent the
    // turned search's scratch meanwhile; best_stays as polish_starts()'.
    bool polish_lent(Run &run, uint32_t count, bool coupled, bool *best_stays);
    // walk() with the turned search's scratch lent to the room for more
    // turned templates (TurnedRoom::lend()): its result.
    template <class Walk>
    bool with_lent_room(const Walk &walk);
    // Whether the best start scores as reliable and clear of the best start
    // well separated from it (the verdict's score and rival rules).
    bool clear_best();
    static constexpr double kSmallTurn = 15.0;
    void verdict(Run &run, evoreg_result *r);
    bool verdict_begins(const Run &run, evoreg_result *r) const;
    // With rotation (registration_verdict.cpp).
    void verdict_turned(Run &run, evoreg_result *r);
    // match_score() of a footprint turned by angle (Q16.16 degrees).
    real turned_score(int32_t x, int32_t y, Footprint f, int32_t angle);
    // A further match's verdict: its rival well separated from the
    // `before` matches too.
    void verdict_among(Run &run, evoreg_result *r, const Placed *before, uint32_t count);
    template <bool kAmong>
    void judge(Run &run, evoreg_result *r, const Placed *before, uint32_t count);
    // A further match: candidate i polished in `run`, and grown into the
    // instance it lies inside (rescan()), its pose in *r; with `known`, that
    // pose polished in place of the rescan (registration_instances.cpp).
    bool polish_candidate(Run &run, const Candidate &c, const real *known, evoreg_result *r);
    // The best footprint up to twice a polished candidate's sides that
    // contains it, scanned at full resolution: its pose in out, its error
    // in *out_v (value_worst(): none).
    bool rescan(Run &run, const real *x, real *out, value *out_v);
    bool settled(Run &run, const evoreg_result &r);
    // The rival a verdict's scan finds, and the descent that settles each
    // (kTurned: at the result's size and angle; registration_verdict.cpp).
    template <bool kTurned>
    real scanned_rival(Run &run, const evoreg_result &r, const RivalScan &scan, value *error);
    template <bool kTurned>
    bool descended_rival(Run &run, const evoreg_result &r, const RivalScan &scan, int32_t steps,
                         int32_t *x, int32_t *y, value *fx);
    bool extra_error(Run &run, int32_t x, int32_t y, real s, value *error);
    // match_score() of a fw x fh footprint at (x, y).
    real score_at(int32_t x, int32_t y, int32_t fw, int32_t fh);
    template <typename Eval>
    bool rises_beyond(int32_t x, int32_t y, Footprint f, value error, const int32_t bounds[4],
                      const SizeWindow &w, const Eval &eval);
    static constexpr int kSettleSteps = 8;

    ImageView scene_;
    ImageView tmpl_;
    // The template's mask (pixels nullptr: none, or one that counts every
    // pixel, which runs as none); before the terms, which read it.
    ImageView mask_;
    ImageView coarse_mask_;  // the simplex grid's, when both are used
    Arena arena_;
    FootprintCache cache_;
    ColumnTaps taps_;  // of footprints streamed a row at a time
    bool streams_ = false;  // under a workspace limit (workspace_plan.h)
    size_t full_area_ = 0;  // the footprint at s_max
    EvaluationMemo memo_;  // once the search has run: the polish's, the method's, the verdict's
    ErrorTerms terms_;     // the objective's: before the objectives, which copy them
    Objective objective_;
    Objective coarse_objective_;
    int32_t coarse_factor_ = 1;
    int32_t coarse_tmpl_w_ = 1, coarse_tmpl_h_ = 1;
    Problem problem_;
    Problem coarse_problem_;
    ImageProblem images_;
    const ImageView *mask() const { return kMaskBuilt && mask_.pixels != nullptr ? &mask_ : nullptr; }
    // A turned footprint's pixels and mask (with rotation: turns()). It and
    // the turned search are constructed in a build with rotation alone
    // (variant members: a build without never uses them, and their initial
    // values would be all the constructor's code of them).
    union {
        TurnedRoom turned_;
    };
    bool turns_ = false;
    // Whether this run turns its footprint: a constant false in a build
    // without rotation, so that none of its code is linked.
    bool turning() const { return kRotationBuilt && turns_; }
    PyramidSearch pyramid_;
    union {
        TurnedSearch turned_search_;
    };
    bool use_pyramid_ = false;
    // The first start_count_ are set: the constructor need not clear them.
    real starts_[EVOREG_MAX_CANDIDATES * kMaxDim];
    value start_values_[EVOREG_MAX_CANDIDATES];
    uint32_t start_count_ = 0;
    // A copy: the caller's config may change during the run (the callback
    // may do anything), the run reads this one. Last: the constructor's
    // stores to the members above reach them with shorter offsets (M0).
    const evoreg_config cfg_;
};

// Inlined in run(), so that its code is what it was before run_all() took
// the same settings for its search for every instance.
__attribute__((always_inline)) inline void Registration::budget_run(Run &run) {
    // With a pixel budget the evaluation budget bounds the work outside
    // evaluations too: 2^24 comparisons (a few milliseconds, enough for
    // the pyramid on a 256^2 scene) and two scene-sized passes per budgeted
    // evaluation (the paper's grid takes 1.1 per). Without one, as in the
    // paper, it counts evaluations only.
    if (cfg_.pixel_budget != 0)
        run.set_coarse_allowance((uint64_t(1) << 24) + uint64_t(cfg_.budget) * 2u *
                                                           uint64_t(scene_.width) *
                                                           uint64_t(scene_.height));
    if (cfg_.progress != nullptr) run.set_progress(progress, this);
}

}  // namespace evoreg

#endif
