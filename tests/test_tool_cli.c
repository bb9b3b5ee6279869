/* The evoreg tool as a user meets it: the built binary run with arguments,
 * its exit status, stdout, stderr and files checked. Help agrees with the
 * manual, the README and the library's defaults; every bad input is one
 * line on stderr with status 2 and leaves no file behind; synth then
 * register finds the truth; register's exit status follows the verdict and
 * its output tells all the work, the same bytes for the same input unless
 * --timing; --timeout stops a run; a refused config blames only options
 * given; bench runs the paper's protocol and each configuration once; the
 * tool stands on its own (demo from any directory, options that do not
 * apply and misnamed outputs refused, swapped arguments named, --version
 * anywhere, progress on a terminal); batch is register for many pairs; and
 * issue 17's papercuts: --budget holds on a 600x400 photo for every method,
 * --seed and repeated options refused, notes on a swapped or flat input, an
 * overlay that tells an unreliable match, progress as a fraction done; and
 * --objective, said in every output, finding a template of another
 * contrast that the default SSD does not; and the template mask, --mask
 * FILE or a PNG template's alpha, said in every output, finding an
 * occluded template that no mask does not; and issue 20's rotation:
 * --angles parsed against the library's table, said in every output (none
 * changed without it but for JSON's new fields), refused where the library
 * does not turn, synth --angle's turned case found within 1 and 1 degree
 * and outlined turned. */
#define _XOPEN_SOURCE 700  /* realpath */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include "../include/evoreg.h"
#include "../tools/config_build.h"
#include "support.h"
#include "tool_support.h"

static int run_in(const char *dir, const char *format, ...) {
    va_list ap;
    va_start(ap, format);
    const int status = tool_vrun(dir, NULL, format, ap);
    va_end(ap);
    return status;
}

static int run_with_input(const char *input, const char *format, ...) {
    va_list ap;
    va_start(ap, format);
    const int status = tool_vrun(NULL, input, format, ap);
    va_end(ap);
    return status;
}

/* No file in the scratch folder whose name starts with prefix. */
static void assert_no_file_like(const char *prefix) {
    char command[256];
    snprintf(command, sizeof command, "ls %s | grep -q '^%s'", scratch, prefix);
    if (system(command) == 0) fail_msg("a file %s* was left in %s", prefix, scratch);
}

/* The scratch folder's `name`: a side x side binary PGM of uniform random
 * gray levels from `seed`. */
static void write_noise(const char *name, int side, uint64_t seed) {
    static unsigned char pgm[32 + 64 * 64];
    assert_true(side <= 64);
    const int head = snprintf((char *)pgm, 32, "P5\n%d %d\n255\n", side, side);
    for (int k = 0; k < side * side; ++k) pgm[head + k] = (unsigned char)test_rand(&seed);
    write_bytes(name, pgm, (size_t)head + (size_t)(side * side));
}

/* The first fenced block after the line `heading` in file. */
static void fenced_block(const char *file, const char *heading, char *block, size_t size) {
    static char text[1 << 17];
    read_text(file, text, sizeof text);
    char line[256];
    snprintf(line, sizeof line, "\n%s\n", heading);
    const char *at = strstr(text, line);
    if (at == NULL) fail_msg("%s: no heading '%s'", file, heading);
    const char *start = strstr(at, "\n```\n");
    assert_non_null(start);
    start += 5;
    const char *end = strstr(start, "```\n");
    assert_non_null(end);
    assert_true((size_t)(end - start) < size);
    memcpy(block, start, (size_t)(end - start));
    block[end - start] = '\0';
}

/* ---- help, version, manual, README -------------------------------------- */

static void help_matches_manual_and_readme(void **state) {
    (void)state;
    static char block[1 << 14];
    assert_int_equal(run("--help"), 0);
    fenced_block("../tools/evoreg.1.md", "## SYNOPSIS", block, sizeof block);
    assert_string_equal(out, block);
    fenced_block("../README.md", "## The tool", block, sizeof block);
    assert_string_equal(out, block);
    assert_non_null(strstr(out, "(77 R + 150 G + 29 B) >> 8"));
    const char *commands[] = {"register", "batch", "synth", "bench", "demo"};
    for (size_t k = 0; k < 5; ++k) {
        char heading[64];
        snprintf(heading, sizeof heading, "### evoreg %s", commands[k]);
        assert_int_equal(run("%s --help", commands[k]), 0);
        fenced_block("../tools/evoreg.1.md", heading, block, sizeof block);
        assert_string_equal(out, block);
        assert_string_equal(err, "");
    }
}

/* The library's objectives, by its list (the tool takes their names from it). */
#define OBJECTIVE_ROW_(name, number, text) name,
static const evoreg_objective objectives[] = {EVOREG_OBJECTIVE_LIST(OBJECTIVE_ROW_)};
#undef OBJECTIVE_ROW_
enum { OBJECTIVES = sizeof objectives / sizeof objectives[0] };

/* The pyramid defaults register's help states are evoreg_config_init's;
 * so are its objective's, and it names every objective of the library. */
static void help_states_the_library_defaults(void **state) {
    (void)state;
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, 170, 138));
    assert_int_equal(run("register --help"), 0);
    char want[128];
    snprintf(want, sizeof want, "coarse level, 4..64 (default %u)\n", (unsigned)c.pyramid.min_side);
    if (strstr(out, want) == NULL) fail_msg("register --help lacks '%s'", want);
    snprintf(want, sizeof want, "1..%d\n                         (default %u)\n",
             EVOREG_MAX_CANDIDATES, (unsigned)c.pyramid.candidates);
    if (strstr(out, want) == NULL) fail_msg("register --help lacks '%s'", want);
    assert_int_equal(c.method, EVOREG_METHOD_AUTO);
    assert_non_null(strstr(out, "--method NAME          auto (default)"));
    assert_int_equal(c.preprocess, EVOREG_PREPROCESS_PYRAMID);
    assert_non_null(strstr(out, "pyramid (default"));
    assert_true(c.pixel_budget == 4096u * 256u * 256u);
    assert_non_null(strstr(out, "(default 4096 per SCENE\n"));
    snprintf(want, sizeof want, "at the match) >= %g, the\nrival's mismatch (1 - its score; the best "
             "candidate elsewhere) at least %g\n", EVOREG_RELIABLE_SCORE, EVOREG_RELIABLE_RIVAL_RATIO);
    if (strstr(out, want) == NULL) fail_msg("register --help lacks '%s'", want);
    snprintf(want, sizeof want, "--objective NAME       what the run minimises: %s (default)",
             evoreg_objective_name(c.objective));
    const char *objective = strstr(out, want), *next = objective ? strstr(objective, "\n  --") : NULL;
    if (objective == NULL || next == NULL) fail_msg("register --help lacks '%s'", want);
    for (size_t k = 0; k < OBJECTIVES; ++k) {
        snprintf(want, sizeof want, " %s", evoreg_objective_name(objectives[k]));
        const char *at = strstr(objective, want);
        if (at == NULL || at > next) fail_msg("register --help's --objective lacks '%s'", want);
    }
}

static void version_is_the_headers(void **state) {
    (void)state;
    assert_int_equal(run("--version"), 0);
    char expect[64];
    snprintf(expect, sizeof expect, "evoreg %d.%d.%d ", EVOREG_VERSION_MAJOR, EVOREG_VERSION_MINOR,
             EVOREG_VERSION_PATCH);
    assert_true(strncmp(out, expect, strlen(expect)) == 0);
}

/* ---- bad input ------------------------------------------------------------ */

typedef struct bad_case {
    const char *args;     /* %s is the scratch folder */
    const char *message;  /* a part of the one line on stderr */
} bad_case;

static const bad_case bad_cases[] = {
    {"", "no command given"},
    {"frobnicate", "frobnicate: unknown command"},
    /* files */
    {"register %s/missing.png data/camera.png", "missing.png: cannot read image: No such file"},
    {"register data data/camera.png", "data: cannot read image: is a directory"},
    {"register data/camera.png %s/truncated.png", "truncated.png: corrupt or truncated image"},
    {"register data/camera.png %s/short.pgm", "short.pgm: corrupt or truncated image"},
    {"register %s/junk.png data/camera.png", "junk.png: not an image stb_image can read"},
    {"register %s/wide.pgm data/camera.png", "wide.pgm: image 40000x10 is too large"},
    {"register %s/huge.pgm data/camera.png", "huge.pgm: image 10000x10000 is too large"},
    {"register %s/small.png data/camera.png --scale-min 1", "data/camera.png (256x256) does not fit "},
    {"register %s/small.png data/camera.png --scale-min 1 --scale-max 2", "(64x64) at any scale from 1; are SCENE and TEMPLATE swapped?"},
    /* option values */
    {"register data/camera.png data/coins.png --budget -5", "--budget: '-5' is not a whole number"},
    {"register data/camera.png data/coins.png --budget 0", "--budget: '0' is not a whole number"},
    {"register data/camera.png data/coins.png --budget ten", "--budget: 'ten' is not a whole number"},
    {"register data/camera.png data/coins.png --scale-min 2 --scale-max 1", "--scale-min 2 is greater than --scale-max 1"},
    {"register data/camera.png data/coins.png --scale-min nan", "--scale-min: 'nan' is not a number"},
    {"register data/camera.png data/coins.png --scale-max 1x", "--scale-max: '1x' is not a number"},
    {"register data/camera.png data/coins.png --bounds 1,2,3", "--bounds: '1,2,3' is not 4 comma-separated numbers"},
    {"register data/camera.png data/coins.png --bounds 9,0,1,5", "--bounds: '9,0,1,5' is inverted"},
    {"register data/camera.png data/coins.png --penalty -1", "--penalty: '-1' is not a number"},
    {"register data/camera.png data/coins.png --seed -1", "--seed: '-1' is not a whole number"},
    {"register data/camera.png data/coins.png --method newton", "unknown method 'newton'"},
    {"register data/camera.png data/coins.png --method swarm --preset fast", "--preset fast: not a preset of swarm (paper, constriction)"},
    {"register data/camera.png data/coins.png --penalty 40000", "--penalty: '40000' is not a number in [0, 30000]"},
    {"register data/camera.png data/coins.png --pixel-budget -1", "--pixel-budget: '-1' is not a whole number in 0..2^64-1"},
    {"register data/camera.png data/coins.png --pixel-budget 1e9", "--pixel-budget: '1e9' is not a whole number"},
    {"register data/camera.png data/coins.png --workspace-limit -1", "--workspace-limit: '-1' is not a whole number in 0..2^64-1"},
    {"register data/camera.png data/coins.png --workspace-limit 16k", "--workspace-limit: '16k' is not a whole number"},
    {"register data/camera.png data/coins.png --workspace-limit 18446744073709551616", "--workspace-limit: '18446744073709551616' is not a whole number"},
    {"register data/camera.png data/coins.png --workspace-limit", "--workspace-limit: missing value"},
    {"register data/camera.png data/coins.png --min-side 3", "--min-side: '3' is not a whole number in 4..64"},
    {"register data/camera.png data/coins.png --min-side 65", "--min-side: '65' is not a whole number in 4..64"},
    {"register data/camera.png data/coins.png --candidates 0", "--candidates: '0' is not a whole number in 1..16"},
    {"register data/camera.png data/coins.png --candidates 17", "--candidates: '17' is not a whole number in 1..16"},
    {"register data/camera.png data/coins.png --population 1", "--population: '1' is not a whole number in 2..65535"},
    /* The ranges of the library's table (EVOREG_CONFIG_LIMITS), an open end too. */
    {"register data/camera.png data/coins.png --method exhaustive --scale-step 0", "--scale-step: '0' is not a number in (0, 30000]"},
    {"register data/camera.png data/coins.png --method exhaustive --scale-step 40000", "--scale-step: '40000' is not a number in (0, 30000]"},
    {"register data/camera.png data/coins.png --method annealing --t-start 30001", "--t-start: '30001' is not a number in [0, 30000]"},
    /* --angles MIN,MAX: two finite numbers, each in its row of the table
     * (angle_min's, angle_max's), MIN <= MAX; the one line gives the rule. */
    {"register data/camera.png data/coins.png --angles 30", "--angles: '30' is not two finite numbers (MIN,MAX in degrees, -180 <= MIN <= MAX <= 180; -180,180 for any turn)"},
    {"register data/camera.png data/coins.png --angles 1,2,3", "--angles: '1,2,3' is not two finite numbers"},
    {"register data/camera.png data/coins.png --angles nan,0", "--angles: 'nan,0' is not two finite numbers"},
    {"register data/camera.png data/coins.png --angles 0,inf", "--angles: '0,inf' is not two finite numbers"},
    {"register data/camera.png data/coins.png --angles 0,1e999", "--angles: '0,1e999' is not two finite numbers"},
    {"register data/camera.png data/coins.png --angles 10x,20", "--angles: '10x,20' is not two finite numbers"},
    {"register data/camera.png data/coins.png --angles -180.5,0", "--angles: '-180.5,0': MIN -180.5 is outside [-180, 180] (MIN,MAX in degrees"},
    {"register data/camera.png data/coins.png --angles 0,181", "--angles: '0,181': MAX 181 is outside [-180, 180]"},
    {"register data/camera.png data/coins.png --angles 10,-10", "--angles: '10,-10' is inverted, MIN 10 above MAX -10 (MIN,MAX in degrees, -180 <= MIN <= MAX <= 180; -180,180 for any turn)"},
    {"register data/camera.png data/coins.png --angles", "--angles: missing value"},
    {"batch data/camera.png data/coins.png --angles 5,1", "--angles: '5,1' is inverted"},
    {"synth data/camera.png --crop 100,100,20,20 --upscale 2 --angle 180.5 -o %s/t.png", "--angle: '180.5' is not a number in [-180, 180]"},
    {"synth data/camera.png --crop 100,100,20,20 --upscale 2 --angle nan -o %s/t.png", "--angle: 'nan' is not a number in [-180, 180]"},
    {"synth data/camera.png --crop 100,100,20,20 --upscale 2 --angle -o %s/t.png", "--angle: '-o' is not a number"},
    {"synth data/camera.png --crop 0,0,60,50 --upscale 1.5 --angle 30 -o %s/t.png", "--crop: 0,0,60,50 turned by 30 degrees (--angle) reaches [-8.5, 68.5] x [-11.7, 61.7], not inside the 256x256 scene"},
    {"register data/camera.png data/coins.png --preprocess fast", "--preprocess: 'fast' is not none, grid or pyramid"},
    {"register data/camera.png data/coins.png --preprocess none,pyramid", "--preprocess: give one of none, grid, pyramid"},
    {"register data/camera.png data/coins.png --method swarm --preprocess grid", "--preprocess grid: the library refuses it for swarm (the grid is the simplex's"},
    {"register data/camera.png data/coins.png --method annealing --preset keep-best --preprocess grid", "refuses it for annealing/keep-best"},
    {"register data/camera.png data/coins.png --method genetic --preprocess grid", "refuses it for genetic"},
    {"register data/camera.png data/coins.png --preprocess grid", "--preprocess grid: auto always starts with the pyramid search"},
    {"register data/camera.png data/coins.png --method exhaustive --preprocess pyramid", "exhaustive has no pre-processing"},
    {"register data/camera.png data/coins.png --method auto --preset fast", "--preset fast: unknown preset (annealing: fresh, keep-best, t0; swarm: paper, constriction)"},
    {"register data/camera.png data/coins.png --frobnicate", "--frobnicate: unknown option"},
    {"register data/camera.png data/coins.png --timeout 0", "--timeout: '0' is not a positive number of seconds"},
    {"register data/camera.png data/coins.png --timeout -1", "--timeout: '-1' is not a positive number"},
    {"register data/camera.png data/coins.png --timeout nan", "--timeout: 'nan' is not a positive number"},
    {"register data/camera.png data/coins.png --timeout inf", "--timeout: 'inf' is not a positive number"},
    {"register data/camera.png data/coins.png --timeout 1e999", "--timeout: '1e999' is not a positive number"},
    {"register data/camera.png data/coins.png --timeout 1s", "--timeout: '1s' is not a positive number"},
    {"register data/camera.png data/coins.png --timeout", "--timeout: missing value"},
    {"bench --paper-case data/camera.png --timeout 0", "--timeout: '0' is not a positive number of seconds"},
    {"register data/camera.png data/coins.png --budget", "--budget: missing value"},
    {"register data/camera.png", "SCENE and TEMPLATE are required"},
    {"register data/camera.png data/coins.png data/text.png", "data/text.png: unexpected argument"},
    {"synth data/camera.png --crop 200,0,100,50 --upscale 2 -o %s/t.png", "--crop: 200,0,100,50 is not inside the 256x256 scene"},
    {"synth data/camera.png --crop 1,2,3 --upscale 2 -o %s/t.png", "--crop: '1,2,3' is not 4"},
    {"synth data/camera.png --crop 0,0,10,10 --upscale 0 -o %s/t.png", "--upscale: '0' is not a number"},
    {"synth data/camera.png --crop 0,0,10,10 --upscale 2 --blur -1 -o %s/t.png", "--blur: '-1' is not in"},
    {"synth data/camera.png --crop 0,0,10,10 --upscale 2 --stretch 2 -o %s/t.png", "--stretch: '2' is not 2 comma-separated numbers"},
    {"synth data/camera.png --crop 0,0,10,10 --upscale 2 --vortex 1,2,3 -o %s/t.png", "--vortex: '1,2,3' is not 1 to 2"},
    {"synth data/camera.png --crop 0,0,10,10 --upscale 2", "-o TEMPLATE.png is required"},
    {"synth data/camera.png --upscale 2 -o %s/t.png", "--crop X,Y,W,H is required"},
    {"synth %s/junk.png --crop 0,0,10,10 --upscale 2 -o %s/t.png", "junk.png: not an image"},
    {"synth data/camera.png --crop 0,0,10,10 --upscale 2 -o %s/nowhere/t.png", "nowhere/t.png: cannot create"},
    {"bench --paper-case data/camera.png --runs 0", "--runs: '0' is not a whole number"},
    {"bench --paper-case data/camera.png --methods simplex,newton", "--methods: unknown method 'newton'"},
    {"bench --paper-case data/camera.png --methods swarm,genetic --preprocess grid", "--preprocess: no method of --methods takes it (grid is the simplex's"},
    {"bench --paper-case data/camera.png --preprocess none,pyramid,none", "--preprocess: 'none,pyramid,none' names none twice"},
    {"bench --paper-case data/camera.png --preprocess none,", "--preprocess: '' is not none, grid or pyramid"},
    {"bench --paper-case data/camera.png --min-side 100", "--min-side: '100' is not a whole number in 4..64"},
    {"bench --paper-case data/camera.png --pixel-budget x", "--pixel-budget: 'x' is not a whole number"},
    {"bench --paper-case data/camera.png --workspace-limit x", "--workspace-limit: 'x' is not a whole number"},
    {"batch data/camera.png data/coins.png --workspace-limit 1.5", "--workspace-limit: '1.5' is not a whole number"},
    {"bench data/camera.png data/coins.png", "give SCENE TEMPLATE --truth X,Y,S or --paper-case SCENE"},
    {"bench data/camera.png data/coins.png --truth 1,2", "--truth: '1,2' is not 3"},
    {"bench data/camera.png data/coins.png --truth 1,2,0.5 --blur 1", "apply to --paper-case only"},
    {"bench --paper-case %s/missing.png", "missing.png: cannot read image"},
    {"bench --paper-case %s/small.png", "--crop: 109,117,85,69 is not inside the 64x64 scene"},
    {"bench --paper-case data/camera.png --png %s/nowhere/p.png", "--png: "},
    {"demo data/camera.png data/coins.png", "data/coins.png: unexpected argument"},
    {"batch data/camera.png", "SCENE and a TEMPLATE at least, or --pairs FILE, are required"},
    {"batch", "SCENE and a TEMPLATE at least, or --pairs FILE, are required"},
    {"batch --pairs %s/missing.txt", "/missing.txt: cannot read: No such file"},
    {"batch --pairs %s/junk.png data/camera.png data/coins.png", "give SCENE TEMPLATE... or --pairs FILE, not both"},
    {"batch %s/missing.png data/coins.png", "missing.png: cannot read image: No such file"},
    {"batch data/camera.png data/coins.png --budget 0", "--budget: '0' is not a whole number"},
    {"batch data/camera.png data/coins.png --method newton", "unknown method 'newton'"},
    {"batch data/camera.png data/coins.png --frobnicate", "--frobnicate: unknown option (see evoreg batch --help)"},
};

