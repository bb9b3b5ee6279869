// The extern "C" entry points: validate, then hand over to the C++ core.
// Outputs are written only on EVOREG_OK.
#include "../../include/evoreg.h"
#include "../common/numeric.h"
#include "../optim/method_spec.h"
#include "../methods/swarm.h"
#include "../registration/registration.h"
#include "../kernels/resample.h"
#include "../registration/validate.h"

using namespace evoreg;

namespace {

// Copies the caller's config into *c, checking its size, both images and
// then the copy, in that order.
evoreg_status check_inputs(const evoreg_image *scene, const evoreg_image *tmpl,
                           const evoreg_config *cfg, evoreg_config *c, Geometry *g) {
    evoreg_status st = copy_config(cfg, scene, tmpl, c);
    if (st == EVOREG_OK)
        st = check_config(c, scene->width, scene->height, tmpl->width, tmpl->height, g);
    return st;
}

// A registration's inputs checked and its state placed in the workspace,
// for a run. The config is read once: the callback may change the
// caller's, or free it.
evoreg_status placed(const evoreg_image *scene, const evoreg_image *tmpl, const evoreg_config *cfg,
                     void *workspace, size_t workspace_size, Registration **reg) {
    evoreg_config c;
    Geometry g;
    const evoreg_status st = check_inputs(scene, tmpl, cfg, &c, &g);
    if (st != EVOREG_OK) return st;
    return Registration::place(*scene, *tmpl, c, g, workspace, workspace_size, true, reg);
}

}  // namespace

namespace evoreg {

// evoreg_config_init()'s defaults, in one place: also what copy_config()
// gives the fields past an older caller's config (validate.h).
bool config_defaults(int32_t scene_w, int32_t scene_h, int32_t tmpl_w, int32_t tmpl_h,
                     evoreg_config *cfg) {
    // Zeroed first: the settings of methods outside the build's set
    // (EVOREG_METHODS) stay 0.
    evoreg_config c = {};
    c.size = sizeof(evoreg_config);
    c.method = default_method();
    const int32_t short_side = tmpl_w < tmpl_h ? tmpl_w : tmpl_h;
    const real s_min = short_side <= 8 ? real(1) : real(8) / real_from_int(short_side);
    const real sx = real_from_int(scene_w) / real_from_int(tmpl_w);
    const real sy = real_from_int(scene_h) / real_from_int(tmpl_h);
    const real s_max = sx < sy ? sx : sy;
    const Footprint smallest = footprint_of(tmpl_w, tmpl_h, s_min);
    const bool fits = !(s_max < s_min || smallest.w > scene_w || smallest.h > scene_h);
    c.s_min = real_to_api(s_min);
    c.s_max = real_to_api(s_max);
    c.x_min = 0;
    c.x_max = scene_w - smallest.w;
    c.y_min = 0;
    c.y_max = scene_h - smallest.h;
    c.penalty = real_to_api(real(1000));
    c.budget = 0;  // the library's: evoreg_budget()
    c.seed = 1;
    c.cache_slots = 4;
    // Each built method's own settings, from its file, in method order;
    // through method_spec(), the one place that names the methods.
    const Footprint largest = footprint_of(tmpl_w, tmpl_h, s_max);
    const ImageSizes sizes = {scene_w, scene_h, tmpl_w, tmpl_h, largest.w, largest.h, false};
    for (int32_t m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
        const MethodSpec *spec = method_spec(static_cast<evoreg_method>(m));
        if (spec != nullptr) spec->defaults(&c, sizes);
    }

    c.progress = nullptr;
    c.progress_user = nullptr;
    c.preprocess = EVOREG_PREPROCESS_PYRAMID;
    c.pyramid.min_side = 6;
    c.pyramid.candidates = 4;
    c.pixel_budget = uint64_t(4096) * uint64_t(scene_w) * uint64_t(scene_h);
    c.objective = default_objective();
    c.min_score = real_to_api(real(0));
    c.mask = evoreg_image{nullptr, 0, 0, 0};
    c.angle_min = c.angle_max = real_to_api(real(0));
    *cfg = c;
    return fits;
}

// evoreg_evaluate() and evoreg_evaluate_turned(): the pose (the angle in
// degrees, 0 for an unturned one) checked against the config's limits.
evoreg_status evaluate_pose(const evoreg_image *scene, const evoreg_image *tmpl,
                            const evoreg_config *cfg, const evoreg_turned_pose &pose,
                            void *workspace, size_t workspace_size, evoreg_evaluation *out) {
    if (out == nullptr) return EVOREG_ERR_NULL;
    evoreg_config c;
    Geometry g;
    evoreg_status st = check_inputs(scene, tmpl, cfg, &c, &g);
    if (st != EVOREG_OK) return st;
    const real s = real_from_api(pose.s), a = real_from_api(pose.angle);
    if (!real_is_finite(s) || s < real_from_api(c.s_min) || s > real_from_api(c.s_max) ||
        !position_ok(pose.x, pose.y))
        return EVOREG_ERR_POSE;
    // 0 (the unturned footprint, whatever the range), else within the
    // config's range (in a build without rotation, none).
    if (!real_is_finite(a) ||
        (a != real(0) && (!kRotationBuilt || a < real_from_api(c.angle_min) || a > real_from_api(c.angle_max))))
        return EVOREG_ERR_POSE;
    Registration *reg = nullptr;
    st = Registration::place(*scene, *tmpl, c, g, workspace, workspace_size, false, &reg);
    if (st != EVOREG_OK) return st;
    const Evaluation e = reg->evaluate(pose.x, pose.y, s, angle_q16(a));
    out->error = value_to_api(e.error);
    out->fw = e.fw;
    out->fh = e.fh;
    out->n_in = e.n_in;
    out->n_out = e.n_out;
    return EVOREG_OK;
}


}  // namespace evoreg

