#define EVOREG_STATIC_LINKING_ONLY /* evoreg_method_info() */
#include "variants.h"

#include <string.h>

static void fresh(evoreg_config *c) { c->annealing.restart = EVOREG_RESTART_FRESH; }
static void keep_best(evoreg_config *c) { c->annealing.restart = EVOREG_RESTART_KEEP_BEST; }
static void zero_temperature(evoreg_config *c) { c->annealing.t_start = 0; }
static void swarm_paper(evoreg_config *c) { evoreg_swarm_set_preset(&c->swarm, EVOREG_SWARM_PAPER); }
static void swarm_constriction(evoreg_config *c) {
    evoreg_swarm_set_preset(&c->swarm, EVOREG_SWARM_CONSTRICTION);
}

/* A preset of the method its label names before the '/'. The defaults set
 * their preset all the same, so that they stay what they say if a library
 * default changes (test_tool_synth checks that they still equal the plain
 * method). */
typedef struct preset {
    const char *label;
    void (*tweak)(evoreg_config *cfg);
    int is_default;  /* another name of the plain method */
    const char *fixes, *fixes_why;
} preset;

static const preset presets[] = {
    {"annealing/fresh", fresh, 1, NULL, NULL},
    {"annealing/keep-best", keep_best, 0, NULL, NULL},
    {"annealing/t0", zero_temperature, 0, "annealing.t_start", "its start temperature is 0"},
    {"swarm/paper", swarm_paper, 1, NULL, NULL},
    {"swarm/constriction", swarm_constriction, 0, NULL, NULL},
};
#define PRESET_COUNT (sizeof presets / sizeof presets[0])

typedef struct method_row {
    evoreg_method method;
    const char *name;
} method_row;

#define METHOD_ROW_(name, number, text) {name, text},
static const method_row methods[] = {EVOREG_METHOD_LIST(METHOD_ROW_)};
#undef METHOD_ROW_
#define METHOD_COUNT (sizeof methods / sizeof methods[0])

/* The library's answer for each method of the list, by index in methods[];
 * held[] 0 for one this build of the library does not hold. */
static evoreg_method_traits traits[METHOD_COUNT];
static int held[METHOD_COUNT];
static variant table[METHOD_COUNT + PRESET_COUNT];
static size_t table_count;

static void add_method(size_t k) {
    const char *name = methods[k].name;
    const size_t n = strlen(name);
    variant *v = &table[table_count++];
    memset(v, 0, sizeof *v);
    v->label = name;
    v->method = methods[k].method;
    for (size_t i = 0; i < PRESET_COUNT; ++i) {
        if (strncmp(presets[i].label, name, n) != 0 || presets[i].label[n] != '/') continue;
        v = &table[table_count++];
        v->label = presets[i].label;
        v->method = methods[k].method;
        v->tweak = presets[i].tweak;
        v->same_as = presets[i].is_default ? name : NULL;
        v->fixes = presets[i].fixes;
        v->fixes_why = presets[i].fixes_why;
    }
}

/* Rank 0 the default method (what `register` runs), 2 the provers (the
 * reference, which `all` leaves out), 1 the others. */
static int rank(size_t k, int default_method) {
    if ((int)methods[k].method == default_method) return 0;
    return traits[k].proves ? 2 : 1;
}

static void build_table(void) {
    evoreg_config cfg;
    const int default_method =
        evoreg_config_init(&cfg, 1, 1, 1, 1) == EVOREG_OK ? (int)cfg.method : -1;
    for (size_t k = 0; k < METHOD_COUNT; ++k) {
        traits[k].size = sizeof traits[k];
        held[k] = evoreg_method_info(methods[k].method, &traits[k]) == EVOREG_OK;
    }
    for (int r = 0; r < 3; ++r)
        for (size_t k = 0; k < METHOD_COUNT; ++k)
            if (held[k] && rank(k, default_method) == r) add_method(k);
}

const variant *variant_table(size_t *count) {
    if (table_count == 0) build_table();
    *count = table_count;
    return table;
}

/* The library's traits of m; NULL if it does not hold m. */
static const evoreg_method_traits *traits_of(evoreg_method m) {
    size_t count;
    variant_table(&count);
    for (size_t k = 0; k < METHOD_COUNT; ++k)
        if (methods[k].method == m) return held[k] ? &traits[k] : NULL;
    return NULL;
}

const variant *variant_find(const char *text, size_t n) {
    size_t count;
    const variant *t = variant_table(&count);
    for (size_t k = 0; k < count; ++k)
        if (strlen(t[k].label) == n && strncmp(t[k].label, text, n) == 0) return &t[k];
    return NULL;
}

const variant *variant_canonical(const variant *v) {
    const variant *same = v->same_as ? variant_find(v->same_as, strlen(v->same_as)) : NULL;
    return same ? same : v;
}

int variant_in_all(const variant *v) { return v->same_as == NULL && !variant_proves(v); }

int variant_reads_preprocess(const variant *v) {
    const evoreg_method_traits *t = traits_of(v->method);
    return t != NULL && t->preprocessings != 0;
}

int variant_reads_seed(const variant *v) {
    const evoreg_method_traits *t = traits_of(v->method);
    return t != NULL && t->random;
}

int variant_proves(const variant *v) {
    const evoreg_method_traits *t = traits_of(v->method);
    return t != NULL && t->proves;
}

int method_accepts(evoreg_method m, evoreg_preprocess p) {
    const evoreg_method_traits *t = traits_of(m);
    return t != NULL && (int)p >= 0 && (int)p < 32 && (t->preprocessings >> p & 1u) != 0;
}

evoreg_preprocess variant_preprocess(const variant *v, evoreg_preprocess p) {
    const evoreg_method_traits *t = traits_of(v->method);
    if (t == NULL || t->preprocessings != 0) return p;
    return t->pyramid == EVOREG_PYRAMID_ALWAYS ? EVOREG_PREPROCESS_PYRAMID : EVOREG_PREPROCESS_NONE;
}

evoreg_preprocess paper_preprocess(evoreg_method method) {
    return method_accepts(method, EVOREG_PREPROCESS_GRID) ? EVOREG_PREPROCESS_GRID
                                                          : EVOREG_PREPROCESS_NONE;
}

static const char *const preprocess_names[PREPROCESS_KINDS] = {"none", "grid", "pyramid"};

const char *preprocess_name(evoreg_preprocess p) {
    return (int)p >= 0 && (int)p < PREPROCESS_KINDS ? preprocess_names[p] : "?";
}

evoreg_preprocess config_runs(const variant *v, int preprocess, config_defaults defaults) {
    evoreg_preprocess p = (evoreg_preprocess)preprocess;
    if (preprocess == PREPROCESS_DEFAULT)
        p = defaults == DEFAULTS_BENCH ? paper_preprocess(v->method) : EVOREG_PREPROCESS_PYRAMID;
    return variant_preprocess(v, p);
}
