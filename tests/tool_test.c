#include "tool_test.h"

#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

char tool_out[1 << 17], tool_err[1 << 14];

void tool_expand(const char *text, char *buf, size_t size) {
    size_t at = 0;
    for (const char *p = text; *p != '\0' && at + sizeof scratch + 1 < size; ++p) {
        if (p[0] == '%' && p[1] == 'S') {
            at += (size_t)snprintf(buf + at, size - at, "%s", scratch);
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
    argv[argc++] = tool;
    for (char *w = strtok(words, " "); w != NULL && argc < 127; w = strtok(NULL, " "))
        argv[argc++] = w;
    argv[argc] = NULL;
    char out_path[128], err_path[128];
    snprintf(out_path, sizeof out_path, "%s/stdout", scratch);
    snprintf(err_path, sizeof err_path, "%s/stderr", scratch);
    fflush(NULL);
    const pid_t child = fork();
    if (child < 0) return -1;
    if (child == 0) {
        const int in = open(input ? input : "/dev/null", O_RDONLY);
        const int o = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || o < 0 || e < 0) _exit(125);
        dup2(in, 0), dup2(o, 1), dup2(e, 2);
        execv(tool, argv);
        _exit(126);
    }
    int status;
    if (waitpid(child, &status, 0) != child) return -1;
    read_text(out_path, tool_out, sizeof tool_out);
    read_text(err_path, tool_err, sizeof tool_err);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
