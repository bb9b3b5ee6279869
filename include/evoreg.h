/*
 * evoreg.h - register a template image into a scene by optimisation.
 *
 * evoreg finds the pose (x, y, s) at which a template best matches a scene:
 * an integer translation (x, y) of the template footprint's top-left corner
 * and a continuous uniform scale s. It minimises
 *
 *     error(p) = sum_in (A(x+i, y+j) - Ts(i, j))^2 / n_in  +  c * n_out
 *
 * where Ts is the template resampled to the footprint size
 * (fw, fh) = (max(1, round(W*s)), max(1, round(H*s))), n_in the footprint
 * pixels inside the scene and n_out those outside. If n_in == 0 the error is
 * c * n_out. A perfect match is 0. That is the paper's objective,
 * EVOREG_OBJECTIVE_SSD; cfg.objective may choose instead
 * EVOREG_OBJECTIVE_ZNCC, for a template from another picture (other
 * exposure, contrast, tone curve):
 *
 *     error(p) = 2 v_T (1 - r)  +  c * n_out
 *
 * r the zero-mean normalised cross-correlation of the scene and Ts over the
 * footprint's pixels inside the scene (0 if either is flat there), v_T the
 * template's own variance: the mean squared difference of the two after
 * each is brought to the template's own mean and variance, so that the
 * error keeps the SSD's units and c its meaning. Brightness and positive
 * contrast changes of the scene, and brightness changes of the template,
 * leave it unchanged; a contrast change g of the template scales v_T, and
 * the error inside the scene, by g^2 (r, and the pose, stay the same).
 *
 * Usage (the default method, auto, needs no hint about the scale); every
 * call's status is checked, and nothing is read from an output after an
 * error:
 *     evoreg_config cfg;
 *     size_t need = 0;
 *     evoreg_result res;
 *     evoreg_status st = evoreg_config_init(&cfg, scene.width, scene.height,
 *                                           tmpl.width, tmpl.height);
 *     if (st == EVOREG_OK)
 *         st = evoreg_workspace_size(&cfg, scene.width, scene.height,
 *                                    tmpl.width, tmpl.height, &need);
 *     if (st == EVOREG_OK && need > sizeof my_static_buffer)
 *         st = EVOREG_ERR_WORKSPACE;
 *     if (st == EVOREG_OK)
 *         st = evoreg_register(&scene, &tmpl, &cfg, my_static_buffer, need,
 *                              &res);
 *     if (st != EVOREG_OK)
 *         report(evoreg_status_string(st));
 *     else if (res.reliable)
 *         use(res.pose, res.fw, res.fh);
 *
 * Memory: the library never allocates. Every call that needs memory takes a
 * caller-owned workspace (any alignment; it aligns internally) that must stay
 * valid for the duration of the call only. Nothing is kept between calls, so
 * calls with distinct workspaces may run concurrently.
 *
 * Errors: every entry point returns an evoreg_status. On any status other
 * than EVOREG_OK nothing is written through the output pointers.
 *
 * Two parts: the stable API (everything up to "Static linking only"
 * below), and a section that a program sees only if it defines
 * EVOREG_STATIC_LINKING_ONLY before including this header: compile-time
 * workspace sizes, the config's limits table and smallest size, facts of
 * this version of the library that a program may rely on only when it is
 * built with this header and linked with this version (statically).
 *
 * The specification (the objectives and the mask, the resampling rule,
 * the footprint and the distance, the rotation convention, the verdict,
 * the benchmark protocols): doc/spec.md in the source, installed as
 * share/doc/evoreg/spec.md under the install prefix.
 *
 * Valid C99 and C++.
 */
#ifndef EVOREG_H
#define EVOREG_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Marks the exported functions: the shared library exports nothing else. */
#if defined(__GNUC__)
#define EVOREG_API __attribute__((visibility("default")))
#else
#define EVOREG_API
#endif

#ifdef EVOREG_FIXED_POINT
/* The fixed build's symbols carry the mode (see "Numbers" below). */
#define evoreg_version evoreg_q16_version
#define evoreg_status_string evoreg_q16_status_string
#define evoreg_footprint evoreg_q16_footprint
#define evoreg_distance evoreg_q16_distance
#define evoreg_resample evoreg_q16_resample
#define evoreg_method_name evoreg_q16_method_name
#define evoreg_stop_string evoreg_q16_stop_string
#define evoreg_swarm_set_preset evoreg_q16_swarm_set_preset
#define evoreg_config_init evoreg_q16_config_init
#define evoreg_budget evoreg_q16_budget
#define evoreg_workspace_size evoreg_q16_workspace_size
#define evoreg_evaluate evoreg_q16_evaluate
#define evoreg_evaluate_turned evoreg_q16_evaluate_turned
#define evoreg_register evoreg_q16_register
#define evoreg_register_all evoreg_q16_register_all
#define evoreg_layout evoreg_q16_layout
#define evoreg_method_info evoreg_q16_method_info
#define evoreg_objective_name evoreg_q16_objective_name
#endif

/* ---- Version ----------------------------------------------------------- */

#define EVOREG_VERSION_MAJOR 0
#define EVOREG_VERSION_MINOR 1
#define EVOREG_VERSION_PATCH 0
#define EVOREG_VERSION_NUMBER \
    (EVOREG_VERSION_MAJOR * 10000 + EVOREG_VERSION_MINOR * 100 + EVOREG_VERSION_PATCH)

/* The library's version as EVOREG_VERSION_NUMBER, to compare the header a
 * program was built with against the library it runs with. */
EVOREG_API int evoreg_version(void);

/* ---- Status codes ------------------------------------------------------- */

/* X(name, number, description). Numbers are stable and never reused. */
#define EVOREG_STATUS_LIST(X)                                                          \
    X(EVOREG_OK, 0, "ok")                                                              \
    X(EVOREG_ERR_NULL, 1, "a required pointer is NULL")                                \
    X(EVOREG_ERR_IMAGE_SIZE, 2, "image width or height is zero or negative")           \
    X(EVOREG_ERR_STRIDE, 3, "image stride is smaller than its width")                  \
    X(EVOREG_ERR_TOO_LARGE, 4, "image or footprint larger than EVOREG_MAX_DIMENSION")   \
    X(EVOREG_ERR_BOUNDS, 5, "translation bounds are inverted or out of range")         \
    X(EVOREG_ERR_SCALE, 6, "scale limits are not finite, not positive or inverted")    \
    X(EVOREG_ERR_CONFIG, 7, "a config value is not finite or out of its range")       \
    X(EVOREG_ERR_BUDGET, 8, "the evaluation budget is zero")                          \
    X(EVOREG_ERR_NO_FIT, 9, "the template does not fit in the scene at the smallest scale") \
    X(EVOREG_ERR_WORKSPACE, 10, "the workspace is too small")                          \
    X(EVOREG_ERR_METHOD, 11, "unknown method")                                         \
    X(EVOREG_ERR_POSE, 12, "pose not finite, its scale or angle outside the configured limits or its position out of range") \
    X(EVOREG_ERR_OVERLAP, 13, "the workspace overlaps an input image")               \
    X(EVOREG_ERR_INTERNAL, 14, "internal error: a library invariant failed (a bug)")  \
    X(EVOREG_ERR_CONFIG_SIZE, 15, "the config's size field is not one this library takes (set it with evoreg_config_init)") \
    X(EVOREG_ERR_UNKNOWN_NAME, 16, "no such public type or field")                    \
    X(EVOREG_ERR_CAPACITY, 17, "the results' capacity is 0 or above EVOREG_MAX_CANDIDATES") \
    X(EVOREG_ERR_MASK, 18, "the template mask is not the template's size or counts no pixel")

typedef enum evoreg_status {
#define EVOREG_STATUS_ENUM_(name, number, text) name = number,
    EVOREG_STATUS_LIST(EVOREG_STATUS_ENUM_)
#undef EVOREG_STATUS_ENUM_
    EVOREG_STATUS_COUNT_,
    EVOREG_STATUS_MAX_ = 0x7fffffff /* any int is a value of the type */
} evoreg_status;

/* A short English description of a status; "unknown status" for numbers
 * that are not in the list. Never NULL. */
EVOREG_API const char *evoreg_status_string(evoreg_status status);

/* ---- Numbers ------------------------------------------------------------ */

/* Two builds from one source. The float build (the default) takes and
 * returns float. The fixed-point build (define EVOREG_FIXED_POINT for the
 * library and every file that includes this header) has no floating point
 * anywhere: evoreg_real is Q16.16 in an int32_t (value / 65536, range
 * +-32768) and evoreg_error is Q47.16 in an int64_t (value / 65536). Its
 * functions are exported as evoreg_q16_*, so a program built for one mode
 * and linked with the other's library fails to link instead of running
 * wrong; its archive is libevoreg-q16.a. */
#ifdef EVOREG_FIXED_POINT
typedef int32_t evoreg_real;   /* scales, the penalty, coefficients: Q16.16 */
typedef int64_t evoreg_error;  /* errors: Q47.16 */
/* A real constant, rounded to nearest; the compiler folds it for literals. */
#define EVOREG_REAL(x) ((evoreg_real)((x) * 65536.0 + ((x) < 0 ? -0.5 : 0.5)))
#define EVOREG_REAL_TO_DOUBLE(v) ((double)(v) / 65536.0)
#define EVOREG_ERROR_TO_DOUBLE(v) ((double)(v) / 65536.0)
#else
typedef float evoreg_real;
typedef float evoreg_error;
#define EVOREG_REAL(x) ((evoreg_real)(x))
#define EVOREG_REAL_TO_DOUBLE(v) ((double)(v))
#define EVOREG_ERROR_TO_DOUBLE(v) ((double)(v))
#endif

/* Largest image or footprint side, in pixels. Sized so that a row's SSD fits
 * a 32-bit accumulator (32767 * 255^2 < 2^31) and a coordinate fits Q16.16. */
#define EVOREG_MAX_DIMENSION 32767

/* ---- Images and poses --------------------------------------------------- */

/* A read-only view of an 8-bit grayscale image owned by the caller.
 * Pixel (x, y) is pixels[y * stride + x]. */
typedef struct evoreg_image {
    const uint8_t *pixels;  /* not NULL */
    int32_t width;          /* 1..EVOREG_MAX_DIMENSION */
    int32_t height;         /* 1..EVOREG_MAX_DIMENSION */
    size_t stride;          /* bytes between rows, >= width */
} evoreg_image;

