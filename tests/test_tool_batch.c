/* evoreg batch on every core (issue 21): the built tool run as a user runs
 * it. -j N workers print the bytes -j 1 prints (the time fields aside), in
 * the input's order whatever order the pairs finish in; the pairs file as
 * blank-separated pairs, CSV or JSON lines, chosen by its name or its
 * content, a pair's own options parsed by register's own parser and the
 * same runs as those options on the command line; a bad line refused with
 * FILE:LINE before any pair runs, a pair's mask that cannot be read its
 * bad input; the progress bar on a terminal only; the summary's throughput
 * under --timing; and an RLE BMP (ImageMagick's default for gray) refused
 * with the way to convert it. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "tool_test.h"

/* The scratch folder's file `name`, with text. */
static void write_file(const char *name, const char *text) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", scratch, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fputs(text, f) >= 0, 1);
    fclose(f);
}

/* The scratch folder's file `name` with text, "%S" the scratch folder. */
static void write_pairs(const char *name, const char *text) {
    static char expanded[1 << 14];
    tool_expand(text, expanded, sizeof expanded);
    write_file(name, expanded);
}

/* Fails unless stderr is the one line "evoreg batch: --pairs: %S/FILE:" +
 * rest, nothing went to stdout and the status was 2. */
static void assert_bad_line(int status, const char *file, const char *rest) {
    char want[1024];
    snprintf(want, sizeof want, "evoreg batch: --pairs: %s/%s:%s\n", scratch, file, rest);
    if (status != 2 || strcmp(tool_err, want) != 0 || tool_out[0] != '\0')
        fail_msg("status %d, stderr '%s', stdout '%.80s'; want 2 and '%s'", status, tool_err,
                 tool_out, want);
}

/* Line k (from 0) of text, without its newline (a static buffer). */
static const char *line_of(const char *text, int k) {
    static char line[4096];
    for (int at = k; at > 0 && text != NULL; --at) {
        text = strchr(text, '\n');
        if (text != NULL) ++text;
    }
    if (text == NULL) fail_msg("no line %d", k);
    const size_t n = strcspn(text, "\n");
    assert_true(n < sizeof line);
    memcpy(line, text, n);
    line[n] = '\0';
    return line;
}

/* Fails unless stdout's line k is, starts with or holds want ("%S" the
 * scratch folder). */
typedef enum { LINE_IS, LINE_STARTS, LINE_HAS } line_test;
static void assert_line(int k, line_test how, const char *want) {
    char expanded[1024];
    tool_expand(want, expanded, sizeof expanded);
    const char *line = line_of(tool_out, k);
    const int ok = how == LINE_IS       ? strcmp(line, expanded) == 0
                   : how == LINE_STARTS ? strncmp(line, expanded, strlen(expanded)) == 0
                                        : strstr(line, expanded) != NULL;
    if (!ok)
        fail_msg("line %d '%s': want %s '%s'", k, line,
                 how == LINE_IS       ? "it"
                 : how == LINE_STARTS ? "its start"
                                      : "in it",
                 expanded);
}

/* text with its time fields cut out: the digits before " ms" and before
 * " pairs/s", and the values of JSON's "seconds" and "pairs_per_second". */
static void strip_times(char *text) {
    char *w = text;
    for (const char *r = text; *r != '\0';) {
        size_t n = strspn(r, "0123456789.");
        if (n > 0 && (strncmp(r + n, " ms", 3) == 0 || strncmp(r + n, " pairs/s", 8) == 0)) {
            *w++ = 'T';
            r += n;
            continue;
        }
        const char *keys[] = {"\"seconds\": ", "\"pairs_per_second\": "};
        int skipped = 0;
        for (int k = 0; k < 2 && !skipped; ++k) {
            const size_t len = strlen(keys[k]);
            if (strncmp(r, keys[k], len) != 0) continue;
            memmove(w, r, len);
            w += len, r += len;
            r += strspn(r, "0123456789.e+-");
            *w++ = 'T';
            skipped = 1;
        }
        if (!skipped) *w++ = *r++;
    }
    *w = '\0';
}

