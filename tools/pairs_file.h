/* batch's pairs: from the command line, or from --pairs FILE in one of its
 * three formats, chosen by the file's name or else its content: pairs
 * separated by blanks (today's), CSV (scene,template[,option=value...]) or
 * JSON lines ({"scene": ..., "template": ..., "option": value, ...}). A
 * pair's own options are kept as register's spelling ("--budget", "500")
 * for register's own parser (registration.h) to read: this file knows no
 * option's name. */
#ifndef EVOREG_TOOL_PAIRS_FILE_H
#define EVOREG_TOOL_PAIRS_FILE_H

#include <stddef.h>

/* One option of a pair: name as register spells it ("--budget", "-j"),
 * value NULL for a flag; `off` for a JSON false (the flag left out). */
typedef struct pair_option {
    char *name, *value;
    int off;
} pair_option;

typedef struct pair {
    const char *scene, *tmpl;
    pair_option *options; /* option_count of them; NULL if none */
    int option_count;
    int line; /* its line in the file; 0 on the command line */
} pair;

typedef struct string_chunk string_chunk;

/* Zero it before use; free with pair_list_free(). */
typedef struct pair_list {
    pair *items;
    size_t count, capacity;
    const char *name;      /* the file as messages name it; "standard input" for - */
    char *text;            /* the file's text: the blank-separated pairs point into it */
    string_chunk *strings; /* what the CSV and JSON pairs' fields were decoded to */
} pair_list;

/* A pair of the command line: 0, or -1 out of memory. */
int pair_list_add(pair_list *l, const char *scene, const char *tmpl);

/* --pairs FILE ("-": standard input), every line read and checked before
 * it returns: 0, or -1 with one line in msg ("FILE:3: not a pair (...)",
 * "FILE: cannot read: ...", "FILE lists no pair"). */
int pairs_file_read(const char *path, pair_list *l, char *msg, size_t msg_size);

void pair_list_free(pair_list *l);

#endif
