#define _POSIX_C_SOURCE 200809L /* strcasecmp */
#include "pairs_file.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "json_line.h"

/* The strings the CSV and JSON pairs were decoded to, in chunks that never
 * move, so that the pairs may point into them. */
struct string_chunk {
    string_chunk *next;
    size_t used, size;
    char data[];
};

static char *take(pair_list *l, size_t n) {
    string_chunk *c = l->strings;
    if (c == NULL || c->size - c->used < n) {
        const size_t size = n > 65536 ? n : 65536;
        if ((c = malloc(sizeof *c + size)) == NULL) return NULL;
        c->next = l->strings, c->used = 0, c->size = size;
        l->strings = c;
    }
    char *at = c->data + c->used;
    c->used += n;
    return at;
}

static int add(pair_list *l, const char *scene, const char *tmpl, const pair_option *options,
               int option_count, int line) {
    if (l->count == l->capacity) {
        const size_t capacity = l->capacity ? 2 * l->capacity : 16;
        pair *items = realloc(l->items, capacity * sizeof *items);
        if (items == NULL) return -1;
        l->items = items, l->capacity = capacity;
    }
    pair *p = &l->items[l->count];
    p->scene = scene, p->tmpl = tmpl, p->options = NULL, p->option_count = 0, p->line = line;
    if (option_count > 0) {
        if ((p->options = malloc((size_t)option_count * sizeof *p->options)) == NULL) return -1;
        memcpy(p->options, options, (size_t)option_count * sizeof *options);
        p->option_count = option_count;
    }
    ++l->count;
    return 0;
}

int pair_list_add(pair_list *l, const char *scene, const char *tmpl) {
    return add(l, scene, tmpl, NULL, 0, 0);
}

void pair_list_free(pair_list *l) {
    for (size_t k = 0; k < l->count; ++k) free(l->items[k].options);
    free(l->items);
    free(l->text);
    while (l->strings != NULL) {
        string_chunk *next = l->strings->next;
        free(l->strings);
        l->strings = next;
    }
    memset(l, 0, sizeof *l);
}

/* What a line's reading found wrong, as "FILE:LINE: ...". */
typedef struct line_error {
    const pair_list *l;
    int line;
    char *msg;
    size_t msg_size;
} line_error;

static int bad(const line_error *e, const char *format, ...) __attribute__((format(printf, 2, 3)));
static int bad(const line_error *e, const char *format, ...) {
    const int n = snprintf(e->msg, e->msg_size, "%s:%d: ", e->l->name, e->line);
    va_list ap;
    va_start(ap, format);
    if (n >= 0 && (size_t)n < e->msg_size)
        vsnprintf(e->msg + n, e->msg_size - (size_t)n, format, ap);
    va_end(ap);
    return -1;
}

/* The whole of a file ("-": standard input), NUL-terminated; NULL with the
 * reason in msg. */
static char *read_whole(const pair_list *l, const char *path, char *msg, size_t msg_size) {
    FILE *f = strcmp(path, "-") == 0 ? stdin : fopen(path, "rb");
    if (f == NULL) {
        snprintf(msg, msg_size, "%s: cannot read: %s", l->name, strerror(errno));
        return NULL;
    }
    size_t n = 0, capacity = 4096;
    char *text = malloc(capacity);
    const char *failure = NULL;
    for (;;) {
        if (text == NULL) {
            failure = "out of memory";
            break;
        }
        n += fread(text + n, 1, capacity - 1 - n, f);
        if (ferror(f)) failure = "read failed";
        if (ferror(f) || feof(f)) break;
        char *more = realloc(text, 2 * capacity);
        if (more == NULL) free(text);
        text = more, capacity *= 2;
    }
    if (f != stdin) fclose(f);
    if (failure != NULL) {
        free(text);
        snprintf(msg, msg_size, "%s: %s", l->name, failure);
        return NULL;
    }
    text[n] = '\0';
    return text;
}

static int is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r';
}

/* A line that holds no pair: empty, blank, or a comment. */
static int skipped(const char *line) {
    while (is_blank(*line)) ++line;
    return *line == '\0' || *line == '#';
}

/* Today's format: SCENE TEMPLATE, each cut out by a NUL over the blank
 * after it. */
