/* A run of the built tool without a shell (tool_support.h finds it and
 * makes the scratch folder): its exit status, stdout and stderr. */
#ifndef EVOREG_TEST_TOOL_TEST_H
#define EVOREG_TEST_TOOL_TEST_H

#include <stddef.h>

#include "tool_support.h" /* tool, scratch, tool_run_setup(), read_text() */

extern char tool_out[1 << 17], tool_err[1 << 14];

/* text with every "%S" the scratch folder, into buf. */
void tool_expand(const char *text, char *buf, size_t size);

/* Run the tool with the words of the formatted line as its arguments,
 * split at spaces after "%S" is expanded (tool_expand); standard input from
 * file input (NULL: /dev/null), stdout into tool_out and stderr into
 * tool_err: the exit status (128 + the signal that ended it). */
int tool_run(const char *input, const char *format, ...) __attribute__((format(printf, 2, 3)));

#endif