/* Where the template sits: (x, y) is the scene position of the top-left
 * corner of its footprint, s its uniform scale (footprint = template * s). */
typedef struct evoreg_pose {
    int32_t x;
    int32_t y;
    evoreg_real s;
} evoreg_pose;

/* A pose with rotation (cfg.angle_min, angle_max): (x, y, s) as
 * evoreg_pose, and the footprint turned about its centre by `angle`
 * degrees. The convention: a template pixel at offset (u, v) from the
 * template's centre (pixel centres, x right, y down) lies in the scene at
 * the footprint's centre + s R(angle) (u, v), R(a) = [[cos a, -sin a],
 * [sin a, cos a]] in those pixel axes, so that positive angles turn
 * clockwise on screen. The footprint's centre is (x + fw/2, y + fh/2): x, y
 * stay the unturned footprint's top-left corner, and angle 0 is
 * evoreg_pose's footprint exactly. The footprint's pixels are the scene
 * pixels whose centres lie in the turned fw x fh rectangle (half-open),
 * each comparing the template's bilinear sample at its place in the
 * unturned footprint (evoreg_resample()'s rule in the footprint's axes);
 * those outside the scene are n_out. The angle's cosine and sine are
 * integer (Q30) in every build, from the angle rounded to 2^-16 degree, so
 * that both builds turn a footprint alike. (A separate type, so that
 * evoreg_pose, passed by value, keeps its layout for callers built
 * against earlier headers.) */
typedef struct evoreg_turned_pose {
    int32_t x;
    int32_t y;
    evoreg_real s;
    evoreg_real angle; /* degrees, finite, within [cfg.angle_min, cfg.angle_max] */
} evoreg_turned_pose;

/* Footprint of a W x H template at scale s: max(1, round(W*s)) by
 * max(1, round(H*s)), rounding halves up. Writes *fw and *fh.
 * EVOREG_ERR_POSE if s is not finite or not positive; EVOREG_ERR_TOO_LARGE if
 * a side would exceed EVOREG_MAX_DIMENSION. */
EVOREG_API evoreg_status evoreg_footprint(int32_t tmpl_w, int32_t tmpl_h, evoreg_real s,
                               int32_t *fw, int32_t *fh);

/* The benchmark's distance between two poses of a W x H template:
 * sqrt(dxc^2 + dyc^2 + ds^2) on footprint-centre coordinates
 * (x + fw/2, y + fh/2) and scale. A registration succeeds when it is < 1. */
EVOREG_API evoreg_status evoreg_distance(int32_t tmpl_w, int32_t tmpl_h, evoreg_pose a,
                              evoreg_pose b, evoreg_real *distance);

/* Resample a whole image to dst_w x dst_h with the objective's bilinear
 * pixel-centre rule (the objective's, lib/kernels/resample.h): the rule that the
 * objective applies to the template, offered so that test cases can be
 * synthesised with it. dst must hold dst_stride * dst_h bytes. */
EVOREG_API evoreg_status evoreg_resample(const evoreg_image *src, uint8_t *dst, int32_t dst_w,
                              int32_t dst_h, size_t dst_stride);

/* ---- Methods ------------------------------------------------------------ */

/* X(name, number, short name). Numbers are stable and never reused.
 * - simplex: Nelder-Mead refining the best well-separated minima of a coarse
 *   pre-processing grid (reduced-resolution images);
 * - annealing: the same simplex engine with Numerical Recipes' amebsa
 *   thermal fluctuations, geometric cooling and restarts when stuck;
 * - genetic: a real-coded genetic algorithm with GAOT's operators;
 * - swarm: particle swarm optimisation with a ring neighbourhood;
 * - exhaustive: every footprint size between the scale limits at every
 *   position in the bounds: the objective's exact global minimum, found
 *   with a lower bound that never prunes it (see the config);
 * - auto (the default): the coarse-to-fine pyramid search (below), then a
 *   full-resolution polish of its best candidates: what measured best on
 *   templates cut from photographs and resized by other software. */
#define EVOREG_METHOD_LIST(X)                 \
    X(EVOREG_METHOD_EXHAUSTIVE, 0, "exhaustive") \
    X(EVOREG_METHOD_SIMPLEX, 1, "simplex")       \
    X(EVOREG_METHOD_ANNEALING, 2, "annealing")   \
    X(EVOREG_METHOD_GENETIC, 3, "genetic")       \
    X(EVOREG_METHOD_SWARM, 4, "swarm")           \
    X(EVOREG_METHOD_AUTO, 5, "auto")

typedef enum evoreg_method {
#define EVOREG_METHOD_ENUM_(name, number, text) name = number,
    EVOREG_METHOD_LIST(EVOREG_METHOD_ENUM_)
#undef EVOREG_METHOD_ENUM_
    EVOREG_METHOD_COUNT_,
    EVOREG_METHOD_MAX_ = 0x7fffffff /* any int is a value of the type */
} evoreg_method;

/* The method's short name ("exhaustive", ...); NULL if unknown. */
EVOREG_API const char *evoreg_method_name(evoreg_method method);

/* Link what you use (firmware). A library compiled with EVOREG_METHODS
 * defined to a comma-separated list of the constants above, e.g.
 *     -DEVOREG_METHODS=EVOREG_METHOD_AUTO
 *     -DEVOREG_METHODS=EVOREG_METHOD_AUTO,EVOREG_METHOD_SIMPLEX
 * holds only those methods: the others are never referenced, so a program
 * linked with -ffunction-sections -fdata-sections -Wl,--gc-sections carries
 * none of their code (port/README.md gives the bytes). A method outside the
 * set is refused like an unknown one, EVOREG_ERR_METHOD, by every entry
 * point that takes a config; evoreg_config_init() fills only the built
 * methods' settings (the others' are 0, but for simplex.tolerance_s, which
 * annealing reads too) and sets the method to auto if it is built, else to
 * the lowest-numbered method built. The define is read by the library's
 * own sources only, not by this header: give it where the library is
 * compiled. Default: every method (the host builds). */

/* ---- Objectives -------------------------------------------------------- */

/* The objective a registration minimises (see the top of this header).
 * X(name, number, short name). */
#define EVOREG_OBJECTIVE_LIST(X)         \
    X(EVOREG_OBJECTIVE_SSD, 0, "ssd")    \
    X(EVOREG_OBJECTIVE_ZNCC, 1, "zncc")

typedef enum evoreg_objective {
#define EVOREG_OBJECTIVE_ENUM_(name, number, text) name = number,
    EVOREG_OBJECTIVE_LIST(EVOREG_OBJECTIVE_ENUM_)
#undef EVOREG_OBJECTIVE_ENUM_
    EVOREG_OBJECTIVE_COUNT_,
    EVOREG_OBJECTIVE_MAX_ = 0x7fffffff /* any int is a value of the type */
} evoreg_objective;

/* The objective's short name ("ssd", "zncc"); NULL if unknown. */
EVOREG_API const char *evoreg_objective_name(evoreg_objective objective);

/* As with the methods, a library compiled with EVOREG_OBJECTIVES defined to
 * a comma-separated list of the constants above (e.g.
 * -DEVOREG_OBJECTIVES=EVOREG_OBJECTIVE_SSD) holds only those objectives: a
 * firmware that needs one carries no code of the other. An objective
 * outside the set is refused with EVOREG_ERR_CONFIG; evoreg_config_init()
 * chooses ZNCC if it is built, else SSD.
 * Default: every objective. */

/* Why a registration stopped. X(name, number, description). */
#define EVOREG_STOP_LIST(X)                                           \
    X(EVOREG_STOP_BUDGET, 0, "evaluation budget used up")             \
    X(EVOREG_STOP_COMPLETE, 1, "the method finished its search")      \
    X(EVOREG_STOP_CONVERGED, 2, "the method met its tolerance")      \
    X(EVOREG_STOP_CALLBACK, 3, "the progress callback asked to stop") \
    X(EVOREG_STOP_PIXEL_BUDGET, 4, "pixel budget used up")

typedef enum evoreg_stop {
#define EVOREG_STOP_ENUM_(name, number, text) name = number,
    EVOREG_STOP_LIST(EVOREG_STOP_ENUM_)
#undef EVOREG_STOP_ENUM_
    EVOREG_STOP_COUNT_,
    EVOREG_STOP_MAX_ = 0x7fffffff /* any int is a value of the type */
} evoreg_stop;

/* A short description of a stop reason; "unknown stop reason" otherwise. */
EVOREG_API const char *evoreg_stop_string(evoreg_stop stop);

/* ---- Configuration ------------------------------------------------------ */

/* Progress of a registration, passed to the optional callback. Only the
 * library makes one (a caller reads the struct it is passed and never
 * allocates one), so it may grow at its end: fields are only ever
 * appended, never moved, resized or reused, and a callback built against
 * an earlier header reads the fields it knows where they were. A program
 * that may run with an earlier shared library reads a field only if that
 * library's evoreg_layout() knows it (best_angle: appended with rotation). */
typedef struct evoreg_progress {
    uint32_t evaluations;    /* budgeted evaluations so far */
    evoreg_error best_error; /* the best error so far */
    evoreg_pose best_pose;   /* where it was found */
    /* Its angle in degrees, as evoreg_result's angle: 0 without rotation
     * (a range [0, 0]), else within [cfg.angle_min, cfg.angle_max] (a
     * fixed angle [a, a], a != 0, gives a). Once a pose has been evaluated,
     * evoreg_evaluate_turned() with the run's config at best_pose turned
     * by best_angle gives best_error, in either build. */
    evoreg_real best_angle;
} evoreg_progress;

/* Called after every budgeted evaluation, and before any work (an
 * evaluation, a part of the pyramid's levels, of the simplex's grid or of
 * the exhaustive's bounds) that would take the run more than 65536 pixel
 * comparisons past the previous call, the first call before any work
 * (best_error is the largest value until a pose has been evaluated). A
 * nonzero return stops the run (stop = EVOREG_STOP_CALLBACK) with the best
 * result so far, before that work and with no verdict work (settled 0):
 * a stop costs at most 65536 comparisons, or one evaluation, more. Before
 * the first call the library reads the images once to carve the workspace
 * (the pyramid's levels, the grid's box filter). The callback may change
 * anything of the caller's, the config included: the library copies the
 * config at entry. Not the images' pixels: the run keeps what it has read
 * of them (resampled templates, pyramid levels, the errors of poses it may
 * be asked again). */
