/* Helpers of the tool's tests (test_tool_*.c, linked with the tool's
 * objects): running the built tool as a user meets it (its arguments,
 * exit status, stdout and stderr, the files it writes in a scratch folder
 * of the run's own) and reading its JSON. */
#ifndef EVOREG_TEST_TOOL_SUPPORT_H
#define EVOREG_TEST_TOOL_SUPPORT_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

extern char tool[512];   /* the binary: ../evoreg beside the test's folder, absolute */
extern char scratch[64]; /* the scratch folder */
extern char out[1 << 16], err[1 << 16]; /* the last run's stdout and stderr */

/* Find the tool from the test's argv[0] and make the scratch folder
 * (template: "/tmp/evoreg-NAME-XXXXXX"); 0, or 1 after a message. */
int tool_run_setup(const char *argv0, const char *scratch_template);
/* Remove the scratch folder. */
void tool_run_cleanup(void);

/* The file at path into buf, NUL-terminated (empty if unreadable). */
void read_text(const char *path, char *buf, size_t size);

/* Run the tool in folder dir (NULL: this one) with standard input from
 * file input (NULL: /dev/null) and the arguments (a shell word list);
 * stdout and stderr go to out and err; the exit status is returned. */
int tool_vrun(const char *dir, const char *input, const char *format, va_list ap);
int run(const char *format, ...);

/* Whether the scratch folder holds `name`. */
int exists(const char *name);

/* The scratch folder's image `name`, `channels` bytes a pixel, its size in
 * *w and *h (fails the test if it does not decode); free it with
 * stbi_image_free(). */
unsigned char *load_image(const char *name, int channels, int *w, int *h);

/* n bytes into the scratch folder's `name`. */
void write_bytes(const char *name, const void *data, size_t n);

/* The pixel (x, y) of a loaded RGB image as 0xRRGGBB. */
uint32_t rgb_at(const unsigned char *px, int w, int x, int y);

/* Crude field reader for the tool's one-line JSON: the number after
 * "key": (fails the test if there is none). */
double json_number(const char *json, const char *key);

#endif