static void make_bad_files(void) {
    static unsigned char png[1 << 16];
    FILE *f = fopen("data/astronaut.png", "rb");
    assert_non_null(f);
    const size_t n = fread(png, 1, sizeof png, f);
    fclose(f);
    write_bytes("truncated.png", png, n / 3);
    unsigned char junk[300];
    uint64_t rng = 3;
    for (size_t k = 0; k < sizeof junk; ++k) junk[k] = (unsigned char)test_rand(&rng);
    write_bytes("junk.png", junk, sizeof junk);
    write_bytes("wide.pgm", "P5\n40000 10\n255\n", 16);
    write_bytes("huge.pgm", "P5\n10000 10000\n255\nabc", 23);
    write_bytes("short.pgm", "P5\n# a comment\n100 100\n255\nabc", 30);
    assert_int_equal(run("synth data/camera.png --crop 0,0,64,64 --upscale 1 -o %s/small.png", scratch), 0);
}

static void bad_input_is_one_line_and_status_2(void **state) {
    (void)state;
    make_bad_files();
    for (size_t k = 0; k < sizeof bad_cases / sizeof bad_cases[0]; ++k) {
        const int status = run(bad_cases[k].args, scratch, scratch);
        const char *nl = strchr(err, '\n');
        if (status != 2 || strncmp(err, "evoreg", 6) != 0 || nl == NULL || nl[1] != '\0' ||
            strstr(err, bad_cases[k].message) == NULL || out[0] != '\0')
            fail_msg("evoreg %s: status %d, stderr '%s', stdout '%.80s'; want 2 and one line "
                     "with '%s'", bad_cases[k].args, status, err, out, bad_cases[k].message);
    }
    assert_no_file_like("t.png");
    assert_no_file_like("nowhere");
}

/* A failing command leaves no output, not even a temporary file, and an
 * existing output as it was. */
static void failures_leave_no_files(void **state) {
    (void)state;
    make_bad_files();
    assert_int_equal(run("register data/camera.png %s/junk.png --overlay %s/overlay.png", scratch, scratch), 2);
    assert_false(exists("overlay.png"));
    assert_no_file_like("overlay.png");
    write_bytes("keep.png", "old", 3);
    assert_int_equal(run("synth data/camera.png --crop 250,0,10,10 --upscale 2 -o %s/keep.png", scratch), 2);
    char path[256], text[16];
    snprintf(path, sizeof path, "%s/keep.png", scratch);
    read_text(path, text, sizeof text);
    assert_string_equal(text, "old");
    assert_int_equal(run("bench data/camera.png %s/junk.png --truth 1,1,1 --csv %s/c.csv --svg %s/s.svg",
                         scratch, scratch, scratch), 2);
    assert_no_file_like("c.csv");
    assert_no_file_like("s.svg");
    /* Killed by a closed pipe half way: the temporary file goes too. */
    char command[1024];
    snprintf(command, sizeof command, "%s bench --paper-case data/astronaut.png --runs 3 --methods "
             "simplex,genetic,swarm --csv %s/pipe.csv | head -c 1 >/dev/null", tool, scratch);
    assert_int_equal(system(command), 0);
    assert_no_file_like("pipe.csv");
}

/* ---- register ------------------------------------------------------------- */

/* synth then register, 20 seeded random crops of astronaut and camera
 * (sizes 40..110, upscale 1.2..3.0): the exhaustive method over narrowed
 * bounds finds the truth synth printed. (Its verdict is not asked: a walk
 * this small leaves the verdict too little room, twice its own work, to
 * look around the pose, and one of the 20 is then not settled.) */
static void synth_register_round_trip(void **state) {
    (void)state;
    uint64_t rng = 2024;
    for (int k = 0; k < 20; ++k) {
        const char *image = k % 2 ? "data/camera.png" : "data/astronaut.png";
        const int w = test_rand_range(&rng, 40, 110), h = test_rand_range(&rng, 40, 110);
        const int x = test_rand_range(&rng, 0, 256 - w), y = test_rand_range(&rng, 0, 256 - h);
        const double f = test_rand_range(&rng, 1200, 3000) / 1000.0;  /* 1.2..3.0, printed exactly */
        assert_int_equal(run("synth %s --crop %d,%d,%d,%d --upscale %.3f -o %s/rt.png --json",
                             image, x, y, w, h, f, scratch), 0);
        const double tx = json_number(out, "x"), ty = json_number(out, "y"), ts = json_number(out, "s");
        const int tw = (int)json_number(out, "width"), th = (int)json_number(out, "height");
        assert_int_equal((int)tx, x);
        assert_int_equal((int)ty, y);
        assert_near(ts, 1.0 / f, 1e-6);
        assert_int_equal(run("register %s %s/rt.png --method exhaustive --objective ssd --bounds %d,%d,%d,%d "
                             "--scale-min %.6f --scale-max %.6f --scale-step 0.0005 --json --accept-unreliable",
                             image, scratch, x - 4, y - 4, x + 4, y + 4, ts - 0.03, ts + 0.03), 0);
        const evoreg_pose truth = {(int32_t)tx, (int32_t)ty, (float)ts};
        const evoreg_pose found = {(int32_t)json_number(out, "x"), (int32_t)json_number(out, "y"),
                                   (float)json_number(out, "s")};
        float d;
        assert_ok(evoreg_distance(tw, th, found, truth, &d));
        if (!(d < 1.0f))
            fail_msg("crop %d: %dx%d at (%d, %d) x %.3f of %s: found (%d, %d, %.4f), d = %.2f", k,
                     w, h, x, y, f, image, found.x, found.y, (double)found.s, (double)d);
    }
}

static void register_overlay_json_and_no_match(void **state) {
    (void)state;
    assert_int_equal(run("synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %s/paper.png", scratch), 0);
    assert_non_null(strstr(out, "truth x=109 y=117 s=0.5 footprint 85x69 centre (151.5, 151.5)"));
    assert_int_equal(run("register data/astronaut.png %s/paper.png --overlay %s/overlay.png", scratch, scratch), 0);
    assert_non_null(strstr(out, "x=109 y=117"));
    int w, h;
    unsigned char *px = load_image("overlay.png", 3, &w, &h);
    assert_int_equal(w, 256);
    assert_int_equal(h, 256);
    const unsigned char *corner = px + 3 * (117 * 256 + 109);  /* the outline's top-left */
    assert_int_equal(corner[0], 255);
    assert_int_equal(corner[1], 0);
    stbi_image_free(px);
    assert_int_equal(run("register data/astronaut.png %s/paper.png --json --method genetic --seed 3", scratch), 0);
    assert_int_equal(out[0], '{');
    assert_near(json_number(out, "evaluations"), 1000, 1000);
    assert_non_null(
        strstr(out, "\"method\": \"genetic\", \"objective\": \"zncc\", \"preprocess\": \"pyramid\""));
    assert_non_null(strstr(out, "\"reliable\": true"));
    assert_int_equal(run("register data/astronaut.png %s/paper.png --max-error 0", scratch), 1);
    assert_non_null(strstr(err, "no match: the best error"));
    assert_non_null(strstr(out, "x=109 y=117"));  /* the result all the same */
}

/* One line on stderr, starting "evoreg register: " and holding part. */
static void assert_one_line(const char *part) {
    const char *nl = strchr(err, '\n');
    if (strncmp(err, "evoreg register: ", 17) != 0 || nl == NULL || nl[1] != '\0' ||
        strstr(err, part) == NULL)
        fail_msg("stderr '%s': want one line with '%s'", err, part);
}

/* The verdict sets the exit status: a crop of the scene is a reliable
 * match (0); random noise in a photograph is not (1, one line on stderr,
 * the result still printed), unless --accept-unreliable. */
static void register_exit_status_is_the_verdict(void **state) {
    (void)state;
    assert_int_equal(run("synth data/camera.png --crop 60,40,90,70 --upscale 1.6 -o %s/crop.png", scratch), 0);
    assert_int_equal(run("register data/camera.png %s/crop.png", scratch), 0);
    assert_string_equal(err, "");
    assert_non_null(strstr(out, "x=60 y=40 "));
    assert_non_null(strstr(out, "\nverdict: reliable, score "));
    assert_non_null(strstr(out, "\nauto (pyramid, objective zncc): "));
    assert_int_equal(run("register data/camera.png %s/crop.png --json", scratch), 0);
    assert_true(json_number(out, "score") >= EVOREG_RELIABLE_SCORE);
    assert_true(1 - json_number(out, "rival_score") >=
                EVOREG_RELIABLE_RIVAL_RATIO * (1 - json_number(out, "score")));
    assert_non_null(strstr(out, "\"settled\": true"));

    /* Noise: 64x64 uniform random gray levels, as a binary PGM. */
    write_noise("noise.pgm", 64, 11);
    assert_int_equal(run("register data/astronaut.png %s/noise.pgm", scratch), 1);
    assert_one_line("no reliable match (score ");
    char want[160];
    snprintf(want, sizeof want, "; thresholds score >= %g, 1 - rival >= %g (1 - score), settled)"
             "; if the template may be turned, try --angles -180,180\n",
             EVOREG_RELIABLE_SCORE, EVOREG_RELIABLE_RIVAL_RATIO);
    assert_non_null(strstr(err, want));
    /* With a turn searched, no such hint. */
    assert_int_equal(run("register data/astronaut.png %s/noise.pgm --angles -5,5", scratch), 1);
    assert_one_line("no reliable match (score ");
    assert_non_null(strstr(err, "settled)\n"));
    assert_null(strstr(err, "--angles"));
    assert_true(strncmp(out, "x=", 2) == 0);
    assert_non_null(strstr(out, "\nverdict: not reliable, score "));
    assert_int_equal(run("register data/astronaut.png %s/noise.pgm --json", scratch), 1);
    assert_non_null(strstr(out, "\"reliable\": false"));
    assert_true(json_number(out, "score") < EVOREG_RELIABLE_SCORE ||
                1 - json_number(out, "rival_score") <
                    EVOREG_RELIABLE_RIVAL_RATIO * (1 - json_number(out, "score")) ||
                strstr(out, "\"settled\": false") != NULL);
    assert_one_line("no reliable match");
    assert_int_equal(run("register data/astronaut.png %s/noise.pgm --accept-unreliable", scratch), 0);
    assert_string_equal(err, "");
    assert_non_null(strstr(out, "verdict: not reliable"));
    /* --max-error still fails a match that is accepted. */
    assert_int_equal(run("register data/astronaut.png %s/noise.pgm --accept-unreliable --max-error 1", scratch), 1);
    assert_one_line("no match: the best error");
}

/* The number after `key` in text, which must hold it. */
static double number_after(const char *text, const char *key) {
    const char *at = strstr(text, key);
    if (at == NULL) fail_msg("no '%s' in '%s'", key, text);
    return strtod(at + strlen(key), NULL);
}

/* --budget 10: the output tells all the work, the 10 budgeted evaluations
 * and the pre-processing's coarse ones with their pixel comparisons; a pixel
 * budget spent before any full-resolution evaluation leaves no pose. */
static void register_output_tells_all_the_work(void **state) {
    (void)state;
    assert_int_equal(run("synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %s/paper.png", scratch), 0);
    assert_int_equal(run("register data/astronaut.png %s/paper.png --budget 10", scratch), 0);
    assert_non_null(strstr(out, "auto (pyramid, objective zncc): 10 evaluations at full resolution "
                                "(budget 10) and "));
    assert_true(number_after(out, "(budget 10) and ") > 0);
    const char *line = strstr(out, "\npixel comparisons: ");
    assert_non_null(line);
    const double pixels = number_after(line, "pixel comparisons: "), coarse = number_after(line, ", ");
    assert_true(coarse > 0 && coarse < pixels);
    assert_non_null(strstr(out, " of them coarse (budget 268435456)\n"));
    assert_int_equal(run("register data/astronaut.png %s/paper.png --budget 10 --json", scratch), 0);
    assert_int_equal((int)json_number(out, "evaluations"), 10);
    assert_int_equal((int)json_number(out, "budget"), 10);
    assert_true(json_number(out, "preprocess_evaluations") > 0);
    assert_true(json_number(out, "preprocess_pixel_comparisons") > 0);
    assert_true(json_number(out, "pixel_comparisons") > json_number(out, "preprocess_pixel_comparisons"));
    assert_near(json_number(out, "pixel_budget"), 4096.0 * 256 * 256, 0.5);
    /* The paper's simplex: its coarse grid, no pixel budget, its objective. */
    assert_int_equal(run("register data/astronaut.png %s/paper.png --method simplex --preprocess grid "
                         "--pixel-budget 0 --objective ssd --json", scratch), 0);
    assert_non_null(strstr(out, "\"preprocess\": \"grid\""));
    assert_true(json_number(out, "preprocess_evaluations") > 0);
    assert_int_equal((int)json_number(out, "pixel_budget"), 0);
    assert_int_equal(run("register data/astronaut.png %s/paper.png --method swarm --preprocess none "
                         "--accept-unreliable", scratch), 0);
    assert_non_null(strstr(out, "swarm (none, objective zncc): "));
    assert_non_null(strstr(out, " and 0 coarse; "));
    /* Nothing affordable at full resolution. */
    assert_int_equal(run("register data/astronaut.png %s/paper.png --pixel-budget 1000 --accept-unreliable", scratch), 1);
    assert_one_line("no match: the pixel budget ran out before any evaluation at full resolution");
    assert_true(strncmp(out, "no pose: ", 9) == 0);
    assert_non_null(strstr(out, "0 evaluations at full resolution"));
    assert_int_equal(run("register data/astronaut.png %s/paper.png --pixel-budget 1000 --json", scratch), 1);
    assert_non_null(strstr(out, "\"pose\": null"));
}

/* out up to its last line, which must start with `last`, into head. */
static void split_last_line(const char *last, char *head, size_t size) {
    const size_t n = strlen(out);
    assert_true(n > 0 && out[n - 1] == '\n' && n < size);
    size_t at = n - 1;
    while (at > 0 && out[at - 1] != '\n') --at;
    if (strncmp(out + at, last, strlen(last)) != 0)
        fail_msg("last line of '%s' does not start with '%s'", out, last);
    memcpy(head, out, at);
    head[at] = '\0';
}

/* --workspace-limit: the same registration in less memory. On each of the
 * bundled images the paper's crop registers (the SSD objective, whose
 * search alone fits 16 KB) to the same pose, verdict and work with a 20 KB
 * limit (16 KB and the registration's state) as without; the last line (JSON:
 * workspace_bytes) tells the workspace taken, within the limit. A limit
 * too small is bad input naming the smallest that fits, which then runs
 * while one byte less does not; batch reports it as a pair's bad input. */
