#include "json_line.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* The parse: where it reads in line, where it writes in out. Every token
 * writes at most as many bytes as it reads, plus its NUL, so out needs no
 * more than the line's length and one. */
typedef struct parse {
    const char *line, *p;
    char *w, *end;
    char *msg;
    size_t msg_size;
} parse;

static int fail(parse *s, const char *what) {
    if (*s->p == '\0')
        snprintf(s->msg, s->msg_size, "not a JSON object: the line ends inside it");
    else
        snprintf(s->msg, s->msg_size, "not a JSON object: %s at column %d", what,
                 (int)(s->p - s->line) + 1);
    return -1;
}

static void skip_space(parse *s) {
    while (*s->p == ' ' || *s->p == '\t' || *s->p == '\r' || *s->p == '\n') ++s->p;
}

static int put(parse *s, char c) {
    if (s->w == s->end) return fail(s, "internal: no room");
    *s->w++ = c;
    return 0;
}

static int hex4(const char *p, uint32_t *v) {
    *v = 0;
    for (int i = 0; i < 4; ++i) {
        const char c = p[i];
        const int d = c >= '0' && c <= '9'   ? c - '0'
                      : c >= 'a' && c <= 'f' ? c - 'a' + 10
                      : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                             : -1;
        if (d < 0) return -1;
        *v = *v << 4 | (uint32_t)d;
    }
    return 0;
}

/* A \u escape at s->p (at its backslash), a surrogate pair whole, as UTF-8. */
static int put_escape_u(parse *s) {
    uint32_t cp, low;
    if (hex4(s->p + 2, &cp) != 0) return fail(s, "a \\u escape without four hex digits");
    if (cp == 0) return fail(s, "\\u0000 in a string");
    if (cp >= 0xDC00 && cp <= 0xDFFF) return fail(s, "a lone low surrogate");
    if (cp >= 0xD800 && cp <= 0xDBFF) {
        if (s->p[6] != '\\' || s->p[7] != 'u' || hex4(s->p + 8, &low) != 0 || low < 0xDC00 ||
            low > 0xDFFF)
            return fail(s, "a high surrogate without its low one");
        cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
        s->p += 6;
    }
    s->p += 6;
    int rc = 0;
    if (cp < 0x80) {
        rc |= put(s, (char)cp);
    } else if (cp < 0x800) {
        rc |= put(s, (char)(0xC0 | cp >> 6));
        rc |= put(s, (char)(0x80 | (cp & 0x3F)));
    } else if (cp < 0x10000) {
        rc |= put(s, (char)(0xE0 | cp >> 12));
        rc |= put(s, (char)(0x80 | (cp >> 6 & 0x3F)));
        rc |= put(s, (char)(0x80 | (cp & 0x3F)));
    } else {
        rc |= put(s, (char)(0xF0 | cp >> 18));
        rc |= put(s, (char)(0x80 | (cp >> 12 & 0x3F)));
        rc |= put(s, (char)(0x80 | (cp >> 6 & 0x3F)));
        rc |= put(s, (char)(0x80 | (cp & 0x3F)));
    }
    return rc;
}

/* A string at s->p, decoded to out (no NUL: the caller ends it). */
static int string_body(parse *s) {
    if (*s->p != '"') return fail(s, "'\"' expected");
    ++s->p;
    static const char escapes[] = "\"\"\\\\//b\bf\fn\nr\rt\t";
    for (;;) {
        const unsigned char c = (unsigned char)*s->p;
        if (c == '\0') return fail(s, "");
        if (c == '"') {
            ++s->p;
            return 0;
        }
        if (c < 0x20) return fail(s, "a control character in a string");
        if (c != '\\') {
            if (put(s, (char)c) != 0) return -1;
            ++s->p;
            continue;
        }
        if (s->p[1] == 'u') {
            if (put_escape_u(s) != 0) return -1;
            continue;
        }
        const char *e = s->p[1] != '\0' ? strchr(escapes, s->p[1]) : NULL;
        /* The table's pairs: a letter, then what it stands for. */
        if (e == NULL || (e - escapes) % 2 != 0) return fail(s, "a bad escape in a string");
        if (put(s, e[1]) != 0) return -1;
        s->p += 2;
    }
}

