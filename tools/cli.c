#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "help.h"

int cli_error(const char *command, const char *format, ...) {
    va_list ap;
    va_start(ap, format);
    fprintf(stderr, "evoreg%s%s: ", command ? " " : "", command ? command : "");
    vfprintf(stderr, format, ap);
    fputc('\n', stderr);
    va_end(ap);
    return EXIT_USAGE;
}

int cli_unknown_option(const char *command, const char *option) {
    const char *owners = help_option_commands(option);
    if (owners != NULL)
        return cli_error(command, "%s applies to %s only (see evoreg %s --help)", option, owners,
                         command);
    return cli_error(command, "%s: unknown option (see evoreg %s --help)", option, command);
}

int cli_once(const char *command, cli_seen *seen, const char *arg) {
    if (arg[0] != '-' || arg[1] == '\0') return 0;
    const char *name = strcmp(arg, "-o") == 0 ? "--output" : arg;
    for (int i = 0; i < seen->count; ++i)
        if (strcmp(seen->names[i], name) == 0)
            return cli_error(command, "%s: given more than once (give each option once)",
                             strcmp(name, "--output") == 0 ? "-o, --output" : arg);
    /* More options than there are: an option not known, refused next. */
    if (seen->count < (int)(sizeof seen->names / sizeof seen->names[0]))
        seen->names[seen->count++] = name;
    return 0;
}

const char *cli_value(const char *command, int argc, char **argv, int *k) {
    if (*k + 1 >= argc) {
        cli_error(command, "%s: missing value", argv[*k]);
        return NULL;
    }
    return argv[++*k];
}

int cli_long(const char *command, const char *option, const char *text, long lo, long hi,
             long *out) {
    char *end;
    errno = 0;
    const long v = strtol(text, &end, 10);
    if (*text == '\0' || *end != '\0' || errno != 0 || v < lo || v > hi)
        return cli_error(command, "%s: '%s' is not a whole number in %ld..%ld", option, text, lo,
                         hi);
    *out = v;
    return 0;
}

/* One number from text up to a comma or the end; NULL if there is none. */
static const char *scan_double(const char *text, double *out) {
    char *end;
    errno = 0;
    *out = strtod(text, &end);
    if (end == text || errno == ERANGE || !isfinite(*out) || (*end != '\0' && *end != ','))
        return NULL;
    return end;
}

int cli_double(const char *command, const char *option, const char *text, double lo, double hi,
               double *out) {
    return cli_double_in(command, option, text, lo, hi, 0, 0, out);
}

int cli_double_in(const char *command, const char *option, const char *text, double lo, double hi,
                  int open_lo, int open_hi, double *out) {
    double v;
    const char *end = scan_double(text, &v);
    if (end == NULL || *end != '\0' || (open_lo ? !(v > lo) : v < lo) || (open_hi ? !(v < hi) : v > hi))
        return cli_error(command, "%s: '%s' is not a number in %s%g, %g%s", option, text,
                         open_lo ? "(" : "[", lo, hi, open_hi ? ")" : "]");
    *out = v;
    return 0;
}

int cli_scan_doubles(const char *text, int n_min, int n_max, double *out, int *n) {
    int count = 0;
    for (const char *p = text;; ++p) {
        const char *end = count < n_max ? scan_double(p, &out[count]) : NULL;
        if (end == NULL) return -1;
        ++count;
        p = end;
        if (*p == '\0') {
            if (count < n_min) return -1;
            *n = count;
            return 0;
        }
    }
}

int cli_doubles(const char *command, const char *option, const char *text, int n_min, int n_max,
                double *out, int *n) {
    if (cli_scan_doubles(text, n_min, n_max, out, n) == 0) return 0;
    if (n_min == n_max)
        return cli_error(command, "%s: '%s' is not %d comma-separated numbers", option, text,
                         n_min);
    return cli_error(command, "%s: '%s' is not %d to %d comma-separated numbers", option, text,
                     n_min, n_max);
}

int cli_is_help(const char *text) { return strcmp(text, "--help") == 0 || strcmp(text, "-h") == 0; }

int cli_uint64(const char *command, const char *option, const char *text, uint64_t *out) {
    char *end;
    errno = 0;
    const unsigned long long v = strtoull(text, &end, 10);
    if (*text < '0' || *text > '9' || *end != '\0' || errno != 0)
        return cli_error(command, "%s: '%s' is not a whole number in 0..2^64-1", option, text);
    *out = (uint64_t)v;
    return 0;
}

void cli_json_string(FILE *out, const char *text) {
    fputc('"', out);
    for (const unsigned char *p = (const unsigned char *)text; *p; ++p) {
        if (*p == '"' || *p == '\\') fprintf(out, "\\%c", *p);
        else if (*p < 0x20) fprintf(out, "\\u%04x", *p);
        else fputc(*p, out);
    }
    fputc('"', out);
}

double cli_seconds(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