typedef int (*evoreg_progress_fn)(void *user, const evoreg_progress *progress);

/* Most starting points the simplex method refines. */
#define EVOREG_MAX_STARTS 8

/* Simplex (Nelder-Mead: reflection 1, expansion 2, contraction 0.5,
 * shrink 0.5). Its starts come from the pre-processing (evoreg_config's
 * preprocess). With the pyramid (the default), its polished candidates,
 * each refined from a simplex of 2 px and 2% of the scale. With the grid
 * (the paper's; the fields below): the objective
 * on scene and template box-filtered by preprocess_factor, over a coarse grid
 * (every preprocess_factor px in x and y, preprocess_scales scales evenly
 * spaced over [s_min, s_max]); the best `starts` grid minima that are more
 * than 2 grid steps apart on some axis are each refined in turn, best first,
 * within the shared budget; a refinement has converged when its vertices
 * span less than 1 px in x and y and tolerance_s in s, or when their values
 * agree to 1e-5. Coarse evaluations are not budgeted evaluations but count
 * against pixel_budget and the budget's allowance for work outside
 * evaluations (see budget): the result reports them and their pixel
 * comparisons; a grid larger than the allowance stops the run (raise the
 * factor or the budget). */
typedef struct evoreg_simplex_config {
    /* 1..16 (also the step of the grid on the objective itself, when the
     * simplex has no pre-processing); with the grid, at most the template's
     * and the scene's short side; default:
     * template short side / 16, in [1, 4]. */
    uint32_t preprocess_factor;
    uint32_t preprocess_scales;  /* 1..32767; default 14 */
    uint32_t starts;             /* 1..EVOREG_MAX_STARTS; default 4 */
    /* See above; in (0, 30000]; default 0.002. Annealing uses it too. */
    evoreg_real tolerance_s;
} evoreg_simplex_config;

/* How annealing restarts a stuck simplex. */
typedef enum evoreg_restart {
    EVOREG_RESTART_FRESH = 0,     /* a new random simplex anywhere in the bounds */
    EVOREG_RESTART_KEEP_BEST = 1, /* a new random simplex with the best point as a vertex */
    EVOREG_RESTART_MAX_ = 0x7fffffff
} evoreg_restart;

/* Annealing: the simplex engine with amebsa fluctuations. Stored vertex
 * values become y - T ln u and trial values y + T ln u (u uniform in (0, 1]),
 * so uphill moves are accepted with probability about exp(-dE / T). The
 * temperature cools geometrically with the evaluations used, from
 * t_start * V to t_start * t_end * V at the end of the budget, where V is
 * the objective's scale without penalties: twice the variance of the
 * template's pixels (the expected SSD between unrelated patches of like
 * contrast), so that the 1000-per-pixel penalty cannot inflate it. A simplex
 * whose vertices' values and rounded positions have not changed for
 * stall_iterations iterations, or that has converged (as the simplex
 * method's tolerance, or values agreeing to 1e-5), restarts. The defaults
 * are what measured best on the paper case (README): a temperature close to
 * zero, and fresh restarts rather than the paper's keep-best ones. */
typedef struct evoreg_annealing_config {
    evoreg_real t_start;         /* in [0, 30000]; default 1/2048 */
    evoreg_real t_end;           /* in (0, 1]; default 1/1024 */
    uint32_t stall_iterations;   /* >= 1; default 10 */
    evoreg_restart restart;      /* default EVOREG_RESTART_FRESH (measured better) */
    /* Size of a new simplex as a fraction of the bounds on each axis, at
     * least 1 px in x and y; in (0, 1]; default 0.2. */
    evoreg_real initial_step;
} evoreg_annealing_config;

/* Genetic: real-coded, after GAOT. Each generation selects a new population
 * by normalised geometric ranking (rank r has probability q'(1-q)^(r-1),
 * q' = q / (1 - (1-q)^P)); applies `crossovers` arithmetic crossovers (two
 * random members a, b and one r uniform in [0, 1) give r*a + (1-r)*b and
 * (1-r)*a + r*b) and `mutations` multi-non-uniform mutations (every gene
 * moves towards a random bound by (r * (1 - g/G))^shape of its distance to
 * it); a child equal to its parent keeps the parent's value; and the
 * previous best replaces the new worst. */
typedef struct evoreg_genetic_config {
    /* P, 2..65535, or 0 to derive it from the budget: budget / 10 in [10, 80]. */
    uint32_t population;
    uint32_t crossovers;   /* per generation, <= 65536; default 10 */
    uint32_t mutations;    /* per generation, <= 65536; default 20 */
    evoreg_real q;         /* probability of the best, in (0, 1); default 0.6 */
    uint32_t shape;        /* b, 1..16; default 3 */
} evoreg_genetic_config;
/* GAOT's g/G, the progress that narrows the mutation, is the share of the
 * budget spent after the initial population (capped at 0.99, as GAOT caps
 * it): generations would finish the schedule early, since children equal to
 * their parents cost no evaluation. A generation that evaluates nothing
 * (the population has collapsed) ends the run, stop = CONVERGED. */

/* Swarm presets. */
typedef enum evoreg_swarm_preset {
    /* The paper's: inertia 0.99, attractions 0.01 each, no random factors
     * (stable but hardly damped). */
    EVOREG_SWARM_PAPER = 0,
    /* Clerc and Kennedy's constriction: 0.7298, 1.49618 each, each
     * attraction times a uniform random factor per axis. */
    EVOREG_SWARM_CONSTRICTION = 1,
    EVOREG_SWARM_PRESET_MAX_ = 0x7fffffff
} evoreg_swarm_preset;

/* Swarm: particles start uniformly in the bounds with velocities uniform in
 * +-initial_velocity of each axis' range; each is drawn to its own best point
 * p_i and to the best p_g of the `neighbours` particles either side of it by
 * index (a ring), v <- inertia*v + c_personal*(p_i - x) + c_neighbour*(p_g - x),
 * x <- x + v. Walls absorb: a particle that would leave the bounds stops on
 * the wall with that axis' velocity set to 0; velocities are limited to each
 * axis' range. A swarm whose every velocity is under half a pixel in x and y
 * and under tolerance_s in s has converged. */
typedef struct evoreg_swarm_config {
    uint32_t size;              /* particles, 1..65536; default 20 */
    uint32_t neighbours;        /* either side, 1..65536; default 3 */
    evoreg_real inertia;        /* in [-30000, 30000]; default by preset */
    evoreg_real c_personal;     /* in [-30000, 30000]; default by preset */
    evoreg_real c_neighbour;    /* in [-30000, 30000]; default by preset */
    int32_t random_factors;     /* 0 or 1; default by preset */
    evoreg_real initial_velocity; /* in [0, 1]; default 0.1 */
    evoreg_real tolerance_s;    /* in (0, 30000]; default 0.002 */
} evoreg_swarm_config;

/* Set the swarm's coefficients to a preset; EVOREG_ERR_CONFIG if unknown. */
EVOREG_API evoreg_status evoreg_swarm_set_preset(evoreg_swarm_config *swarm,
                                                 evoreg_swarm_preset preset);

/* Where a method starts: its pre-processing stage. */
typedef enum evoreg_preprocess {
    /* None: the method searches the whole box from its own starting points
     * (the paper's annealing, genetic and swarm). */
    EVOREG_PREPROCESS_NONE = 0,
    /* The simplex's coarse grid on box-filtered images (evoreg_simplex_config),
     * the paper's simplex; simplex only. */
    EVOREG_PREPROCESS_GRID = 1,
    /* The coarse-to-fine pyramid search (evoreg_pyramid_config): the method
     * then works at full resolution in regions around its candidates. */
    EVOREG_PREPROCESS_PYRAMID = 2,
    EVOREG_PREPROCESS_MAX_ = 0x7fffffff
} evoreg_preprocess;

/* Most candidates the pyramid search carries from level to level. */
#define EVOREG_MAX_CANDIDATES 16

/* The coarse-to-fine pyramid search. Scene and template are halved level by
 * level (2x2 box means). Every footprint size (fw, fh) between the scale
 * limits is searched, at every position of the bounds, at the coarsest
 * level at which its short side keeps at least min_side pixels (level 0,
 * full resolution, for footprints shorter than 2 * min_side), each level's
 * footprint resampled from the template level nearest above it. The best
 * `candidates` poses that are well separated (footprint centres more than
 * half the smaller footprint's short side apart, or footprints differing by
 * more than a quarter), and up to three times as many more while their
 * error is within a band's margin of its best (the error that half a
 * pixel's misalignment adds to its template at its home level: where the
 * coarse level cannot tell them from the best), are carried down level by
 * level. A size whose template at its home level is closer to noise than
 * to a smooth image (neighbours correlating less than 1/2: a texture, a
 * document) is scanned one level finer (never at full resolution); a size
 * that leaves its home level fewer than four positions inside the scene (a
 * template nearly as large as the scene) is scanned again, at those inside,
 * at the coarsest finer level with four, while that costs at most two
 * scene-sized passes; a band whose home level's list fills with candidates
 * within its margin is crowded, and when the best
 * candidate then scores below EVOREG_RELIABLE_SCORE the crowded bands are
 * searched again one level finer, their candidates added to the first
 * search's. Each candidate is re-searched at
 * the finer level over +-2 px and +-1 footprint px around where it lands;
 * at full resolution each candidate is evaluated with the objective itself.
 * Its coarse evaluations and pixel comparisons are counted in the result's
 * preprocess_* fields and against pixel_budget; its full-resolution
 * evaluations are budgeted evaluations like the method's own. */
typedef struct evoreg_pyramid_config {
    uint32_t min_side;    /* 4..64; default 6 */
    uint32_t candidates;  /* per band, 1..EVOREG_MAX_CANDIDATES; default 4 */
} evoreg_pyramid_config;

