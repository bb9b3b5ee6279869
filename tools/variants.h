/* The method variants the tool knows (a method of the library, or one of
 * its presets) and what each runs: the table comes from the library's list
 * of methods (EVOREG_METHOD_LIST) and what a method reads from the
 * library's answer for it (evoreg_method_info()), so that a method the
 * library adds or changes needs no copy here; the presets alone are the
 * tool's. */
#ifndef EVOREG_TOOL_VARIANTS_H
#define EVOREG_TOOL_VARIANTS_H

#include <stddef.h>

#include "../include/evoreg.h"

typedef struct variant {
    const char *label;  /* "method" or "method/preset" */
    evoreg_method method;
    void (*tweak)(evoreg_config *cfg);  /* the preset; NULL for a method */
    /* Another name of a variant: the label of the one it equals (the
     * method's default preset named), NULL if it is one of its own. */
    const char *same_as;
    /* The config field (a row of EVOREG_CONFIG_LIMITS) the preset sets and
     * that an option must not undo, and why, for the refusal; NULL if none. */
    const char *fixes, *fixes_why;
} variant;

/* The variants, *count of them: the library's default method first
 * (evoreg_config_init()'s), the ones that prove their answer last (the
 * exhaustive, the reference), the others by number, each followed by its
 * presets. Built on the first call. */
const variant *variant_table(size_t *count);

/* The variant labelled by text[0..n); NULL if none. */
const variant *variant_find(const char *text, size_t n);

/* The variant v is another name of, or v itself. */
const variant *variant_canonical(const variant *v);

/* `--methods all`: every variant but the reference (variant_proves()) and
 * the other names, in table order. */
int variant_in_all(const variant *v);

/* Whether v's method reads cfg.preprocess (auto always runs the pyramid
 * search and exhaustive has none, whatever it says). */
int variant_reads_preprocess(const variant *v);

/* Whether v's method draws random numbers, so that cfg.seed changes its
 * run (test_tool_cli checks it on runs). */
int variant_reads_seed(const variant *v);

/* Whether v's method proves its answer whenever its run completes (the
 * exhaustive): the reference, which --certify cannot add to. */
int variant_proves(const variant *v);

/* Whether method m reads cfg.preprocess and the library accepts p for it
 * (0 for a method the library does not hold). */
int method_accepts(evoreg_method m, evoreg_preprocess p);

/* The pre-processing v's method runs with cfg.preprocess = p. */
evoreg_preprocess variant_preprocess(const variant *v, evoreg_preprocess p);

/* The paper's pre-processing of a method: its own coarse grid where it
 * takes one (the simplex), none for the others (the pyramid is this
 * library's own). */
evoreg_preprocess paper_preprocess(evoreg_method method);

#define PREPROCESS_KINDS 3  /* none, grid, pyramid */

/* "none", "grid", "pyramid"; "?" for anything else. */
const char *preprocess_name(evoreg_preprocess p);

/* Which defaults a config starts from: the library's (register), or the
 * paper's protocol (bench): x, y in [0, W-1] x [0, H-1], s in
 * [0.2, 1.5], 1000 evaluations, no pixel budget, each method with the
 * paper's pre-processing (paper_preprocess()). */
typedef enum { DEFAULTS_LIBRARY, DEFAULTS_BENCH } config_defaults;

/* A pre-processing argument when none is chosen: the defaults' own. */
#define PREPROCESS_DEFAULT (-1)

/* The pre-processing variant v runs with `preprocess` (an evoreg_preprocess
 * or PREPROCESS_DEFAULT) from those defaults. */
evoreg_preprocess config_runs(const variant *v, int preprocess, config_defaults defaults);

#endif