/* ---- the cases' files ---------------------------------------------------- */

/* Templates cut from the test images by synth, and a noise template no
 * scene holds: made once, for every case. */
static int make_templates(void **state) {
    (void)state;
    const char *synth[] = {
        "synth data/camera.png --crop 60,40,90,70 --upscale 1.6 -o %S/c1.png",
        "synth data/camera.png --crop 10,20,40,30 --upscale 1.3 -o %S/c2.png",
        "synth data/camera.png --crop 150,100,80,90 --upscale 0.8 -o %S/c3.png",
        "synth data/astronaut.png --crop 109,117,85,69 --upscale 2 -o %S/paper.png",
        "synth data/coins.png --crop 100,80,60,60 --upscale 1.5 --blur 1 -o %S/coin.png",
    };
    for (size_t k = 0; k < sizeof synth / sizeof synth[0]; ++k)
        if (tool_run(NULL, "%s", synth[k]) != 0)
            return fprintf(stderr, "%s: %s", synth[k], tool_err), -1;
    /* 64x64 noise (a binary PGM): no reliable match anywhere. */
    char pgm[32 + 64 * 64];
    const int head = snprintf(pgm, 32, "P5\n64 64\n255\n");
    uint64_t s = 11;
    for (int k = 0; k < 64 * 64; ++k) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        pgm[head + k] = (char)(s >> 56);
    }
    char path[256];
    snprintf(path, sizeof path, "%s/noise.pgm", scratch);
    FILE *f = fopen(path, "wb");
    if (f == NULL || fwrite(pgm, 1, (size_t)head + 64 * 64, f) != (size_t)head + 64 * 64) return -1;
    fclose(f);
    /* A mask of c1.png's size (144x112) that counts its left half. */
    static char mask[32 + 144 * 112];
    const int mhead = snprintf(mask, 32, "P5\n144 112\n255\n");
    for (int y = 0; y < 112; ++y)
        for (int x = 0; x < 144; ++x) mask[mhead + y * 144 + x] = (char)(x < 72 ? 255 : 0);
    snprintf(path, sizeof path, "%s/half.pgm", scratch);
    f = fopen(path, "wb");
    if (f == NULL || fwrite(mask, 1, (size_t)mhead + 144 * 112, f) != (size_t)mhead + 144 * 112)
        return -1;
    fclose(f);
    return 0;
}

/* Ten pairs, as CSV: a slow first pair (so that -j 2 finishes later ones
 * first), pairs of several scenes and sizes in turn, per-pair options, two
 * pairs that are no match (noise; a small crop the simplex's grid misses)
 * and one whose template cannot be read. */
static const char ten_pairs_csv[] =
    "scene,template\n"
    "data/astronaut.png,%S/paper.png,method=annealing,budget=40000\n"
    "data/camera.png,%S/c1.png\n"
    "data/camera.png,%S/c2.png,method=simplex,preprocess=grid\n"
    "data/camera.png,%S/missing.png\n"
    "data/coins.png,%S/coin.png,objective=ssd\n"
    "data/camera.png,%S/c3.png,\"bounds=100,60,256,256\"\n"
    "data/astronaut.png,%S/noise.pgm\n"
    "data/camera.png,%S/c1.png,mask=%S/half.pgm\n"
    "data/astronaut.png,%S/paper.png,method=swarm,seed=7,swarm-size=20\n"
    "data/camera.png,%S/c1.png,\"angles=-5,5\"\n";

/* ---- -j ------------------------------------------------------------------ */

/* -j 2 and -j 3 print what -j 1 prints, byte for byte (text and JSON);
 * with --timing, all but the time fields; the default -j (the cores) too. */