typedef struct evoreg_config {
    /* The config's size in bytes, as the caller's header declares it:
     * evoreg_config_init() sets it, and every entry point reads no more
     * than that of the config. The ABI rule: fields are only ever appended,
     * never moved, resized or reused; a library accepts any size from that
     * of the first layout with the field (up to pixel_budget:
     * EVOREG_CONFIG_SIZE_MIN, static-linking section) to its own
     * sizeof(evoreg_config), and gives the fields a smaller config lacks
     * (those a later version appended) the values evoreg_config_init()
     * gives them for the call's image sizes. Any other size (0: a config not
     * made by evoreg_config_init(); larger: a newer header than the
     * library) is refused with EVOREG_ERR_CONFIG_SIZE. */
    uint32_t size;

    /* The optimiser. Default EVOREG_METHOD_AUTO (in a library built with
     * a method set without auto, the lowest-numbered method built). */
    evoreg_method method;

    /* Inclusive range of the footprint's top-left corner, in scene pixels,
     * |value| <= EVOREG_MAX_DIMENSION, max - min <= EVOREG_MAX_DIMENSION
     * (the fixed build's Q16.16 range). Default: every position at which the
     * smallest footprint lies wholly inside the scene, [0, Ws - fw(s_min)]
     * and [0, Hs - fh(s_min)]. */
    int32_t x_min, x_max;
    int32_t y_min, y_max;

    /* Hard scale limits, 0 < s_min <= s_max, finite. Default: s_min makes the
     * footprint's short side 8 px (or 1 if the template is shorter than 8
     * px); s_max is the largest scale at which the footprint fits the scene. */
    evoreg_real s_min, s_max;

    /* c, the error added per footprint pixel outside the scene; in
     * [0, 30000]. Default 1000. */
    evoreg_real penalty;

    /* Most objective evaluations a registration may use, or 0 (the
     * default) for the library's choice, evoreg_budget(): EVOREG_BUDGET
     * (1000, the paper's) without an angle range, EVOREG_TURNED_BUDGET
     * (4000) with one, whose four-parameter polish the paper's budget cuts
     * short in most runs (README, Turned templates). (0 was refused with
     * EVOREG_ERR_BUDGET before; no budget is refused now.) With a
     * pixel_budget (the default), it bounds the work outside evaluations
     * too (coarse evaluations, the pyramid's levels, the exhaustive's
     * bounds) to 2^24 + budget * 2 * scene_w * scene_h units: its pixel
     * comparisons, and 128 for each step of it (a coarse evaluation, a row
     * of bounds); with pixel_budget 0, as in the paper, it counts
     * evaluations only. Every method stops when it is spent (stop =
     * EVOREG_STOP_BUDGET). What the methods use: see README, Measured. */
    uint32_t budget;

    /* Seed of the run's random number generator (PCG32): equal seeds and
     * inputs give bit-identical results. Default 1. */
    uint64_t seed;

    /* Resampled templates kept in the workspace, one per footprint size, so
     * that a repeated footprint costs one SSD pass: a pool of cache_slots *
     * fw(s_max) * fh(s_max) bytes (each rounded to 16) and 8 records a slot,
     * filled first in, first out, each entry taking its own footprint's
     * bytes, so it holds many small footprints or a few large ones.
     * 1..1024. Default 4. */
    uint32_t cache_slots;

    /* Exhaustive method. It walks every footprint size between s_min and
     * s_max (each at the middle of its scale interval; ascending) and, for
     * each, every position of the bounds (y outer, x inner), and returns the
     * objective's exact global minimum, the first in that order among equal
     * errors; a lower bound from block sums (successive elimination) skips
     * the positions it proves cannot win, so that it evaluates few. First
     * (at grid_stride 1) the pyramid search's candidates and a descent from
     * the best give it an incumbent, as budgeted evaluations; the positions
     * the bound does not skip are evaluated privately (counted in
     * preprocess_*), and each new best again through the budget. grid_stride: step between positions,
     * 1..EVOREG_MAX_DIMENSION, default 1 (exact; larger is a coarser walk,
     * exact only over its own positions). scale_step: in (0, 30000], fewer
     * than 2^24 steps over [s_min, s_max], default 0.01; used only by the
     * library's own analytic problems (registration walks the sizes). */
    int32_t grid_stride;
    evoreg_real scale_step;

    /* The other methods' parameters; evoreg_config_init fills the paper's
     * presets. */
    evoreg_simplex_config simplex;
    evoreg_annealing_config annealing;
    evoreg_genetic_config genetic;
    evoreg_swarm_config swarm;

    /* Optional progress callback (NULL: none) and its first argument. */
    evoreg_progress_fn progress;
    void *progress_user;

    /* The method's pre-processing; ignored by exhaustive and auto (auto
     * always runs the pyramid search). Default EVOREG_PREPROCESS_PYRAMID. */
    evoreg_preprocess preprocess;
    evoreg_pyramid_config pyramid;

    /* Most pixel comparisons (the sum of fw * fh over every evaluation at
     * every level and stage) a registration may use; 0: no limit. It bounds
     * all the work, pre-processing included: a run stops (stop =
     * EVOREG_STOP_PIXEL_BUDGET) before an evaluation that would pass it.
     * Default: 4096 per scene pixel (what the methods use: see README,
     * Measured). */
    uint64_t pixel_budget;

    /* Most bytes the workspace may take; 0: no limit (the default). With a
     * limit, evoreg_workspace_size() plans the run to fit it and reports
     * at most the limit (so a static buffer of the limit's size will do):
     * what the default keeps for speed (resampled footprints, the pyramid's
     * finer levels) is kept while it fits and otherwise made a row at a
     * time as it is read. The results are bit for bit the default's; only
     * the time grows (see README, Measured). EVOREG_ERR_WORKSPACE if not
     * even the irreducible part fits: the size table, candidates and row
     * buffers, room in the cache for the pyramid scans' small footprints,
     * the method's scratch, the simplex grid's images; the exhaustive
     * method streams nothing. */
    uint64_t workspace_limit;

    /* 1: finish with a proof, within the budget, that the result is the
     * objective's exact minimum over every footprint size between the scale
     * limits and every position of the bounds (the exhaustive method's walk
     * and lower bounds, pruning from the result; a better pose it meets
     * becomes the result): the result's certified field. The workspace then
     * holds the exhaustive's scratch too (EVOREG_EXHAUSTIVE_BYTES of its
     * cover). With rotation the proof is the exhaustive's turned walk
     * (angle_min, angle_max): over every size, every angle of its grid and
     * every position, from the result, which it proves no worse than any
     * of those poses (the grid's angles, not the continuous angle;
     * EVOREG_EXHAUSTIVE_TURNED_BYTES of scratch). 0 (the default): no proof. Read by every method but the
     * exhaustive, which proves its answer whatever this says; a library
     * built without the exhaustive (EVOREG_METHODS) has no proof and
     * refuses 1 with EVOREG_ERR_CONFIG. */
    int32_t certify;

    /* The objective (see the top of this header): EVOREG_OBJECTIVE_SSD, the
     * paper's, or EVOREG_OBJECTIVE_ZNCC, for a template from another
     * picture; read by every method, the pyramid search and the verdict.
     * The exact exhaustive (and certify) prunes by each objective's own
     * lower bound: SSD's block sums, ZNCC's bound of the correlation by
     * block regression (EVOREG_EXHAUSTIVE_ZNCC_BYTES of scratch).
     * Default EVOREG_OBJECTIVE_ZNCC, which found more of a user's templates
     * with and without another picture's changes (README, "A template from
     * another picture"); the paper's experiment sets SSD. A config from a
     * header without this field (its size ends before it) runs SSD, as the
     * library it was built for did. */
    evoreg_objective objective;

    /* evoreg_register_all() returns no match whose score (evoreg_result)
     * is below it, and ends its list at the first such match; in [-1, 1].
     * Default 0: a pose that correlates with the template no better than
     * chance is no instance of it. evoreg_register() does not read it. */
    evoreg_real min_score;

    /* Which template pixels count: mask.pixels NULL (the default) for all
     * of them, else an image of the template's width and height (its own
     * stride) whose nonzero pixels count. The objective, the pyramid
     * search, the exhaustive and the verdict then read only the footprint
     * pixels that count: footprint pixel (i, j) counts when every template
     * pixel its bilinear sample weighs (evoreg_resample()'s rule: one, two
     * or four) counts, so that no pixel that does not count (an occluder,
     * a background) enters a sum; the error's n_in and n_out are the
     * counting pixels inside and outside the scene. A pyramid level's
     * template pixel counts when two or more of the four below it count,
     * and is then their mean (as the simplex grid's coarse template pixel
     * counts when every pixel of its block counts). A mask that
     * counts every pixel runs as none (the same results and workspace, bit
     * for bit). EVOREG_ERR_MASK for a mask of another size, a stride below
     * its width or one that counts no pixel. Away from scale 1 a footprint
     * pixel weighs two template pixels a side, so a mask's parts thinner
     * than two pixels (a line, a checkerboard, scattered pixels) count
     * nowhere: a footprint none of whose pixels counts has an error worse
     * than any other (it matches nothing) and is never settled, so the
     * verdict is not reliable. A run with a mask keeps its resampled
     * footprints' masks beside them (the cache's bytes twice: see
     * EVOREG_MASK_CACHE_BYTES) and the template levels' masks, and streams
     * nothing (a workspace_limit below its default workspace is refused);
     * the pyramid scans footprint by footprint, and the exhaustive has no
     * lower bound (it evaluates every pose). The mask's pixels must stay
     * valid and unchanged during the call, as the images'. A library
     * compiled with EVOREG_MASKS defined 0 (a firmware that never masks
     * its template carries no mask code) refuses a mask with
     * EVOREG_ERR_CONFIG. */
    evoreg_image mask;

    /* The footprint's angle (evoreg_turned_pose's convention), in degrees:
     * an inclusive range, -180 <= angle_min <= angle_max <= 180, finite;
     * [-180, 180] for any turn. Default [0, 0]: no rotation, the paper's
     * three-parameter search, with today's results and speed bit for bit.
     * With a range other than [0, 0], every search runs over (x, y, s,
     * angle): auto's pyramid search tries the angles at each level by the
     * footprint's radius there (a step that moves its rim about a pixel)
     * after ranking positions and sizes by a bound no turn beats (the
     * means and spreads of rings about the footprint's centre), then polishes in
     * four dimensions; the simplex, annealing, genetic and swarm methods
     * search the angle as a fourth continuous coordinate (the simplex five
     * vertices). The result's angle, centre_x and centre_y say where it is.
     * The exhaustive method (and certify) walks a grid of angles: for each
     * footprint size f, lo + k step while <= hi, and hi (unless hi - lo is
     * a full turn), step = max(1, floor(3754936 / diagonal)) in Q16.16
     * degrees (the turn that moves the rim, half the diagonal from the
     * centre, at most half a pixel; lo, hi the range's ends in Q16.16), so
     * its proof covers those angles, not the continuous angle. Its
     * incumbent is auto's turned search and polish (run first, as auto's
     * pre-processing; their pose may lie off the grid), and the result is
     * the least (error, walk order: size, angle, y, x) of the grid's poses,
     * unless that incumbent's error is strictly lower. The SSD objective
     * without a mask prunes by block bounds of each turned footprint;
     * with ZNCC or a mask every pose of the grid is evaluated. Its scratch
     * is EVOREG_EXHAUSTIVE_TURNED_BYTES. The cost grows with the angles
     * (about 570 for a 64 px footprint over [-180, 180]): README, "The API
     * in short" (its turned runs) and doc/spec.md, Rotation.
     * Refused with rotation (EVOREG_ERR_CONFIG): the simplex's grid
     * pre-processing. evoreg_register_all()
     * with rotation returns its first match alone. A library compiled with
     * EVOREG_ROTATION defined 0 (a firmware that never turns its template)
     * refuses any range but [0, 0] with EVOREG_ERR_CONFIG. A config from a
     * header without these fields (its size ends before angle_max) runs
     * without rotation. */
    evoreg_real angle_min, angle_max;
} evoreg_config;

