/* Command-line plumbing shared by the commands: exit codes, the one-line
 * error message, and parsers for option values. */
#ifndef EVOREG_TOOL_CLI_H
#define EVOREG_TOOL_CLI_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* Exit status: 0 ok; 1 registration failed, no reliable match, the error
 * above --max-error or the run stopped by --timeout; 2 bad usage or input. */
enum { EXIT_OK = 0, EXIT_FAILED = 1, EXIT_USAGE = 2 };

/* Print "evoreg COMMAND: message" as one line on stderr; returns EXIT_USAGE
 * so that `return cli_error(...)` reads as what it does. */
int cli_error(const char *command, const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* An option `command` does not take: "--X applies to register only (see
 * evoreg COMMAND --help)" if another command takes it, else unknown.
 * Returns EXIT_USAGE after the message. */
int cli_unknown_option(const char *command, const char *option);

/* The options a command line gave so far, so that one given twice is
 * refused rather than the last silently kept. */
typedef struct cli_seen {
    const char *names[64];
    int count;
} cli_seen;

/* Call with each argument a command's loop reaches (its options' values
 * are skipped by then): 0 for a positional argument or an option given the
 * first time (remembered), else EXIT_USAGE after "OPTION: given more than
 * once". -o and --output are one option. A command whose option may be
 * repeated (synth's and bench's distortions, applied in turn) handles it
 * before calling this. */
int cli_once(const char *command, cli_seen *seen, const char *arg);

/* The value of option argv[*k] (argv[*k + 1]), advancing *k; NULL after a
 * message if it is missing. */
const char *cli_value(const char *command, int argc, char **argv, int *k);

/* Parse one whole number in [lo, hi] / one finite number in [lo, hi] for
 * option `option`; 0, or EXIT_USAGE after a message. */
int cli_long(const char *command, const char *option, const char *text, long lo, long hi,
             long *out);
int cli_double(const char *command, const char *option, const char *text, double lo, double hi,
               double *out);
/* The same, either end excluded where open_lo / open_hi say so. */
int cli_double_in(const char *command, const char *option, const char *text, double lo, double hi,
                  int open_lo, int open_hi, double *out);

/* A comma-separated list of n_min..n_max finite numbers; writes *n.
 * 0, or -1 (no message: the caller words it). */
int cli_scan_doubles(const char *text, int n_min, int n_max, double *out, int *n);

/* The same, 0, or EXIT_USAGE after a message. */
int cli_doubles(const char *command, const char *option, const char *text, int n_min, int n_max,
                double *out, int *n);

/* A whole number in 0..2^64-1 (a seed, a pixel budget). 0, or EXIT_USAGE
 * after a message. */
int cli_uint64(const char *command, const char *option, const char *text, uint64_t *out);

/* text as a JSON string, quoted and escaped. */
void cli_json_string(FILE *out, const char *text);

/* Monotonic seconds, for timing runs. */
double cli_seconds(void);

/* Whether text is "--help" or "-h". */
int cli_is_help(const char *text);

#endif