static void workers_print_what_one_prints(void **state) {
    (void)state;
    write_pairs("ten.csv", ten_pairs_csv);
    static char one[sizeof tool_out], other[sizeof tool_out];
    const char *forms[] = {"", " --json", " --accept-unreliable",
                           " --mask %S/half.pgm --budget 300"};
    for (size_t f = 0; f < sizeof forms / sizeof forms[0]; ++f) {
        char args[256];
        snprintf(args, sizeof args, "batch --pairs %%S/ten.csv%s", forms[f]);
        char one_err[sizeof tool_err];
        const int status = tool_run(NULL, "%s -j 1", args);
        strcpy(one, tool_out);
        strcpy(one_err, tool_err);
        assert_true(strlen(one) > 500);
        const char *jobs[] = {"-j 2", "-j 3", ""};
        for (size_t j = 0; j < 3; ++j) {
            assert_int_equal(tool_run(NULL, "%s %s", args, jobs[j]), status);
            if (strcmp(tool_out, one) != 0)
                fail_msg("%s %s:\n%s\nwant (-j 1):\n%s", args, jobs[j], tool_out, one);
            assert_string_equal(tool_err, one_err);
        }
        /* --timing: the same but for the time fields. */
        assert_int_equal(tool_run(NULL, "%s --timing -j 1", args), status);
        strcpy(one, tool_out);
        strip_times(one);
        assert_int_equal(tool_run(NULL, "%s --timing -j 2", args), status);
        strcpy(other, tool_out);
        strip_times(other);
        /* The summary names the threads: 1 then 2. */
        char *a = strstr(one, "1 thread"), *b = strstr(other, "2 threads");
        if (f == 1) a = strstr(one, "\"threads\": 1"), b = strstr(other, "\"threads\": 2");
        assert_non_null(a);
        assert_non_null(b);
        *a = *b = '\0';
        assert_string_equal(other, one);
    }
    /* The pairs are in input order and the run is the expected one. */
    tool_run(NULL, "batch --pairs %%S/ten.csv -j 2");
    assert_line(0, LINE_STARTS, "data/astronaut.png %S/paper.png: x=109 y=117 s=0.5 ");
    assert_line(0, LINE_HAS, "; annealing (pyramid, objective zncc): ");
    assert_line(3, LINE_IS,
                "data/camera.png %S/missing.png: bad input: %S/missing.png: cannot read "
                "image: No such file or directory");
    assert_line(6, LINE_HAS, "; no reliable match");
    assert_line(10, LINE_IS, "10 pairs: 7 matched, 2 no match, 1 bad input");
}