static void register_workspace_limit_changes_only_the_memory(void **state) {
    (void)state;
    static char plain[sizeof out], limited[sizeof out];
    const char *images[] = {"astronaut", "camera", "coins", "text"};
    for (size_t k = 0; k < 4; ++k) {
        assert_int_equal(run("synth data/%s.png --crop 109,117,85,69 --upscale 2 -o %s/wl.png",
                             images[k], scratch), 0);
        const int status = run("register data/%s.png %s/wl.png --objective ssd --accept-unreliable", images[k], scratch);
        assert_int_equal(status, 0);
        split_last_line("workspace: ", plain, sizeof plain);
        const double unlimited = number_after(out, "\nworkspace: ");
        assert_non_null(strstr(out, " bytes (no limit)\n"));
        assert_int_equal(run("register data/%s.png %s/wl.png --objective ssd --accept-unreliable --workspace-limit 20480",
                             images[k], scratch), status);
        split_last_line("workspace: ", limited, sizeof limited);
        assert_string_equal(limited, plain);
        const double bytes = number_after(out, "\nworkspace: ");
        assert_true(bytes > 0 && bytes <= 20480 && bytes < unlimited);
        assert_non_null(strstr(out, " bytes (limit 20480)\n"));
        if (k == 0) assert_non_null(strstr(plain, "x=109 y=117 s=0.5 footprint 85x69 "));
        /* JSON says the same. */
        assert_int_equal(run("register data/%s.png %s/wl.png --objective ssd --accept-unreliable --workspace-limit "
                             "20480 --json", images[k], scratch), status);
        assert_near(json_number(out, "workspace_bytes"), bytes, 0.5);
        assert_int_equal((int)json_number(out, "workspace_limit"), 20480);
        assert_int_equal(run("register data/%s.png %s/wl.png --objective ssd --accept-unreliable --json",
                             images[k], scratch), status);
        assert_near(json_number(out, "workspace_bytes"), unlimited, 0.5);
        assert_int_equal((int)json_number(out, "workspace_limit"), 0);
    }
    /* The largest limit is no limit's result too. */
    assert_int_equal(run("register data/text.png %s/wl.png --objective ssd --accept-unreliable "
                         "--workspace-limit 18446744073709551615", scratch), 0);
    split_last_line("workspace: ", limited, sizeof limited);
    assert_string_equal(limited, plain);
    assert_non_null(strstr(out, " bytes (limit 18446744073709551615)\n"));

    /* Too small: exit 2, nothing on stdout, the smallest limit named. */
    assert_int_equal(run("synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %s/wl.png", scratch), 0);
    assert_int_equal(run("register data/astronaut.png %s/wl.png --objective ssd --workspace-limit 1000", scratch), 2);
    assert_string_equal(out, "");
    const char *part = "--workspace-limit 1000: too small; the smallest limit that fits auto "
                       "(pyramid) on these images is ";
    assert_one_line(part);
    const double least = number_after(err, part);
    assert_true(least > 1000 && least <= 20480);
    assert_non_null(strstr(err, " bytes (with no limit it takes "));
    assert_int_equal(run("register data/astronaut.png %s/wl.png --objective ssd --workspace-limit %.0f", scratch, least), 0);
    assert_non_null(strstr(out, "x=109 y=117 s=0.5 footprint 85x69 "));
    assert_int_equal(run("register data/astronaut.png %s/wl.png --objective ssd --workspace-limit %.0f --json",
                         scratch, least), 0);
    assert_true(json_number(out, "workspace_bytes") <= least);
    assert_int_equal(run("register data/astronaut.png %s/wl.png --objective ssd --workspace-limit %.0f", scratch,
                         least - 1), 2);
    char want[256];
    snprintf(want, sizeof want, "--workspace-limit %.0f: too small; the smallest limit that fits "
             "auto (pyramid) on these images is %.0f bytes", least - 1, least);
    assert_one_line(want);
    /* The method's own least: the exhaustive streams nothing. */
    assert_int_equal(run("register data/astronaut.png %s/wl.png --objective ssd --method exhaustive --bounds "
                         "105,113,113,121 --scale-min 0.45 --scale-max 0.55 --workspace-limit 1000",
                         scratch), 2);
    assert_one_line("--workspace-limit 1000: too small; the smallest limit that fits exhaustive "
                    "(none) on these images is ");
    /* batch: each pair's bad input, the batch going on. */
    assert_int_equal(run("batch data/astronaut.png %s/wl.png %s/wl.png --objective ssd --workspace-limit 1000",
                         scratch, scratch), 2);
    assert_non_null(strstr(out, "/wl.png: bad input: --workspace-limit 1000: too small; the "
                                "smallest limit that fits auto (pyramid) on these images is "));
    assert_non_null(strstr(out, "\n2 pairs: 0 matched, 0 no match, 2 bad input\n"));
}

/* ---- synth ---------------------------------------------------------------- */

static int same_file(const char *a, const char *b) {
    char command[256];
    snprintf(command, sizeof command, "cmp -s %s/%s %s/%s", scratch, a, scratch, b);
    return system(command) == 0;
}

static void synth_is_deterministic(void **state) {
    (void)state;
    const char *args = "synth data/camera.png --crop 50,60,70,80 --upscale 1.7 --noise 8 --smudge 4 --vortex 30";
    assert_int_equal(run("%s --seed 5 -o %s/a.png", args, scratch), 0);
    assert_int_equal(run("%s --seed 5 -o %s/b.png", args, scratch), 0);
    assert_int_equal(run("%s --seed 6 -o %s/c.png", args, scratch), 0);
    assert_true(same_file("a.png", "b.png"));
    assert_false(same_file("a.png", "c.png"));
    assert_int_equal(run("synth data/camera.png --crop 109,117,85,69 --upscale 2 --stretch 1.2,0.9 -o %s/s.png --json", scratch), 0);
    assert_int_equal((int)json_number(out, "width"), 204);
    assert_near(json_number(out, "s"), sqrt(85.0 / 204 * (69.0 / 124)), 1e-6);
}

/* ---- bench ---------------------------------------------------------------- */

static void bench_writes_csv_svg_png(void **state) {
    (void)state;
    assert_int_equal(run("bench --paper-case data/astronaut.png --runs 3 --methods simplex,genetic "
                         "--csv %s/b.csv --svg %s/b.svg --png %s/b.png", scratch, scratch, scratch), 0);
    assert_string_equal(err, "");  /* not a terminal: no progress bar */
    assert_non_null(strstr(out, "simplex "));
    assert_non_null(strstr(out, "[9,inf)"));
    char path[256], text[8192];
    snprintf(path, sizeof path, "%s/b.csv", scratch);
    read_text(path, text, sizeof text);
    int lines = 0;
    for (const char *p = text; *p; ++p) lines += *p == '\n';
    assert_int_equal(lines, 1 + 2 * 3);
    assert_true(strncmp(text, "method,seed,", 12) == 0);
    char command[256];
    snprintf(command, sizeof command, "xmllint --noout %s/b.svg", scratch);
    assert_int_equal(system(command), 0);
    int w, h;
    unsigned char *px = load_image("b.png", 3, &w, &h);
    assert_int_equal(w, 20 + 300 * 2);
    assert_int_equal(h, 50 + 290);
    stbi_image_free(px);
    assert_no_file_like("b.csv.");
}

/* The CSV's lines as rows of fields, up to max_rows; the header is row 0. */
enum { CSV_ROWS = 64, CSV_FIELDS = 24 };
static char csv_text[1 << 16];
static int read_csv(const char *name, char *rows[CSV_ROWS][CSV_FIELDS]) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", scratch, name);
    read_text(path, csv_text, sizeof csv_text);
    int n = 0;
    for (char *line = csv_text; *line && n < CSV_ROWS; ++n) {
        char *end = strchr(line, '\n');
        assert_non_null(end);
        *end = '\0';
        int f = 0;
        for (char *p = line; f < CSV_FIELDS; ++f) {
            rows[n][f] = p;
            char *comma = strchr(p, ',');
            if (comma == NULL) break;
            *comma = '\0';
            p = comma + 1;
        }
        for (++f; f < CSV_FIELDS; ++f) rows[n][f] = NULL;
        line = end + 1;
    }
    return n;
}

/* The column of the header row named name. */
static int csv_column(char *rows[CSV_ROWS][CSV_FIELDS], const char *name) {
    for (int f = 0; f < CSV_FIELDS && rows[0][f]; ++f)
        if (strcmp(rows[0][f], name) == 0) return f;
    fail_msg("no CSV column %s", name);
    return -1;
}

/* `all` runs each distinct configuration once, auto first; other names of
 * a variant and repeats run once; with --preprocess each method runs with
 * each pre-processing it takes, labelled unless it is the paper's. */
static void bench_runs_each_configuration_once(void **state) {
    (void)state;
    static char *rows[CSV_ROWS][CSV_FIELDS];
    const char *expect_all[] = {"auto", "simplex", "annealing", "annealing/keep-best",
                                "annealing/t0", "genetic", "swarm", "swarm/constriction"};
    assert_int_equal(run("bench --paper-case data/astronaut.png --runs 1 --methods all --csv %s/all.csv", scratch), 0);
    int n = read_csv("all.csv", rows);
    assert_int_equal(n, 1 + 8);
    for (int k = 0; k < 8; ++k) assert_string_equal(rows[1 + k][0], expect_all[k]);
    assert_int_equal(run("bench --paper-case data/astronaut.png --runs 1 --methods swarm,swarm/paper,"
                         "annealing/fresh,annealing,swarm --csv %s/same.csv", scratch), 0);
    n = read_csv("same.csv", rows);
    assert_int_equal(n, 1 + 2);
    assert_string_equal(rows[1][0], "swarm");
    assert_string_equal(rows[2][0], "annealing/fresh");
    const char *expect_pre[] = {"auto", "simplex/none", "simplex", "simplex/pyramid",
                                "annealing", "annealing/pyramid", "annealing/keep-best",
                                "annealing/keep-best/pyramid", "annealing/t0", "annealing/t0/pyramid",
                                "genetic", "genetic/pyramid", "swarm", "swarm/pyramid",
                                "swarm/constriction", "swarm/constriction/pyramid"};
    assert_int_equal(run("bench --paper-case data/astronaut.png --runs 1 --methods all "
                         "--preprocess none,grid,pyramid --csv %s/pre.csv", scratch), 0);
    n = read_csv("pre.csv", rows);
    assert_int_equal(n, 1 + 16);
    for (int k = 0; k < 16; ++k) assert_string_equal(rows[1 + k][0], expect_pre[k]);
    assert_non_null(strstr(out, "\nannealing/keep-best/pyramid "));
    /* grid alone: only the simplex takes it; auto and exhaustive run once. */
    assert_int_equal(run("bench --paper-case data/astronaut.png --runs 1 --methods swarm,auto,simplex "
                         "--preprocess grid --csv %s/grid.csv", scratch), 0);
    n = read_csv("grid.csv", rows);
    assert_int_equal(n, 1 + 2);
    assert_string_equal(rows[1][0], "auto");
    assert_string_equal(rows[2][0], "simplex");
}

/* --paper-case runs each method as the paper did: the simplex on its coarse
 * grid with no pixel budget (the grid alone passes the library's default),
 * the others without pre-processing, 1000 evaluations; --preprocess pyramid
 * gives them the pyramid. */
static void bench_paper_case_is_the_papers(void **state) {
    (void)state;
    static char *rows[CSV_ROWS][CSV_FIELDS];
    assert_int_equal(run("bench --paper-case data/astronaut.png --runs 1 --methods simplex,annealing,"
                         "swarm --csv %s/paper.csv", scratch), 0);
    int n = read_csv("paper.csv", rows);
    assert_int_equal(n, 1 + 3);
    const int evals = csv_column(rows, "evaluations"), coarse = csv_column(rows, "preprocess_evaluations");
    const int success = csv_column(rows, "success"), stop = csv_column(rows, "stop");
    const int pixels = csv_column(rows, "pixel_comparisons");
    const int coarse_pixels = csv_column(rows, "preprocess_pixel_comparisons");
    assert_null(rows[0][csv_column(rows, "seconds") + 1]);  /* the time last, as ever */
    /* simplex: the grid's coarse evaluations, all of it, and the truth. */
    assert_true(atof(rows[1][coarse]) > 0);
    assert_true(atof(rows[1][coarse_pixels]) > 1024.0 * 256 * 256);
    assert_true(atof(rows[1][pixels]) > atof(rows[1][coarse_pixels]));
    assert_string_equal(rows[1][success], "1");
    assert_string_equal(rows[1][stop], "the method met its tolerance");
    for (int k = 2; k <= 3; ++k) {
        assert_string_equal(rows[k][coarse], "0");
        assert_string_equal(rows[k][evals], "1000");
        assert_string_equal(rows[k][stop], "evaluation budget used up");
    }
    assert_int_equal(run("bench --paper-case data/astronaut.png --runs 1 --methods annealing "
                         "--preprocess pyramid --budget 300 --csv %s/pyr.csv", scratch), 0);
    n = read_csv("pyr.csv", rows);
    assert_int_equal(n, 1 + 1);
    assert_string_equal(rows[1][0], "annealing/pyramid");
    assert_true(atof(rows[1][coarse]) > 0);
    assert_string_equal(rows[1][evals], "300");
    assert_string_equal(rows[1][csv_column(rows, "reliable")], "1");
}

/* Row `label`'s line of bench's table without its last field (the time),
 * into line. */
static void bench_row_but_time(const char *label, char *line, size_t size) {
    char start[64];
    snprintf(start, sizeof start, "\n%s ", label);
    const char *at = strstr(out, start);
    if (at == NULL) fail_msg("no row %s in '%s'", label, out);
    ++at;
    const char *end = strchr(at, '\n');
    assert_non_null(end);
    while (end > at && end[-1] == ' ') --end;
    while (end > at && end[-1] != ' ') --end;
    while (end > at && end[-1] == ' ') --end;  /* the time's padding */
    assert_true((size_t)(end - at) < size);
    memcpy(line, at, (size_t)(end - at));
    line[end - at] = '\0';
}

static void assert_error_line(const char *command, const char *part);

/* --workspace-limit is every run's: the same success, histogram and work
 * as without it; a limit too small for a row fails before any output. */
static void bench_workspace_limit_gives_the_same_runs(void **state) {
    (void)state;
    char plain[512], limited[512];
    assert_int_equal(run("bench --paper-case data/astronaut.png --methods auto --runs 3"), 0);
    bench_row_but_time("auto", plain, sizeof plain);
    assert_non_null(strstr(plain, " 100%  3 0 0 0 0 0 0 0 0 0 "));
    assert_int_equal(run("bench --paper-case data/astronaut.png --methods auto --runs 3 "
                         "--workspace-limit 20480"), 0);
    bench_row_but_time("auto", limited, sizeof limited);
    assert_string_equal(limited, plain);
    assert_int_equal(run("bench --paper-case data/astronaut.png --methods simplex,swarm --runs 2 "
                         "--budget 200"), 0);
    bench_row_but_time("simplex", plain, sizeof plain);
    assert_int_equal(run("bench --paper-case data/astronaut.png --methods simplex,swarm --runs 2 "
                         "--budget 200 --workspace-limit 20480"), 0);
    bench_row_but_time("simplex", limited, sizeof limited);
    assert_string_equal(limited, plain);
    assert_int_equal(run("bench --paper-case data/astronaut.png --methods auto --runs 3 "
                         "--workspace-limit 1000"), 2);
    assert_string_equal(out, "");
    assert_error_line("bench", "--workspace-limit 1000: too small; the smallest limit that fits "
                      "auto (pyramid) on these images is ");
}

/* SCENE TEMPLATE --truth gives what --paper-case gives for the same case. */
static void bench_on_files_matches_paper_case(void **state) {
    (void)state;
    assert_int_equal(run("synth data/camera.png --crop 109,117,85,69 --upscale 2 --blur 1 -o %s/blur.png", scratch), 0);
    assert_int_equal(run("bench data/camera.png %s/blur.png --truth 109,117,0.5 --runs 2 --methods swarm --csv %s/f.csv", scratch, scratch), 0);
    assert_int_equal(run("bench --paper-case data/camera.png --blur 1 --runs 2 --methods swarm --csv %s/p.csv", scratch), 0);
    char a[4096], b[4096], path[256];
    snprintf(path, sizeof path, "%s/f.csv", scratch);
    read_text(path, a, sizeof a);
    snprintf(path, sizeof path, "%s/p.csv", scratch);
    read_text(path, b, sizeof b);
    /* Equal up to the last column, the time. */
    char *la = a, *lb = b;
    while (*la && *lb) {
        char *ea = strchr(la, '\n'), *eb = strchr(lb, '\n');
        assert_non_null(ea);
        assert_non_null(eb);
        char *ca = ea, *cb = eb;
        while (*ca != ',') --ca;
        while (*cb != ',') --cb;
        assert_int_equal(ca - la, cb - lb);
        assert_memory_equal(la, lb, (size_t)(ca - la));
        la = ea + 1, lb = eb + 1;
    }
    assert_true(*la == '\0' && *lb == '\0');
}

/* ---- timing, --timeout, refused configs ----------------------------------- */

/* Equal inputs print equal bytes: no wall-clock time unless --timing. */
static void register_output_is_deterministic(void **state) {
    (void)state;
    static char first[sizeof out];
    assert_int_equal(run("synth data/camera.png --crop 60,40,90,70 --upscale 1.6 -o %s/det.png", scratch), 0);
    const char *modes[] = {"--json", ""};
    for (int m = 0; m < 2; ++m) {
        assert_int_equal(run("register data/camera.png %s/det.png %s", scratch, modes[m]), 0);
        strcpy(first, out);
        assert_int_equal(run("register data/camera.png %s/det.png %s", scratch, modes[m]), 0);
        assert_string_equal(out, first);
        assert_null(strstr(out, "seconds"));
        assert_null(strstr(out, " ms; "));
    }
    assert_int_equal(run("register data/camera.png %s/det.png --json --timing", scratch), 0);
    assert_true(json_number(out, "seconds") > 0);
    assert_non_null(strstr(out, "\"timeout\": null, "));
    assert_int_equal(run("register data/camera.png %s/det.png --timing", scratch), 0);
    assert_non_null(strstr(out, " coarse; "));
    assert_non_null(strstr(out, " ms; the method "));
}

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* --timeout stops a long run soon after its time, through the library's
 * progress callback: the best result so far is printed, the stop reason
 * says so and the exit status is 1 (the exhaustive method on a 1024x1024
 * scene takes about a minute and a half, annealing with a budget of 4e9
 * evaluations far longer). A run that finishes in time is not affected. */