static int blank_line(pair_list *l, char *line, const line_error *e) {
    char *fields[3];
    int n = 0;
    for (char *p = line; n < 3;) {
        while (is_blank(*p)) *p++ = '\0';
        if (*p == '\0') break;
        fields[n++] = p;
        while (*p != '\0' && !is_blank(*p)) ++p;
    }
    if (n != 2) return bad(e, "not a pair (SCENE TEMPLATE, separated by blanks)");
    return add(l, fields[0], fields[1], NULL, 0, e->line) == 0 ? 0 : bad(e, "out of memory");
}

/* An option as register spells it: the name without its dashes, '_' as
 * '-', then "--" (a one-letter name "-"): budget, --budget and scale_min
 * are "--budget" and "--scale-min". NULL out of memory. */
static char *option_name(pair_list *l, const char *name, size_t n) {
    for (int k = 0; k < 2 && n > 0 && *name == '-'; ++k) ++name, --n;
    char *out = take(l, n + 3);
    if (out == NULL) return NULL;
    const size_t dashes = n == 1 ? 1 : 2;
    memcpy(out, "--", dashes);
    for (size_t k = 0; k < n; ++k) out[dashes + k] = name[k] == '_' ? '-' : name[k];
    out[dashes + n] = '\0';
    return out;
}

enum { MAX_FIELDS = 128 };

/* CSV: fields split at commas, each in double quotes or not (a quote
 * inside quotes doubled), blanks around it dropped; decoded to out. */
static int csv_fields(char *line, char *out, char **fields, int *n, const line_error *e) {
    *n = 0;
    for (const char *p = line;;) {
        while (is_blank(*p)) ++p;
        if (*n == MAX_FIELDS) return bad(e, "more than %d fields", MAX_FIELDS);
        fields[(*n)++] = out;
        if (*p == '"') {
            for (++p;; ++p) {
                if (*p == '\0') return bad(e, "a quote that is not closed");
                if (*p == '"' && p[1] != '"') break;
                if (*p == '"') ++p;
                *out++ = *p;
            }
            for (++p; is_blank(*p); ++p) {
            }
            if (*p != ',' && *p != '\0') return bad(e, "'%c' after a closing quote", *p);
        } else {
            char *start = out;
            while (*p != ',' && *p != '\0') *out++ = *p++;
            while (out > start && is_blank(out[-1])) --out;
        }
        *out++ = '\0';
        if (*p == '\0') return 0;
        ++p;
    }
}

static int csv_line(pair_list *l, char *line, int *header_possible, const line_error *e) {
    /* Each field decodes to no more than it reads, and its NUL stands for
     * the comma after it. */
    char *out = take(l, strlen(line) + 1), *fields[MAX_FIELDS];
    int n;
    if (out == NULL) return bad(e, "out of memory");
    if (csv_fields(line, out, fields, &n, e) != 0) return -1;
    const int first = *header_possible;
    *header_possible = 0;
    if (first && n == 2 && strcmp(fields[0], "scene") == 0 && strcmp(fields[1], "template") == 0)
        return 0;
    if (n < 2 || fields[0][0] == '\0' || fields[1][0] == '\0')
        return bad(e, "not a pair (CSV: scene,template[,option=value...])");
    pair_option options[MAX_FIELDS];
    int count = 0;
    for (int k = 2; k < n; ++k) {
        const char *f = fields[k], *eq = strchr(f, '=');
        if (f[0] == '\0') continue;
        const size_t len = eq ? (size_t)(eq - f) : strlen(f);
        const char *letter = f + strspn(f, "-");
        /* A name starts with a letter: "0" is most likely the rest of an
         * unquoted value with commas. */
        if (!((*letter >= 'a' && *letter <= 'z') || (*letter >= 'A' && *letter <= 'Z')) ||
            letter >= f + len)
            return bad(e,
                       "'%s' is not OPTION=VALUE (quote a value with commas whole: "
                       "\"bounds=0,0,99,99\")",
                       f);
        pair_option *o = &options[count++];
        o->name = option_name(l, f, len);
        o->value = eq ? (char *)eq + 1 : NULL;
        o->off = 0;
        if (o->name == NULL) return bad(e, "out of memory");
    }
    return add(l, fields[0], fields[1], options, count, e->line) == 0 ? 0 : bad(e, "out of memory");
}

