// evoreg_layout(): the size and offset of every public struct field, so
// that a binding in another language (python/) checks its own copy of the
// structs against the library it loaded instead of trusting it.
#include <stddef.h>

#include "../include/evoreg.h"

namespace {

struct Field {
    const char *type;
    const char *name;  // nullptr: the type itself
    size_t offset, size;
};

#define EVOREG_TYPE_(T) {#T, nullptr, 0, sizeof(T)},
#define EVOREG_FIELD_(T, f) {#T, #f, offsetof(T, f), sizeof(static_cast<T *>(nullptr)->f)},

constexpr Field kFields[] = {
    EVOREG_TYPE_(evoreg_image)
    EVOREG_FIELD_(evoreg_image, pixels) EVOREG_FIELD_(evoreg_image, width)
    EVOREG_FIELD_(evoreg_image, height) EVOREG_FIELD_(evoreg_image, stride)
    EVOREG_TYPE_(evoreg_pose)
    EVOREG_FIELD_(evoreg_pose, x) EVOREG_FIELD_(evoreg_pose, y) EVOREG_FIELD_(evoreg_pose, s)
    EVOREG_TYPE_(evoreg_progress)
    EVOREG_FIELD_(evoreg_progress, evaluations) EVOREG_FIELD_(evoreg_progress, best_error)
    EVOREG_FIELD_(evoreg_progress, best_pose)
    EVOREG_TYPE_(evoreg_evaluation)
    EVOREG_FIELD_(evoreg_evaluation, error) EVOREG_FIELD_(evoreg_evaluation, fw)
    EVOREG_FIELD_(evoreg_evaluation, fh) EVOREG_FIELD_(evoreg_evaluation, n_in)
    EVOREG_FIELD_(evoreg_evaluation, n_out)
    EVOREG_TYPE_(evoreg_config)
    EVOREG_FIELD_(evoreg_config, size) EVOREG_FIELD_(evoreg_config, method)
    EVOREG_FIELD_(evoreg_config, x_min) EVOREG_FIELD_(evoreg_config, x_max)
    EVOREG_FIELD_(evoreg_config, y_min) EVOREG_FIELD_(evoreg_config, y_max)
    EVOREG_FIELD_(evoreg_config, s_min) EVOREG_FIELD_(evoreg_config, s_max)
    EVOREG_FIELD_(evoreg_config, penalty) EVOREG_FIELD_(evoreg_config, budget)
    EVOREG_FIELD_(evoreg_config, seed) EVOREG_FIELD_(evoreg_config, cache_slots)
    EVOREG_FIELD_(evoreg_config, grid_stride) EVOREG_FIELD_(evoreg_config, scale_step)
    EVOREG_FIELD_(evoreg_config, simplex.preprocess_factor)
    EVOREG_FIELD_(evoreg_config, simplex.preprocess_scales)
    EVOREG_FIELD_(evoreg_config, simplex.starts) EVOREG_FIELD_(evoreg_config, simplex.tolerance_s)
    EVOREG_FIELD_(evoreg_config, annealing.t_start) EVOREG_FIELD_(evoreg_config, annealing.t_end)
    EVOREG_FIELD_(evoreg_config, annealing.stall_iterations)
    EVOREG_FIELD_(evoreg_config, annealing.restart)
    EVOREG_FIELD_(evoreg_config, annealing.initial_step)
    EVOREG_FIELD_(evoreg_config, genetic.population) EVOREG_FIELD_(evoreg_config, genetic.crossovers)
    EVOREG_FIELD_(evoreg_config, genetic.mutations) EVOREG_FIELD_(evoreg_config, genetic.q)
    EVOREG_FIELD_(evoreg_config, genetic.shape)
    EVOREG_FIELD_(evoreg_config, swarm.size) EVOREG_FIELD_(evoreg_config, swarm.neighbours)
    EVOREG_FIELD_(evoreg_config, swarm.inertia) EVOREG_FIELD_(evoreg_config, swarm.c_personal)
    EVOREG_FIELD_(evoreg_config, swarm.c_neighbour) EVOREG_FIELD_(evoreg_config, swarm.random_factors)
    EVOREG_FIELD_(evoreg_config, swarm.initial_velocity)
    EVOREG_FIELD_(evoreg_config, swarm.tolerance_s)
    EVOREG_FIELD_(evoreg_config, progress) EVOREG_FIELD_(evoreg_config, progress_user)
    EVOREG_FIELD_(evoreg_config, preprocess) EVOREG_FIELD_(evoreg_config, pyramid.min_side)
    EVOREG_FIELD_(evoreg_config, pyramid.candidates) EVOREG_FIELD_(evoreg_config, pixel_budget)
    EVOREG_FIELD_(evoreg_config, workspace_limit)
    EVOREG_TYPE_(evoreg_result)
    EVOREG_FIELD_(evoreg_result, pose) EVOREG_FIELD_(evoreg_result, error)
    EVOREG_FIELD_(evoreg_result, fw) EVOREG_FIELD_(evoreg_result, fh)
    EVOREG_FIELD_(evoreg_result, evaluations) EVOREG_FIELD_(evoreg_result, pixel_comparisons)
    EVOREG_FIELD_(evoreg_result, preprocess_evaluations)
    EVOREG_FIELD_(evoreg_result, preprocess_pixel_comparisons)
    EVOREG_FIELD_(evoreg_result, restarts) EVOREG_FIELD_(evoreg_result, stop)
    EVOREG_FIELD_(evoreg_result, saturated) EVOREG_FIELD_(evoreg_result, score)
    EVOREG_FIELD_(evoreg_result, rival_score) EVOREG_FIELD_(evoreg_result, settled)
    EVOREG_FIELD_(evoreg_result, reliable)
};

#undef EVOREG_TYPE_
#undef EVOREG_FIELD_

bool same(const char *a, const char *b) {
    if (a == nullptr || b == nullptr) return a == b;
    while (*a != '\0' && *a == *b) ++a, ++b;
    return *a == *b;
}

}  // namespace

extern "C" evoreg_status evoreg_layout(const char *type, const char *field, size_t *offset,
                                       size_t *size) {
    if (type == nullptr || offset == nullptr || size == nullptr) return EVOREG_ERR_NULL;
    for (const Field &f : kFields)
        if (same(f.type, type) && same(f.name, field)) {
            *offset = f.offset;
            *size = f.size;
            return EVOREG_OK;
        }
    return EVOREG_ERR_UNKNOWN_NAME;
}