static void register_timeout_stops_the_run(void **state) {
    (void)state;
    assert_int_equal(run("synth data/camera.png --crop 0,0,256,256 --upscale 4 -o %s/scene1k.png", scratch), 0);
    assert_int_equal(run("synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %s/paper.png", scratch), 0);
    double t0 = now();
    assert_int_equal(run("register %s/scene1k.png %s/paper.png --method exhaustive --objective ssd --timeout 0.05",
                         scratch, scratch), 1);
    assert_true(now() - t0 < 5);
    assert_non_null(strstr(out, "; time limit used up (--timeout 0.05)\n"));
    /* Before or after its incumbent's first evaluations at full
     * resolution, as fast as the build is. */
    assert_one_line("no match: --timeout 0.05 stopped the run before ");
    t0 = now();
    assert_int_equal(run("register %s/scene1k.png %s/paper.png --method annealing --preprocess none "
                         "--budget 4000000000 --pixel-budget 0 --timeout 0.05 --json", scratch, scratch), 1);
    assert_true(now() - t0 < 5);
    assert_non_null(strstr(out, "\"stop\": \"time limit used up\""));
    assert_near(json_number(out, "timeout"), 0.05, 1e-12);
    assert_true(json_number(out, "evaluations") > 0);
    assert_non_null(strstr(out, "\"pose\": {\"x\": "));
    assert_one_line("no match: --timeout 0.05 stopped the run before the method finished (the best "
                    "result so far is printed)");
    /* --accept-unreliable does not accept a run cut short. */
    assert_int_equal(run("register %s/scene1k.png %s/paper.png --method annealing --preprocess none "
                         "--budget 4000000000 --pixel-budget 0 --timeout 0.05 --accept-unreliable",
                         scratch, scratch), 1);
    assert_one_line("stopped the run before the method finished");
    assert_int_equal(run("register data/astronaut.png %s/paper.png --timeout 600 --json", scratch), 0);
    assert_string_equal(err, "");
    assert_non_null(strstr(out, "\"timeout\": 600, "));
    assert_null(strstr(out, "time limit"));
    /* bench: each run on its own clock, counted as it stood; exit 0. */
    t0 = now();
    assert_int_equal(run("bench --paper-case data/astronaut.png --runs 2 --methods annealing "
                         "--budget 4000000000 --timeout 0.02 --csv %s/timeout.csv", scratch), 0);
    assert_true(now() - t0 < 5);
    assert_non_null(strstr(out, "\n    2 of 2 runs stopped by --timeout 0.02, each counted as it stood\n"));
    static char *rows[CSV_ROWS][CSV_FIELDS];
    assert_int_equal(read_csv("timeout.csv", rows), 1 + 2);
    const int stop = csv_column(rows, "stop");
    for (int k = 1; k <= 2; ++k) assert_string_equal(rows[k][stop], "the progress callback asked to stop");
}

/* A config the library refuses names an option the user gave, or says in
 * plain words what is wrong; never "method options" when none was given. */
static void config_errors_name_what_was_given(void **state) {
    (void)state;
    /* The exhaustive's scale grid: fewer than 2^24 steps (evoreg.h). */
    assert_int_equal(run("synth data/camera.png --crop 100,100,8,8 --upscale 1 -o %s/t8.png", scratch), 0);
    assert_int_equal(run("register data/camera.png %s/t8.png --method exhaustive --objective ssd --scale-step 0.000001",
                         scratch), 2);
    assert_string_equal(out, "");
    assert_one_line("--scale-step: a step of 1e-06 makes 31000000 scale steps over [1, 32]; the "
                    "library takes fewer than 16777216\n");
    /* bench's paper protocol on a 2304x2304 scene, no option given: a
     * library that refuses the simplex's grid there is reported as such,
     * before any output. */
    assert_int_equal(run("synth data/camera.png --crop 0,0,256,256 --upscale 9 -o %s/big.png", scratch), 0);
    const int status = run("bench %s/big.png data/coins.png --truth 0,0,1 --methods simplex --runs 1 "
                           "--budget 10", scratch);
    if (status != 0) {
        assert_int_equal(status, 2);
        assert_string_equal(out, "");
        assert_non_null(strstr(err, "evoreg bench: simplex with the paper's protocol on a 2304x2304 "
                                    "scene and a 256x256 template: "));
        assert_null(strstr(err, "method options"));
    }
    /* The message itself, for a refusal no option explains. */
    static uint8_t pixels[256 * 256];
    const evoreg_image scene = {pixels, 256, 256, 256}, tmpl = {pixels, 8, 8, 256};
    evoreg_config cfg;
    assert_ok(evoreg_config_init(&cfg, 256, 256, 8, 8));
    config_options none;
    memset(&none, 0, sizeof none);
    char line[512];
    config_refusal(line, sizeof line, variant_find("auto", 4), PREPROCESS_DEFAULT, &none,
                   DEFAULTS_LIBRARY, &scene, &tmpl, &cfg, EVOREG_ERR_CONFIG);
    assert_string_equal(line, "auto with the library's defaults on a 256x256 scene and a 8x8 "
                              "template: a config value is not finite or out of its range");
    config_refusal(line, sizeof line, variant_find("swarm", 5), PREPROCESS_DEFAULT, &none,
                   DEFAULTS_BENCH, &scene, &tmpl, &cfg, EVOREG_ERR_TOO_LARGE);
    assert_null(strstr(line, "--scale-max"));
    assert_non_null(strstr(line, "swarm with the paper's protocol on a 256x256 scene"));
}

/* On a terminal, a progress bar on stderr (script(1) gives the tool one). */
static void bench_progress_bar_on_a_terminal(void **state) {
    (void)state;
    if (system("command -v script >/dev/null 2>&1") != 0) skip();
    char command[1024];
    snprintf(command, sizeof command,
             "script -qec '%s bench --paper-case data/astronaut.png --runs 2 --methods simplex "
             ">/dev/null' /dev/null >%s/tty 2>&1", tool, scratch);
    assert_int_equal(system(command), 0);
    char path[256], text[4096];
    snprintf(path, sizeof path, "%s/tty", scratch);
    read_text(path, text, sizeof text);
    assert_non_null(strstr(text, "] 1/1 simplex 2/2"));
}

/* ---- the tool on its own (issue 10) --------------------------------------- */

/* One line on stderr, starting "evoreg COMMAND: " and holding part. */
static void assert_error_line(const char *command, const char *part) {
    char prefix[64];
    snprintf(prefix, sizeof prefix, "evoreg %s: ", command);
    const char *nl = strchr(err, '\n');
    if (strncmp(err, prefix, strlen(prefix)) != 0 || nl == NULL || nl[1] != '\0' ||
        strstr(err, part) == NULL)
        fail_msg("stderr '%s': want one line '%s...' with '%s'", err, prefix, part);
}

typedef struct refusal {
    const char *args;     /* %s is the scratch folder */
    const char *command;  /* the command named on the line */
    const char *message;  /* the line's end, after "evoreg COMMAND: " */
} refusal;

/* Each case: status 2, no stdout, exactly the one line. */
static void assert_refusals(const refusal *cases, size_t n) {
    for (size_t k = 0; k < n; ++k) {
        char want[512];
        snprintf(want, sizeof want, "evoreg %s: %s\n", cases[k].command, cases[k].message);
        const int status = run(cases[k].args, scratch, scratch);
        if (status != 2 || strcmp(err, want) != 0 || out[0] != '\0')
            fail_msg("evoreg %s: status %d, stderr '%s', stdout '%.80s'; want 2 and '%s'",
                     cases[k].args, status, err, out, want);
    }
}

/* demo's default scene comes from EVOREG_DATA_DIR (tests/data for this
 * build, relative to the working directory): from the tree's top it runs;
 * from elsewhere the one line says where it looked and that demo takes a
 * SCENE, which then runs from anywhere. */
static void demo_default_scene_and_where_it_looked(void **state) {
    (void)state;
    assert_int_equal(run_in("..", "demo"), 0);
    assert_true(strncmp(out, "paper case on tests/data/astronaut.png: ", 40) == 0);
    assert_int_equal(run_in(scratch, "demo"), 2);
    assert_string_equal(out, "");
    char *here = realpath(scratch, NULL);
    assert_non_null(here);
    char want[512];
    snprintf(want, sizeof want, "evoreg demo: default scene %s/tests/data/astronaut.png: cannot "
             "read image: No such file or directory; demo takes a SCENE argument (evoreg demo "
             "SCENE)\n", here);
    free(here);
    assert_string_equal(err, want);
    char *scene = realpath("data/astronaut.png", NULL);
    assert_non_null(scene);
    assert_int_equal(run_in(scratch, "demo %s", scene), 0);
    free(scene);
    assert_non_null(strstr(out, "\nauto "));
    assert_string_equal(err, "");
}

/* An option that would change nothing for the method or command chosen is
 * refused, naming what it applies to; where it applies, it runs. */
static void options_that_do_not_apply_are_refused(void **state) {
    (void)state;
    static const refusal cases[] = {
        {"register data/camera.png data/coins.png --method genetic --swarm-size 5", "register",
         "--swarm-size applies to --method swarm only"},
        {"register data/camera.png data/coins.png --population 20", "register",
         "--population applies to --method genetic only"},
        {"register data/camera.png data/coins.png --method simplex --t-start 2", "register",
         "--t-start applies to --method annealing only"},
        {"register data/camera.png data/coins.png --method swarm --starts 2", "register",
         "--starts applies to --method simplex only"},
        {"register data/camera.png data/coins.png --grid-stride 2", "register",
         "--grid-stride applies to --method exhaustive only"},
        {"register data/camera.png data/coins.png --method annealing --preset t0 --t-start 3",
         "register", "--t-start does not apply to --preset t0 (its start temperature is 0)"},
        {"register data/camera.png data/coins.png --method exhaustive --min-side 8", "register",
         "--min-side applies to the pyramid search only, which exhaustive does not run"},
        {"register data/camera.png data/coins.png --method swarm --preprocess none --candidates 2",
         "register", "--candidates applies to the pyramid search only, which --preprocess none "
         "leaves out"},
        {"register data/camera.png data/coins.png --preset constriction", "register",
         "--preset constriction applies to --method swarm only (the method is auto)"},
        {"register data/camera.png data/coins.png --method genetic --preset keep-best", "register",
         "--preset keep-best applies to --method annealing only (the method is genetic)"},
        {"batch data/camera.png data/coins.png --method genetic --swarm-size 5", "batch",
         "--swarm-size applies to --method swarm only"},
        {"bench --paper-case data/camera.png --methods simplex,genetic --swarm-size 5", "bench",
         "--swarm-size applies to swarm only, which --methods leaves out"},
        {"bench --paper-case data/camera.png --methods simplex,swarm --min-side 8", "bench",
         "--min-side applies to the pyramid search only, which no row runs (auto does, and "
         "--preprocess pyramid)"},
        {"bench --paper-case data/camera.png --methods annealing/t0 --t-start 1", "bench",
         "--t-start does not apply to annealing/t0 (its start temperature is 0)"},
        {"register data/camera.png data/coins.png --csv %s/x.csv", "register",
         "--csv applies to bench only (see evoreg register --help)"},
        {"batch data/camera.png data/coins.png --overlay %s/o.png", "batch",
         "--overlay applies to register only (see evoreg batch --help)"},
        {"bench --paper-case data/camera.png --json", "bench",
         "--json applies to register, batch and synth only (see evoreg bench --help)"},
        {"synth data/camera.png --crop 0,0,10,10 --upscale 2 -o %s/t.png --budget 5", "synth",
         "--budget applies to register, batch and bench only (see evoreg synth --help)"},
        {"demo --seed 3", "demo",
         "--seed applies to register, batch, synth and bench only (see evoreg demo --help)"},
        {"demo data/camera.png --methods all", "demo",
         "--methods applies to bench only (see evoreg demo --help)"},
        {"synth data/camera.png --crop 0,0,10,10 --upscale 2 -o %s/t.png --workspace-limit 16384",
         "synth", "--workspace-limit applies to register, batch and bench only (see evoreg synth "
         "--help)"},
        {"demo --workspace-limit 16384", "demo",
         "--workspace-limit applies to register, batch and bench only (see evoreg demo --help)"},
        {"register data/camera.png data/coins.png --seed 3", "register",
         "--seed applies to --method annealing, genetic and swarm only (auto draws no random "
         "numbers)"},
        /* Rotation is register's and batch's (bench's cases have no angle),
         * the turned case synth's. */
        {"bench --paper-case data/camera.png --angles -180,180", "bench",
         "--angles applies to register and batch only (see evoreg bench --help)"},
        {"synth data/camera.png --crop 0,0,10,10 --upscale 2 -o %s/t.png --angles 0,1", "synth",
         "--angles applies to register and batch only (see evoreg synth --help)"},
        {"demo --angles -180,180", "demo",
         "--angles applies to register and batch only (see evoreg demo --help)"},
        {"register data/camera.png data/coins.png --angle 30", "register",
         "--angle applies to synth only (see evoreg register --help)"},
        {"register data/camera.png data/coins.png --method exhaustive --seed 3", "register",
         "--seed applies to --method annealing, genetic and swarm only (exhaustive draws no "
         "random numbers)"},
        {"register data/camera.png data/coins.png --method simplex --preprocess grid --seed 1",
         "register", "--seed applies to --method annealing, genetic and swarm only (simplex "
         "draws no random numbers)"},
        {"batch data/camera.png data/coins.png --seed 3", "batch",
         "--seed applies to --method annealing, genetic and swarm only (auto draws no random "
         "numbers)"},
    };
    assert_refusals(cases, sizeof cases / sizeof cases[0]);
    assert_no_file_like("t.png");
    /* Where they apply they run: a preset with its method, the pyramid's
     * options with the pyramid, an option some bench row reads. */
    assert_int_equal(run("register data/camera.png data/coins.png --method swarm --preset "
                         "constriction --swarm-size 5 --min-side 8 --candidates 2 "
                         "--accept-unreliable --budget 200"), 0);
    assert_int_equal(run("bench --paper-case data/astronaut.png --runs 1 --methods genetic,swarm "
                         "--swarm-size 5 --budget 50"), 0);
}

/* An output file named for another format than the one written is refused
 * before any work; a name of the right format in any case, or with no
 * extension, is written. */
static void output_names_match_their_format(void **state) {
    (void)state;
    static const refusal cases[] = {
        {"register data/camera.png data/coins.png --overlay %s/out.jpg", "register",
         "--overlay: %s/out.jpg"},
        {"synth data/camera.png --crop 0,0,10,10 --upscale 2 -o %s/t.bmp", "synth", "-o: %s/t.bmp"},
        {"bench --paper-case data/camera.png --png %s/fig.svg", "bench", "--png: %s/fig.svg"},
        {"bench --paper-case data/camera.png --svg %s/fig.png", "bench", "--svg: %s/fig.png"},
        {"bench --paper-case data/camera.png --csv %s/runs.txt", "bench", "--csv: %s/runs.txt"},
    };
    static const char *const formats[][2] = {
        {"PNG", "png"}, {"PNG", "png"}, {"PNG", "png"}, {"SVG", "svg"}, {"CSV", "csv"}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        char name[256], message[512];
        snprintf(name, sizeof name, cases[k].message, scratch);
        snprintf(message, sizeof message, "%s: the file is written as %s, so its name must end "
                 "in .%s", name, formats[k][0], formats[k][1]);
        const refusal one = {cases[k].args, cases[k].command, message};
        assert_refusals(&one, 1);
    }
    assert_no_file_like("out.jpg");
    assert_no_file_like("t.bmp");
    assert_no_file_like("fig.");
    assert_no_file_like("runs.txt");
    assert_int_equal(run("synth data/camera.png --crop 0,0,10,10 --upscale 2 -o %s/UP.PNG", scratch), 0);
    assert_true(exists("UP.PNG"));
    assert_int_equal(run("synth data/camera.png --crop 0,0,10,10 --upscale 2 -o %s/plain", scratch), 0);
    assert_true(exists("plain"));
}

/* A template that fits the scene at no allowed scale names both images and
 * their sizes; larger both ways, it asks whether they are swapped. */
static void swapped_scene_and_template_are_named(void **state) {
    (void)state;
    assert_int_equal(run("synth data/camera.png --crop 0,0,64,64 --upscale 1 -o %s/small.png", scratch), 0);
    assert_int_equal(run("synth data/camera.png --crop 100,100,150,10 --upscale 2 -o %s/wide.png", scratch), 0);
    char message[512];
    snprintf(message, sizeof message, "data/camera.png (256x256) does not fit %s/small.png (64x64) "
             "at any scale from 1; are SCENE and TEMPLATE swapped?", scratch);
    const refusal swapped[] = {
        {"register %s/small.png data/camera.png --scale-min 1", "register", message},
        {"bench %s/small.png data/camera.png --truth 0,0,1 --scale-min 1", "bench", message},
    };
    assert_refusals(swapped, 2);
    /* Too wide, not too high: the arguments are as they should be. */
    snprintf(message, sizeof message, "%s/wide.png (300x20) does not fit data/camera.png (256x256) "
             "at any scale from 1", scratch);
    const refusal wide = {"register data/camera.png %s/wide.png --scale-min 1", "register", message};
    assert_refusals(&wide, 1);
    /* Not a scale the user gave: said so. */
    const refusal low = {"register data/camera.png data/coins.png --scale-max 0.001", "register",
                         "--scale-max 0.001 is below the smallest scale 0.03125 (the default of "
                         "--scale-min)"};
    assert_refusals(&low, 1);
}

/* --version after any command, whatever else is there. */
static void version_after_any_command(void **state) {
    (void)state;
    const char *args[] = {"register --version", "register data/camera.png data/coins.png --version",
                          "batch --version", "synth --version", "bench --paper-case x.png --version",
                          "demo --version", "register --budget 0 --version"};
    char expect[64];
    snprintf(expect, sizeof expect, "evoreg %d.%d.%d ", EVOREG_VERSION_MAJOR, EVOREG_VERSION_MINOR,
             EVOREG_VERSION_PATCH);
    for (size_t k = 0; k < sizeof args / sizeof args[0]; ++k) {
        if (run("%s", args[k]) != 0 || strncmp(out, expect, strlen(expect)) != 0 || err[0] != '\0')
            fail_msg("evoreg %s: stdout '%s', stderr '%s'", args[k], out, err);
    }
}

/* The tool's stderr on a terminal (script(1) gives it one), into text. */
static void on_a_terminal(const char *args, char *text, size_t size) {
    char command[2048], path[256];
    snprintf(command, sizeof command, "script -qec '%s %s >/dev/null' /dev/null >%s/tty 2>&1",
             tool, args, scratch);
    if (system(command) == -1) fail_msg("script failed");
    snprintf(path, sizeof path, "%s/tty", scratch);
    read_text(path, text, size);
}

/* register draws its progress on stderr when that is a terminal, once a run
 * has taken a quarter of a second: the fraction of the budget used (a bar,
 * a percentage and the count); the exhaustive, which has no budget and
 * whose walk the library's progress does not measure, says the fraction is
 * unknown. It clears the line before its last; nothing is drawn when
 * stderr is not a terminal. */