/* Fill *cfg with the defaults above for a scene_w x scene_h scene and a
 * tmpl_w x tmpl_h template. EVOREG_ERR_NO_FIT if even the smallest default
 * footprint is larger than the scene. */
EVOREG_API evoreg_status evoreg_config_init(evoreg_config *cfg, int32_t scene_w, int32_t scene_h,
                                 int32_t tmpl_w, int32_t tmpl_h);

/* The library's choices of cfg.budget 0: the paper's budget for the
 * three-parameter search, and one for a search over the angle too, which
 * 2 of the 1,290 turned runs of the README's benchmarks reach. */
#define EVOREG_BUDGET 1000u
#define EVOREG_TURNED_BUDGET 4000u

/* The evaluation budget a registration with this config uses: cfg.budget,
 * or where it is 0 the library's choice (EVOREG_TURNED_BUDGET with an
 * angle range other than [0, 0], else EVOREG_BUDGET). 0 if cfg is NULL or
 * its size field is not one this library takes. */
EVOREG_API uint32_t evoreg_budget(const evoreg_config *cfg);

/* ---- Workspace ---------------------------------------------------------- */

/* Bytes of workspace evoreg_register() and evoreg_evaluate() need for this
 * config and these image sizes; the config is validated as they would. A
 * smaller workspace is refused with EVOREG_ERR_WORKSPACE. (The same sums as
 * compile-time constants, for a static buffer: EVOREG_WORKSPACE_SIZE in the
 * static-linking section.) */
EVOREG_API evoreg_status evoreg_workspace_size(const evoreg_config *cfg, int32_t scene_w,
                                    int32_t scene_h, int32_t tmpl_w, int32_t tmpl_h,
                                    size_t *size);

/* ---- The objective ------------------------------------------------------ */

typedef struct evoreg_evaluation {
    evoreg_error error; /* the objective at the pose */
    int32_t fw, fh;     /* the footprint size */
    uint64_t n_in;      /* footprint pixels inside the scene */
    uint64_t n_out;     /* footprint pixels outside the scene */
} evoreg_evaluation;

/* The objective at one pose. Any x, y with |x|, |y| <= EVOREG_MAX_DIMENSION
 * is allowed (pixels off the scene are penalised); s must lie in
 * [cfg->s_min, cfg->s_max], else EVOREG_ERR_POSE. The workspace is sized by
 * evoreg_workspace_size(). */
EVOREG_API evoreg_status evoreg_evaluate(const evoreg_image *scene, const evoreg_image *tmpl,
                              const evoreg_config *cfg, evoreg_pose pose,
                              void *workspace, size_t workspace_size,
                              evoreg_evaluation *out);

/* The objective at a turned pose (evoreg_turned_pose): as
 * evoreg_evaluate(), the footprint turned by pose.angle, which must be 0 or
 * lie in [cfg->angle_min, cfg->angle_max] (else EVOREG_ERR_POSE: the
 * workspace holds a turned footprint only for a config with a range;
 * evoreg_evaluate() is angle 0 whatever the range); fw and fh are
 * the unturned footprint's size, n_in and n_out the turned footprint's
 * pixels (which for angles other than multiples of 90 degrees are not fw
 * * fh). At angle 0 it equals evoreg_evaluate() bit for bit. A library
 * built with EVOREG_ROTATION 0 takes angle 0 alone. */
EVOREG_API evoreg_status evoreg_evaluate_turned(const evoreg_image *scene,
                                                const evoreg_image *tmpl,
                                                const evoreg_config *cfg,
                                                evoreg_turned_pose pose, void *workspace,
                                                size_t workspace_size, evoreg_evaluation *out);

/* ---- Registration ------------------------------------------------------- */

typedef struct evoreg_result {
    evoreg_pose pose;             /* best pose evaluated */
    evoreg_error error;           /* its error */
    int32_t fw, fh;               /* its footprint; effective scales are
                                     fw / W and fh / H */
    /* Budgeted (full-resolution) evaluations, <= cfg->budget. 0 if the
     * pixel budget, the budget's allowance for coarse work (stop =
     * EVOREG_STOP_BUDGET) or the callback stopped the run before the
     * first: then
     * no pose was evaluated, pose is (x_min, y_min, s_min), error is the
     * largest value of evoreg_error and reliable is 0. */
    uint32_t evaluations;
    uint64_t pixel_comparisons;   /* sum of fw * fh over every evaluation at
                                     every level, <= cfg->pixel_budget; a pose
                                     evaluated again is counted again, though
                                     the library may answer it from memory */
    /* Work outside the budgeted evaluations: the pyramid's coarse levels,
     * the simplex grid's coarse evaluations, the exact exhaustive's bounds;
     * their count and their pixel comparisons (part of pixel_comparisons). */
    uint64_t preprocess_evaluations;
    uint64_t preprocess_pixel_comparisons;
    uint32_t restarts;            /* simplex: starts refined after the first;
                                     annealing: restarts */
    evoreg_stop stop;             /* why the method stopped */
    /* Nonzero if a coordinate or an error reached the limit of its number
     * format during the run: in the fixed build, a Q format's end
     * (saturated instead of wrapping); in the float build, infinity or NaN.
     * The result is then less trustworthy. */
    int32_t saturated;

    /* The verdict. score: the zero-mean normalised cross-correlation of the
     * scene under the footprint (pixels inside the scene) with the resampled
     * template, in [-1, 1], independent of contrast and brightness (0 if
     * either is flat). rival_score: the same score at the best-valued start
     * (after the polish) or pyramid candidate well separated from the result
     * (see evoreg_pyramid_config), or, where that leaves the result
     * reliable, at a rival that a scan at the result's footprint finds if
     * it scores higher: without the pyramid's candidates (with an angle
     * range: where the turned search, whose final candidates are few, gave
     * the starts), the best match well separated from the result anywhere
     * in the bounds; and a repeated pattern's nearest copy (nearer than
     * well separated, more than 2 px away). With an angle range each scan
     * is at the result's footprint turned by its angle. Each scan takes the best three local minima of the SSD on a
     * sparse grid of about 64 of the footprint's pixels, at corners a step
     * apart (the longest power-of-two shift at which the template still
     * correlates 1/2 with itself), each settled by a descent over
     * positions; charged like the settled test. -1 if the run had none, so that any
     * score passes the rival test. settled: 1 if a discrete descent from
     * the pose (the six footprint sizes either way, each at every corner
     * within 1 px of the one that keeps the centre; at most 8 steps, charged to pixel_budget only and
     * counted in pixel_comparisons) ends within 1 px and 1 footprint px of
     * it, and every pose just beyond that tolerance of the minimum it ends
     * on (corner and footprint sides within 2 px of the minimum's, not all
     * within 1) has an error at least EVOREG_SETTLED_RISE times the
     * minimum's (else a near pose the objective rates almost as well may be
     * the right one); 0 if it moves
     * further or the objective rises less, if it does not fit the pixel budget or
     * twice the work the run did before it (not started when its first
     * step alone would not fit), or if the callback stopped the run: a pose
     * short of its minimum is not a converged match, and a verdict never
     * costs more than twice its search. reliable: 1 if settled, score >=
     * EVOREG_RELIABLE_SCORE and the rival's mismatch is at least
     * EVOREG_RELIABLE_RIVAL_RATIO times the result's, 1 - rival_score >=
     * ratio * (1 - score), and the rival's error is above
     * EVOREG_SETTLED_RISE times the result's (a repeated pattern's copies
     * score alike near 1, where the ratio is noise), else 0. How often a
     * reliable pose is wrong, and a right one rejected: see README,
     * Measured ("The verdict"). */
    evoreg_real score;
    evoreg_real rival_score;
    int32_t settled;
    int32_t reliable;

    /* 1 if the run proved the pose the objective's exact minimum over the
     * whole search space (every footprint size between the scale limits,
     * every position of the bounds; among equal errors the first in the
     * exhaustive's walk order): the exhaustive method at grid_stride 1 when
     * it completes, any other with cfg->certify when the proof finished
     * within the budget; else 0. Written only for a caller whose config has
     * the certify field (cfg->size): an older header's result ends before
     * it. */
    int32_t certified;

    /* The pose's angle in degrees (0 without rotation) and the footprint's
     * centre in scene pixel coordinates, (x + fw/2, y + fh/2), the point
     * it is turned about (evoreg_turned_pose). Written only for a caller
     * whose config has angle_max (cfg->size): an older header's result
     * ends before them. */
    evoreg_real angle;
    evoreg_real centre_x, centre_y;
} evoreg_result;

