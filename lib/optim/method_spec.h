// A method in one place: its MethodSpec, the registry that finds it
// (method_spec(), optim/run.cpp, the one file that names the methods), and
// what the registry says of the build's set (method_set.h).
#ifndef EVOREG_METHOD_SPEC_H
#define EVOREG_METHOD_SPEC_H

#include <stddef.h>
#include <stdint.h>

#include "../../include/evoreg.h"
#include "method_set.h"
#include "optimiser.h"

namespace evoreg {

// The image sizes that a method's settings are checked and sized against.
struct ImageSizes {
    int32_t scene_w, scene_h, tmpl_w, tmpl_h;
    int32_t fw_max, fh_max;  // the footprint at s_max
    bool masked;             // a template mask that leaves some pixel out
};

// How a method uses the pyramid search: never, when cfg.preprocess asks
// for it, or always.
enum class PyramidUse : uint8_t { kNever, kWhenAsked, kAlways };

// One method in one place: its file defines its run function, the check of
// its own settings (EVOREG_OK or EVOREG_ERR_CONFIG), the scratch it takes
// from the arena besides the pre-processing's, and the defaults of its
// settings, side by side, and says all that the rest of the library asks
// of a method: no file but the registry (method_spec()) names one. Each
// reads only its own part of the config (and the budget, where the
// method's sizes follow it). The ranges of its numbers are the header's
// table (EVOREG_CONFIG_LIMITS), checked before `check`, which keeps what
// the table cannot say. The optional parts are functions, NULL when the
// method has none, so that what only one method needs is referenced by its
// spec alone and leaves a firmware without it (method_built()).
struct MethodSpec {
    Optimiser run;
    evoreg_status (*check)(const evoreg_config &cfg, const ImageSizes &sizes);
    size_t (*scratch_bytes)(const evoreg_config &cfg, const ImageSizes &sizes);
    void (*defaults)(evoreg_config *cfg, const ImageSizes &sizes);
    // The pre-processings it accepts, bit 1 << EVOREG_PREPROCESS_*; none
    // (0): it does not read cfg.preprocess, and any value is ignored.
    uint8_t preprocessings = 0;
    PyramidUse pyramid = PyramidUse::kNever;
    // Whether its workspace may shrink under cfg.workspace_limit, streaming
    // footprints and pyramid levels (workspace_plan.h); else it takes its
    // whole size or nothing.
    bool streams = false;
    // Whether it searches the angle too (a config with rotation for a
    // method without is refused).
    bool turns = false;
    // Whether, with rotation, it runs the pyramid (the auto method's turned
    // search and polish) whatever `pyramid` says: the exhaustive's
    // incumbent before its walk.
    bool pyramid_when_turned = false;
    // Whether it draws random numbers (run.rng()), so that the seed changes
    // its run: the library asks nothing of it, evoreg_method_info() tells.
    bool random = false;
    // After the pre-processing's starts: shrinks the run's box to the
    // region it searches around the best (NULL: the whole box).
    void (*near_starts)(Run &run, int32_t tmpl_w, int32_t tmpl_h) = nullptr;
    // Problem::value_scale for a registration's template, over the pixels
    // its mask counts (mask nullptr: all; NULL: 1).
    value (*value_scale)(const ImageView &tmpl, const ImageView *mask) = nullptr;
    // Whether its own run proved its answer the exact minimum (NULL: it
    // proves nothing, and cfg.certify asks the prover for the proof).
    bool (*certified)(const Run &run, const evoreg_config &cfg) = nullptr;
    // The prover (the exhaustive's walk): proves the run's best the exact
    // minimum of run.problem().images, or finds the minimum; its scratch
    // is scratch_bytes(). False if the proof stopped (the run's stop).
    bool (*prove)(Run &run, Arena &scratch) = nullptr;
    // The simplex's grid images: scene and template box-filtered by
    // `factor`, taken from the arena (NULL: no grid; then preprocessings
    // lacks EVOREG_PREPROCESS_GRID). False if they do not fit.
    bool (*grid_images)(Arena &arena, const ImageView &scene, const ImageView &tmpl,
                        int32_t factor, ImageView *scene_out, ImageView *tmpl_out) = nullptr;

    bool reads_preprocess() const { return preprocessings != 0; }
};

constexpr uint8_t preprocessing_bit(int32_t p) { return uint8_t(1u << p); }
// What the methods that read cfg.preprocess accept but the simplex: none,
// or the pyramid.
constexpr uint8_t kNoneOrPyramid =
    preprocessing_bit(EVOREG_PREPROCESS_NONE) | preprocessing_bit(EVOREG_PREPROCESS_PYRAMID);

extern const MethodSpec kExhaustiveSpec, kSimplexSpec, kAnnealingSpec, kGeneticSpec, kSwarmSpec,
    kAutoSpec;

// The method's spec, or NULL if the method is unknown or not in this
// build's set (any int is read safely).
const MethodSpec *method_spec(const evoreg_method &method);

// The optimiser of a method, or NULL if the method is unknown.
Optimiser optimiser_for(const evoreg_method &method);

// The spec of a built method that proves another's result (MethodSpec::
// prove), or NULL if the build has none.
const MethodSpec *prover_spec();

// The region the stochastic methods search around the pre-processing's
// best start (their MethodSpec::near_starts): +-max(3, short side / 8) px
// and scales within 8% (the angle within four of its units).
void narrow_near_best_start(Run &run, int32_t tmpl_w, int32_t tmpl_h);

}  // namespace evoreg

#endif
