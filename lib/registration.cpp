#include "registration.h"

namespace evoreg {

namespace {

ImageView view_of(const evoreg_image &image) {
    return ImageView{image.pixels, image.width, image.height, image.stride};
}

}  // namespace

Registration::Registration(const evoreg_image &scene, const evoreg_image &tmpl,
                           const evoreg_config &cfg)
    : scene_(view_of(scene)),
      tmpl_(view_of(tmpl)),
      cache_slots_(cfg.cache_slots),
      arena_(nullptr, 0),
      objective_(scene_, tmpl_, cfg.penalty, cache_) {
    problem_.dim = 3;
    problem_.lower[0] = real_from_int(cfg.x_min);
    problem_.upper[0] = real_from_int(cfg.x_max);
    problem_.lower[1] = real_from_int(cfg.y_min);
    problem_.upper[1] = real_from_int(cfg.y_max);
    problem_.lower[2] = cfg.s_min;
    problem_.upper[2] = cfg.s_max;
    problem_.discrete[0] = problem_.discrete[1] = true;
    problem_.discrete[2] = false;
    problem_.f = problem_f;
    problem_.equivalent = problem_equivalent;
    problem_.ctx = this;
}

evoreg_status Registration::carve(const Geometry &g, void *workspace, size_t workspace_size) {
    if (workspace == nullptr) return EVOREG_ERR_NULL;
    arena_ = Arena(workspace, workspace_size);
    if (!cache_.carve(arena_, cache_slots_, size_t(g.fw_max) * size_t(g.fh_max)))
        return EVOREG_ERR_WORKSPACE;
    return EVOREG_OK;
}

Evaluation Registration::evaluate(int32_t x, int32_t y, real s) {
    return objective_.at(x, y, real_scaled_len(tmpl_.width, s), real_scaled_len(tmpl_.height, s));
}

real Registration::problem_f(void *ctx, const real *x) {
    // Run::evaluate() has snapped x: x[0], x[1] are integers in the bounds.
    return static_cast<Registration *>(ctx)->evaluate(real_round(x[0]), real_round(x[1]), x[2]).error;
}

bool Registration::problem_equivalent(void *ctx, const real *a, const real *b) {
    const ImageView &t = static_cast<Registration *>(ctx)->tmpl_;
    return a[0] == b[0] && a[1] == b[1] &&
           real_scaled_len(t.width, a[2]) == real_scaled_len(t.width, b[2]) &&
           real_scaled_len(t.height, a[2]) == real_scaled_len(t.height, b[2]);
}

}  // namespace evoreg