static void register_progress_on_a_terminal(void **state) {
    (void)state;
    if (system("command -v script >/dev/null 2>&1") != 0) skip();
    if (!exists("scene1k.png"))
        assert_int_equal(run("synth data/camera.png --crop 0,0,256,256 --upscale 4 -o %s/scene1k.png", scratch), 0);
    assert_int_equal(run("synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %s/paper.png", scratch), 0);
    static char text[1 << 16];
    char args[512];
    snprintf(args, sizeof args, "register %s/scene1k.png %s/paper.png --method exhaustive --objective ssd "
             "--timeout 0.6", scratch, scratch);
    on_a_terminal(args, text, sizeof text);
    assert_non_null(strstr(text, "\rexhaustive, "));
    assert_non_null(strstr(text, " of 0.6 s: "));
    assert_non_null(strstr(text, " fraction done unknown"));
    assert_non_null(strstr(text, "\r\033[Kevoreg register: no match: --timeout 0.6"));
    snprintf(args, sizeof args, "register %s/scene1k.png %s/paper.png --method annealing "
             "--preprocess none --budget 4000000000 --pixel-budget 0 --timeout 0.6", scratch, scratch);
    on_a_terminal(args, text, sizeof text);
    const char *at = strstr(text, "\rannealing, ");
    assert_non_null(at);
    at = strstr(at, " s: [");
    assert_non_null(at);
    at = strchr(at, ']');
    unsigned percent, used;
    unsigned long long budget;
    if (at == NULL || sscanf(at, "] %u%% %u/%llu evaluations", &percent, &used, &budget) != 3)
        fail_msg("progress line '%.100s'", at ? at : text);
    assert_true(used > 0 && budget == 4000000000ull);
    assert_int_equal(percent, (unsigned)((unsigned long long)used * 100 / budget));
    /* Not a terminal: the one line only. */
    assert_int_equal(run("%s", args), 1);
    assert_one_line("no match: --timeout 0.6 stopped the run before the method finished");
    /* A quick run draws nothing. */
    snprintf(args, sizeof args, "register data/astronaut.png %s/paper.png", scratch);
    on_a_terminal(args, text, sizeof text);
    assert_string_equal(text, "");
}

/* The JSON object with batch's "status" and "message" taken out. */
static void strip_status(char *line) {
    char *at = strstr(line, ", \"status\": "), *end = strstr(line, ", \"method\": ");
    assert_non_null(at);
    assert_non_null(end);
    memmove(at, end, strlen(end) + 1);
}

/* batch runs register on each pair: its JSON lines are register's objects
 * (with "status" and "message"), templates of several sizes in turn in one
 * workspace; a bad file is reported on its line and the batch goes on; the
 * summary counts; exit status 2 for bad input, 1 for no match, else 0. */
static void batch_is_register_for_each_pair(void **state) {
    (void)state;
    assert_int_equal(run("synth data/camera.png --crop 60,40,90,70 --upscale 1.6 -o %s/b1.png", scratch), 0);
    assert_int_equal(run("synth data/camera.png --crop 10,20,40,30 --upscale 1.3 -o %s/b2.png", scratch), 0);
    assert_int_equal(run("synth data/camera.png --crop 150,100,80,90 --upscale 0.8 -o %s/b3.png", scratch), 0);
    const char *names[] = {"b1.png", "b2.png", "missing.png", "b3.png", "b1.png"};
    enum { N = 5 };
    assert_int_equal(run("batch data/camera.png %s/b1.png %s/b2.png %s/missing.png %s/b3.png "
                         "%s/b1.png --json", scratch, scratch, scratch, scratch, scratch), 2);
    assert_error_line("batch", "1 of 5 pairs not matched (0 no match, 1 bad input; see their lines)");
    static char lines[sizeof out], single[sizeof out];
    strcpy(lines, out);
    char *line = lines;
    for (int k = 0; k < N; ++k) {
        char *end = strchr(line, '\n');
        assert_non_null(end);
        *end = '\0';
        if (k == 2) {
            char want[512];
            snprintf(want, sizeof want, "{\"scene\": \"data/camera.png\", \"template\": "
                     "\"%s/missing.png\", \"status\": \"bad input\", \"message\": \"%s/missing.png: "
                     "cannot read image: No such file or directory\"}", scratch, scratch);
            assert_string_equal(line, want);
        } else {
            assert_non_null(strstr(line, "\", \"status\": \"match\", \"message\": null, \"method\": "));
            strip_status(line);
            assert_int_equal(run("register data/camera.png %s/%s --json", scratch, names[k]), 0);
            strcpy(single, out);
            single[strlen(single) - 1] = '\0';
            assert_string_equal(line, single);
        }
        line = end + 1;
    }
    assert_string_equal(line, "{\"pairs\": 5, \"matched\": 4, \"no_match\": 0, \"bad_input\": 1}\n");

    /* Text: a line each, SCENE TEMPLATE first, then the summary. */
    assert_int_equal(run("batch data/camera.png %s/b1.png %s/missing.png", scratch, scratch), 2);
    char want[1024];
    snprintf(want, sizeof want, "data/camera.png %s/b1.png: x=60 y=40 s=0.625 footprint 90x70 error ",
             scratch);
    assert_true(strncmp(out, want, strlen(want)) == 0);
    assert_non_null(strstr(out, "; reliable (score "));
    assert_non_null(strstr(out, ", settled); auto (pyramid, objective zncc): "));
    snprintf(want, sizeof want, "\ndata/camera.png %s/missing.png: bad input: %s/missing.png: cannot "
             "read image: No such file or directory\n2 pairs: 1 matched, 0 no match, 1 bad input\n",
             scratch, scratch);
    assert_non_null(strstr(out, want));

    /* All matched: 0 and nothing on stderr; the same bytes twice, no time
     * unless --timing. */
    static char first[sizeof out];
    assert_int_equal(run("batch data/camera.png %s/b1.png %s/b2.png", scratch, scratch), 0);
    assert_string_equal(err, "");
    strcpy(first, out);
    assert_int_equal(run("batch data/camera.png %s/b1.png %s/b2.png", scratch, scratch), 0);
    assert_string_equal(out, first);
    assert_null(strstr(out, " ms"));
    assert_int_equal(run("batch data/camera.png %s/b1.png %s/b2.png --timing", scratch, scratch), 0);
    assert_non_null(strstr(out, " ms; the method "));
    assert_non_null(strstr(out, "\n2 pairs: 2 matched, 0 no match, 0 bad input; "));
    assert_int_equal(run("batch data/camera.png %s/b1.png --json --timing", scratch), 0);
    assert_true(json_number(out, "seconds") > 0);

    /* No match: 1, why at the end of its line; --accept-unreliable: 0. */
    write_noise("noise.pgm", 64, 11);
    assert_int_equal(run("batch data/astronaut.png %s/noise.pgm", scratch), 1);
    assert_non_null(strstr(out, "; not reliable (score "));
    assert_non_null(strstr(out, "; no reliable match\n1 pair: 0 matched, 1 no match, 0 bad input\n"));
    assert_error_line("batch", "1 of 1 pair not matched (1 no match, 0 bad input; see their lines)");
    assert_int_equal(run("batch data/astronaut.png %s/noise.pgm --json", scratch), 1);
    assert_non_null(strstr(out, "\"status\": \"no match\", \"message\": \"no reliable match (score "));
    assert_int_equal(run("batch data/astronaut.png %s/noise.pgm --accept-unreliable", scratch), 0);
    assert_string_equal(err, "");
}

/* --pairs FILE: pairs of any scenes, comments, blank lines, tabs and CRLF;
 * the file checked whole before any run; - is standard input. */
static void batch_pairs_file(void **state) {
    (void)state;
    assert_int_equal(run("synth data/camera.png --crop 60,40,90,70 --upscale 1.6 -o %s/b1.png", scratch), 0);
    assert_int_equal(run("synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %s/paper.png", scratch), 0);
    char text[1024];
    snprintf(text, sizeof text, "# scene template\n\ndata/camera.png %s/b1.png\r\n"
             "  data/astronaut.png\t%s/paper.png  \ndata/camera.png %s/b1.png", scratch, scratch,
             scratch);
    write_bytes("pairs.txt", text, strlen(text));
    assert_int_equal(run("batch --pairs %s/pairs.txt", scratch), 0);
    char want[512];
    snprintf(want, sizeof want, "data/camera.png %s/b1.png: x=60 y=40 ", scratch);
    assert_true(strncmp(out, want, strlen(want)) == 0);
    snprintf(want, sizeof want, "\ndata/astronaut.png %s/paper.png: x=109 y=117 s=0.5 ", scratch);
    assert_non_null(strstr(out, want));
    assert_non_null(strstr(out, "\n3 pairs: 3 matched, 0 no match, 0 bad input\n"));
    static char first[sizeof out];
    strcpy(first, out);
    char input[256];
    snprintf(input, sizeof input, "%s/pairs.txt", scratch);
    assert_int_equal(run_with_input(input, "batch --pairs -"), 0);
    assert_string_equal(out, first);
    /* A scene that cannot be read is its pairs' bad input. */
    snprintf(text, sizeof text, "%s/none.png %s/b1.png\ndata/camera.png %s/b1.png\n", scratch,
             scratch, scratch);
    write_bytes("pairs2.txt", text, strlen(text));
    assert_int_equal(run("batch --pairs %s/pairs2.txt", scratch), 2);
    snprintf(want, sizeof want, "%s/none.png %s/b1.png: bad input: %s/none.png: cannot read image: ",
             scratch, scratch, scratch);
    assert_true(strncmp(out, want, strlen(want)) == 0);
    assert_non_null(strstr(out, "\n2 pairs: 1 matched, 0 no match, 1 bad input\n"));
    /* Not a list of pairs: bad usage, nothing run. */
    write_bytes("bad.txt", "data/camera.png a.png\n\ndata/camera.png a.png b.png\n", 50);
    char message[512];
    snprintf(message, sizeof message, "--pairs: %s/bad.txt:3: not a pair (SCENE TEMPLATE, "
             "separated by blanks)", scratch);
    const refusal bad[] = {{"batch --pairs %s/bad.txt", "batch", message}};
    assert_refusals(bad, 1);
    write_bytes("empty.txt", "# none\n\n", 8);
    snprintf(message, sizeof message, "--pairs: %s/empty.txt lists no pair", scratch);
    const refusal empty[] = {{"batch --pairs %s/empty.txt", "batch", message}};
    assert_refusals(empty, 1);
}

/* ---- the tool's papercuts (issue 17, item 5) ------------------------------ */

/* A 600x400 photograph (astronaut's 240x160 region at (8, 48) upscaled by
 * 2.5) and a 120x96 template cut from it at (300, 150) and upscaled by 1.2,
 * written once. */
static void make_photo_case(void) {
    if (exists("photo.png") && exists("photo_t.png")) return;
    assert_int_equal(run("synth data/astronaut.png --crop 8,48,240,160 --upscale 2.5 -o %s/photo.png",
                         scratch), 0);
    assert_int_equal(run("synth %s/photo.png --crop 300,150,100,80 --upscale 1.2 -o %s/photo_t.png",
                         scratch, scratch), 0);
}

/* --budget is evaluations at full resolution for every method and
 * pre-processing at the defaults: on the 600x400 photograph each run
 * evaluates at full resolution, within the budget. The simplex's grid at
 * the library's default reduction (4) spent the budget's allowance for
 * coarse work on the grid alone and evaluated nothing ("evaluation budget
 * used up"); the tool raises the factor until its grid takes at most half
 * that allowance (6 here, 8 for a budget of 300, 11 for 50; the library's 4 on
 * the paper's case, and with no pixel budget). A budget too small for the
 * pyramid's coarse work is said in so many words. */
static void budgets_hold_on_a_600x400_photo(void **state) {
    (void)state;
    make_photo_case();
    const char *runs[] = {"auto", "simplex", "simplex --preprocess grid", "simplex --preprocess none",
                          "annealing", "annealing --preprocess none", "genetic",
                          "genetic --preprocess none", "swarm", "swarm --preprocess none",
                          "exhaustive --objective ssd"};
    for (size_t k = 0; k < sizeof runs / sizeof runs[0]; ++k) {
        const int status = run("register %s/photo.png %s/photo_t.png --method %s --json "
                               "--accept-unreliable", scratch, scratch, runs[k]);
        const double evaluations = status == 0 ? json_number(out, "evaluations") : 0;
        if (status != 0 || !(evaluations >= 1) || evaluations > json_number(out, "budget"))
            fail_msg("register --method %s on 600x400: status %d, %.0f evaluations; stdout '%.300s', "
                     "stderr '%s'", runs[k], status, evaluations, out, err);
    }
    assert_int_equal(run("register %s/photo.png %s/photo_t.png --method simplex --preprocess grid "
                         "--accept-unreliable", scratch, scratch), 0);
    assert_true(strncmp(out, "x=", 2) == 0);
    assert_non_null(strstr(out, "\nsimplex (grid, objective zncc): "));
    assert_null(strstr(out, " 0 evaluations at full resolution"));
    const struct {
        const char *args;
        int factor;
    } grids[] = {
        {"%s/photo.png %s/photo_t.png", 6},
        {"%s/photo.png %s/photo_t.png --budget 300", 8},
        {"%s/photo.png %s/photo_t.png --budget 50", 11},
        {"%s/photo.png %s/photo_t.png --pixel-budget 0", 4},
        {"data/astronaut.png %s/paper.png", 4},
    };
    assert_int_equal(run("synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %s/paper.png", scratch), 0);
    for (size_t k = 0; k < sizeof grids / sizeof grids[0]; ++k) {
        char args[256];
        if (k < 4) snprintf(args, sizeof args, grids[k].args, scratch, scratch);
        else snprintf(args, sizeof args, grids[k].args, scratch);
        const int status = run("register %s --method simplex --preprocess grid --json "
                               "--accept-unreliable", args);
        if (status != 0 || (int)json_number(out, "preprocess_factor") != grids[k].factor ||
            !(json_number(out, "evaluations") >= 1))
            fail_msg("register %s --method simplex --preprocess grid: status %d, '%.400s'", args,
                     status, out);
    }
    assert_int_equal(run("register data/astronaut.png %s/paper.png --json", scratch), 0);
    assert_non_null(strstr(out, "\"preprocess\": \"pyramid\", \"preprocess_factor\": null, "));
    /* A budget smaller than its coarse work: no pose, and why. */
    assert_int_equal(run("register %s/photo.png %s/photo_t.png --budget 10", scratch, scratch), 1);
    assert_true(strncmp(out, "no pose: ", 9) == 0);
    assert_one_line("no match: the coarse work (");
    assert_non_null(strstr(err, ") used up what the budget of 10 evaluations allows it (2^24 + 2 x 10 "
                                "x 600x400 = 21577216 pixel comparisons, 128 more a coarse "
                                "evaluation) before any evaluation at full resolution; raise "
                                "--budget, or give --pixel-budget 0\n"));
    assert_int_equal(run("register %s/photo.png %s/photo_t.png --budget 10 --pixel-budget 0 "
                         "--accept-unreliable", scratch, scratch), 0);
    assert_non_null(strstr(out, "auto (pyramid, objective zncc): 10 evaluations at full resolution "
                                "(budget 10)"));
}

/* Whether two results are the same run's. */
static int same_result(const evoreg_result *a, const evoreg_result *b) {
    return a->pose.x == b->pose.x && a->pose.y == b->pose.y && a->pose.s == b->pose.s &&
           a->error == b->error && a->evaluations == b->evaluations &&
           a->pixel_comparisons == b->pixel_comparisons &&
           a->preprocess_evaluations == b->preprocess_evaluations &&
           a->restarts == b->restarts && a->stop == b->stop && a->score == b->score &&
           a->rival_score == b->rival_score && a->settled == b->settled &&
           a->reliable == b->reliable;
}

/* --seed is refused where it would change nothing, as any option is
 * (options_that_do_not_apply_are_refused): auto, the simplex and the
 * exhaustive draw no random numbers. The tool's rule (variant_reads_seed)
 * is checked on the library itself: for every variant and pre-processing,
 * two seeds give the same run exactly when the tool refuses the seed. */
static void seed_matters_exactly_where_the_tool_takes_it(void **state) {
    (void)state;
    assert_int_equal(run("register data/camera.png data/coins.png --method annealing --preset t0 "
                         "--seed 3 --accept-unreliable --budget 200"), 0);

    int w, h, ch;
    unsigned char *px = stbi_load("data/camera.png", &w, &h, &ch, 1);
    assert_non_null(px);
    const evoreg_image scene = {px, w, h, (size_t)w};
    const evoreg_image tmpl = {px + 70 * w + 80, 60, 50, (size_t)w};
    static unsigned char workspace[1 << 22];
    size_t count;
    const variant *table = variant_table(&count);
    for (size_t k = 0; k < count; ++k) {
        const variant *v = &table[k];
        for (int p = 0; p < PREPROCESS_KINDS; ++p) {
            if (variant_preprocess(v, (evoreg_preprocess)p) != (evoreg_preprocess)p) continue;
            if (p == EVOREG_PREPROCESS_GRID && v->method != EVOREG_METHOD_SIMPLEX) continue;
            evoreg_result r[2];
            for (int i = 0; i < 2; ++i) {
                evoreg_config c;
                size_t need;
                assert_ok(evoreg_config_init(&c, w, h, 60, 50));
                c.method = v->method;
                c.preprocess = (evoreg_preprocess)p;
                if (v->tweak != NULL) v->tweak(&c);
                if (v->method == EVOREG_METHOD_EXHAUSTIVE) {
                    c.x_min = 76, c.x_max = 84, c.y_min = 66, c.y_max = 74;
                    c.s_min = EVOREG_REAL(0.9), c.s_max = EVOREG_REAL(1.1);
                    c.budget = UINT32_MAX, c.pixel_budget = 0;
                }
                c.seed = i == 0 ? 1 : 0x9e3779b97f4a7c15ull;
                assert_ok(evoreg_workspace_size(&c, w, h, 60, 50, &need));
                assert_true(need <= sizeof workspace);
                assert_ok(evoreg_register(&scene, &tmpl, &c, workspace, need, &r[i]));
            }
            if (same_result(&r[0], &r[1]) == variant_reads_seed(v))
                fail_msg("%s (%s): two seeds give %s runs, but the tool %s --seed", v->label,
                         preprocess_name((evoreg_preprocess)p),
                         same_result(&r[0], &r[1]) ? "the same" : "different",
                         variant_reads_seed(v) ? "takes" : "refuses");
        }
    }
    stbi_image_free(px);
}