enum { MAX_MEMBERS = 64 };

static int json_pair_line(pair_list *l, const char *line, const line_error *e) {
    static const char form[] =
        "(JSON lines: {\"scene\": SCENE, \"template\": TEMPLATE, OPTION: "
        "VALUE...})";
    json_member m[MAX_MEMBERS];
    int n;
    char *out = take(l, strlen(line) + 1), why[256];
    if (out == NULL) return bad(e, "out of memory");
    if (json_line_parse(line, m, MAX_MEMBERS, &n, out, strlen(line) + 1, why, sizeof why) != 0)
        return bad(e, "%s", why);
    const char *files[2] = {NULL, NULL}, *const keys[2] = {"scene", "template"};
    pair_option options[MAX_MEMBERS];
    int count = 0;
    for (int k = 0; k < n; ++k) {
        int file = -1;
        for (int i = 0; i < 2; ++i)
            if (strcmp(m[k].key, keys[i]) == 0) file = i;
        if (file >= 0) {
            if (files[file] != NULL) return bad(e, "\"%s\" given twice", keys[file]);
            if (m[k].kind != JSON_STRING) return bad(e, "\"%s\" is not a string", keys[file]);
            files[file] = m[k].text;
            continue;
        }
        if (m[k].kind == JSON_NULL)
            return bad(e, "\"%s\": null is not an option's value", m[k].key);
        pair_option *o = &options[count++];
        o->name = option_name(l, m[k].key, strlen(m[k].key));
        o->value = m[k].text ? (char *)m[k].text : NULL;
        o->off = m[k].kind == JSON_FALSE;
        if (o->name == NULL) return bad(e, "out of memory");
    }
    for (int i = 0; i < 2; ++i)
        if (files[i] == NULL) return bad(e, "no \"%s\" %s", keys[i], form);
    if (files[0][0] == '\0' || files[1][0] == '\0') return bad(e, "an empty file name %s", form);
    return add(l, files[0], files[1], options, count, e->line) == 0 ? 0 : bad(e, "out of memory");
}

typedef enum { FORMAT_BLANKS, FORMAT_CSV, FORMAT_JSON } pairs_format;

static int named(const char *path, const char *ending) {
    const size_t n = strlen(path), m = strlen(ending);
    return n > m && strcasecmp(path + n - m, ending) == 0;
}

/* By the name; else by the first line that holds a pair: '{' JSON lines,
 * a comma CSV, else blank-separated. */
static pairs_format format_of(const char *path, const char *text) {
    if (named(path, ".csv")) return FORMAT_CSV;
    if (named(path, ".jsonl") || named(path, ".ndjson") || named(path, ".json")) return FORMAT_JSON;
    if (named(path, ".txt")) return FORMAT_BLANKS;
    for (const char *line = text; *line != '\0';) {
        const size_t n = strcspn(line, "\n");
        const char *at = line + strspn(line, " \t\r");
        if (at < line + n && *at != '#') {
            if (*at == '{') return FORMAT_JSON;
            return memchr(line, ',', n) != NULL ? FORMAT_CSV : FORMAT_BLANKS;
        }
        line += n + (line[n] == '\n');
    }
    return FORMAT_BLANKS;
}

int pairs_file_read(const char *path, pair_list *l, char *msg, size_t msg_size) {
    l->name = strcmp(path, "-") == 0 ? "standard input" : path;
    if ((l->text = read_whole(l, path, msg, msg_size)) == NULL) return -1;
    const pairs_format format = format_of(path, l->text);
    int header_possible = 1;
    line_error e = {l, 0, msg, msg_size};
    for (char *line = l->text, *next; line != NULL; line = next) {
        ++e.line;
        char *end = strchr(line, '\n');
        next = end ? end + 1 : NULL;
        if (end != NULL) *end = '\0';
        if (skipped(line)) continue;
        const int rc = format == FORMAT_JSON  ? json_pair_line(l, line, &e)
                       : format == FORMAT_CSV ? csv_line(l, line, &header_possible, &e)
                                              : blank_line(l, line, &e);
        if (rc != 0) return -1;
    }
    if (l->count == 0) {
        snprintf(msg, msg_size, "%s lists no pair", l->name);
        return -1;
    }
    return 0;
}