/* The verdict's thresholds (see evoreg_result). */
#define EVOREG_RELIABLE_SCORE 0.8
#define EVOREG_RELIABLE_RIVAL_RATIO 2.0
/* The rise the objective must show just beyond a settled pose's tolerance:
 * the result's error and a quarter more (its trade-off: see README,
 * Measured, "The verdict"). */
#define EVOREG_SETTLED_RISE 1.25
/* The score threshold in the build's own numbers (an evoreg_real: float,
 * or Q16.16 in the fixed build), the value the library compares a score
 * with: res.score >= EVOREG_RELIABLE_SCORE_REAL holds in either build
 * exactly when the verdict's score test passes. (res.score >=
 * EVOREG_RELIABLE_SCORE, a double, is right in the float build alone: in
 * the fixed build it compares the raw integer.) The ratio and the rise are
 * pure numbers, right as they are in either build:
 *     EVOREG_REAL(1) - res.rival_score >=
 *         EVOREG_RELIABLE_RIVAL_RATIO * (EVOREG_REAL(1) - res.score)
 * To print a result's numbers in either build, convert them:
 * EVOREG_REAL_TO_DOUBLE(res.score), EVOREG_ERROR_TO_DOUBLE(res.error). */
#define EVOREG_RELIABLE_SCORE_REAL EVOREG_REAL(EVOREG_RELIABLE_SCORE)

/* Run cfg->method and write the best pose it evaluated to *result. */
EVOREG_API evoreg_status evoreg_register(const evoreg_image *scene, const evoreg_image *tmpl,
                              const evoreg_config *cfg, void *workspace,
                              size_t workspace_size, evoreg_result *result);

/* ---- Every instance ---------------------------------------------------- */

/* The matches of a template that occurs more than once in the scene (a
 * board with three identical chips): up to `capacity` of them, 1..
 * EVOREG_MAX_CANDIDATES, into results[0 .. *count). results[0] is
 * evoreg_register()'s result for the same inputs, bit for bit. The others
 * come from a search for every instance, run before the registration in a
 * run of its own (the config's budget, pixel_budget and callback; its work
 * is counted in no result): the pyramid search's scans
 * (evoreg_pyramid_config), each band then carrying every candidate its
 * list keeps (4 x cfg->pyramid.candidates local minima, well separated:
 * raise candidates to carry more) down to full resolution, where the
 * objective ranks them, rather than the best few the registration's
 * search carries (its coarse errors rank one match well, not several: a
 * copy at a size between the scanned ones errs there as much as clutter
 * does). Its best EVOREG_MAX_CANDIDATES well separated, with the
 * registration's own final candidates merged in, are the further matches'
 * candidates: each that is not results[0]'s match is polished by the
 * descent of the registration's own polish (wide steps, until no neighbour
 * is better) in a run of its own, within the config's budget and
 * pixel_budget; a candidate may lie inside a copy rather than on it (a
 * smaller footprint matching part of it), so the footprints up to twice its
 * sides that contain the polished one are then scanned (a sampled
 * comparison on a grid of their positions, at every other size; the best
 * few judged by the objective, the best descended over positions: work
 * charged to the pixel budget, outside the evaluation budget, as the
 * pyramid's), and the pose found polished in turn if it errs less. Those
 * polished are taken best error first, each unless
 * it is the same match as one taken before it, results[0] included. Two
 * poses are the same match when their footprints' sides are within a
 * quarter of each other and their centres within half the smaller short
 * side of each other on both axes (the pyramid's "well separated",
 * negated), so that no two matches returned are the same match. A
 * registration that does not run the pyramid search (the exhaustive,
 * cfg->preprocess NONE or GRID) returns its one result.
 *
 * Each further match carries its own pose, error, fw, fh and verdict, the
 * verdict of evoreg_register() at its pose in a run of its own (its
 * polish again, then the verdict, within the config's budgets), but for
 * the rival: the best candidate well separated from this match and from
 * every match before it (results[0]'s rival is well separated from
 * results[0] alone, as evoreg_register()'s). So reliable says that a
 * match stands clear of every pose after it: where copies score alike,
 * only the last of them may be reliable; judge copies by their score. Its
 * evaluations, pixel_comparisons and preprocess_* count that run alone,
 * its restarts are 0, stop and saturated are that run's, certified is 0
 * (that run polishes the candidate and the pose its scan found again, and
 * does not repeat the scan). The call's further work (the search for
 * every instance, polishing and scanning around every candidate, those not
 * returned too) is counted in no result; with capacity 1 there is none.
 *
 * The list ends early at the first match whose score is below
 * cfg->min_score (results[0] too: then *count is 0), when the candidates
 * run out, or when a run stops before its polish ends (the budget, the
 * pixel budget or the callback; a callback's stop ends the call; where the
 * search for every instance stops, the registration's own candidates are
 * the further matches', and the registration runs as evoreg_register()). The
 * workspace is evoreg_register()'s (evoreg_workspace_size()); no memory
 * besides. Deterministic, as evoreg_register(). EVOREG_ERR_NULL if results
 * or count is NULL, EVOREG_ERR_CAPACITY for a capacity outside 1..
 * EVOREG_MAX_CANDIDATES, then evoreg_register()'s statuses; on any status
 * but EVOREG_OK nothing is written, and on EVOREG_OK only results[0 ..
 * *count) and *count. */
EVOREG_API evoreg_status evoreg_register_all(const evoreg_image *scene, const evoreg_image *tmpl,
                                             const evoreg_config *cfg, void *workspace,
                                             size_t workspace_size, evoreg_result *results,
                                             uint32_t capacity, uint32_t *count);

/* ---- Layout ------------------------------------------------------------ */

/* The offset and size in bytes of `field` of the public struct `type`
 * ("evoreg_config", "pixel_budget"; a nested field as "swarm.inertia"), or
 * with field NULL offset 0 and the struct's size: so that a binding in
 * another language checks its copy of the structs against the library it
 * loaded. EVOREG_ERR_UNKNOWN_NAME for a name the header does not declare. */
EVOREG_API evoreg_status evoreg_layout(const char *type, const char *field, size_t *offset,
                                       size_t *size);

#ifdef __cplusplus
}
#endif

#endif /* EVOREG_H */

/* ==== Static linking only ================================================
 *
 * What follows describes this version of the library: the workspace
 * sizing macros, which count the bytes of its internal layout, the table
 * of the config's limits as its validation applies them, and a detail of
 * the config's layout (its smallest accepted size). A later library may
 * need more workspace for the same call or take wider ranges, so a
 * program that relies on them must be
 * built with the header of the library it runs with: linked statically (a
 * firmware's static workspace, tests that check the library against its
 * own tables). Everything above is the stable API (evoreg_workspace_size()
 * is the stable way to size a workspace). Define EVOREG_STATIC_LINKING_ONLY
 * before including this header to see this section; it may be included
 * again with the macro defined after an include without it. */
#if defined(EVOREG_STATIC_LINKING_ONLY) && !defined(EVOREG_H_STATIC_LINKING_ONLY)
#define EVOREG_H_STATIC_LINKING_ONLY

/* ---- Workspace sizes ----------------------------------------------------- */

/* Bytes of workspace a call needs, as integer constant expressions for a
 * static buffer:
 *
 *   EVOREG_WORKSPACE_SIZE(EVOREG_CACHE_BYTES(fw_max, fh_max, cache_slots),
 *                         scratch)
 *
 * where fw_max x fh_max is the footprint at s_max (evoreg_footprint()) and
 * scratch is what the method needs besides the footprint cache: its
 * pre-processing's bytes plus its own,
 *   pre-processing PYRAMID (and auto): EVOREG_PYRAMID_BYTES(scene_w, scene_h,
 *            tmpl_w, tmpl_h, fw_max, fh_max, pyramid.candidates), plus
 *            EVOREG_ZNCC_BYTES(scene_w) with the ZNCC objective
 *   pre-processing GRID (simplex): EVOREG_PREPROCESS_BYTES(scene_w, scene_h,
 *            tmpl_w, tmpl_h, preprocess_factor)   (the box-filtered images)
 *   pre-processing NONE: 0
 *   own: genetic: EVOREG_POPULATION_BYTES(P)   swarm: EVOREG_POPULATION_BYTES(size)
 *        exhaustive: EVOREG_EXHAUSTIVE_BYTES(cover_w, cover_h) (below); with
 *          rotation EVOREG_EXHAUSTIVE_TURNED_BYTES(scene_w, scene_h, fw_max,
 *          fh_max) instead, and the auto method's pyramid and turned
 *          search (its incumbent), as auto's
 *        others: 0
 *   with rotation (an angle range other than [0, 0]): plus
 *        EVOREG_TURNED_BYTES(fw_max, fh_max) (a turned footprint's pixels
 *        and mask over its box, its rows' spans), and with auto EVOREG_TURNED_SEARCH_BYTES(
 *        scene_w, fw_max, fh_max)
 * evoreg_workspace_size() reports the same sum for the same values. */
#define EVOREG_WORKSPACE_ALIGN 16
#define EVOREG_ROUND_UP_(n) (((size_t)(n) + 15u) & ~(size_t)15u)
#define EVOREG_CACHE_BYTES(fw_max, fh_max, cache_slots)    \
    (EVOREG_ROUND_UP_((size_t)(cache_slots) * 128u) +     \
     (size_t)(cache_slots) * EVOREG_ROUND_UP_((size_t)(fw_max) * (size_t)(fh_max)))
#define EVOREG_PREPROCESS_BYTES(scene_w, scene_h, tmpl_w, tmpl_h, factor)                 \
    (EVOREG_ROUND_UP_((size_t)((scene_w) / (factor)) * (size_t)((scene_h) / (factor))) + \
     EVOREG_ROUND_UP_((size_t)((tmpl_w) / (factor)) * (size_t)((tmpl_h) / (factor))))
/* The pyramid search (an upper bound that evoreg_workspace_size() reports
 * as it is): both images' levels, the footprint-size table, the bands'
 * candidates and a row of sums. */
/* A band's candidates on the way down: up to four times pyramid.candidates
 * while they stay within the margin a coarse level cannot resolve. */
#define EVOREG_PYRAMID_BAND_(candidates) (4u * (size_t)(candidates))
/* The candidate lists: a band per level and one more, two more than the
 * levels, which a scene of short side n allows while n >> level keeps 4 px
 * (the least min_side). */