/* -j's value: a whole number 1..256, given once; a batch command's. */
static void j_takes_a_count_of_threads(void **state) {
    (void)state;
    const struct {
        const char *args, *message;
    } bad[] = {
        {"batch data/camera.png %S/c1.png -j 0",
         "evoreg batch: -j: '0' is not a whole number in 1..256\n"},
        {"batch data/camera.png %S/c1.png -j 257",
         "evoreg batch: -j: '257' is not a whole number in 1..256\n"},
        {"batch data/camera.png %S/c1.png -j two",
         "evoreg batch: -j: 'two' is not a whole number in 1..256\n"},
        {"batch data/camera.png %S/c1.png -j", "evoreg batch: -j: missing value\n"},
        {"batch data/camera.png %S/c1.png -j 1 -j 2",
         "evoreg batch: -j: given more than once (give each option once)\n"},
        {"register data/camera.png %S/c1.png -j 2",
         "evoreg register: -j applies to batch only (see evoreg register --help)\n"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        const int status = tool_run(NULL, "%s", bad[k].args);
        if (status != 2 || strcmp(tool_err, bad[k].message) != 0 || tool_out[0] != '\0')
            fail_msg("%s: status %d, stderr '%s'; want 2 and '%s'", bad[k].args, status, tool_err,
                     bad[k].message);
    }
    /* More threads than pairs: as many as there are pairs. */
    assert_int_equal(tool_run(NULL, "batch data/camera.png %%S/c1.png -j 8 --timing"), 0);
    assert_non_null(strstr(tool_out, "\n1 pair: 1 matched, 0 no match, 0 bad input; "));
    assert_non_null(strstr(tool_out, " pairs/s on 1 thread\n"));
    assert_int_equal(
        tool_run(NULL, "batch data/camera.png %%S/c1.png %%S/c2.png -j 8 --json --timing"), 0);
    assert_non_null(strstr(tool_out, "\"threads\": 2}\n"));
}

/* ---- the pairs file's formats -------------------------------------------- */

/* A pair's line from a pairs file is the line of its options on the
 * command line: CSV's NAME=VALUE and JSON's "NAME": VALUE are register's
 * options, parsed by its parser, added to the command line's (here
 * --budget 400) and taking the place of one it gives too. */
static void pair_options_are_register_options(void **state) {
    (void)state;
    const struct {
        const char *csv, *json, *args;
    } cases[] = {
        {"data/camera.png,%S/c1.png",
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\"}",
         "data/camera.png %S/c1.png --budget 400"},
        {" data/camera.png , %S/c2.png , method=simplex , budget=300 ",
         "{\"scene\":\"data/camera.png\",\"template\":\"%S/"
         "c2.png\",\"method\":\"simplex\",\"budget\":300}",
         "data/camera.png %S/c2.png --method simplex --budget 300"},
        {"\"data/camera.png\",\"%S/c3.png\",\"bounds=100,60,256,256\",--scale-min=0.5",
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c3.png\", \"bounds\": [100, 60, 256, "
         "256], "
         "\"scale_min\": 0.5}",
         "data/camera.png %S/c3.png --bounds 100,60,256,256 --scale-min 0.5 --budget 400"},
        {"data/astronaut.png,%S/noise.pgm,accept-unreliable,method=genetic,seed=5",
         "{\"template\": \"%S/noise.pgm\", \"scene\": \"data/astronaut.png\", "
         "\"accept_unreliable\": true, "
         "\"method\": \"genetic\", \"seed\": 5, \"certify\": false}",
         "data/astronaut.png %S/noise.pgm --accept-unreliable --method genetic --seed 5 --budget "
         "400"},
        {"data/camera.png,%S/c1.png,\"angles=-5,5\",mask=%S/half.pgm,timeout=100",
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\", \"angles\": [-5, 5], "
         "\"mask\": \"%S/half.pgm\", \"timeout\": 100}",
         "data/camera.png %S/c1.png --angles -5,5 --mask %S/half.pgm --timeout 100 --budget 400"},
        {"data/astronaut.png,%S/paper.png,budget=250",
         "{\"scene\": \"data/astronaut.png\", \"template\": \"%S/paper.png\", \"budget\": 250}",
         "data/astronaut.png %S/paper.png --budget 250"},
    };
    enum { N = sizeof cases / sizeof cases[0] };
    static char csv[4096], json[4096], from_csv[sizeof tool_out], from_json[sizeof tool_out];
    size_t c = 0, j = 0;
    for (size_t k = 0; k < N; ++k) {
        c += (size_t)snprintf(csv + c, sizeof csv - c, "%s\n", cases[k].csv);
        j += (size_t)snprintf(json + j, sizeof json - j, "%s\n", cases[k].json);
    }
    write_pairs("opts.csv", csv);
    write_pairs("opts.jsonl", json);
    assert_int_equal(tool_run(NULL, "batch --pairs %%S/opts.csv -j 2 --budget 400"), 0);
    strcpy(from_csv, tool_out);
    assert_int_equal(tool_run(NULL, "batch --pairs %%S/opts.jsonl -j 2 --budget 400"), 0);
    strcpy(from_json, tool_out);
    assert_string_equal(from_json, from_csv);
    assert_non_null(strstr(from_csv, "\n6 pairs: 6 matched, 0 no match, 0 bad input\n"));
    for (size_t k = 0; k < N; ++k) {
        assert_int_equal(tool_run(NULL, "batch %s", cases[k].args), 0);
        char want[4096];
        snprintf(want, sizeof want, "%s", line_of(tool_out, 0));
        assert_string_equal(line_of(from_csv, (int)k), want);
    }
}

/* The format by name (.csv, .jsonl/.ndjson/.json, .txt), else by the first
 * line that is not blank or a comment: '{' JSON lines, a comma CSV, else
 * blank-separated; standard input by its content. */
static void format_by_name_or_content(void **state) {
    (void)state;
    static char want[sizeof tool_out];
    assert_int_equal(tool_run(NULL, "batch data/camera.png %%S/c1.png %%S/c2.png"), 0);
    strcpy(want, tool_out);
    const struct {
        const char *name, *text;
    } files[] = {
        {"a.csv", "data/camera.png,%S/c1.png\r\n\r\n# a comment\r\ndata/camera.png,%S/c2.png\r\n"},
        {"a.jsonl",
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\"}\n"
         "  {\"scene\": \"data/camera.png\", \"template\": \"%S/c2.png\"}  \n"},
        {"a.ndjson",
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\"}\n"
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c2.png\"}"},
        {"a.txt", "data/camera.png %S/c1.png\ndata/camera.png\t%S/c2.png\n"},
        {"csv.list", "# pairs\n\ndata/camera.png,%S/c1.png\ndata/camera.png,%S/c2.png\n"},
        {"json.list",
         "\n{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\"}\n"
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c2.png\"}\n"},
        {"blank.list", "data/camera.png %S/c1.png\ndata/camera.png %S/c2.png\n"},
        /* JSON string escapes: \/ and \u0063 ('c'). */
        {"escapes.json",
         "{\"scene\": \"data\\/camera.png\", \"template\": \"%S/\\u00631.png\"}\n"
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c2.png\"}\n"},
    };
    for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k) {
        write_pairs(files[k].name, files[k].text);
        assert_int_equal(tool_run(NULL, "batch --pairs %%S/%s", files[k].name), 0);
        if (strcmp(tool_out, want) != 0)
            fail_msg("%s:\n%s\nwant:\n%s", files[k].name, tool_out, want);
        /* Standard input: by content alone. */
        if (strstr(files[k].name, ".list") == NULL) continue;
        char input[256];
        snprintf(input, sizeof input, "%s/%s", scratch, files[k].name);
        assert_int_equal(tool_run(input, "batch --pairs -"), 0);
        assert_string_equal(tool_out, want);
    }
    /* A name says the format whatever the content: a CSV in a .txt is one
     * field a line. */
    write_pairs("csv.txt", "data/camera.png,%S/c1.png\n");
    assert_bad_line(tool_run(NULL, "batch --pairs %%S/csv.txt"), "csv.txt",
                    "1: not a pair (SCENE TEMPLATE, separated by blanks)");
}