extern "C" {

int evoreg_version(void) { return EVOREG_VERSION_NUMBER; }

// Enum arguments are read as ints (validate.h): a caller may pass any. One
// case of the header's X(name, number, text) lists, for each of them.
#define EVOREG_TEXT_CASE_(name, number, text) \
    case name: {                              \
        static constexpr char s[] = text;    \
        return s;                             \
    }

const char *evoreg_status_string(evoreg_status status) {
    switch (enum_value(status)) {
        EVOREG_STATUS_LIST(EVOREG_TEXT_CASE_)
    default: return "unknown status";
    }
}

const char *evoreg_method_name(evoreg_method method) {
    switch (enum_value(method)) {
        EVOREG_METHOD_LIST(EVOREG_TEXT_CASE_)
    default: return nullptr;
    }
}

const char *evoreg_objective_name(evoreg_objective objective) {
    switch (enum_value(objective)) {
        EVOREG_OBJECTIVE_LIST(EVOREG_TEXT_CASE_)
    default: return nullptr;
    }
}

const char *evoreg_stop_string(evoreg_stop stop) {
    switch (enum_value(stop)) {
        EVOREG_STOP_LIST(EVOREG_TEXT_CASE_)
    default: return "unknown stop reason";
    }
}
#undef EVOREG_TEXT_CASE_

evoreg_status evoreg_footprint(int32_t tmpl_w, int32_t tmpl_h, evoreg_real s, int32_t *fw,
                               int32_t *fh) {
    if (fw == nullptr || fh == nullptr) return EVOREG_ERR_NULL;
    const evoreg_status st = check_dimensions(tmpl_w, tmpl_h);
    if (st != EVOREG_OK) return st;
    const real sr = real_from_api(s);
    if (!real_is_finite(sr) || !(sr > real(0))) return EVOREG_ERR_POSE;
    const Footprint f = footprint_of(tmpl_w, tmpl_h, sr);
    if (f.w > EVOREG_MAX_DIMENSION || f.h > EVOREG_MAX_DIMENSION) return EVOREG_ERR_TOO_LARGE;
    *fw = f.w;
    *fh = f.h;
    return EVOREG_OK;
}

evoreg_status evoreg_distance(int32_t tmpl_w, int32_t tmpl_h, evoreg_pose a, evoreg_pose b,
                              evoreg_real *distance) {
    if (distance == nullptr) return EVOREG_ERR_NULL;
    int32_t aw, ah, bw, bh;
    evoreg_status st = evoreg_footprint(tmpl_w, tmpl_h, a.s, &aw, &ah);
    if (st == EVOREG_OK) st = evoreg_footprint(tmpl_w, tmpl_h, b.s, &bw, &bh);
    if (st != EVOREG_OK) return st;
    if (!position_ok(a.x, a.y) || !position_ok(b.x, b.y)) return EVOREG_ERR_POSE;
    // Twice the centre, 2x + fw, is an integer: the halves stay exact.
    const real dx = real_half_of((2 * int64_t(a.x) + aw) - (2 * int64_t(b.x) + bw));
    const real dy = real_half_of((2 * int64_t(a.y) + ah) - (2 * int64_t(b.y) + bh));
    const real ds = real_from_api(a.s) - real_from_api(b.s);
    *distance = real_to_api(real_hypot3(dx, dy, ds));
    return EVOREG_OK;
}

evoreg_status evoreg_resample(const evoreg_image *src, uint8_t *dst, int32_t dst_w,
                              int32_t dst_h, size_t dst_stride) {
    evoreg_status st = check_image(src);
    if (st != EVOREG_OK) return st;
    if (dst == nullptr) return EVOREG_ERR_NULL;
    const evoreg_image out = {dst, dst_w, dst_h, dst_stride};
    st = check_image(&out);
    if (st != EVOREG_OK) return st;
    const ImageView from{src->pixels, src->width, src->height, src->stride};
    if (bytes_overlap(dst, ImageView{dst, dst_w, dst_h, dst_stride}.span(), from.pixels, from.span()))
        return EVOREG_ERR_OVERLAP;
    resample(from, dst, dst_w, dst_h, dst_stride);
    return EVOREG_OK;
}

evoreg_status evoreg_config_init(evoreg_config *cfg, int32_t scene_w, int32_t scene_h,
                                 int32_t tmpl_w, int32_t tmpl_h) {
    if (cfg == nullptr) return EVOREG_ERR_NULL;
    evoreg_status st = check_dimensions(scene_w, scene_h);
    if (st == EVOREG_OK) st = check_dimensions(tmpl_w, tmpl_h);
    if (st != EVOREG_OK) return st;
    evoreg_config c;
    if (!config_defaults(scene_w, scene_h, tmpl_w, tmpl_h, &c)) return EVOREG_ERR_NO_FIT;
    *cfg = c;
    return EVOREG_OK;
}

uint32_t evoreg_budget(const evoreg_config *cfg) {
    // The caller's bytes over zeros: a config from a header without the
    // angle range has none.
    uint32_t size;
    if (config_size(cfg, &size) != EVOREG_OK) return 0;
    evoreg_config c = {};
    __builtin_memcpy(&c, cfg, size);
    return budget_of(c);
}

evoreg_status evoreg_swarm_set_preset(evoreg_swarm_config *swarm, evoreg_swarm_preset preset) {
    if (swarm == nullptr) return EVOREG_ERR_NULL;
    return swarm_apply_preset(swarm, preset) ? EVOREG_OK : EVOREG_ERR_CONFIG;
}

evoreg_status evoreg_workspace_size(const evoreg_config *cfg, int32_t scene_w, int32_t scene_h,
                                    int32_t tmpl_w, int32_t tmpl_h, size_t *size) {
    if (size == nullptr) return EVOREG_ERR_NULL;
    evoreg_config c;
    evoreg_status st = copy_config(cfg, scene_w, scene_h, tmpl_w, tmpl_h, &c);
    Geometry g;
    if (st == EVOREG_OK) st = check_config(&c, scene_w, scene_h, tmpl_w, tmpl_h, &g);
    if (st != EVOREG_OK) return st;
    *size = g.workspace_bytes;
    return EVOREG_OK;
}


evoreg_status evoreg_evaluate(const evoreg_image *scene, const evoreg_image *tmpl,
                              const evoreg_config *cfg, evoreg_pose pose, void *workspace,
                              size_t workspace_size, evoreg_evaluation *out) {
    const evoreg_turned_pose p = {pose.x, pose.y, pose.s, real_to_api(real(0))};
    return evoreg::evaluate_pose(scene, tmpl, cfg, p, workspace, workspace_size, out);
}

evoreg_status evoreg_evaluate_turned(const evoreg_image *scene, const evoreg_image *tmpl,
                                     const evoreg_config *cfg, evoreg_turned_pose pose,
                                     void *workspace, size_t workspace_size,
                                     evoreg_evaluation *out) {
    return evoreg::evaluate_pose(scene, tmpl, cfg, pose, workspace, workspace_size, out);
}

// From the method's spec (the registry that validation and runs follow),
// written whole into a local first so that nothing is written on an error.
evoreg_status evoreg_method_info(evoreg_method method, evoreg_method_traits *traits) {
    if (traits == nullptr) return EVOREG_ERR_NULL;
    uint32_t size;
    __builtin_memcpy(&size, &traits->size, sizeof size);
    if (size < EVOREG_METHOD_TRAITS_SIZE_MIN || size > sizeof(evoreg_method_traits))
        return EVOREG_ERR_CONFIG_SIZE;
    const MethodSpec *spec = method_spec(method);
    if (spec == nullptr) return EVOREG_ERR_METHOD;
    static_assert(uint32_t(PyramidUse::kNever) == EVOREG_PYRAMID_NEVER &&
                  uint32_t(PyramidUse::kWhenAsked) == EVOREG_PYRAMID_WHEN_ASKED &&
                  uint32_t(PyramidUse::kAlways) == EVOREG_PYRAMID_ALWAYS);
    evoreg_method_traits t = {};
    t.size = size;
    t.preprocessings = spec->preprocessings;
    t.pyramid = uint32_t(spec->pyramid);
    t.random = spec->random ? 1u : 0u;
    t.proves = spec->certified != nullptr ? 1u : 0u;
    t.turns = kRotationBuilt && spec->turns ? 1u : 0u;
    __builtin_memcpy(traits, &t, size);
    return EVOREG_OK;
}

evoreg_status evoreg_register(const evoreg_image *scene, const evoreg_image *tmpl,
                              const evoreg_config *cfg, void *workspace, size_t workspace_size,
                              evoreg_result *result) {
    if (result == nullptr) return EVOREG_ERR_NULL;
    Registration *reg = nullptr;
    const evoreg_status st = placed(scene, tmpl, cfg, workspace, workspace_size, &reg);
    if (st != EVOREG_OK) return st;
    return reg->run(result);
}

// evoreg_register()'s checks and run, then the further matches
// (registration_instances.cpp); its own checks first.
evoreg_status evoreg_register_all(const evoreg_image *scene, const evoreg_image *tmpl,
                                  const evoreg_config *cfg, void *workspace, size_t workspace_size,
                                  evoreg_result *results, uint32_t capacity, uint32_t *count) {
    if (results == nullptr || count == nullptr) return EVOREG_ERR_NULL;
    if (capacity == 0 || capacity > EVOREG_MAX_CANDIDATES) return EVOREG_ERR_CAPACITY;
    Registration *reg = nullptr;
    const evoreg_status st = placed(scene, tmpl, cfg, workspace, workspace_size, &reg);
    if (st != EVOREG_OK) return st;
    return reg->run_all(results, capacity, count);
}

}  // extern "C"
