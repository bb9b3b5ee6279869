/* One registration of a template into a scene as `register` runs it: its
 * options, the run, the verdict and the JSON object; shared by `register`
 * (one pair) and `batch` (many), implemented in cmd_register.c. */
#ifndef EVOREG_TOOL_REGISTRATION_H
#define EVOREG_TOOL_REGISTRATION_H

#include <stddef.h>
#include <stdint.h>

#include "../include/evoreg.h"
#include "image_io.h"
#include "options.h"
#include "run_timer.h"
#include "variants.h"

/* The options of a registration, as given, then resolved. */
typedef struct register_options {
    config_options config;
    run_timer timer;            /* --timeout, and the progress line */
    const char *method;         /* --method; default "auto" */
    const char *preset;         /* --preset; NULL: the method's own */
    uint64_t seed;
    int json, timing, accept_unreliable, has_max_error, method_given, seed_given;
    double max_error;
    /* register's --matches K (0: one registration, evoreg_register) and
     * --min-score S (evoreg_register_all). */
    uint32_t matches;
    int min_score_given;
    double min_score;
    /* --mask FILE or --no-mask; neither: a template's alpha, if it has
     * one, is its mask. */
    const char *mask_path;
    int no_mask;
    /* Set by register_options_resolve(). */
    const variant *v;
    int preprocess;  /* an evoreg_preprocess or PREPROCESS_DEFAULT */
    gray_image mask; /* --mask's image (pixels NULL without it) */
} register_options;

void register_options_init(register_options *o);

/* Free what register_options_resolve() read (--mask's image). */
void register_options_free(register_options *o);

/* If argv[*k] is a registration option (every one of register's but
 * --overlay), parse it (advancing *k) and return 1; 0 if it is not; -1
 * after a message. */
int register_option(const char *command, int argc, char **argv, int *k, register_options *o);

/* Resolve the method variant and the pre-processing, refuse any option
 * that would not change the run, and read --mask's image: 0, or EXIT_USAGE
 * after a message. */
int register_options_resolve(const char *command, register_options *o);

/* A workspace kept from run to run, grown when a run needs more. */
typedef struct workspace {
    void *data;
    size_t size;
} workspace;

void workspace_free(workspace *ws);

/* What one run gave. */
typedef struct registration {
    evoreg_config cfg;
    evoreg_result result;  /* with --matches, the first match (zeroed if none) */
    /* With --matches: matches[0 .. match_count), result the first. */
    evoreg_result matches[EVOREG_MAX_CANDIDATES];
    uint32_t match_count;
    double seconds;  /* the run's time; < 0 unless --timing */
    size_t workspace_bytes;  /* the workspace the run took (its config's need) */
    int32_t scene_w, scene_h;
    const char *mask;  /* which mask the run counted by: "none", "alpha" or "file" */
} registration;

/* Read TEMPLATE at path as o asks: with its alpha (alpha->pixels NULL if
 * it has none) unless --mask or --no-mask says to leave it. 0, or -1 with
 * the reason, naming the file, in msg. Free both. */
int register_load_template(const register_options *o, const char *path, gray_image *tmpl,
                           gray_image *alpha, char *msg, size_t msg_size);

/* Register tmpl into scene with o (the names are for messages), counting
 * the template pixels --mask's image, else the template's alpha (NULL or
 * pixels NULL: none), marks nonzero: EXIT_OK with *out filled, or
 * EXIT_USAGE (a config refused for these images, a mask of another size
 * than the template's or that counts no pixel) or EXIT_FAILED (out of
 * memory, the library failed) with a one-line reason in msg (no command,
 * no newline). */
int register_run(register_options *o, const gray_image *scene, const gray_image *tmpl,
                 const gray_image *alpha, const char *scene_name, const char *tmpl_name,
                 workspace *ws, registration *out, char *msg, size_t msg_size);

/* Whether a run is a match (exit 0): 0 if so; else 1 with the first reason
 * it is not in msg, as register prints it ("no match: ...", "no reliable
 * match (...)"); `brief` leaves out of the latter what the verdict line
 * says already. */
int register_no_match(const register_options *o, const registration *g, int brief, char *msg,
                      size_t msg_size);

/* A note on the input that explains a poor match, one line into msg (no
 * command, no newline): a template larger than the scene both ways (SCENE
 * and TEMPLATE swapped?), else a flat template, else a flat scene (any
 * pose then matches as well as any other). 0 if there is none. */
int register_note(const gray_image *scene, const gray_image *tmpl, const char *scene_name,
                  const char *tmpl_name, char *msg, size_t msg_size);

/* A score as printed: the rival's -1 means the run had none. */
void register_format_score(char *buf, size_t size, evoreg_real score);

/* The JSON object of a run (one line). For batch, status and message come
 * after "template" (status NULL: neither; message NULL: null). */
void register_print_json(const register_options *o, const char *scene_name,
                         const char *tmpl_name, const char *status, const char *message,
                         const gray_image *tmpl, const registration *g);

/* What pre-processing the variant ran, as printed. */
const char *register_preprocess_name(const register_options *o, const registration *g);

/* The objective the run minimised, by the library's name ("ssd", "zncc"). */
const char *register_objective_name(const registration *g);

/* Whether g's run searched turned footprints (an angle range other than
 * [0, 0], --angles): its text then gives the angle. */
int register_turns(const registration *g);

/* A pose as the text lines say it: "x=X y=Y s=S footprint WxH", with
 * " angle=A" after s if the run turned (register_turns()), and with
 * `centre` " centre (CX, CY)" after the footprint. */
void register_format_pose(char *buf, size_t size, const registration *g, const evoreg_result *r,
                          int centre);

/* What ran, as the text lines say it: the variant's label, then its
 * pre-processing and objective, its mask if it had one and its angles if
 * it turned, "auto (pyramid, objective ssd)", "auto (pyramid, objective
 * zncc, mask alpha, angles -180,180)". */
void register_format_run(char *buf, size_t size, const register_options *o,
                         const registration *g);

#endif