/* Every bad line is bad usage before any pair runs: one line on stderr
 * naming FILE:LINE and what is wrong, nothing on stdout, status 2. */
static void bad_lines_name_file_and_line(void **state) {
    (void)state;
    const char *ok_csv = "data/camera.png,%S/c1.png\n";
    const char *ok_json = "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\"}\n";
    const struct {
        const char *name, *bad, *message;
    } cases[] = {
        {"b.csv", "data/camera.png", "not a pair (CSV: scene,template[,option=value...])"},
        {"b.csv", ",%S/c1.png", "not a pair (CSV: scene,template[,option=value...])"},
        {"b.csv", "\"data/camera.png,%S/c1.png", "a quote that is not closed"},
        {"b.csv", "\"data/camera.png\"x,%S/c1.png", "'x' after a closing quote"},
        {"b.csv", "data/camera.png,%S/c1.png,frobnicate=1",
         "--frobnicate: unknown option (see evoreg register --help)"},
        {"b.csv", "data/camera.png,%S/c1.png,bounds=0,0,99,99",
         "'0' is not OPTION=VALUE (quote a value with commas whole: \"bounds=0,0,99,99\")"},
        {"b.csv", "data/camera.png,%S/c1.png,j=2",
         "-j applies to the whole batch: give it on the command line"},
        {"b.csv", "data/camera.png,%S/c1.png,budget=0",
         "--budget: '0' is not a whole number in 1..4294967295"},
        {"b.csv", "data/camera.png,%S/c1.png,budget", "--budget: missing value"},
        {"b.csv", "data/camera.png,%S/c1.png,budget=5,budget=6",
         "--budget: given more than once (give each option once)"},
        {"b.csv", "data/camera.png,%S/c1.png,accept-unreliable=yes",
         "--accept-unreliable takes no value ('yes' given)"},
        {"b.csv", "data/camera.png,%S/c1.png,method=simplex,swarm-size=5",
         "--swarm-size applies to --method swarm only"},
        {"b.csv", "data/camera.png,%S/c1.png,json",
         "--json applies to the whole batch: give it on the command line"},
        {"b.csv", "data/camera.png,%S/c1.png,overlay=o.png", "--overlay applies to register only"},
        {"b.csv", "data/camera.png,%S/c1.png,mask=%S/half.pgm,no-mask",
         "--mask and --no-mask: give one (--mask FILE counts its nonzero pixels; --no-mask counts "
         "every pixel)"},
        {"b.jsonl", "{\"scene\": \"data/camera.png\"}",
         "no \"template\" (JSON lines: {\"scene\": SCENE, \"template\": TEMPLATE, OPTION: "
         "VALUE...})"},
        {"b.jsonl", "{\"scene\": \"data/camera.png\", \"template\": 3}",
         "\"template\" is not a string"},
        {"b.jsonl", "{\"scene\": \"data/camera.png\", \"scene\": \"x\", \"template\": \"t\"}",
         "\"scene\" given twice"},
        {"b.jsonl", "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\"",
         "not a JSON object: the line ends inside it"},
        {"b.jsonl", "{\"scene\": \"data/camera.png\" \"template\": \"%S/c1.png\"}",
         "not a JSON object: ',' or '}' expected at column 29"},
        {"b.jsonl", "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\"} x",
         "not a JSON object: text after it at column"},
        {"b.jsonl", "[\"data/camera.png\", \"%S/c1.png\"]",
         "not a JSON object: '{' expected at column 1"},
        {"b.jsonl",
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\", \"budget\": null}",
         "\"budget\": null is not an option's value"},
        {"b.jsonl",
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\", \"budget\": {\"a\": 1}}",
         "\"budget\": an object is not an option's value"},
        {"b.jsonl", "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\", \"budget\": 01}",
         "not a JSON object: a number with a leading zero at column"},
        {"b.jsonl",
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\", \"budget\": 1.5}",
         "--budget: '1.5' is not a whole number in 1..4294967295"},
        {"b.jsonl",
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\", \"timing\": true}",
         "--timing applies to the whole batch: give it on the command line"},
        {"b.jsonl",
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\", \"method\": true}",
         "--method: missing value"},
        {"b.jsonl",
         "{\"scene\": \"data/camera.png\", \"template\": \"%S/c1.png\", \"a\\u0000\": 1}",
         "not a JSON object: \\u0000 in a string at column"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        char text[1024];
        const char *ok = strstr(cases[k].name, ".csv") ? ok_csv : ok_json;
        /* Line 3: a good line, a comment or blank, then the bad one. */
        snprintf(text, sizeof text, "%s%s\n%s\n%s", ok, strstr(cases[k].name, ".csv") ? "# x" : "",
                 cases[k].bad, ok);
        write_pairs(cases[k].name, text);
        char rest[512];
        tool_expand(cases[k].message, rest, sizeof rest);
        char message[600];
        snprintf(message, sizeof message, "3: %s", rest);
        const int status = tool_run(NULL, "batch --pairs %%S/%s -j 2", cases[k].name);
        char want[1024];
        snprintf(want, sizeof want, "evoreg batch: --pairs: %s/%s:%s", scratch, cases[k].name,
                 message);
        if (status != 2 || strncmp(tool_err, want, strlen(want)) != 0 ||
            strchr(tool_err, '\n')[1] != '\0' || tool_out[0] != '\0')
            fail_msg("line '%s': status %d, stderr '%s'; want 2 and '%s...'", cases[k].bad, status,
                     tool_err, want);
    }
    /* Standard input is named as such. */
    write_pairs("bad.list", "data/camera.png,%S/c1.png\ndata/camera.png\n");
    char input[256];
    snprintf(input, sizeof input, "%s/bad.list", scratch);
    assert_int_equal(tool_run(input, "batch --pairs -"), 2);
    assert_string_equal(tool_err,
                        "evoreg batch: --pairs: standard input:2: not a pair (CSV: "
                        "scene,template[,option=value...])\n");
    /* A file with no pair in any format. */
    write_pairs("none.csv", "scene,template\n# none\n");
    assert_int_equal(tool_run(NULL, "batch --pairs %%S/none.csv"), 2);
    char want[512];
    snprintf(want, sizeof want, "evoreg batch: --pairs: %s/none.csv lists no pair\n", scratch);
    assert_string_equal(tool_err, want);
}

/* A pair's mask is read with its template: one that cannot be read is that
 * pair's bad input, and the batch goes on. */
static void a_pairs_mask_is_read_with_its_template(void **state) {
    (void)state;
    write_pairs("masks.csv",
                "data/camera.png,%S/c1.png,mask=%S/nomask.pgm\n"
                "data/camera.png,%S/c1.png,mask=%S/half.pgm\n");
    for (int j = 1; j <= 2; ++j) {
        assert_int_equal(tool_run(NULL, "batch --pairs %%S/masks.csv -j %d", j), 2);
        assert_line(0, LINE_IS,
                    "data/camera.png %S/c1.png: bad input: --mask: %S/nomask.pgm: "
                    "cannot read image: No such file or directory");
        assert_line(1, LINE_HAS, "auto (pyramid, objective zncc, mask file): ");
        assert_non_null(strstr(tool_out, "\n2 pairs: 1 matched, 0 no match, 1 bad input\n"));
    }
}

/* ---- the terminal, the summary ------------------------------------------- */

/* On a terminal, stderr shows the pairs done as a bar (any -j); off one,
 * nothing. script(1) gives the tool a terminal. */
static void progress_bar_on_a_terminal_only(void **state) {
    (void)state;
    if (system("command -v script >/dev/null 2>&1") != 0) skip();
    write_pairs("ten.csv", ten_pairs_csv);
    for (int j = 1; j <= 2; ++j) {
        char command[1024], path[256];
        snprintf(path, sizeof path, "%s/tty", scratch);
        snprintf(
            command, sizeof command,
            "cd . && script -qec '%s batch --pairs %s/ten.csv -j %d >/dev/null' /dev/null >%s 2>&1",
            tool, scratch, j, path);
        if (system(command) == -1) fail_msg("script failed");
        static char text[1 << 16];
        read_text(path, text, sizeof text);
        if (strstr(text, "] 10/10 pairs") == NULL || strstr(text, "] 1/10 pairs") == NULL)
            fail_msg("-j %d: no pairs bar in '%.300s'", j, text);
        /* The pair's own notes and the count at the end, as off a terminal. */
        assert_non_null(strstr(text, "evoreg batch: 3 of 10 pairs not matched"));
        assert_int_equal(tool_run(NULL, "batch --pairs %%S/ten.csv -j %d", j), 2);
        assert_null(strstr(tool_err, "pairs\033"));
        assert_null(strchr(tool_err, '\r'));
    }
}

/* --timing: the summary's time, pairs a second and threads; without it no
 * time at all. */
static void summary_gives_the_throughput_under_timing(void **state) {
    (void)state;
    assert_int_equal(tool_run(NULL, "batch data/camera.png %%S/c1.png %%S/c2.png %%S/c3.png -j 2"),
                     0);
    assert_non_null(strstr(tool_out, "\n3 pairs: 3 matched, 0 no match, 0 bad input\n"));
    assert_null(strstr(tool_out, " ms"));
    assert_int_equal(
        tool_run(NULL, "batch data/camera.png %%S/c1.png %%S/c2.png %%S/c3.png -j 2 --timing"), 0);
    const char *at = strstr(tool_out, "\n3 pairs: 3 matched, 0 no match, 0 bad input; ");
    assert_non_null(at);
    double ms, rate;
    int threads;
    char unit[16];
    if (sscanf(at, "\n3 pairs: 3 matched, 0 no match, 0 bad input; %lf ms, %lf pairs/s on %d %15s",
               &ms, &rate, &threads, unit) != 4)
        fail_msg("summary '%s'", at + 1);
    assert_true(ms > 0 && rate > 0);
    assert_true(rate > 0.5 * 3e3 / ms && rate < 2 * 3e3 / ms);
    assert_int_equal(threads, 2);
    assert_string_equal(unit, "threads");
    assert_int_equal(
        tool_run(NULL, "batch data/camera.png %%S/c1.png %%S/c2.png --json --timing -j 1"), 0);
    at = strstr(tool_out,
                "{\"pairs\": 2, \"matched\": 2, \"no_match\": 0, \"bad_input\": 0, \"seconds\": ");
    assert_non_null(at);
    assert_non_null(strstr(at, ", \"pairs_per_second\": "));
    assert_non_null(strstr(at, ", \"threads\": 1}\n"));
}

/* ---- the BMP hint -------------------------------------------------------- */

/* ImageMagick writes a gray BMP RLE-compressed unless told otherwise, and
 * stb_image reads none: the refusal says how to convert it. */
static void rle_bmp_refusal_names_the_fix(void **state) {
    (void)state;
    const char hint[] =
        "unsupported image: an RLE-compressed BMP (stb_image reads uncompressed "
        "ones; ImageMagick writes gray BMPs so by default: convert IN.bmp -compress "
        "none OUT.bmp, or save it as PNG)";
    assert_int_equal(tool_run(NULL, "register data/hostile/rle8.bmp %%S/c1.png"), 2);
    char want[512];
    snprintf(want, sizeof want, "evoreg register: data/hostile/rle8.bmp: %s\n", hint);
    assert_string_equal(tool_err, want);
    assert_int_equal(tool_run(NULL, "batch data/camera.png data/hostile/rle8.bmp %%S/c1.png"), 2);
    snprintf(want, sizeof want,
             "data/camera.png data/hostile/rle8.bmp: bad input: "
             "data/hostile/rle8.bmp: %s\n",
             hint);
    assert_true(strncmp(tool_out, want, strlen(want)) == 0);
}

int main(int argc, char **argv) {
    (void)argc;
    if (tool_run_setup(argv[0], "/tmp/evoreg-batch-XXXXXX") != 0) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(workers_print_what_one_prints),
        cmocka_unit_test(j_takes_a_count_of_threads),
        cmocka_unit_test(pair_options_are_register_options),
        cmocka_unit_test(format_by_name_or_content),
        cmocka_unit_test(bad_lines_name_file_and_line),
        cmocka_unit_test(a_pairs_mask_is_read_with_its_template),
        cmocka_unit_test(progress_bar_on_a_terminal_only),
        cmocka_unit_test(summary_gives_the_throughput_under_timing),
        cmocka_unit_test(rle_bmp_refusal_names_the_fix),
    };
    const int failed = cmocka_run_group_tests(tests, make_templates, NULL);
    tool_run_cleanup();
    return failed;
}
