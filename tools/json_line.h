/* One JSON object on one line, flat: its members' values strings, numbers,
 * true, false, null or arrays of strings and numbers, as a line of a JSON
 * lines pairs file holds (batch --pairs). Not a general JSON reader: a
 * nested object, or an array of anything else, is refused by name. */
#ifndef EVOREG_TOOL_JSON_LINE_H
#define EVOREG_TOOL_JSON_LINE_H

#include <stddef.h>

typedef enum json_kind {
    JSON_STRING,
    JSON_NUMBER,
    JSON_TRUE,
    JSON_FALSE,
    JSON_NULL,
    JSON_ARRAY
} json_kind;

typedef struct json_member {
    const char *key; /* decoded */
    json_kind kind;
    /* A string decoded; a number as written; an array its items so, joined
     * by commas ([-5, 5] is "-5,5"); NULL for true, false and null. */
    const char *text;
} json_member;

/* Parse line (NUL-terminated; white space around the object allowed) into
 * at most max members, their keys and texts written to out (out_size at
 * least strlen(line) + 1, which always suffices). 0 with *count set, or -1
 * with the reason in msg: "not a JSON object: ',' or '}' expected at column
 * 30" (columns count bytes from 1), "\"budget\": an object is not an
 * option's value". A string may not hold \u0000 (the texts are C
 * strings). */
int json_line_parse(const char *line, json_member *members, int max, int *count, char *out,
                    size_t out_size, char *msg, size_t msg_size);

#endif
