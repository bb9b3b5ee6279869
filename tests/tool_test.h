/* The harness of a suite that runs the built tool as a user does: the
 * binary beside the suite (build/.../tests/test_X -> build/.../evoreg), a
 * scratch folder of the run's own, removed at the end, and a run of the
 * tool without a shell, its exit status, stdout and stderr. */
#ifndef EVOREG_TEST_TOOL_TEST_H
#define EVOREG_TEST_TOOL_TEST_H

#include <stddef.h>

extern char tool_path[512]; /* absolute, so that the tool runs from any folder */
extern char tool_scratch[64];
extern char tool_out[1 << 17], tool_err[1 << 14];

/* Find the tool from the suite's argv[0] and make /tmp/PREFIX-XXXXXX: 0, or
 * -1 after a message on stderr. */
int tool_test_begin(const char *argv0, const char *prefix);

/* Remove the scratch folder. */
void tool_test_end(void);

/* The whole of file path into buf (empty if there is none). */
void tool_slurp(const char *path, char *buf, size_t size);

/* text with every "%S" the scratch folder, into buf. */
void tool_expand(const char *text, char *buf, size_t size);

/* Run the tool with the words of the formatted line as its arguments,
 * split at spaces after "%S" is expanded (tool_expand); standard input from
 * file input (NULL: /dev/null), stdout into tool_out and stderr into
 * tool_err: the exit status (128 + the signal that ended it). */
int tool_run(const char *input, const char *format, ...) __attribute__((format(printf, 2, 3)));

#endif
