#include "workspace_plan.h"

#include "../objective/footprint_cache.h"
#include "../methods/pyramid_search.h"
#include "../kernels/resample.h"
#include "../common/workspace.h"

namespace evoreg {

evoreg_status plan_within_limit(const evoreg_config &cfg, const ImageSizes &im, Geometry *g) {
    const uint64_t limit = cfg.workspace_limit;
    const size_t full_area = size_t(g->fw_max) * size_t(g->fh_max);
    // A method that streams nothing takes its whole workspace or none, as
    // does a masked run (its footprints' masks are cached, never streamed)
    // and a turned one (its search reads every level).
    if (!method_spec(cfg.method)->streams || masks_pixels(cfg) || turns(cfg))
        return g->workspace_bytes <= limit ? EVOREG_OK : EVOREG_ERR_WORKSPACE;
    const bool pyramid = uses_pyramid(cfg);
    PyramidNeeds needs = {};
    PyramidStorage st;
    st.zero_mean = zero_mean_objective(cfg);
    size_t min_area = 1;
    if (pyramid) {
        needs = PyramidSearch::needs(im.scene_w, im.scene_h, im.tmpl_w, im.tmpl_h,
                                     real_from_api(cfg.s_min), real_from_api(cfg.s_max), cfg.pyramid,
                                     cfg.x_min, cfg.x_max, cfg.y_min, cfg.y_max);
        st.scene_from = needs.plan.levels + 1;
        st.tmpl_from = needs.tmpl_levels + 1;
        if (needs.scan_area > min_area) min_area = needs.scan_area;
    }
    // The grid's images and the method's scratch stay as they are; the
    // alignment slack and the state are EVOREG_WORKSPACE_SIZE's own terms.
    const size_t fixed = add_sizes(add_sizes(EVOREG_WORKSPACE_SIZE(0, 0),
                                             pyramid ? 0 : g->preprocess_bytes),
                                   g->optimiser_bytes);
    const size_t full_pool = g->cache_pool;
    // The bytes of a plan: its storage, and a pool that holds entries of
    // up to `area` pixels.
    // Whether a plan streams anything: a footprint, or a level below the
    // first stored one.
    const auto streams = [&](const PyramidStorage &s, size_t area) {
        return area < full_area ||
               (pyramid && ((s.scene_from > 1 && needs.plan.levels >= 1) ||
                            (s.tmpl_from > 1 && needs.tmpl_levels >= 1)));
    };
    const auto total = [&](PyramidStorage s, size_t area, size_t pool) {
        s.streams = streams(s, area);
        size_t t = add_sizes(fixed, FootprintCache::bytes(cfg.cache_slots, pool));
        // The objective's row and its column taps.
        if (s.streams)
            t = add_sizes(t, round_up(size_t(g->fw_max)) + round_up(size_t(g->fw_max) * sizeof(Tap)));
        return pyramid ? add_sizes(t, needs.bytes(s)) : t;
    };
    const size_t least_pool = round_up(min_area);
    if (total(st, min_area, least_pool) > limit) return EVOREG_ERR_WORKSPACE;
    // Levels first: once the search has run, its room becomes the cache's
    // (Registration::preprocess), so they cost the polish nothing
    // (callgrind on the paper case: 3-10% fewer instructions than giving
    // them half of what is left).
    const int top = needs.plan.levels > needs.tmpl_levels ? needs.plan.levels : needs.tmpl_levels;
    for (int k = top; pyramid && k >= 1; --k) {
        PyramidStorage s = st;
        if (k <= needs.plan.levels && st.scene_from == k + 1) {
            s.scene_from = k;
            if (total(s, min_area, least_pool) <= limit) st = s;
        }
        s = st;
        if (k <= needs.tmpl_levels && st.tmpl_from == k + 1) {
            s.tmpl_from = k;
            if (total(s, min_area, least_pool) <= limit) st = s;
        }
    }
    // What is left grows the pool (a ring: it keeps the last footprints,
    // however many fit), up to the default's.
    const size_t spare = size_t(limit - total(st, min_area, least_pool)) / kAlign * kAlign;
    const size_t pool = spare >= full_pool - least_pool ? full_pool : least_pool + spare;
    const size_t area = pool >= full_area ? full_area : pool;
    g->cache_area = area;
    g->cache_pool = pool;
    g->scene_from = st.scene_from;
    g->tmpl_from = st.tmpl_from;
    g->streams = streams(st, area);
    g->workspace_bytes = total(st, area, pool);
    if (pyramid) {
        st.streams = g->streams;
        g->preprocess_bytes = needs.bytes(st);
    }
    return g->workspace_bytes <= limit ? EVOREG_OK : EVOREG_ERR_INTERNAL;
}

}  // namespace evoreg
