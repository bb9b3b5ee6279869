/* Compiled twice (see parity.h and the Makefile): once per build. */
#include <stdlib.h>

#include "../include/evoreg.h"
#include "parity.h"

parity_result PARITY_RUN(const uint8_t *scene, int32_t scene_w, int32_t scene_h,
                         const uint8_t *tmpl, int32_t tmpl_w, int32_t tmpl_h, int method,
                         uint64_t seed) {
    parity_result out = {0, 0, 0, 0, 0, 0.0, 0.0, 0, 0};
    const evoreg_image sv = {scene, scene_w, scene_h, (size_t)scene_w};
    const evoreg_image tv = {tmpl, tmpl_w, tmpl_h, (size_t)tmpl_w};
    evoreg_config cfg;
    evoreg_status st = evoreg_config_init(&cfg, scene_w, scene_h, tmpl_w, tmpl_h);
    /* PARITY_PAPER in `method`: the paper's pre-processing (the simplex's
     * grid, none for the others) and no pixel budget; else the pyramid. */
    cfg.method = (evoreg_method)(method & ~PARITY_PAPER);
    if (method & PARITY_PAPER) {
        cfg.preprocess = cfg.method == EVOREG_METHOD_SIMPLEX ? EVOREG_PREPROCESS_GRID : EVOREG_PREPROCESS_NONE;
        cfg.pixel_budget = 0;
    }
    cfg.x_min = 0, cfg.x_max = scene_w - 1, cfg.y_min = 0, cfg.y_max = scene_h - 1;
    cfg.s_min = EVOREG_REAL(0.2), cfg.s_max = EVOREG_REAL(1.5);
    cfg.seed = seed;
    evoreg_swarm_set_preset(&cfg.swarm, EVOREG_SWARM_CONSTRICTION);
    size_t need = 0;
    if (st == EVOREG_OK) st = evoreg_workspace_size(&cfg, scene_w, scene_h, tmpl_w, tmpl_h, &need);
    void *ws = st == EVOREG_OK ? malloc(need) : NULL;
    evoreg_result r;
    if (st == EVOREG_OK) st = evoreg_register(&sv, &tv, &cfg, ws, need, &r);
    free(ws);
    out.status = (int)st;
    if (st != EVOREG_OK) return out;
    out.x = r.pose.x, out.y = r.pose.y, out.fw = r.fw, out.fh = r.fh;
    out.s = EVOREG_REAL_TO_DOUBLE(r.pose.s);
    out.error = EVOREG_ERROR_TO_DOUBLE(r.error);
    out.evaluations = r.evaluations;
    out.saturated = r.saturated;
    return out;
}