/* An option given twice is refused, in every command, rather than the last
 * one silently kept; -o and --output are one option; only the distortions,
 * which apply in turn, may repeat. */
static void repeated_options_are_refused(void **state) {
    (void)state;
    static const refusal cases[] = {
        {"register data/camera.png data/coins.png --method swarm --method genetic", "register",
         "--method: given more than once (give each option once)"},
        {"register data/camera.png data/coins.png --budget 10 --budget 20", "register",
         "--budget: given more than once (give each option once)"},
        {"register data/camera.png data/coins.png --json --json", "register",
         "--json: given more than once (give each option once)"},
        {"register data/camera.png data/coins.png --overlay %s/twice1.png --overlay %s/twice2.png",
         "register", "--overlay: given more than once (give each option once)"},
        {"register data/camera.png data/coins.png --preprocess none --preprocess grid", "register",
         "--preprocess: given more than once (give each option once)"},
        {"batch data/camera.png data/coins.png --timeout 1 --timeout 2", "batch",
         "--timeout: given more than once (give each option once)"},
        {"synth data/camera.png --crop 0,0,10,10 --crop 0,0,20,20 --upscale 2 -o %s/t.png",
         "synth", "--crop: given more than once (give each option once)"},
        {"synth data/camera.png --crop 0,0,10,10 --upscale 2 -o %s/t.png --output %s/u.png",
         "synth", "-o, --output: given more than once (give each option once)"},
        {"bench --paper-case data/camera.png --runs 2 --runs 3", "bench",
         "--runs: given more than once (give each option once)"},
        {"bench --paper-case data/camera.png --seed 2 --seed 3", "bench",
         "--seed: given more than once (give each option once)"},
        {"register data/camera.png data/coins.png --angles 0,1 --angles 0,2", "register",
         "--angles: given more than once (give each option once)"},
        {"synth data/camera.png --crop 50,50,10,10 --angle 1 --upscale 2 --angle 2 -o %s/t.png",
         "synth", "--angle: given more than once (give each option once)"},
    };
    assert_refusals(cases, sizeof cases / sizeof cases[0]);
    assert_no_file_like("t.png");
    assert_no_file_like("twice1.png");
    assert_int_equal(run("synth data/camera.png --crop 50,60,70,80 --upscale 1.7 --blur 1 --blur 2 "
                         "-o %s/twice.png", scratch), 0);
    assert_int_equal(run("bench --paper-case data/astronaut.png --blur 1 --blur 1 --runs 1 --methods "
                         "auto"), 0);
}

/* A poor match that the input explains gets one note on stderr, before the
 * verdict's line: a template larger than the scene both ways that still
 * fits at the smallest scale runs (no reliable match) and asks whether the
 * two are swapped; a flat template matches anywhere equally. */
static void inputs_that_explain_a_poor_match_are_noted(void **state) {
    (void)state;
    assert_int_equal(run("synth data/camera.png --crop 0,0,64,64 --upscale 1 -o %s/small.png", scratch), 0);
    char want[512];
    snprintf(want, sizeof want, "evoreg register: note: the template data/camera.png (256x256) is "
             "larger than the scene %s/small.png (64x64) both ways; are SCENE and TEMPLATE "
             "swapped?\n", scratch);
    assert_int_equal(run("register %s/small.png data/camera.png --accept-unreliable", scratch), 0);
    assert_string_equal(err, want);
    assert_int_equal(run("register %s/small.png data/camera.png", scratch), 1);
    assert_true(strncmp(err, want, strlen(want)) == 0);
    assert_non_null(strstr(err + strlen(want), "evoreg register: no reliable match"));
    /* Flat: every pixel 128. */
    static unsigned char pgm[32 + 40 * 30];
    const int head = snprintf((char *)pgm, 32, "P5\n40 30\n255\n");
    memset(pgm + head, 128, 40 * 30);
    write_bytes("flat.pgm", pgm, (size_t)head + 40 * 30);
    snprintf(want, sizeof want, "evoreg register: note: the template %s/flat.pgm is flat (every "
             "pixel 128): it matches anywhere equally\n", scratch);
    assert_int_equal(run("register data/camera.png %s/flat.pgm --json --accept-unreliable", scratch), 0);
    assert_string_equal(err, want);
    assert_non_null(strstr(out, "\"reliable\": false"));
    assert_int_equal(run("register data/camera.png %s/flat.pgm", scratch), 1);
    assert_true(strncmp(err, want, strlen(want)) == 0);
    /* batch notes it too; a plain pair has no note. */
    assert_int_equal(run("batch data/camera.png %s/flat.pgm --accept-unreliable", scratch), 0);
    snprintf(want, sizeof want, "evoreg batch: note: the template %s/flat.pgm is flat (every pixel "
             "128): it matches anywhere equally\n", scratch);
    assert_string_equal(err, want);
    assert_int_equal(run("synth data/camera.png --crop 60,40,90,70 --upscale 1.6 -o %s/crop.png", scratch), 0);
    assert_int_equal(run("register data/camera.png %s/crop.png", scratch), 0);
    assert_string_equal(err, "");
}

/* Whether the region [x0, x1) x [y0, y1) holds a pixel of colour rgb. */
static int has_colour(const unsigned char *px, int w, int x0, int y0, int x1, int y1, uint32_t rgb) {
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            if (rgb_at(px, w, x, y) == rgb) return 1;
    return 0;
}

/* --overlay draws a reliable match solid red and any other dashed yellow,
 * with a legend in the outline's colour at the bottom left; where the file
 * went is one line on stderr, standard output staying the JSON object. */
static void overlay_tells_reliable_from_unreliable(void **state) {
    (void)state;
    char want[512];
    int w, h;
    assert_int_equal(run("synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %s/paper.png", scratch), 0);
    assert_int_equal(run("register data/astronaut.png %s/paper.png --overlay %s/good.png --json",
                         scratch, scratch), 0);
    snprintf(want, sizeof want, "evoreg register: wrote the overlay %s/good.png (solid red: reliable "
             "match, score ", scratch);
    assert_true(strncmp(err, want, strlen(want)) == 0);
    assert_non_null(strchr(out, '\n'));
    assert_int_equal(strchr(out, '\n')[1], '\0');
    unsigned char *px = load_image("good.png", 3, &w, &h);
    for (int x = 108; x < 108 + 87; ++x) assert_int_equal(rgb_at(px, w, x, 116), 0xff0000);
    assert_int_equal(rgb_at(px, w, 0, h - 1), 0x000000);
    assert_true(has_colour(px, w, 0, h - 11, 160, h, 0xff0000));
    stbi_image_free(px);

    /* Noise: not reliable, dashed yellow. */
    write_noise("noise.pgm", 64, 11);
    assert_int_equal(run("register data/astronaut.png %s/noise.pgm --overlay %s/bad.png --json",
                         scratch, scratch), 1);
    snprintf(want, sizeof want, "evoreg register: wrote the overlay %s/bad.png (dashed yellow: not "
             "reliable, score ", scratch);
    assert_true(strncmp(err, want, strlen(want)) == 0);
    assert_non_null(strstr(err, "\nevoreg register: no reliable match (score "));
    const int x = (int)json_number(out, "x"), y = (int)json_number(out, "y");
    const int fw = (int)json_number(out, "width");
    assert_true(fw >= 8);
    px = load_image("bad.png", 3, &w, &h);
    if (x >= 1 && y >= 1) {
        /* The top side from (x - 1, y - 1): 6 px drawn, then 4 left out
         * (short of the right side, at x + fw - 1). */
        for (int i = 0; i < 6; ++i) assert_int_equal(rgb_at(px, w, x - 1 + i, y - 1), 0xffff00);
        for (int i = 6; i < 10 && i < fw; ++i)
            assert_true(rgb_at(px, w, x - 1 + i, y - 1) != 0xffff00);
    }
    assert_false(has_colour(px, w, 0, 0, w, h, 0xff0000));
    assert_true(has_colour(px, w, 0, 0, 160, 11, 0xffff00) || has_colour(px, w, 0, h - 11, 160, h, 0xffff00));
    stbi_image_free(px);
}

/* ---- --objective ---------------------------------------------------------- */

/* The objectives' names as the tool lists them, "ssd or zncc". */
static void objective_names(char *buf, size_t size) {
    size_t at = 0;
    buf[0] = '\0';
    for (size_t k = 0; k < OBJECTIVES && at < size; ++k)
        at += (size_t)snprintf(buf + at, size - at, "%s%s",
                               k == 0 ? "" : k + 1 == OBJECTIVES ? " or " : ", ",
                               evoreg_objective_name(objectives[k]));
}

/* --objective takes each of the library's names and every output says
 * which ran: register's method line and JSON (the default's when it is not
 * given), batch's lines, bench's first line (only when given: the paper's
 * protocol is the default's). A name the library lacks is bad usage naming
 * those it has, for every command that takes the option; the commands that
 * build no config refuse it as another command's. */
static void objective_is_chosen_and_reported(void **state) {
    (void)state;
    evoreg_config c;
    assert_ok(evoreg_config_init(&c, 256, 256, 170, 138));
    const char *dflt = evoreg_objective_name(c.objective);
    assert_non_null(dflt);
    char want[256];
    assert_int_equal(run("synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %s/paper.png", scratch), 0);
    assert_int_equal(run("register data/astronaut.png %s/paper.png", scratch), 0);
    snprintf(want, sizeof want, "\nauto (pyramid, objective %s): ", dflt);
    assert_non_null(strstr(out, want));
    assert_int_equal(run("register data/astronaut.png %s/paper.png --json", scratch), 0);
    snprintf(want, sizeof want, "\"method\": \"auto\", \"objective\": \"%s\", \"preprocess\": ", dflt);
    assert_non_null(strstr(out, want));
    for (size_t k = 0; k < OBJECTIVES; ++k) {
        const char *name = evoreg_objective_name(objectives[k]);
        assert_int_equal(run("register data/astronaut.png %s/paper.png --objective %s", scratch, name), 0);
        assert_non_null(strstr(out, "x=109 y=117 s=0.5 footprint 85x69 "));
        snprintf(want, sizeof want, "\nauto (pyramid, objective %s): ", name);
        assert_non_null(strstr(out, want));
        assert_int_equal(run("register data/astronaut.png %s/paper.png --objective %s --json",
                             scratch, name), 0);
        snprintf(want, sizeof want, "\"method\": \"auto\", \"objective\": \"%s\", ", name);
        assert_non_null(strstr(out, want));
    }
    assert_int_equal(run("batch data/astronaut.png %s/paper.png --objective zncc", scratch), 0);
    assert_non_null(strstr(out, ", settled); auto (pyramid, objective zncc): "));
    assert_int_equal(run("batch data/astronaut.png %s/paper.png --objective zncc --json", scratch), 0);
    assert_non_null(strstr(out, "\"method\": \"auto\", \"objective\": \"zncc\", "));
    assert_int_equal(run("bench --paper-case data/astronaut.png --runs 1 --methods auto,simplex "
                         "--objective zncc"), 0);
    const char *first = "paper case on data/astronaut.png, 1 runs, objective zncc; template ";
    assert_true(strncmp(out, first, strlen(first)) == 0);
    assert_int_equal(run("bench --paper-case data/astronaut.png --runs 1 --methods auto"), 0);
    assert_null(strstr(out, "objective"));

    char names[128], bad[4][256];
    objective_names(names, sizeof names);
    snprintf(bad[0], sizeof bad[0], "--objective: 'ncc' is not %s", names);
    snprintf(bad[1], sizeof bad[1], "--objective: 'ZNCC' is not %s", names);
    snprintf(bad[2], sizeof bad[2], "--objective: '' is not %s", names);
    const refusal cases[] = {
        {"register data/camera.png data/coins.png --objective ncc", "register", bad[0]},
        {"register data/camera.png data/coins.png --objective ZNCC", "register", bad[1]},
        {"register data/camera.png data/coins.png --objective ''", "register", bad[2]},
        {"batch data/camera.png data/coins.png --objective ncc", "batch", bad[0]},
        {"bench --paper-case data/camera.png --objective ncc", "bench", bad[0]},
        {"register data/camera.png data/coins.png --objective", "register",
         "--objective: missing value"},
        {"register data/camera.png data/coins.png --objective zncc --objective ssd", "register",
         "--objective: given more than once (give each option once)"},
        {"synth data/camera.png --crop 0,0,10,10 --upscale 2 -o %s/t.png --objective zncc", "synth",
         "--objective applies to register, batch and bench only (see evoreg synth --help)"},
        {"demo --objective zncc", "demo",
         "--objective applies to register, batch and bench only (see evoreg demo --help)"},
    };
    assert_refusals(cases, sizeof cases / sizeof cases[0]);
    assert_no_file_like("t.png");
}

/* A template from another exposure: the crop's gray levels made 0.6 t + 30
 * (less contrast, brighter). --objective zncc, blind to both, finds it at
 * the crop's pose, reliable. To the default SSD the change is a mismatch
 * of its own: its exact minimum (the exhaustive's, certified) lies away
 * from the crop, below its error at the crop's pose, so that no SSD search can
 * return the truth as its best; auto's run with it is no reliable match.
 * (Where that run lands is the search's, not asserted.) */
static void zncc_finds_a_template_of_another_contrast(void **state) {
    (void)state;
    assert_int_equal(run("synth data/astronaut.png --crop 60,40,90,70 --upscale 1.6 -o %s/crop.png",
                         scratch), 0);
    int w, h;
    unsigned char *px = load_image("crop.png", 1, &w, &h);
    assert_int_equal(w, 144);
    assert_int_equal(h, 112);
    static unsigned char pgm[32 + 144 * 112];
    const int head = snprintf((char *)pgm, 32, "P5\n%d %d\n255\n", w, h);
    for (int k = 0; k < w * h; ++k) pgm[head + k] = (unsigned char)(0.6 * px[k] + 30 + 0.5);
    stbi_image_free(px);
    write_bytes("contrast.pgm", pgm, (size_t)head + (size_t)(w * h));
    const evoreg_pose truth = {60, 40, 0.625f};

    assert_int_equal(run("register data/astronaut.png %s/contrast.pgm --objective zncc --json",
                         scratch), 0);
    assert_non_null(strstr(out, "\"objective\": \"zncc\", "));
    assert_non_null(strstr(out, "\"pose\": {\"x\": 60, \"y\": 40, "));
    assert_non_null(strstr(out, "\"footprint\": {\"width\": 90, \"height\": 70}"));
    assert_non_null(strstr(out, "\"reliable\": true"));

    /* The SSD at the crop's pose, then its exact minimum. */
    assert_int_equal(run("register data/astronaut.png %s/contrast.pgm --method exhaustive --objective ssd --bounds "
                         "60,40,60,40 --scale-min 0.625 --scale-max 0.625 --json "
                         "--accept-unreliable", scratch), 0);
    assert_non_null(strstr(out, "\"objective\": \"ssd\", "));
    assert_non_null(strstr(out, "\"footprint\": {\"width\": 90, \"height\": 70}"));
    const double at_truth = json_number(out, "error");
    assert_int_equal(run("register data/astronaut.png %s/contrast.pgm --method exhaustive --objective ssd --json "
                         "--accept-unreliable", scratch), 0);
    assert_non_null(strstr(out, "\"certified\": true"));
    const evoreg_pose found = {(int32_t)json_number(out, "x"), (int32_t)json_number(out, "y"),
                               (float)json_number(out, "s")};
    float d;
    assert_ok(evoreg_distance(w, h, found, truth, &d));
    if (!(d >= 1) || !(json_number(out, "error") < at_truth))
        fail_msg("the SSD's exact minimum (%d, %d, %.4f), error %g, d = %.1f; at the crop's pose "
                 "%g", found.x, found.y, (double)found.s, json_number(out, "error"), (double)d,
                 at_truth);
    assert_int_equal(run("register data/astronaut.png %s/contrast.pgm --objective ssd", scratch), 1);
    assert_non_null(strstr(out, "\nauto (pyramid, objective ssd): "));
    assert_one_line("no reliable match (score ");
    /* The default, ZNCC, finds it. */
    assert_int_equal(run("register data/astronaut.png %s/contrast.pgm", scratch), 0);
    assert_non_null(strstr(out, "\nauto (pyramid, objective zncc): "));
}

/* ---- --matches ------------------------------------------------------------ */

/* A 40x32 patch of camera.png pasted three times, each resampled to its
 * own size, into astronaut.png turned upside down: the scene and the
 * patch as PGM files, the copies' corners in x[], y[]. */
static void make_copies_case(int32_t x[3], int32_t y[3]) {
    test_image camera = image_load("camera.png"), astronaut = image_load("astronaut.png");
    static unsigned char scene[32 + 256 * 256], patch[32 + 40 * 32];
    const int sh = snprintf((char *)scene, 32, "P5\n256 256\n255\n");
    const int ph = snprintf((char *)patch, 32, "P5\n40 32\n255\n");
    for (int32_t j = 0; j < 256; ++j)
        for (int32_t i = 0; i < 256; ++i)
            scene[sh + j * 256 + i] = astronaut.view.pixels[(255 - j) * astronaut.view.stride + 255 - i];
    for (int32_t j = 0; j < 32; ++j)
        memcpy(patch + ph + j * 40, camera.view.pixels + (70 + j) * camera.view.stride + 110, 40);
    const evoreg_image p = {patch + ph, 40, 32, 40};
    const int32_t sizes[3] = {90, 120, 75};
    uint8_t copy[64 * 64];
    for (int k = 0; k < 3; ++k) {
        const int32_t w = (40 * sizes[k] + 50) / 100, h = (32 * sizes[k] + 50) / 100;
        assert_ok(evoreg_resample(&p, copy, w, h, (size_t)w));
        x[k] = 8 + 85 * k, y[k] = 12 + 5 * k;
        for (int32_t j = 0; j < h; ++j)
            memcpy(scene + sh + (y[k] + j) * 256 + x[k], copy + j * w, (size_t)w);
    }
    write_bytes("copies.pgm", scene, (size_t)sh + 256 * 256);
    write_bytes("patch.pgm", patch, (size_t)ph + 40 * 32);
    image_free(&camera);
    image_free(&astronaut);
}

