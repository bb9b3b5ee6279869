/* Output files that appear whole or not at all: written to a temporary file
 * beside the target (so that rename stays on one file system) and renamed
 * onto it only when everything has been written. A failed or abandoned
 * output leaves nothing behind. */
#ifndef EVOREG_TOOL_OUT_FILE_H
#define EVOREG_TOOL_OUT_FILE_H

#include <stddef.h>
#include <stdio.h>

typedef struct out_file {
    FILE *stream;        /* write here between out_open and out_commit */
    char *path;          /* the target */
    char *temp_path;     /* the temporary file, NULL when none is open */
} out_file;

/* Create the temporary file for path; 0, or -1 with "PATH: reason" in err.
 * Opening early lets a command fail on an unwritable path before it works. */
int out_open(out_file *f, const char *path, char *err, size_t err_size);

/* Flush, close and rename onto the target; 0, or -1 with a reason in err
 * (the temporary file is then removed). */
int out_commit(out_file *f, char *err, size_t err_size);

/* Close and remove the temporary file, if one is open. Safe to repeat. */
void out_abort(out_file *f);

/* Whether path may hold a file of that format: its name ends in .ext (any
 * case) or has no extension; a name that claims another format (a PNG
 * named out.jpg) is -1 with "PATH: reason" in err. */
int out_check_name(const char *path, const char *ext, const char *format, char *err,
                   size_t err_size);

#endif
