#define _XOPEN_SOURCE 700 /* realpath, mkdtemp */
#include "tool_test.h"

#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

char tool_path[512];
char tool_scratch[64];
char tool_out[1 << 17], tool_err[1 << 14];

int tool_test_begin(const char *argv0, const char *prefix) {
    char path[512];
    snprintf(path, sizeof path, "%s", argv0);
    char *slash = strrchr(path, '/');
    if (slash == NULL || (size_t)(slash - path) + sizeof "/../evoreg" > sizeof path)
        return fprintf(stderr, "run me by my path\n"), -1;
    strcpy(slash, "/../evoreg");
    char *absolute = realpath(path, NULL);
    if (absolute == NULL) return perror(path), -1;
    snprintf(tool_path, sizeof tool_path, "%s", absolute);
    free(absolute);
    snprintf(tool_scratch, sizeof tool_scratch, "/tmp/%s-XXXXXX", prefix);
    if (mkdtemp(tool_scratch) == NULL) return perror("mkdtemp"), -1;
    return 0;
}

void tool_test_end(void) {
    char command[128];
    snprintf(command, sizeof command, "rm -rf %s", tool_scratch);
    if (system(command) != 0) fprintf(stderr, "could not remove %s\n", tool_scratch);
}

void tool_slurp(const char *path, char *buf, size_t size) {
    size_t n = 0;
    FILE *f = fopen(path, "rb");
    if (f != NULL) {
        n = fread(buf, 1, size - 1, f);
        fclose(f);
    }
    buf[n] = '\0';
}

void tool_expand(const char *text, char *buf, size_t size) {
    size_t at = 0;
    for (const char *p = text; *p != '\0' && at + sizeof tool_scratch + 1 < size; ++p) {
        if (p[0] == '%' && p[1] == 'S') {
            at += (size_t)snprintf(buf + at, size - at, "%s", tool_scratch);
            ++p;
        } else {
            buf[at++] = *p;
        }
    }
    buf[at] = '\0';
}

int tool_run(const char *input, const char *format, ...) {
    char line[4096], words[8192];
    va_list ap;
    va_start(ap, format);
    vsnprintf(line, sizeof line, format, ap);
    va_end(ap);
    tool_expand(line, words, sizeof words);
    char *argv[128];
    int argc = 0;
    argv[argc++] = tool_path;
    for (char *w = strtok(words, " "); w != NULL && argc < 127; w = strtok(NULL, " "))
        argv[argc++] = w;
    argv[argc] = NULL;
    char out_path[128], err_path[128];
    snprintf(out_path, sizeof out_path, "%s/stdout", tool_scratch);
    snprintf(err_path, sizeof err_path, "%s/stderr", tool_scratch);
    fflush(NULL);
    const pid_t child = fork();
    if (child < 0) return -1;
    if (child == 0) {
        const int in = open(input ? input : "/dev/null", O_RDONLY);
        const int o = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || o < 0 || e < 0) _exit(125);
        dup2(in, 0), dup2(o, 1), dup2(e, 2);
        execv(tool_path, argv);
        _exit(126);
    }
    int status;
    if (waitpid(child, &status, 0) != child) return -1;
    tool_slurp(out_path, tool_out, sizeof tool_out);
    tool_slurp(err_path, tool_err, sizeof tool_err);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