/* --matches K lists every copy, in text and in JSON's "matches", the top
 * level the first match's; --overlay outlines each; --min-score ends the
 * list, and none above it is no match; bad values are refused. */
static void matches_lists_every_copy(void **state) {
    (void)state;
    int32_t x[3], y[3];
    make_copies_case(x, y);
    assert_int_equal(run("register %s/copies.pgm %s/patch.pgm --matches 3 --accept-unreliable "
                         "--overlay %s/copies.png", scratch, scratch, scratch), 0);
    const char *list = strstr(out, "\nmatches: 3 of 3 asked (min score 0; the first is the match above)\n");
    assert_non_null(list);
    char want[96];
    for (int k = 0; k < 3; ++k) {
        snprintf(want, sizeof want, ": x=%d y=%d s=", x[k], y[k]);
        assert_non_null(strstr(list, want));
    }
    assert_non_null(strstr(list, "\nmatch 3: "));
    int w, h;
    unsigned char *px = load_image("copies.png", 3, &w, &h);
    for (int k = 0; k < 3; ++k) {
        const uint32_t c = rgb_at(px, w, x[k] - 1, y[k] - 1);
        assert_true(c == 0xff0000 || c == 0xffff00);
    }
    stbi_image_free(px);

    assert_int_equal(run("register %s/copies.pgm %s/patch.pgm --matches 3 --accept-unreliable --json",
                         scratch, scratch), 0);
    const char *matches = strstr(out, "\"matches\": [{\"pose\": {\"x\": ");
    assert_non_null(matches);
    /* The top level is the first match. */
    char first[64];
    snprintf(first, sizeof first, "{\"pose\": {\"x\": %d, ", (int)json_number(out, "x"));
    assert_true(strncmp(strchr(matches, '{'), first, strlen(first)) == 0);
    for (int k = 0; k < 3; ++k) {
        snprintf(want, sizeof want, "{\"pose\": {\"x\": %d, \"y\": %d, ", x[k], y[k]);
        assert_non_null(strstr(matches, want));
    }
    assert_non_null(strstr(matches, "\"footprint\": {\"width\": "));
    assert_non_null(strstr(matches, "\"error\": "));
    assert_non_null(strstr(matches, "\"score\": "));
    assert_non_null(strstr(matches, "\"reliable\": "));

    /* Six asked, only the copies score 0.9. */
    assert_int_equal(run("register %s/copies.pgm %s/patch.pgm --matches 6 --min-score 0.9 "
                         "--accept-unreliable", scratch, scratch), 0);
    assert_non_null(strstr(out, "\nmatches: 3 of 6 asked (min score 0.9;"));
    /* A template of noise scores below 0.9 everywhere: no match. */
    write_noise("noise24.pgm", 24, 5);
    assert_int_equal(run("register %s/copies.pgm %s/noise24.pgm --matches 2 --min-score 0.9",
                         scratch, scratch), 1);
    assert_true(strncmp(out, "no pose: none scores at least --min-score 0.9\n", 46) == 0);
    assert_non_null(strstr(err, "no match: the best pose scores below --min-score 0.9"));
    assert_int_equal(run("register %s/copies.pgm %s/noise24.pgm --matches 2 --min-score 0.9 --json",
                         scratch, scratch), 1);
    assert_non_null(strstr(out, "\"pose\": null"));
    assert_non_null(strstr(out, "\"matches\": []"));

    const refusal cases[] = {
        {"register a b --matches 0", "register", "--matches: '0' is not a whole number in 1..16"},
        {"register a b --matches 17", "register", "--matches: '17' is not a whole number in 1..16"},
        {"register a b --matches 2 --min-score 1.5", "register",
         "--min-score: '1.5' is not a number in [-1, 1]"},
        {"register a b --min-score 0.5", "register", "--min-score applies with --matches K only"},
        {"batch a b --matches 2", "batch", "--matches applies to register only (see evoreg batch --help)"},
    };
    assert_refusals(cases, sizeof cases / sizeof cases[0]);
}

/* ---- the template mask ---------------------------------------------------- */

/* The scratch folder's PNG `name`, channels bytes a pixel. */
static void write_png(const char *name, int w, int h, int channels, const unsigned char *px) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", scratch, name);
    if (!stbi_write_png(path, w, h, channels, px, w * channels)) fail_msg("cannot write %s", path);
}

enum { OCC_W = 144, OCC_H = 112 };
static const evoreg_pose occluded_truth = {60, 40, 0.625f};
/* Each template with alpha and its twin without: gray and RGBA. */
static const char *const occluded_twins[2][2] = {{"occluded.png", "occluded_gray.png"},
                                                  {"occluded_rgba.png", "occluded_rgb.png"}};

/* synth's template of astronaut's 90x70 crop at (60, 40), 144x112, its
 * right 30% (43 columns) covered by a black and white checkerboard of 6 px
 * squares, unlike anything in the scene: occluded.png gray and alpha (0
 * over the checkerboard, 255 elsewhere), occluded_gray.png its gray alone,
 * occluded_mask.pgm its alpha as a gray file, occluded_full.png its gray
 * with alpha 255 everywhere; occluded_rgba.png and occluded_rgb.png the
 * same tinted (each channel its own function of the gray), with and
 * without that alpha. */
static void make_occluded_case(void) {
    assert_int_equal(run("synth data/astronaut.png --crop 60,40,90,70 --upscale 1.6 -o %s/occ.png",
                         scratch), 0);
    int w, h;
    unsigned char *px = load_image("occ.png", 1, &w, &h);
    assert_int_equal(w, OCC_W);
    assert_int_equal(h, OCC_H);
    static unsigned char gray[OCC_W * OCC_H], ga[2 * OCC_W * OCC_H], full[2 * OCC_W * OCC_H],
        rgba[4 * OCC_W * OCC_H], rgb[3 * OCC_W * OCC_H], pgm[32 + OCC_W * OCC_H];
    const int head = snprintf((char *)pgm, 32, "P5\n%d %d\n255\n", w, h);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const int k = j * w + i, covered = i >= w - 43;
            const unsigned char v = covered ? ((i / 6 + j / 6) % 2 ? 255 : 0) : px[k];
            const unsigned char a = covered ? 0 : 255;
            const unsigned char c[3] = {v, (unsigned char)(255 - v / 2), (unsigned char)(v / 3)};
            gray[k] = v, ga[2 * k] = full[2 * k] = v, ga[2 * k + 1] = a, full[2 * k + 1] = 255;
            pgm[head + k] = a;
            memcpy(rgb + 3 * k, c, 3), memcpy(rgba + 4 * k, c, 3), rgba[4 * k + 3] = a;
        }
    stbi_image_free(px);
    write_png("occluded.png", w, h, 2, ga);
    write_png("occluded_gray.png", w, h, 1, gray);
    write_png("occluded_full.png", w, h, 2, full);
    write_png("occluded_rgba.png", w, h, 4, rgba);
    write_png("occluded_rgb.png", w, h, 3, rgb);
    write_bytes("occluded_mask.pgm", pgm, (size_t)head + (size_t)(w * h));
}

/* The JSON object in out from the field key on. */
static const char *json_from(const char *key) {
    char pattern[64];
    snprintf(pattern, sizeof pattern, "\"%s\": ", key);
    const char *at = strstr(out, pattern);
    if (at == NULL) fail_msg("no %s in %s", key, out);
    return at;
}

/* For each pair of twins (occluded_twins): register's JSON of twin
 * which[0] (0 with alpha, 1 without) with options opts[0] (%s: the scratch
 * folder), its "mask" masks[0], and of twin which[1] with opts[1] and
 * masks[1], both exit status 0, print the same from field `from` on. */
static void assert_twins_alike(const int which[2], const char *const opts[2],
                               const char *const masks[2], const char *from) {
    static char before[sizeof out];
    for (int k = 0; k < 2; ++k)
        for (int i = 0; i < 2; ++i) {
            char tail[128], mask[64];
            snprintf(tail, sizeof tail, opts[i], scratch);
            assert_int_equal(run("register data/astronaut.png %s/%s %s --json --accept-unreliable",
                                 scratch, occluded_twins[k][which[i]], tail), 0);
            snprintf(mask, sizeof mask, "\"mask\": \"%s\", \"pose\": ", masks[i]);
            if (strstr(out, mask) == NULL) fail_msg("no '%s' in %s", mask, out);
            if (i == 0) strcpy(before, json_from(from));
            else if (strcmp(json_from(from), before) != 0)
                fail_msg("%s %s, then %s %s:\n%s\n%s", occluded_twins[k][which[0]], opts[0],
                         occluded_twins[k][which[1]], tail, before, json_from(from));
        }
}

/* A mask of another size than the template's is bad input naming both
 * sizes, for register and for a batch's pair (which is then bad input on
 * its line, the others run); so is a mask, given or the alpha, that counts
 * no pixel; --mask and --no-mask together, an unreadable mask and the
 * commands that read no template refuse them. */
static void mask_of_another_size_is_refused(void **state) {
    (void)state;
    make_occluded_case();
    static unsigned char zero[32 + OCC_W * OCC_H], clear[2 * OCC_W * OCC_H];
    const int head = snprintf((char *)zero, 32, "P5\n%d %d\n255\n", OCC_W, OCC_H);
    write_bytes("zero.pgm", zero, (size_t)head + OCC_W * OCC_H);
    for (int k = 0; k < OCC_W * OCC_H; ++k) clear[2 * k] = (unsigned char)(k * 7);
    write_png("clear.png", OCC_W, OCC_H, 2, clear);
    char size[512], none[256], alpha[256];
    snprintf(size, sizeof size, "--mask data/coins.png is 256x256 and the template "
             "%s/occluded_gray.png is 144x112: the mask must be the template's size", scratch);
    snprintf(none, sizeof none, "--mask %s/zero.pgm is 0 everywhere: it counts no pixel of the "
             "template", scratch);
    snprintf(alpha, sizeof alpha, "%s/clear.png: its alpha, the template's mask, is 0 "
             "everywhere: it counts no pixel (--no-mask ignores it)", scratch);
    const refusal cases[] = {
        {"register data/astronaut.png %s/occluded_gray.png --mask data/coins.png", "register",
         size},
        {"register data/astronaut.png %s/occluded.png --mask %s/zero.pgm", "register", none},
        {"register data/astronaut.png %s/clear.png", "register", alpha},
        {"register data/astronaut.png %s/occluded.png --mask %s/occluded_mask.pgm --no-mask",
         "register", "--mask and --no-mask: give one (--mask FILE counts its nonzero pixels; "
         "--no-mask counts every pixel)"},
        {"register data/astronaut.png %s/occluded.png --mask %s/missing.pgm", "register",
         "--mask: /"},
        {"register data/astronaut.png data/coins.png --mask", "register", "--mask: missing value"},
        {"register data/astronaut.png data/coins.png --no-mask --no-mask", "register",
         "--no-mask: given more than once (give each option once)"},
        {"batch data/astronaut.png %s/occluded.png --mask %s/missing.pgm", "batch", "--mask: /"},
        {"bench --paper-case data/astronaut.png --mask %s/occluded_mask.pgm", "bench",
         "--mask applies to register and batch only (see evoreg bench --help)"},
        {"synth data/camera.png --crop 0,0,10,10 --upscale 2 -o %s/t.png --no-mask", "synth",
         "--no-mask applies to register and batch only (see evoreg synth --help)"},
    };
    /* The unreadable mask's line names it (its path is the scratch folder's). */
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        if (strcmp(cases[k].message, "--mask: /") != 0) {
            assert_refusals(&cases[k], 1);
            continue;
        }
        assert_int_equal(run(cases[k].args, scratch, scratch), 2);
        assert_string_equal(out, "");
        assert_error_line(cases[k].command, "/missing.pgm: cannot read image: No such file");
    }
    assert_no_file_like("t.png");
    /* With --no-mask the clear alpha is no mask: the template runs. */
    assert_int_equal(run("register data/astronaut.png %s/clear.png --no-mask --accept-unreliable",
                         scratch), 0);

    /* batch: the pair whose template is not the mask's size is bad input on its line. */
    assert_int_equal(run("batch data/astronaut.png %s/occluded_gray.png data/coins.png --mask "
                         "%s/occluded_mask.pgm", scratch, scratch), 2);
    char want[512];
    snprintf(want, sizeof want, "\ndata/astronaut.png data/coins.png: bad input: --mask "
             "%s/occluded_mask.pgm is 144x112 and the template data/coins.png is 256x256: the mask "
             "must be the template's size\n", scratch);
    assert_non_null(strstr(out, want));
    assert_non_null(strstr(out, ", mask file): "));
    assert_non_null(strstr(out, "2 pairs: 1 matched, 0 no match, 1 bad input\n"));
}

/* A PNG template's alpha is its mask: the run is, field for field, the
 * run of its gray with that alpha written as a gray file and given as
 * --mask, for a gray+alpha PNG and for RGBA (its gray stb_image's, as
 * without alpha); what ran says which mask, in text, JSON and batch. */
static void alpha_masks_as_the_same_gray_file_does(void **state) {
    (void)state;
    make_occluded_case();
    const int which[2] = {0, 1};
    const char *const opts[2] = {"", "--mask %s/occluded_mask.pgm"};
    const char *const masks[2] = {"alpha", "file"};
    assert_twins_alike(which, opts, masks, "pose");
    assert_non_null(strstr(out, "\"preprocess_factor\": null, \"mask\": \"file\", \"pose\": "));
    assert_int_equal(run("register data/astronaut.png %s/occluded.png", scratch), 0);
    assert_non_null(strstr(out, "\nauto (pyramid, objective zncc, mask alpha): "));
    assert_int_equal(run("register data/astronaut.png %s/occluded_gray.png --mask "
                         "%s/occluded_mask.pgm", scratch, scratch), 0);
    assert_non_null(strstr(out, "\nauto (pyramid, objective zncc, mask file): "));
    assert_int_equal(run("batch data/astronaut.png %s/occluded.png %s/occluded_gray.png", scratch,
                         scratch), 1);
    assert_non_null(strstr(out, "occluded.png: x=60 y=40 s=0.625 footprint 90x70 "));
    assert_non_null(strstr(out, "; auto (pyramid, objective zncc, mask alpha): "));
    assert_non_null(strstr(out, "; auto (pyramid, objective zncc): "));
}

/* --no-mask is the template without its alpha, byte for byte but its name;
 * so is a template without alpha, "mask": "none". An alpha 255 everywhere
 * is passed as the mask, which the library runs, and sizes, as none: the
 * same pose, verdict, work and workspace as the gray file's (an opaque PNG
 * keeps the limits a gray one takes). */
static void no_mask_is_the_template_without_alpha(void **state) {
    (void)state;
    make_occluded_case();
    const int which[2] = {1, 0};
    const char *const opts[2] = {"", "--no-mask"}, *const masks[2] = {"none", "none"};
    assert_twins_alike(which, opts, masks, "method");
    assert_int_equal(run("register data/astronaut.png %s/occluded_full.png --json "
                         "--accept-unreliable", scratch), 0);
    assert_non_null(strstr(out, "\"mask\": \"alpha\", \"pose\": "));
    const size_t work = (size_t)(json_from("workspace_bytes") - json_from("pose"));
    static char full[sizeof out];
    strcpy(full, json_from("pose"));
    const double bytes = json_number(out, "workspace_bytes");
    assert_int_equal(run("register data/astronaut.png %s/occluded_gray.png --json "
                         "--accept-unreliable", scratch), 0);
    assert_int_equal((size_t)(json_from("workspace_bytes") - json_from("pose")), work);
    assert_memory_equal(json_from("pose"), full, work);
    assert_string_equal(json_from("workspace_limit"), strstr(full, "\"workspace_limit\": "));
    assert_true(bytes == json_number(out, "workspace_bytes"));
    assert_int_equal(run("register data/astronaut.png %s/occluded_full.png --json "
                         "--accept-unreliable --workspace-limit %.0f", scratch, bytes * 3 / 4), 0);
}

/* The occluded template (30% of it a checkerboard the scene does not
 * have): with its mask, the alpha or the gray file, it is found at its
 * crop's pose, reliable. Without, the checkerboard's mismatch makes the
 * crop's pose no minimum: the run lands elsewhere, at an error below the
 * error at the crop's pose (the exhaustive's there), and is no reliable
 * match. */
static void mask_finds_an_occluded_template(void **state) {
    (void)state;
    make_occluded_case();
    const char *masked[] = {"%s/occluded.png", "%s/occluded_gray.png --mask %s/occluded_mask.pgm"};
    for (int k = 0; k < 2; ++k) {
        char args[256];
        snprintf(args, sizeof args, "register data/astronaut.png %s --json", masked[k]);
        assert_int_equal(run(args, scratch, scratch), 0);
        const evoreg_pose found = {(int32_t)json_number(out, "x"), (int32_t)json_number(out, "y"),
                                   (float)json_number(out, "s")};
        float d;
        assert_ok(evoreg_distance(OCC_W, OCC_H, found, occluded_truth, &d));
        if (!(d < 1)) fail_msg("masked (%s): found (%d, %d, %.4f), d = %.2f", masked[k], found.x,
                               found.y, (double)found.s, (double)d);
        assert_non_null(strstr(out, "\"reliable\": true"));
    }
    assert_int_equal(run("register data/astronaut.png %s/occluded_gray.png --method exhaustive "
                         "--bounds 60,40,60,40 --scale-min 0.625 --scale-max 0.625 --json "
                         "--accept-unreliable", scratch), 0);
    assert_non_null(strstr(out, "\"footprint\": {\"width\": 90, \"height\": 70}"));
    const double at_truth = json_number(out, "error");
    assert_int_equal(run("register data/astronaut.png %s/occluded_gray.png --json", scratch), 1);
    assert_non_null(strstr(out, "\"mask\": \"none\", "));
    assert_non_null(strstr(out, "\"reliable\": false"));
    assert_one_line("no reliable match (score ");
    const evoreg_pose found = {(int32_t)json_number(out, "x"), (int32_t)json_number(out, "y"),
                               (float)json_number(out, "s")};
    float d;
    assert_ok(evoreg_distance(OCC_W, OCC_H, found, occluded_truth, &d));
    if (!(d >= 1) || !(json_number(out, "error") < at_truth))
        fail_msg("no mask: found (%d, %d, %.4f), error %g, d = %.1f; at the crop's pose %g",
                 found.x, found.y, (double)found.s, json_number(out, "error"), (double)d, at_truth);
}

