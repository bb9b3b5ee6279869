#define _XOPEN_SOURCE 700 /* realpath, mkdtemp */
#include "tool_support.h"

#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>
#include <stb_image.h>

char tool[512];
char scratch[64];
char out[1 << 16], err[1 << 16];

int tool_run_setup(const char *argv0, const char *scratch_template) {
    /* build/.../tests/test_x -> build/.../evoreg */
    snprintf(tool, sizeof tool, "%s", argv0);
    char *slash = strrchr(tool, '/');
    if (slash == NULL) return fprintf(stderr, "run me by my path\n"), 1;
    strcpy(slash, "/../evoreg");
    /* Absolute, so that the tool runs from any folder. */
    char *absolute = realpath(tool, NULL);
    if (absolute == NULL) return perror(tool), 1;
    snprintf(tool, sizeof tool, "%s", absolute);
    free(absolute);
    snprintf(scratch, sizeof scratch, "%s", scratch_template);
    if (mkdtemp(scratch) == NULL) return perror("mkdtemp"), 1;
    return 0;
}

void tool_run_cleanup(void) {
    char command[128];
    snprintf(command, sizeof command, "rm -rf %s", scratch);
    if (system(command) != 0) fprintf(stderr, "could not remove %s\n", scratch);
}

void read_text(const char *path, char *buf, size_t size) {
    FILE *f = fopen(path, "rb");
    size_t n = 0;
    if (f != NULL) {
        n = fread(buf, 1, size - 1, f);
        fclose(f);
    }
    buf[n] = '\0';
}

int tool_vrun(const char *dir, const char *input, const char *format, va_list ap) {
    char args[4096], command[8192];
    vsnprintf(args, sizeof args, format, ap);
    snprintf(command, sizeof command, "%s%s%s%s %s >%s/out 2>%s/err <%s", dir ? "cd " : "",
             dir ? dir : "", dir ? " && " : "", tool, args, scratch, scratch,
             input ? input : "/dev/null");
    const int status = system(command);
    char path[128];
    snprintf(path, sizeof path, "%s/out", scratch);
    read_text(path, out, sizeof out);
    snprintf(path, sizeof path, "%s/err", scratch);
    read_text(path, err, sizeof err);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(const char *format, ...) {
    va_list ap;
    va_start(ap, format);
    const int status = tool_vrun(NULL, NULL, format, ap);
    va_end(ap);
    return status;
}

int exists(const char *name) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", scratch, name);
    return access(path, F_OK) == 0;
}

unsigned char *load_image(const char *name, int channels, int *w, int *h) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", scratch, name);
    int ch;
    unsigned char *px = stbi_load(path, w, h, &ch, channels);
    if (px == NULL) fail_msg("%s: %s", path, stbi_failure_reason());
    return px;
}

void write_bytes(const char *name, const void *data, size_t n) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", scratch, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    fclose(f);
}

uint32_t rgb_at(const unsigned char *px, int w, int x, int y) {
    const unsigned char *p = px + 3 * ((size_t)y * (size_t)w + (size_t)x);
    return (uint32_t)p[0] << 16 | (uint32_t)p[1] << 8 | p[2];
}

double json_number(const char *json, const char *key) {
    char pattern[64];
    snprintf(pattern, sizeof pattern, "\"%s\": ", key);
    const char *at = strstr(json, pattern);
    if (at == NULL) fail_msg("no %s in %s", key, json);
    return strtod(at + strlen(pattern), NULL);
}
