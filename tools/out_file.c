#define _POSIX_C_SOURCE 200809L
#include "out_file.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

/* The temporary files open now, so that a command killed by a signal
 * (Ctrl-C, a closed pipe) removes them too: unlink is async-signal-safe. */
#define MAX_OPEN 8
static char *volatile open_temps[MAX_OPEN];

static void remove_temps_and_die(int sig) {
    for (int k = 0; k < MAX_OPEN; ++k)
        if (open_temps[k] != NULL) unlink(open_temps[k]);
    signal(sig, SIG_DFL);
    raise(sig);
}

static void track(char *temp_path, char *untrack) {
    static int handlers_installed;
    if (!handlers_installed) {
        const int signals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = remove_temps_and_die;
        sigemptyset(&sa.sa_mask);
        for (size_t k = 0; k < sizeof signals / sizeof signals[0]; ++k)
            sigaction(signals[k], &sa, NULL);
        handlers_installed = 1;
    }
    for (int k = 0; k < MAX_OPEN; ++k)
        if (open_temps[k] == untrack) {
            open_temps[k] = temp_path;
            return;
        }
}

static void clear(out_file *f) {
    if (f->temp_path != NULL) track(NULL, f->temp_path);
    free(f->path);
    free(f->temp_path);
    f->stream = NULL;
    f->path = f->temp_path = NULL;
}

int out_open(out_file *f, const char *path, char *err, size_t err_size) {
    static const char suffix[] = ".tmp-XXXXXX";
    f->stream = NULL;
    f->path = strdup(path);
    f->temp_path = malloc(strlen(path) + sizeof suffix);
    if (f->path == NULL || f->temp_path == NULL) {
        snprintf(err, err_size, "%s: out of memory", path);
        clear(f);
        return -1;
    }
    strcpy(f->temp_path, path);
    strcat(f->temp_path, suffix);
    const int fd = mkstemp(f->temp_path);
    if (fd < 0) {
        snprintf(err, err_size, "%s: cannot create: %s", path, strerror(errno));
        clear(f);
        return -1;
    }
    /* mkstemp makes the file 0600; give it the permissions a plain fopen would. */
    const mode_t mask = umask(0);
    umask(mask);
    (void)fchmod(fd, 0666 & ~mask);
    track(f->temp_path, NULL);
    f->stream = fdopen(fd, "wb");
    if (f->stream == NULL) {
        snprintf(err, err_size, "%s: cannot create: %s", path, strerror(errno));
        close(fd);
        unlink(f->temp_path);
        clear(f);
        return -1;
    }
    return 0;
}

int out_commit(out_file *f, char *err, size_t err_size) {
    const int failed = ferror(f->stream) != 0;
    const int closed = fclose(f->stream);
    f->stream = NULL;
    if (failed || closed != 0) {
        snprintf(err, err_size, "%s: write failed: %s", f->path, strerror(errno));
    } else if (rename(f->temp_path, f->path) != 0) {
        snprintf(err, err_size, "%s: cannot rename into place: %s", f->path, strerror(errno));
    } else {
        clear(f);
        return 0;
    }
    unlink(f->temp_path);
    clear(f);
    return -1;
}

void out_abort(out_file *f) {
    if (f->temp_path == NULL) return;
    if (f->stream != NULL) fclose(f->stream);
    unlink(f->temp_path);
    clear(f);
}

int out_check_name(const char *path, const char *ext, const char *format, char *err,
                   size_t err_size) {
    const char *slash = strrchr(path, '/');
    const char *name = slash ? slash + 1 : path;
    const char *dot = strrchr(name, '.');
    /* A name without an extension claims no format; a leading dot is a
     * hidden file's, not an extension. */
    if (dot == NULL || dot == name || strcasecmp(dot + 1, ext) == 0) return 0;
    snprintf(err, err_size, "%s: the file is written as %s, so its name must end in .%s", path,
             format, ext);
    return -1;
}
