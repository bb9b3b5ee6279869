// The genetic algorithm: real-coded, after Houck, Joines and Kay's GAOT
// toolbox ("A Genetic Algorithm for Function Optimization: A Matlab
// Implementation", 1995): normGeomSelect, arithXover and
// multiNonUnifMutation, with elitism. evoreg.h documents the operators; the
// details GAOT fixes and this follows:
// - selection draws P members with replacement, rank r (1 = best, ties by
//   index) with probability q'(1-q)^(r-1), by a uniform draw on the
//   cumulative probabilities;
// - crossover and mutation pick their members uniformly from the selected
//   population and overwrite them with the children;
// - mutation's step is (r * (1 - min(g/G, 0.99)))^b of the distance to the
//   bound (GAOT's delta, which caps g/G at 0.99), each gene moving up or
//   down with probability 1/2, where g/G is the share of the budget spent
//   after the initial population;
// - a child whose snapped point equals its parent's keeps the parent's
//   value without an evaluation.
#include "../optim/method_spec.h"
#include "../optim/settings.h"

namespace evoreg {

namespace {

struct Individual {
    real x[kMaxDim];
    value f;
};

bool same_point(Run &run, const real *a, const real *b) {
    const Problem &p = run.problem();
    real sa[kMaxDim], sb[kMaxDim];
    run.snap(a, sa);
    run.snap(b, sb);
    bool equal = true;
    for (int d = 0; d < p.dim; ++d) equal = equal && sa[d] == sb[d];
    return equal || (p.equivalent != nullptr && p.equivalent(p.ctx, sa, sb));
}

// Replace member *m with child c: evaluate c unless it equals the parent.
bool adopt(Run &run, Individual *m, const real *c) {
    const int dim = run.problem().dim;
    if (!same_point(run, m->x, c) && !run.evaluate(c, &m->f)) return false;
    for (int d = 0; d < dim; ++d) m->x[d] = c[d];
    return true;
}

// Indices of pop sorted by f ascending, ties by index (insertion sort: P is
// small and the sort must be stable to be deterministic).
void rank(const Individual *pop, uint32_t n, uint16_t *order) {
    for (uint32_t i = 0; i < n; ++i) {
        uint32_t at = i;
        while (at > 0 && pop[i].f < pop[order[at - 1]].f) {
            order[at] = order[at - 1];
            --at;
        }
        order[at] = static_cast<uint16_t>(i);
    }
}

real integer_power(real v, uint32_t b) {
    real r = real(1);
    for (uint32_t k = 0; k < b; ++k) r *= v;
    return r;
}

}  // namespace

// The population size P for these settings.
static uint32_t genetic_population(const MethodSettings &s) {
    if (s.genetic.population != 0) return s.genetic.population;
    const uint32_t p = s.budget / 10;
    return p < 10 ? 10 : (p > 80 ? 80 : p);
}

static evoreg_status genetic(Run &run, const MethodSettings &settings, Arena &scratch) {
    const Problem &p = run.problem();
    const evoreg_genetic_config &cfg = settings.genetic;
    const uint32_t n = genetic_population(settings);
    Individual *pop = scratch.take_array<Individual>(n);
    Individual *next = scratch.take_array<Individual>(n);
    uint16_t *order = scratch.take_array<uint16_t>(n);
    // The workspace was sized for this population by evoreg_workspace_size.
    if (pop == nullptr || next == nullptr || order == nullptr) return EVOREG_ERR_INTERNAL;

    // GAOT's g/G, the run's progress, is measured in evaluations: the share
    // of the budget after the initial population that is spent. Counting
    // generations instead would finish the schedule early, since children
    // equal to their parents cost nothing.
    const uint32_t after_initial = run.budget() > n ? run.budget() - n : 1;
    // q' normalises the truncated geometric distribution over P ranks.
    const real q = real_from_api(cfg.q);
    const real q_norm = q / (real(1) - integer_power(real(1) - q, n));

    for (uint32_t i = 0; i < n; ++i) {
        for (int d = 0; d < p.dim; ++d) pop[i].x[d] = run.rng().between(p.lower[d], p.upper[d]);
        if (!run.evaluate(pop[i].x, &pop[i].f)) return EVOREG_OK;
    }
    uint32_t last_used = UINT32_MAX;

    for (;;) {
        // A generation all of whose children equalled their parents means
        // the population has collapsed: nothing new would be evaluated.
        if (run.used() == last_used) {
            run.finish(EVOREG_STOP_CONVERGED);
            return EVOREG_OK;
        }
        last_used = run.used();
        rank(pop, n, order);
        const Individual elite = pop[order[0]];
        for (uint32_t i = 0; i < n; ++i) {
            const real u = run.rng().unit();
            real cumulative = real(0), prob = q_norm;
            uint32_t r = 0;
            for (; r + 1 < n; ++r) {
                cumulative += prob;
                if (u < cumulative) break;
                prob *= real(1) - q;
            }
            next[i] = pop[order[r]];
        }

        for (uint32_t c = 0; c < cfg.crossovers; ++c) {
            Individual *a = &next[run.rng().below(n)], *b = &next[run.rng().below(n)];
            const real r = run.rng().unit();
            real ca[kMaxDim], cb[kMaxDim];
            for (int d = 0; d < p.dim; ++d) {
                ca[d] = r * a->x[d] + (real(1) - r) * b->x[d];
                cb[d] = (real(1) - r) * a->x[d] + r * b->x[d];
            }
            if (!adopt(run, a, ca) || !adopt(run, b, cb)) return EVOREG_OK;
        }

        real ratio = real_ratio(run.used() - n, after_initial);
        if (ratio > real(0.99)) ratio = real(0.99);
        for (uint32_t m = 0; m < cfg.mutations; ++m) {
            Individual *a = &next[run.rng().below(n)];
            real child[kMaxDim];
            for (int d = 0; d < p.dim; ++d) {
                const bool up = run.rng().unit() < real(0.5);
                const real step = integer_power(run.rng().unit() * (real(1) - ratio), cfg.shape);
                child[d] = up ? a->x[d] + (p.upper[d] - a->x[d]) * step
                              : a->x[d] - (a->x[d] - p.lower[d]) * step;
            }
            if (!adopt(run, a, child)) return EVOREG_OK;
        }

        // Elitism: the previous best replaces the new worst.
        uint32_t worst = 0;
        for (uint32_t i = 1; i < n; ++i)
            if (next[i].f > next[worst].f) worst = i;
        next[worst] = elite;
        Individual *t = pop;
        pop = next;
        next = t;
    }
}


namespace {

evoreg_status check_genetic(const evoreg_config &c, const ImageSizes &) {
    const evoreg_genetic_config &g = c.genetic;
    // Its numbers are the table's (EVOREG_CONFIG_LIMITS), population's 0
    // (derived from the budget) with them.
    (void)g;
    return EVOREG_OK;
}

// Two populations and a rank order (genetic() carves them).
// The bytes genetic() takes for a population of n, in the arena's rounding.
constexpr size_t genetic_bytes(size_t n) {
    return 2 * round_up(n * sizeof(Individual)) + round_up(n * sizeof(uint16_t));
}

// The header's per-agent bytes cover them at every population size.
constexpr bool population_bytes_cover(size_t lo, size_t hi) {
    for (size_t n = lo; n <= hi; ++n)
        if (genetic_bytes(n) > EVOREG_POPULATION_BYTES(n)) return false;
    return true;
}
static_assert(population_bytes_cover(2, 65535), "EVOREG_AGENT_BYTES_ is too small for genetic");

size_t genetic_scratch(const evoreg_config &c, const ImageSizes &) {
    return EVOREG_POPULATION_BYTES(genetic_population(c));
}

void genetic_defaults(evoreg_config *c, const ImageSizes &) {
    c->genetic.population = 0;
    c->genetic.crossovers = 10;
    c->genetic.mutations = 20;
    c->genetic.q = real_to_api(real(0.6));
    c->genetic.shape = 3;
}

}  // namespace

const MethodSpec kGeneticSpec = {
    .run = genetic,
    .check = check_genetic,
    .scratch_bytes = genetic_scratch,
    .defaults = genetic_defaults,
    .preprocessings = kNoneOrPyramid,
    .pyramid = PyramidUse::kWhenAsked,
    .streams = true,
    .turns = true,
    .random = true,
    .near_starts = narrow_near_best_start,
};

}  // namespace evoreg
