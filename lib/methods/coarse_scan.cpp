#include "coarse_scan.h"

#include "../optim/descent.h"
#include "../objective/footprint_cache.h"
#include "pyramid_search.h"
#include "../common/workspace.h"

namespace evoreg {

bool coarse_search(Run &run, const ImageProblem &images, uint8_t *room, size_t room_bytes) {
    const Problem &p = run.problem();
    const real s_min = p.lower[2], s_max = p.upper[2];
    const int32_t bounds[4] = {real_round(p.lower[0]), real_round(p.lower[1]),
                               real_round(p.upper[0]), real_round(p.upper[1])};
    const int32_t tw = images.tmpl.width, th = images.tmpl.height;
    const evoreg_pyramid_config cfg = {kCoarseMinSide, kCoarseCandidates};
    PyramidStorage storage;
    storage.zero_mean = images.terms->zero_mean();
    // A masked run's coarse templates keep their masks (and its levels').
    storage.masked = images.terms->masked();
    const uint32_t planes = storage.masked ? 2 : 1;
    const PyramidNeeds needs =
        PyramidSearch::needs(images.scene.width, images.scene.height, tw, th, s_min, s_max, cfg,
                             bounds[0], bounds[2], bounds[1], bounds[3]);
    // Its coarse templates: the largest at level 1 (a local search's), a
    // few of them.
    const Footprint largest = footprint_of(tw, th, s_max);
    const size_t area = size_t((largest.w + 1) >> 1) * size_t((largest.h + 1) >> 1);
    const uint32_t slots = 4;
    const size_t pool = FootprintCache::pool_for(slots, area, planes);
    const size_t cache_bytes = pool == SIZE_MAX ? SIZE_MAX : FootprintCache::bytes(slots, pool);
    const size_t search_bytes = needs.bytes(storage);
    if (needs.plan.levels == 0 || cache_bytes == SIZE_MAX || search_bytes == SIZE_MAX ||
        add_sizes(cache_bytes, search_bytes) > room_bytes - (room_bytes < kAlign ? room_bytes : kAlign))
        return true;
    Arena arena(room, room_bytes);
    FootprintCache cache;
    cache.set_planes(planes);
    PyramidSearch search;
    if (!cache.carve(arena, slots, area, pool) ||
        !search.carve(arena, images, cache, nullptr, cfg, storage, s_min, s_max, bounds[0],
                      bounds[2], bounds[1], bounds[3]))
        return true;
    if (!search.search(run)) return false;
    // Its candidates through the run (budgeted), then the best polished.
    for (uint32_t i = 0; i < search.count(); ++i) {
        const Candidate &c = search.candidate(i);
        const real x[3] = {real_from_int(c.x), real_from_int(c.y), search.scale_of(c.size)};
        value fx;
        if (!run.evaluate(x, &fx)) return false;
    }
    if (run.used() == 0) return true;
    int32_t x = real_round(run.best_x()[0]), y = real_round(run.best_x()[1]);
    real s = run.best_x()[2];
    value fx = run.best_f();
    const auto eval = [&run](int32_t qx, int32_t qy, real qs, value *v) {
        const real q[3] = {real_from_int(qx), real_from_int(qy), qs};
        return run.evaluate(q, v);
    };
    for (int32_t step = 0; step < kPolishSteps; ++step) {
        SizeWindow w;
        window_from_table(search.scales(), search.size_count(), s, &w);
        const Step st = descent_step(tw, th, bounds, w, &x, &y, &s, &fx, eval);
        if (st == Step::kStopped) return false;
        if (st == Step::kStayed) break;
    }
    return true;
}

}  // namespace evoreg