static int digits(parse *s) {
    if (*s->p < '0' || *s->p > '9') return fail(s, "a malformed number");
    while (*s->p >= '0' && *s->p <= '9')
        if (put(s, *s->p++) != 0) return -1;
    return 0;
}

/* A number by JSON's grammar, copied as written (no NUL). */
static int number_body(parse *s) {
    if (*s->p == '-' && put(s, *s->p++) != 0) return -1;
    if (s->p[0] == '0' && s->p[1] >= '0' && s->p[1] <= '9')
        return fail(s, "a number with a leading zero");
    if (digits(s) != 0) return -1;
    if (*s->p == '.' && (put(s, *s->p++) != 0 || digits(s) != 0)) return -1;
    if (*s->p == 'e' || *s->p == 'E') {
        if (put(s, *s->p++) != 0) return -1;
        if ((*s->p == '+' || *s->p == '-') && put(s, *s->p++) != 0) return -1;
        if (digits(s) != 0) return -1;
    }
    return 0;
}

static int word(parse *s, const char *w) {
    const size_t n = strlen(w);
    if (strncmp(s->p, w, n) != 0) return 0;
    s->p += n;
    return 1;
}

/* A string or a number (an array's item, or a member's value) to out. */
static int scalar_body(parse *s, json_kind *kind) {
    *kind = *s->p == '"' ? JSON_STRING : JSON_NUMBER;
    if (*kind == JSON_STRING) return string_body(s);
    if (*s->p != '-' && (*s->p < '0' || *s->p > '9')) return fail(s, "a value expected");
    return number_body(s);
}

/* Member m's value at s->p: its kind, and its text in out. */
static int value(parse *s, json_member *m) {
    m->text = NULL;
    if (word(s, "true"))
        m->kind = JSON_TRUE;
    else if (word(s, "false"))
        m->kind = JSON_FALSE;
    else if (word(s, "null"))
        m->kind = JSON_NULL;
    else if (*s->p == '{') {
        snprintf(s->msg, s->msg_size, "\"%s\": an object is not an option's value", m->key);
        return -1;
    } else if (*s->p == '[') {
        m->kind = JSON_ARRAY;
        m->text = s->w;
        ++s->p;
        skip_space(s);
        for (int first = 1; *s->p != ']'; first = 0) {
            if (!first) {
                if (*s->p != ',') return fail(s, "',' or ']' expected");
                ++s->p;
                skip_space(s);
                if (put(s, ',') != 0) return -1;
            }
            json_kind kind;
            if (*s->p != '"' && *s->p != '-' && (*s->p < '0' || *s->p > '9') && *s->p != '\0') {
                snprintf(s->msg, s->msg_size, "\"%s\": an array of strings and numbers only",
                         m->key);
                return -1;
            }
            if (scalar_body(s, &kind) != 0) return -1;
            skip_space(s);
        }
        ++s->p;
        return put(s, '\0');
    } else {
        m->text = s->w;
        if (scalar_body(s, &m->kind) != 0) return -1;
        return put(s, '\0');
    }
    /* true, false and null end where a word does. */
    if ((*s->p >= 'a' && *s->p <= 'z') || (*s->p >= '0' && *s->p <= '9'))
        return fail(s, "',' or '}' expected");
    return 0;
}

int json_line_parse(const char *line, json_member *members, int max, int *count, char *out,
                    size_t out_size, char *msg, size_t msg_size) {
    parse s = {line, line, out, out + out_size, msg, msg_size};
    *count = 0;
    skip_space(&s);
    if (*s.p != '{') return fail(&s, "'{' expected");
    ++s.p;
    skip_space(&s);
    for (int first = 1; *s.p != '}'; first = 0) {
        if (!first) {
            if (*s.p != ',') return fail(&s, "',' or '}' expected");
            ++s.p;
            skip_space(&s);
        }
        if (*count == max) {
            snprintf(msg, msg_size, "more than %d members", max);
            return -1;
        }
        json_member *m = &members[*count];
        m->key = s.w;
        if (string_body(&s) != 0 || put(&s, '\0') != 0) return -1;
        skip_space(&s);
        if (*s.p != ':') return fail(&s, "':' expected");
        ++s.p;
        skip_space(&s);
        if (value(&s, m) != 0) return -1;
        ++*count;
        skip_space(&s);
    }
    ++s.p;
    skip_space(&s);
    if (*s.p != '\0') return fail(&s, "text after it");
    return 0;
}