#define EVOREG_SHORT_(w, h) ((w) < (h) ? (w) : (h))
/* With rotation: a turned footprint's pixels and mask over its box, its
 * rows' spans (8 bytes a row) and a 128-byte record, and auto's turned
 * search's ring map, score rows and lists and eight more turned
 * footprints of up to half the size (a
 * descent's step turns the template by three angles at three sizes; the
 * bound evoreg_workspace_size() reports). */
#define EVOREG_TURNED_BYTES(fw_max, fh_max)                                              \
    (128u + EVOREG_ROUND_UP_(2u * (((size_t)(fw_max) + (size_t)(fh_max)) *                \
                                      ((size_t)(fw_max) + (size_t)(fh_max)) / 2u +       \
                                  3u * ((size_t)(fw_max) + (size_t)(fh_max)) + 9u)) +    \
     EVOREG_ROUND_UP_(8u * ((size_t)(fw_max) + (size_t)(fh_max) + 4u)))
#define EVOREG_TURNED_SEARCH_BYTES(scene_w, fw_max, fh_max)                              \
    (EVOREG_ROUND_UP_((size_t)(fw_max) * (size_t)(fh_max)) +                             \
     EVOREG_ROUND_UP_((size_t)(fw_max) * (size_t)(fh_max) * sizeof(size_t)) + 144u + 1856u + \
     32u * 16u * 12u +                                                                   \
     EVOREG_ROUND_UP_(3u * (size_t)(scene_w) * sizeof(evoreg_error)) + 256u * 24u +     \
     (128u + 16u) * 24u + 8u * EVOREG_TURNED_BYTES(((fw_max) + 1u) / 2u, ((fh_max) + 1u) / 2u))
#define EVOREG_PYRAMID_LISTS_(scene_w, scene_h)                                                \
    (2u + (EVOREG_SHORT_(scene_w, scene_h) >= 8) + (EVOREG_SHORT_(scene_w, scene_h) >= 16) +   \
     (EVOREG_SHORT_(scene_w, scene_h) >= 32) + (EVOREG_SHORT_(scene_w, scene_h) >= 64) +       \
     (EVOREG_SHORT_(scene_w, scene_h) >= 128) + (EVOREG_SHORT_(scene_w, scene_h) >= 256) +     \
     (EVOREG_SHORT_(scene_w, scene_h) >= 512) + (EVOREG_SHORT_(scene_w, scene_h) >= 1024) +    \
     (EVOREG_SHORT_(scene_w, scene_h) >= 2048) + (EVOREG_SHORT_(scene_w, scene_h) >= 4096))
#define EVOREG_PYRAMID_BYTES(scene_w, scene_h, tmpl_w, tmpl_h, fw_max, fh_max, candidates) \
    ((size_t)(scene_w) * (size_t)(scene_h) / 3u + (size_t)(tmpl_w) * (size_t)(tmpl_h) / 3u +   \
     320u + EVOREG_PYRAMID_LISTS_(scene_w, scene_h) *                                           \
                EVOREG_ROUND_UP_(EVOREG_PYRAMID_BAND_(candidates) * 16u) +                     \
     EVOREG_ROUND_UP_(((size_t)(fw_max) + (size_t)(fh_max)) * 8u) +                             \
     EVOREG_ROUND_UP_(((size_t)(fw_max) + (size_t)(fh_max)) * 4u) +                             \
     EVOREG_ROUND_UP_((size_t)(scene_w) * 4u))
/* With cfg.mask the cache keeps each footprint's mask beside it, in place
 * of EVOREG_CACHE_BYTES:
 *   EVOREG_MASK_CACHE_BYTES(fw_max, fh_max, cache_slots)
 * and the pyramid search (pre-processing PYRAMID and auto) adds the
 * template levels' masks: EVOREG_MASK_LEVEL_BYTES(tmpl_w, tmpl_h), */
#define EVOREG_MASK_CACHE_BYTES(fw_max, fh_max, cache_slots) \
    EVOREG_CACHE_BYTES(fw_max, 2u * (size_t)(fh_max), cache_slots)
#define EVOREG_MASK_LEVEL_BYTES(tmpl_w, tmpl_h) \
    ((size_t)(tmpl_w) * (size_t)(tmpl_h) / 3u + 176u)
/* and the simplex's grid (pre-processing GRID) its coarse template's mask:
 * EVOREG_MASK_GRID_BYTES(tmpl_w, tmpl_h, preprocess_factor). */
#define EVOREG_MASK_GRID_BYTES(tmpl_w, tmpl_h, factor) \
    EVOREG_ROUND_UP_((size_t)((tmpl_w) / (factor)) * (size_t)((tmpl_h) / (factor)))
/* With cfg.objective EVOREG_OBJECTIVE_ZNCC the pyramid search (pre-processing
 * PYRAMID and auto) adds its rows of prefix sums:
 *   EVOREG_ZNCC_BYTES(scene_w) */
#define EVOREG_ZNCC_BYTES(scene_w) (EVOREG_ROUND_UP_(((size_t)(scene_w) + 2u) * 24u) + 64u)
/* A swarm's particle: three points of four coordinates (x, y, s, angle),
 * an error and an index. */
#ifdef EVOREG_FIXED_POINT
#define EVOREG_AGENT_BYTES_ 64u  /* Q16.16 genes and a 64-bit error */
#else
#define EVOREG_AGENT_BYTES_ 56u
#endif
#define EVOREG_POPULATION_BYTES(n) EVOREG_ROUND_UP_((size_t)(n) * EVOREG_AGENT_BYTES_)
/* The exact exhaustive's integral image, over the scene region its
 * footprints can cover, its template block sums and its block grids:
 *   EVOREG_EXHAUSTIVE_BYTES(EVOREG_EXHAUSTIVE_COVER(scene_w, x_min, x_max, fw_max),
 *                           EVOREG_EXHAUSTIVE_COVER(scene_h, y_min, y_max, fh_max)) */
#define EVOREG_CLAMP_(v, n) ((v) < 0 ? 0 : ((v) > (long long)(n) ? (long long)(n) : (v)))
#define EVOREG_EXHAUSTIVE_COVER(scene_len, lo, hi, f_max)                  \
    (EVOREG_CLAMP_((long long)(hi) + (long long)(f_max), (scene_len)) - \
     EVOREG_CLAMP_((long long)(lo), (scene_len)))
#define EVOREG_EXHAUSTIVE_BYTES(cover_w, cover_h) \
    (EVOREG_ROUND_UP_((size_t)((cover_w) + 1) * (size_t)((cover_h) + 1) * 4u) + 2720u)
/* With the zero-mean objective (EVOREG_OBJECTIVE_ZNCC) and no mask, its
 * bound's two integral images and its template block terms instead:
 *   EVOREG_EXHAUSTIVE_ZNCC_BYTES(cover_w, cover_h), the same covers */
#define EVOREG_EXHAUSTIVE_ZNCC_BYTES(cover_w, cover_h) \
    (EVOREG_ROUND_UP_((size_t)((cover_w) + 1) * (size_t)((cover_h) + 1) * 8u) + 672u)
/* With rotation (an angle range other than [0, 0]), the turned walk's
 * instead, whatever the objective: the whole scene's integral image, one
 * turned footprint of the largest size (EVOREG_TURNED_BYTES), its blocks
 * (16 bytes each, fewer than a third of the largest box's pixels), its
 * geometry (its rows' spans and its rows' and columns' pixel counts, 16
 * bytes for each of fw_max + fh_max + 5 lines) and a byte a scene pixel
 * (which positions a group of angles keeps):
 *   EVOREG_EXHAUSTIVE_TURNED_BYTES(scene_w, scene_h, fw_max, fh_max) */
#define EVOREG_TURNED_BOX_(fw, fh)                                                  \
    (((size_t)(fw) + (size_t)(fh)) * ((size_t)(fw) + (size_t)(fh)) / 2u +            \
     3u * ((size_t)(fw) + (size_t)(fh)) + 9u)
#define EVOREG_EXHAUSTIVE_TURNED_BYTES(scene_w, scene_h, fw_max, fh_max)                \
    (EVOREG_ROUND_UP_((size_t)((scene_w) + 1) * (size_t)((scene_h) + 1) * 4u) +          \
     EVOREG_TURNED_BYTES(fw_max, fh_max) +                                                \
     EVOREG_ROUND_UP_(16u * (EVOREG_TURNED_BOX_(fw_max, fh_max) / 3u + 3u)) +            \
     EVOREG_ROUND_UP_(8u * ((size_t)(fw_max) + (size_t)(fh_max) + 5u)) +                 \
     2u * EVOREG_ROUND_UP_(4u * ((size_t)(fw_max) + (size_t)(fh_max) + 5u)) +            \
     EVOREG_ROUND_UP_((size_t)(scene_w) * (size_t)(scene_h)))
/* The registration's own state (its images, settings, the pyramid's and the
 * candidates' records), placed at the workspace's start rather than on the
 * stack, so that a firmware's stack need not hold it: a bound of the
 * library's struct for the build and the pointer size (static_assert in
 * registration.cpp, within 64 bytes of it on the builds it is tested on). */
#ifdef EVOREG_FIXED_POINT
#define EVOREG_STATE_BYTES EVOREG_ROUND_UP_(1872u + 180u * sizeof(void *))
#else
#define EVOREG_STATE_BYTES EVOREG_ROUND_UP_(1720u + 180u * sizeof(void *))
#endif
#define EVOREG_WORKSPACE_SIZE(cache_bytes, scratch_bytes)                         \
    ((size_t)EVOREG_WORKSPACE_ALIGN - 1u + EVOREG_STATE_BYTES + (size_t)(cache_bytes) + \
     (size_t)(scratch_bytes))

/* ---- The config ---------------------------------------------------------- */

/* The smallest config size a library accepts: that of the first layout
 * with the size field, which ended at pixel_budget (see evoreg_config's
 * size). */
#define EVOREG_CONFIG_SIZE_MIN (offsetof(evoreg_config, pixel_budget) + sizeof(uint64_t))