/* ---- rotation (issue 20) ------------------------------------------------- */

/* The first line of out, into line. */
static void first_line(char *line, size_t size) {
    const size_t n = strcspn(out, "\n");
    assert_true(n < size);
    memcpy(line, out, n);
    line[n] = '\0';
}

/* That text starts with prefix. */
static void assert_starts(const char *text, const char *prefix) {
    if (strncmp(text, prefix, strlen(prefix)) != 0)
        fail_msg("'%.300s' does not start with '%s'", text, prefix);
}

/* Without --angles, and with --angles 0,0 (the default), every output is
 * what it was before rotation but for JSON's new fields: "angles" [0, 0]
 * after "timeout", and the pose's "angle" 0, "centre" [x, y] (the point it
 * turns about) and "size" [width, height] after s, the top level's fields
 * as they were; each match's pose likewise. With --angles the text's pose
 * gives angle= after s, the line of what ran the range, batch's line the
 * angle and the centre, JSON the range. */
static void angles_in_every_output(void **state) {
    (void)state;
    static char text[sizeof out], json[sizeof out], line[1024];
    assert_int_equal(run("synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %s/paper.png", scratch), 0);
    assert_int_equal(run("register data/astronaut.png %s/paper.png", scratch), 0);
    strcpy(text, out);
    first_line(line, sizeof line);
    assert_starts(line, "x=109 y=117 s=0.5 footprint 85x69 centre (151.5, 151.5) error ");
    assert_null(strstr(out, "angle"));
    assert_non_null(strstr(out, "\nauto (pyramid, objective zncc): "));
    assert_int_equal(run("register data/astronaut.png %s/paper.png --angles 0,0", scratch), 0);
    assert_string_equal(out, text);
    assert_int_equal(run("register data/astronaut.png %s/paper.png --json", scratch), 0);
    strcpy(json, out);
    assert_non_null(strstr(out, "\"timeout\": null, \"angles\": [0, 0], \"restarts\": "));
    assert_non_null(strstr(out, "\"mask\": \"none\", \"pose\": {\"x\": 109, "
                                "\"y\": 117, \"s\": 0.5, \"angle\": 0, \"centre\": [151.5, 151.5], "
                                "\"size\": [85, 69]}, \"footprint\": {\"width\": 85, \"height\": 69}, "
                                "\"centre\": {\"x\": 151.5, \"y\": 151.5}, \"effective_scale\": "
                                "{\"x\": 0.5, \"y\": 0.5}, \"error\": "));
    assert_int_equal(run("register data/astronaut.png %s/paper.png --json --angles 0,0", scratch), 0);
    assert_string_equal(out, json);
    /* No pose: null, as before; the range all the same. */
    assert_int_equal(run("register data/astronaut.png %s/paper.png --pixel-budget 1000 --json", scratch), 1);
    assert_non_null(strstr(out, "\"mask\": \"none\", \"pose\": null, \"footprint\": null, "));
    assert_non_null(strstr(out, "\"angles\": [0, 0], "));
    /* Every match's pose. */
    assert_int_equal(run("register data/astronaut.png %s/paper.png --matches 2 --json "
                         "--accept-unreliable", scratch), 0);
    assert_non_null(strstr(out, "\"matches\": [{\"pose\": {\"x\": 109, \"y\": 117, \"s\": 0.5, "
                                "\"angle\": 0, \"centre\": [151.5, 151.5], \"size\": [85, 69]}, "
                                "\"footprint\": {\"width\": 85, \"height\": 69}, \"error\": "));
    assert_int_equal(run("register data/astronaut.png %s/paper.png --matches 2 --accept-unreliable",
                         scratch), 0);
    assert_non_null(strstr(out, "\nmatch 1: x=109 y=117 s=0.5 footprint 85x69 centre (151.5, 151.5) "
                                "error "));
    assert_null(strstr(out, "angle"));
    assert_int_equal(run("batch data/astronaut.png %s/paper.png", scratch), 0);
    snprintf(line, sizeof line, "data/astronaut.png %s/paper.png: x=109 y=117 s=0.5 footprint 85x69 "
             "error ", scratch);
    assert_starts(out, line);
    assert_null(strstr(out, "angle"));

    /* Asked to turn: the angle said (the untuned case's, about 0). */
    assert_int_equal(run("register data/astronaut.png %s/paper.png --angles -5,5", scratch), 0);
    first_line(line, sizeof line);
    assert_starts(line, "x=109 y=117 s=0.5 angle=");
    assert_true(fabs(number_after(line, " angle=")) < 1);
    assert_non_null(strstr(line, " footprint 85x69 centre (151.5, 151.5) error "));
    assert_non_null(strstr(out, "\nauto (pyramid, objective zncc, angles -5,5): "));
    assert_int_equal(run("register data/astronaut.png %s/paper.png --angles -5,5 --json", scratch), 0);
    assert_non_null(strstr(out, "\"angles\": [-5, 5], "));
    assert_non_null(strstr(out, "\"pose\": {\"x\": 109, \"y\": 117, "));
    assert_true(fabs(json_number(out, "angle")) < 1);
    assert_int_equal(run("batch data/astronaut.png %s/paper.png --angles -5,5", scratch), 0);
    snprintf(line, sizeof line, "data/astronaut.png %s/paper.png: x=109 y=117 s=0.5 angle=", scratch);
    assert_starts(out, line);
    assert_non_null(strstr(out, " footprint 85x69 centre (151.5, 151.5) error "));
    assert_non_null(strstr(out, "; auto (pyramid, objective zncc, angles -5,5): "));
}

/* synth --angle DEG writes the truth's angle: the text's truth line after
 * s, and instead of bench's --truth, register's --angles (bench takes no
 * turned case); JSON's truth.angle, 0 without --angle; --angle 0 the same
 * template as none. */
static void synth_angle_is_the_truth(void **state) {
    (void)state;
    assert_int_equal(run("synth data/astronaut.png --crop 100,100,60,50 --upscale 1.5 --angle 30 "
                         "-o %s/turned.png", scratch), 0);
    char want[512];
    snprintf(want, sizeof want, "%s/turned.png: 90x75 template; truth x=100 y=100 s=0.666666687 "
             "angle=30 footprint 60x50 centre (130.0, 125.0)\nregister with: --angles 20,40 (10 degrees "
             "either way of 30; -180,180 for any turn; bench takes no turned case)\n", scratch);
    assert_string_equal(out, want);
    assert_int_equal(run("synth data/astronaut.png --crop 100,100,60,50 --upscale 1.5 --angle -12.5 "
                         "-o %s/turned.png --json", scratch), 0);
    assert_non_null(strstr(out, "\"truth\": {\"x\": 100, \"y\": 100, \"s\": 0.666666687, "
                                "\"angle\": -12.5}, \"footprint\": {\"width\": 60, \"height\": 50}, "
                                "\"centre\": {\"x\": 130.0, \"y\": 125.0}, "));
    assert_int_equal(run("synth data/astronaut.png --crop 100,100,60,50 --upscale 1.5 -o %s/flat.png "
                         "--json", scratch), 0);
    assert_non_null(strstr(out, "\"truth\": {\"x\": 100, \"y\": 100, \"s\": 0.666666687, "
                                "\"angle\": 0}, "));
    assert_int_equal(run("synth data/astronaut.png --crop 100,100,60,50 --upscale 1.5 -o %s/flat.png",
                         scratch), 0);
    assert_null(strstr(out, "angle"));
    assert_non_null(strstr(out, "\nbench with: --truth 100,100,0.666666687\n"));
    assert_int_equal(run("synth data/astronaut.png --crop 100,100,60,50 --upscale 1.5 --angle 0 "
                         "-o %s/zero.png", scratch), 0);
    assert_non_null(strstr(out, " s=0.666666687 angle=0 footprint 60x50 "));
    int w0, h0, w1, h1, w2, h2;
    unsigned char *flat = load_image("flat.png", 1, &w0, &h0), *zero = load_image("zero.png", 1, &w1, &h1);
    unsigned char *turned = load_image("turned.png", 1, &w2, &h2);
    assert_int_equal(w0, w1);
    assert_int_equal(h0, h1);
    assert_memory_equal(flat, zero, (size_t)w0 * (size_t)h0);
    assert_int_equal(w2, w0);
    assert_int_equal(h2, h0);
    assert_memory_not_equal(flat, turned, (size_t)w0 * (size_t)h0);
    stbi_image_free(flat);
    stbi_image_free(zero);
    stbi_image_free(turned);
}

/* The two numbers of the array after "key": [ in json. */
static void json_pair(const char *json, const char *key, double *a, double *b) {
    char pattern[64];
    snprintf(pattern, sizeof pattern, "\"%s\": [", key);
    const char *at = strstr(json, pattern);
    if (at == NULL) fail_msg("no %s [...] in %s", key, json);
    char *end;
    *a = strtod(at + strlen(pattern), &end);
    if (strncmp(end, ", ", 2) != 0) fail_msg("%s: not two numbers in %s", key, at);
    *b = strtod(end + 2, NULL);
}

/* Turned cases (synth --angle) of both images, the paper's region among
 * them, at angles of every quadrant: register --angles -180,180 finds each
 * within 1 (evoreg_distance() of x, y, s) and 1 degree, reliable, its
 * pose's centre (x + fw/2, y + fh/2) and size the footprint's; batch finds
 * it alike. The overlay outlines the first turned: red at its four turned
 * corners (centre + R(angle) (+-fw/2, +-fh/2)), none at the unturned
 * footprint's corner; --matches gives it alone (the library's
 * evoreg_register_all() with a turn). */
static void turned_cases_are_found(void **state) {
    (void)state;
    static const struct {
        const char *image;
        int x, y, w, h;
        double upscale, angle;
    } cases[] = {
        {"astronaut", 109, 117, 85, 69, 2.0, 30},  {"camera", 60, 40, 90, 70, 1.6, -45},
        {"camera", 80, 80, 80, 80, 1.25, 150},     {"astronaut", 60, 60, 100, 90, 1.0, 90},
        {"camera", 60, 40, 90, 70, 1.6, -120},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        assert_int_equal(run("synth data/%s.png --crop %d,%d,%d,%d --upscale %g --angle %g -o "
                             "%s/turned.png --json", cases[k].image, cases[k].x, cases[k].y,
                             cases[k].w, cases[k].h, cases[k].upscale, cases[k].angle, scratch), 0);
        const int tw = (int)json_number(out, "width"), th = (int)json_number(out, "height");
        const evoreg_pose truth = {(int32_t)json_number(out, "x"), (int32_t)json_number(out, "y"),
                                   (float)json_number(out, "s")};
        assert_true(json_number(out, "angle") == cases[k].angle);
        assert_int_equal(run("register data/%s.png %s/turned.png --angles -180,180 --json",
                             cases[k].image, scratch), 0);
        const evoreg_pose found = {(int32_t)json_number(out, "x"), (int32_t)json_number(out, "y"),
                                   (float)json_number(out, "s")};
        const double angle = json_number(out, "angle");
        float d;
        assert_ok(evoreg_distance(tw, th, found, truth, &d));
        const double off = fabs(remainder(angle - cases[k].angle, 360));
        if (!(d < 1.0f) || !(off < 1))
            fail_msg("%s %d,%d,%d,%d x %g turned %g: found (%d, %d, %.4f) angle %.3f: d = %.2f, "
                     "%.2f degrees off", cases[k].image, cases[k].x, cases[k].y, cases[k].w,
                     cases[k].h, cases[k].upscale, cases[k].angle, found.x, found.y,
                     (double)found.s, angle, (double)d, off);
        double cx, cy, fw, fh;
        json_pair(out, "centre", &cx, &cy);
        json_pair(out, "size", &fw, &fh);
        assert_true(fw == json_number(out, "width") && fh == json_number(out, "height"));
        assert_true(cx == found.x + fw / 2 && cy == found.y + fh / 2);
        assert_non_null(strstr(out, "\"reliable\": true"));
        assert_non_null(strstr(out, "\"angles\": [-180, 180], "));
        if (k > 0) continue;

        assert_int_equal(run("batch data/%s.png %s/turned.png --angles -180,180", cases[k].image,
                             scratch), 0);
        char want[256];
        snprintf(want, sizeof want, ": x=%d y=%d s=%.6g angle=%.6g footprint %.0fx%.0f centre "
                 "(%.1f, %.1f) error ", found.x, found.y, (double)found.s, angle, fw, fh, cx, cy);
        assert_non_null(strstr(out, want));
        assert_int_equal(run("register data/%s.png %s/turned.png --angles -180,180 --matches 3 "
                             "--overlay %s/turned-overlay.png", cases[k].image, scratch, scratch), 0);
        assert_non_null(strstr(out, "\nmatches: 1 of 3 asked "));
        int w, h;
        unsigned char *px = load_image("turned-overlay.png", 3, &w, &h);
        const double a = angle * acos(-1.0) / 180, c = cos(a), s = sin(a);
        for (int corner = 0; corner < 4; ++corner) {
            const double u = (corner == 1 || corner == 2 ? 0.5 : -0.5) * fw;
            const double v = (corner >= 2 ? 0.5 : -0.5) * fh;
            const int x = (int)floor(cx + c * u - s * v), y = (int)floor(cy + s * u + c * v);
            if (!has_colour(px, w, x - 1, y - 1, x + 2, y + 2, 0xff0000))
                fail_msg("no red at the turned corner %d, (%d, %d)", corner, x, y);
        }
        assert_false(has_colour(px, w, found.x - 2, found.y - 2, found.x + 2, found.y + 2, 0xff0000));
        stbi_image_free(px);
    }
}

/* What the library does not turn yet is refused before any work, naming
 * --angles (or --preprocess grid, the one option that, left out, lets the
 * run turn) and the way out; batch reports it as each pair's bad input. */
static void only_the_grid_refuses_angles(void **state) {
    (void)state;
    static const refusal cases[] = {
        {"register data/camera.png data/coins.png --method simplex --preprocess grid --angles 0,5",
         "register", "--preprocess grid: the library does not turn the footprint with the "
         "simplex's coarse grid; give --preprocess pyramid or none, or no --angles"},
    };
    assert_refusals(cases, sizeof cases / sizeof cases[0]);
    /* The methods that turn run, the exhaustive and --certify among them
     * (here stopped by the budget before their walk). */
    assert_int_equal(run("register data/camera.png data/coins.png --method swarm --preprocess none "
                         "--angles -10,10 --accept-unreliable --budget 100"), 0);
    assert_non_null(strstr(out, "swarm (none, objective zncc, angles -10,10): "));
    assert_int_equal(run("register data/camera.png data/coins.png --method exhaustive --angles -10,10 "
                         "--accept-unreliable --budget 1"), 0);
    assert_non_null(strstr(out, "exhaustive (none, objective zncc, angles -10,10): "));
    assert_int_equal(run("register data/camera.png data/coins.png --certify --angles -10,10 "
                         "--accept-unreliable --budget 1"), 0);
    assert_non_null(strstr(out, "proof: not finished within the budget"));
}

int main(int argc, char **argv) {
    (void)argc;
    if (tool_run_setup(argv[0], "/tmp/evoreg-cli-XXXXXX") != 0) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(help_matches_manual_and_readme),
        cmocka_unit_test(help_states_the_library_defaults),
        cmocka_unit_test(version_is_the_headers),
        cmocka_unit_test(bad_input_is_one_line_and_status_2),
        cmocka_unit_test(failures_leave_no_files),
        cmocka_unit_test(synth_register_round_trip),
        cmocka_unit_test(register_overlay_json_and_no_match),
        cmocka_unit_test(register_exit_status_is_the_verdict),
        cmocka_unit_test(register_output_tells_all_the_work),
        cmocka_unit_test(register_workspace_limit_changes_only_the_memory),
        cmocka_unit_test(register_output_is_deterministic),
        cmocka_unit_test(register_timeout_stops_the_run),
        cmocka_unit_test(config_errors_name_what_was_given),
        cmocka_unit_test(synth_is_deterministic),
        cmocka_unit_test(bench_writes_csv_svg_png),
        cmocka_unit_test(bench_runs_each_configuration_once),
        cmocka_unit_test(bench_paper_case_is_the_papers),
        cmocka_unit_test(bench_on_files_matches_paper_case),
        cmocka_unit_test(bench_workspace_limit_gives_the_same_runs),
        cmocka_unit_test(bench_progress_bar_on_a_terminal),
        cmocka_unit_test(demo_default_scene_and_where_it_looked),
        cmocka_unit_test(options_that_do_not_apply_are_refused),
        cmocka_unit_test(output_names_match_their_format),
        cmocka_unit_test(swapped_scene_and_template_are_named),
        cmocka_unit_test(version_after_any_command),
        cmocka_unit_test(register_progress_on_a_terminal),
        cmocka_unit_test(batch_is_register_for_each_pair),
        cmocka_unit_test(batch_pairs_file),
        cmocka_unit_test(budgets_hold_on_a_600x400_photo),
        cmocka_unit_test(seed_matters_exactly_where_the_tool_takes_it),
        cmocka_unit_test(repeated_options_are_refused),
        cmocka_unit_test(inputs_that_explain_a_poor_match_are_noted),
        cmocka_unit_test(overlay_tells_reliable_from_unreliable),
        cmocka_unit_test(objective_is_chosen_and_reported),
        cmocka_unit_test(zncc_finds_a_template_of_another_contrast),
        cmocka_unit_test(matches_lists_every_copy),
        cmocka_unit_test(mask_of_another_size_is_refused),
        cmocka_unit_test(alpha_masks_as_the_same_gray_file_does),
        cmocka_unit_test(no_mask_is_the_template_without_alpha),
        cmocka_unit_test(mask_finds_an_occluded_template),
        cmocka_unit_test(angles_in_every_output),
        cmocka_unit_test(synth_angle_is_the_truth),
        cmocka_unit_test(turned_cases_are_found),
        cmocka_unit_test(only_the_grid_refuses_angles),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    tool_run_cleanup();
    return failed;
}
