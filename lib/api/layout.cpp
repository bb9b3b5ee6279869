// evoreg_layout(): the size and offset of every public struct field, so
// that a binding in another language (python/) checks its own copy of the
// structs against the library it loaded instead of trusting it.
#include <stddef.h>
#include <stdint.h>
// The library sees the whole header (numeric.h).
#ifndef EVOREG_STATIC_LINKING_ONLY
#define EVOREG_STATIC_LINKING_ONLY
#endif

#include "../../include/evoreg.h"

namespace {

// The table, once: TYPE(T) is the type itself, FIELD(T, f) one field.
#define EVOREG_LAYOUT_FIELDS_(TYPE, FIELD) \
    TYPE(evoreg_image) \
    FIELD(evoreg_image, pixels) FIELD(evoreg_image, width) \
    FIELD(evoreg_image, height) FIELD(evoreg_image, stride) \
    TYPE(evoreg_pose) \
    FIELD(evoreg_pose, x) FIELD(evoreg_pose, y) FIELD(evoreg_pose, s) \
    TYPE(evoreg_progress) \
    FIELD(evoreg_progress, evaluations) FIELD(evoreg_progress, best_error) \
    FIELD(evoreg_progress, best_pose) FIELD(evoreg_progress, best_angle) \
    TYPE(evoreg_evaluation) \
    FIELD(evoreg_evaluation, error) FIELD(evoreg_evaluation, fw) \
    FIELD(evoreg_evaluation, fh) FIELD(evoreg_evaluation, n_in) \
    FIELD(evoreg_evaluation, n_out) \
    TYPE(evoreg_config) \
    FIELD(evoreg_config, size) FIELD(evoreg_config, method) \
    FIELD(evoreg_config, x_min) FIELD(evoreg_config, x_max) \
    FIELD(evoreg_config, y_min) FIELD(evoreg_config, y_max) \
    FIELD(evoreg_config, s_min) FIELD(evoreg_config, s_max) \
    FIELD(evoreg_config, penalty) FIELD(evoreg_config, budget) \
    FIELD(evoreg_config, seed) FIELD(evoreg_config, cache_slots) \
    FIELD(evoreg_config, grid_stride) FIELD(evoreg_config, scale_step) \
    FIELD(evoreg_config, simplex.preprocess_factor) \
    FIELD(evoreg_config, simplex.preprocess_scales) \
    FIELD(evoreg_config, simplex.starts) FIELD(evoreg_config, simplex.tolerance_s) \
    FIELD(evoreg_config, annealing.t_start) FIELD(evoreg_config, annealing.t_end) \
    FIELD(evoreg_config, annealing.stall_iterations) \
    FIELD(evoreg_config, annealing.restart) \
    FIELD(evoreg_config, annealing.initial_step) \
    FIELD(evoreg_config, genetic.population) FIELD(evoreg_config, genetic.crossovers) \
    FIELD(evoreg_config, genetic.mutations) FIELD(evoreg_config, genetic.q) \
    FIELD(evoreg_config, genetic.shape) \
    FIELD(evoreg_config, swarm.size) FIELD(evoreg_config, swarm.neighbours) \
    FIELD(evoreg_config, swarm.inertia) FIELD(evoreg_config, swarm.c_personal) \
    FIELD(evoreg_config, swarm.c_neighbour) FIELD(evoreg_config, swarm.random_factors) \
    FIELD(evoreg_config, swarm.initial_velocity) \
    FIELD(evoreg_config, swarm.tolerance_s) \
    FIELD(evoreg_config, progress) FIELD(evoreg_config, progress_user) \
    FIELD(evoreg_config, preprocess) FIELD(evoreg_config, pyramid.min_side) \
    FIELD(evoreg_config, pyramid.candidates) FIELD(evoreg_config, pixel_budget) \
    FIELD(evoreg_config, workspace_limit) FIELD(evoreg_config, certify) \
    FIELD(evoreg_config, objective) FIELD(evoreg_config, min_score) \
    FIELD(evoreg_config, mask) FIELD(evoreg_config, mask.pixels) \
    FIELD(evoreg_config, mask.width) FIELD(evoreg_config, mask.height) \
    FIELD(evoreg_config, mask.stride) \
    FIELD(evoreg_config, angle_min) FIELD(evoreg_config, angle_max) \
    TYPE(evoreg_result) \
    FIELD(evoreg_result, pose) FIELD(evoreg_result, error) \
    FIELD(evoreg_result, fw) FIELD(evoreg_result, fh) \
    FIELD(evoreg_result, evaluations) FIELD(evoreg_result, pixel_comparisons) \
    FIELD(evoreg_result, preprocess_evaluations) \
    FIELD(evoreg_result, preprocess_pixel_comparisons) \
    FIELD(evoreg_result, restarts) FIELD(evoreg_result, stop) \
    FIELD(evoreg_result, saturated) FIELD(evoreg_result, score) \
    FIELD(evoreg_result, rival_score) FIELD(evoreg_result, settled) \
    FIELD(evoreg_result, reliable) FIELD(evoreg_result, certified) \
    FIELD(evoreg_result, angle) FIELD(evoreg_result, centre_x) \
    FIELD(evoreg_result, centre_y) \
    TYPE(evoreg_turned_pose) \
    FIELD(evoreg_turned_pose, x) FIELD(evoreg_turned_pose, y) \
    FIELD(evoreg_turned_pose, s) FIELD(evoreg_turned_pose, angle)

// Compact, for firmware's flash: a type's index in kTypeNames, its offset
// and size in a byte each (static_asserts below), and the names apart, one
// NUL-terminated string after the other in the table's order.
#define EVOREG_LAYOUT_ID_(T) id_##T,
#define EVOREG_LAYOUT_NONE_(T, f)
enum TypeId : uint8_t { EVOREG_LAYOUT_FIELDS_(EVOREG_LAYOUT_ID_, EVOREG_LAYOUT_NONE_) kTypeCount };
#define EVOREG_LAYOUT_TYPE_NAME_(T) #T "\0"
constexpr char kTypeNames[] = EVOREG_LAYOUT_FIELDS_(EVOREG_LAYOUT_TYPE_NAME_, EVOREG_LAYOUT_NONE_);

constexpr uint8_t kWhole = 0x80;  // the type itself, not a field
struct Field {
    uint8_t type;  // TypeId, | kWhole for the type itself
    uint8_t offset, size;
};

#define EVOREG_LAYOUT_TYPE_(T) {uint8_t(id_##T | kWhole), 0, uint8_t(sizeof(T))},
#define EVOREG_LAYOUT_FIELD_(T, f) \
    {id_##T, uint8_t(offsetof(T, f)), uint8_t(sizeof(static_cast<T *>(nullptr)->f))},
constexpr Field kFields[] = {EVOREG_LAYOUT_FIELDS_(EVOREG_LAYOUT_TYPE_, EVOREG_LAYOUT_FIELD_)};
#define EVOREG_LAYOUT_FIELD_NAME_(T, f) #f "\0"
#define EVOREG_LAYOUT_EMPTY_(T) "\0"
constexpr char kNames[] = EVOREG_LAYOUT_FIELDS_(EVOREG_LAYOUT_EMPTY_, EVOREG_LAYOUT_FIELD_NAME_);

#define EVOREG_LAYOUT_FITS_(T) \
    static_assert(sizeof(T) < 256, "evoreg_layout keeps offsets and sizes in a byte");
EVOREG_LAYOUT_FIELDS_(EVOREG_LAYOUT_FITS_, EVOREG_LAYOUT_NONE_)
static_assert(kTypeCount < kWhole, "type ids below the flag");

#undef EVOREG_LAYOUT_ID_
#undef EVOREG_LAYOUT_NONE_
#undef EVOREG_LAYOUT_TYPE_NAME_
#undef EVOREG_LAYOUT_TYPE_
#undef EVOREG_LAYOUT_FIELD_
#undef EVOREG_LAYOUT_FIELD_NAME_
#undef EVOREG_LAYOUT_EMPTY_
#undef EVOREG_LAYOUT_FITS_
#undef EVOREG_LAYOUT_FIELDS_

bool same(const char *a, const char *b) {
    while (*a != '\0' && *a == *b) ++a, ++b;
    return *a == *b;
}

const char *next_name(const char *s) {
    while (*s != '\0') ++s;
    return s + 1;
}

}  // namespace

extern "C" evoreg_status evoreg_layout(const char *type, const char *field, size_t *offset,
                                       size_t *size) {
    if (type == nullptr || offset == nullptr || size == nullptr) return EVOREG_ERR_NULL;
    uint32_t id = 0;
    const char *t = kTypeNames;
    while (id < kTypeCount && !same(t, type)) ++id, t = next_name(t);
    if (id == kTypeCount) return EVOREG_ERR_UNKNOWN_NAME;
    const char *name = kNames;
    for (const Field &f : kFields) {
        if ((f.type & ~kWhole) == id &&
            (field == nullptr ? (f.type & kWhole) != 0 : (f.type & kWhole) == 0 && same(name, field))) {
            *offset = f.offset;
            *size = f.size;
            return EVOREG_OK;
        }
        name = next_name(name);
    }
    return EVOREG_ERR_UNKNOWN_NAME;
}
