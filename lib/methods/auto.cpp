// The auto method: the registration's pre-processing (the pyramid search,
// pyramid_search.h, then the polish, polish.cpp) has done all its work.
#include "../optim/method_spec.h"

namespace evoreg {

static evoreg_status automatic(Run &run, const MethodSettings &, Arena &) {
    // The pre-processing has found and polished the candidates: what is
    // left of the budget is not needed.
    run.finish(EVOREG_STOP_CONVERGED);
    return EVOREG_OK;
}

namespace {

evoreg_status check_auto(const evoreg_config &, const ImageSizes &) { return EVOREG_OK; }
size_t auto_scratch(const evoreg_config &, const ImageSizes &) { return 0; }
void auto_defaults(evoreg_config *, const ImageSizes &) {}

}  // namespace

// auto has no settings of its own: the pyramid's are the pre-processing's.
// It ignores cfg.preprocess: it always runs the pyramid search.
const MethodSpec kAutoSpec = {
    .run = automatic,
    .check = check_auto,
    .scratch_bytes = auto_scratch,
    .defaults = auto_defaults,
    .pyramid = PyramidUse::kAlways,
    .streams = true,
    .turns = true,
};

}  // namespace evoreg