/* The range of every numeric config field that EVOREG_ERR_CONFIG guards (and
 * the budget, EVOREG_ERR_BUDGET, whose row now refuses no value), as
 * validation applies it: the library's
 * one check of them expands this table (evoreg_config's field comments say
 * the same; a test checks each row against the library, at and beyond both
 * ends):
 *   X(field, method, kind, lo, hi, flags)
 * method: a method that reads the field (its value matters only then);
 * kind: EVOREG_LIMIT_INT or EVOREG_LIMIT_REAL (an evoreg_real); flags:
 * EVOREG_LIMIT_CLOSED, or any of
 *   EVOREG_LIMIT_OPEN_LO / _OPEN_HI  that end excluded;
 *   EVOREG_LIMIT_OR_ZERO  0 accepted as well (genetic.population's: derive
 *                         it from the budget; the budget's: the library's);
 *   EVOREG_LIMIT_EVERY    read by every method (`method` is one of them);
 *   EVOREG_LIMIT_PYRAMID  read by whatever runs the pyramid search (auto,
 *                         or a method with EVOREG_PREPROCESS_PYRAMID).
 * A row without EVERY or PYRAMID is read by its method alone. Not in the
 * table: angle_min <= angle_max (EVOREG_ERR_CONFIG), the scale limits and
 * bounds (their own statuses), pixel_budget
 * (any value), simplex.tolerance_s's reading by annealing too (its
 * convergence), simplex.preprocess_factor's bound by the images' sides with
 * the grid pre-processing, and exhaustive.scale_step's rule of fewer than
 * 2^24 steps. */
#define EVOREG_LIMIT_INT 0
#define EVOREG_LIMIT_REAL 1
#define EVOREG_LIMIT_CLOSED 0
#define EVOREG_LIMIT_OPEN_LO 1
#define EVOREG_LIMIT_OPEN_HI 2
#define EVOREG_LIMIT_OR_ZERO 4
#define EVOREG_LIMIT_EVERY 8
#define EVOREG_LIMIT_PYRAMID 16
#define EVOREG_CONFIG_LIMITS(X)                                                              \
    X(penalty, EVOREG_METHOD_AUTO, EVOREG_LIMIT_REAL, 0, 30000, EVOREG_LIMIT_EVERY)           \
    X(budget, EVOREG_METHOD_AUTO, EVOREG_LIMIT_INT, 1, 4294967295.0,                           \
      EVOREG_LIMIT_EVERY | EVOREG_LIMIT_OR_ZERO)                                              \
    X(cache_slots, EVOREG_METHOD_AUTO, EVOREG_LIMIT_INT, 1, 1024, EVOREG_LIMIT_EVERY)         \
    X(pyramid.min_side, EVOREG_METHOD_AUTO, EVOREG_LIMIT_INT, 4, 64, EVOREG_LIMIT_PYRAMID)      \
    X(pyramid.candidates, EVOREG_METHOD_AUTO, EVOREG_LIMIT_INT, 1, EVOREG_MAX_CANDIDATES,      \
      EVOREG_LIMIT_PYRAMID)                                                                   \
    X(certify, EVOREG_METHOD_AUTO, EVOREG_LIMIT_INT, 0, 1, EVOREG_LIMIT_EVERY)                 \
    X(min_score, EVOREG_METHOD_AUTO, EVOREG_LIMIT_REAL, -1, 1, EVOREG_LIMIT_EVERY)             \
    X(angle_min, EVOREG_METHOD_AUTO, EVOREG_LIMIT_REAL, -180, 180, EVOREG_LIMIT_EVERY)         \
    X(angle_max, EVOREG_METHOD_AUTO, EVOREG_LIMIT_REAL, -180, 180, EVOREG_LIMIT_EVERY)         \
    X(grid_stride, EVOREG_METHOD_EXHAUSTIVE, EVOREG_LIMIT_INT, 1, EVOREG_MAX_DIMENSION,        \
      EVOREG_LIMIT_CLOSED)                                                                   \
    X(scale_step, EVOREG_METHOD_EXHAUSTIVE, EVOREG_LIMIT_REAL, 0, 30000, EVOREG_LIMIT_OPEN_LO) \
    X(simplex.preprocess_factor, EVOREG_METHOD_SIMPLEX, EVOREG_LIMIT_INT, 1, 16,               \
      EVOREG_LIMIT_CLOSED)                                                                   \
    X(simplex.preprocess_scales, EVOREG_METHOD_SIMPLEX, EVOREG_LIMIT_INT, 1, 32767,            \
      EVOREG_LIMIT_CLOSED)                                                                   \
    X(simplex.starts, EVOREG_METHOD_SIMPLEX, EVOREG_LIMIT_INT, 1, EVOREG_MAX_STARTS,           \
      EVOREG_LIMIT_CLOSED)                                                                   \
    X(simplex.tolerance_s, EVOREG_METHOD_SIMPLEX, EVOREG_LIMIT_REAL, 0, 30000,                 \
      EVOREG_LIMIT_OPEN_LO)                                                                  \
    X(annealing.t_start, EVOREG_METHOD_ANNEALING, EVOREG_LIMIT_REAL, 0, 30000,                 \
      EVOREG_LIMIT_CLOSED)                                                                   \
    X(annealing.t_end, EVOREG_METHOD_ANNEALING, EVOREG_LIMIT_REAL, 0, 1, EVOREG_LIMIT_OPEN_LO) \
    X(annealing.stall_iterations, EVOREG_METHOD_ANNEALING, EVOREG_LIMIT_INT, 1, 4294967295.0,  \
      EVOREG_LIMIT_CLOSED)                                                                   \
    X(annealing.initial_step, EVOREG_METHOD_ANNEALING, EVOREG_LIMIT_REAL, 0, 1,                \
      EVOREG_LIMIT_OPEN_LO)                                                                  \
    X(genetic.population, EVOREG_METHOD_GENETIC, EVOREG_LIMIT_INT, 2, 65535,                   \
      EVOREG_LIMIT_OR_ZERO)                                                                   \
    X(genetic.crossovers, EVOREG_METHOD_GENETIC, EVOREG_LIMIT_INT, 0, 65536, EVOREG_LIMIT_CLOSED) \
    X(genetic.mutations, EVOREG_METHOD_GENETIC, EVOREG_LIMIT_INT, 0, 65536, EVOREG_LIMIT_CLOSED) \
    X(genetic.q, EVOREG_METHOD_GENETIC, EVOREG_LIMIT_REAL, 0, 1,                               \
      EVOREG_LIMIT_OPEN_LO | EVOREG_LIMIT_OPEN_HI)                                           \
    X(genetic.shape, EVOREG_METHOD_GENETIC, EVOREG_LIMIT_INT, 1, 16, EVOREG_LIMIT_CLOSED)      \
    X(swarm.size, EVOREG_METHOD_SWARM, EVOREG_LIMIT_INT, 1, 65536, EVOREG_LIMIT_CLOSED)        \
    X(swarm.neighbours, EVOREG_METHOD_SWARM, EVOREG_LIMIT_INT, 1, 65536, EVOREG_LIMIT_CLOSED)  \
    X(swarm.inertia, EVOREG_METHOD_SWARM, EVOREG_LIMIT_REAL, -30000, 30000, EVOREG_LIMIT_CLOSED) \
    X(swarm.c_personal, EVOREG_METHOD_SWARM, EVOREG_LIMIT_REAL, -30000, 30000,                 \
      EVOREG_LIMIT_CLOSED)                                                                   \
    X(swarm.c_neighbour, EVOREG_METHOD_SWARM, EVOREG_LIMIT_REAL, -30000, 30000,                \
      EVOREG_LIMIT_CLOSED)                                                                   \
    X(swarm.random_factors, EVOREG_METHOD_SWARM, EVOREG_LIMIT_INT, 0, 1, EVOREG_LIMIT_CLOSED)  \
    X(swarm.initial_velocity, EVOREG_METHOD_SWARM, EVOREG_LIMIT_REAL, 0, 1, EVOREG_LIMIT_CLOSED) \
    X(swarm.tolerance_s, EVOREG_METHOD_SWARM, EVOREG_LIMIT_REAL, 0, 30000, EVOREG_LIMIT_OPEN_LO)

/* ---- The methods' traits -------------------------------------------------- */

/* What this library's registry says of a method (the same facts its
 * validation and runs follow), so that a program offers each method's
 * settings from the library rather than from a copy. The size rule is
 * evoreg_config's: the caller sets size to sizeof(evoreg_method_traits) as
 * its header declares it; fields are only ever appended; the library takes
 * any size from EVOREG_METHOD_TRAITS_SIZE_MIN to its own and writes no
 * byte past it. */
#define EVOREG_PYRAMID_NEVER 0
#define EVOREG_PYRAMID_WHEN_ASKED 1 /* with cfg.preprocess EVOREG_PREPROCESS_PYRAMID */
#define EVOREG_PYRAMID_ALWAYS 2
typedef struct evoreg_method_traits {
    uint32_t size;
    /* The cfg.preprocess values it accepts, bit 1u << EVOREG_PREPROCESS_*;
     * 0: it does not read cfg.preprocess (any value is ignored). */
    uint32_t preprocessings;
    /* Whether it runs the pyramid search: EVOREG_PYRAMID_*. */
    uint32_t pyramid;
    /* 1 if it draws random numbers, so that cfg.seed changes its run; 0 if
     * no seed changes it. */
    uint32_t random;
    /* 1 if its own complete run proves its pose the exact minimum
     * (evoreg_result.certified, the exhaustive's walk at grid_stride 1):
     * cfg.certify adds nothing to it. */
    uint32_t proves;
    /* 1 if it searches the angle too (an angle range other than [0, 0]:
     * its pre-processings other than the grid); 0 if it refuses a range
     * (and always in a library built with EVOREG_ROTATION 0). */
    uint32_t turns;
} evoreg_method_traits;

#define EVOREG_METHOD_TRAITS_SIZE_MIN \
    (offsetof(evoreg_method_traits, proves) + sizeof(uint32_t))

/* The traits of method into *traits, whose size the caller has set.
 * EVOREG_ERR_NULL; EVOREG_ERR_CONFIG_SIZE for a size this library does not
 * take; EVOREG_ERR_METHOD for a method unknown or not in this build's set
 * (EVOREG_METHODS). Nothing is written but on EVOREG_OK. */
#ifdef __cplusplus
extern "C" {
#endif
EVOREG_API evoreg_status evoreg_method_info(evoreg_method method, evoreg_method_traits *traits);
#ifdef __cplusplus
}
#endif

#endif /* EVOREG_STATIC_LINKING_ONLY */
