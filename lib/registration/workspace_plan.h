// A registration within a workspace limit (evoreg_config's workspace_limit).
//
// What the default keeps in the workspace is a speed choice: every
// resampled footprint up to the one at s_max in the cache, every pyramid
// level stored. Under a limit the planner keeps what fits and streams the
// rest, bit for bit the same results, only slower:
//   1. what cannot be streamed: the cache's records and room for the
//      largest footprint a pyramid scan uses, the size table, candidates,
//      streaming's row buffers, the method's scratch, the simplex grid's
//      coarse images;
//   2. pyramid levels, coarsest first (scene, then template, level by
//      level) while they fit; the others are made a row at a time from the
//      level below when a search reads them;
//   3. what is left holds resampled footprints; larger ones are resampled a
//      row at a time as each evaluation reads them. Once the pyramid search
//      has run, its levels and rows join the cache for the polish and the
//      verdict.
// The exhaustive method reads whole resampled templates: it streams
// nothing, and a limit below its default workspace is refused.
#ifndef EVOREG_WORKSPACE_PLAN_H
#define EVOREG_WORKSPACE_PLAN_H

#include "../../include/evoreg.h"
#include "../optim/method_spec.h"
#include "validate.h"

namespace evoreg {

// Fills g's plan (cache_area, scene_from, tmpl_from, streams) and its
// workspace_bytes (<= cfg.workspace_limit), from the default geometry in
// *g; EVOREG_ERR_WORKSPACE if not even step 1 fits the limit.
evoreg_status plan_within_limit(const evoreg_config &cfg, const ImageSizes &sizes, Geometry *g);

}  // namespace evoreg

#endif
