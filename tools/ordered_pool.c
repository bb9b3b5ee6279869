#define _POSIX_C_SOURCE 200809L
#include "ordered_pool.h"

#include <pthread.h>
#include <stdlib.h>

/* The items in flight: item k runs in slot k % window once k is less than
 * emitted + window, so that a slot is reused only after its last item was
 * handed back; ready[k % window] says run(k) has finished. */
typedef struct flight {
    const ordered_pool *p;
    unsigned char *slots;
    unsigned char *ready;
    size_t window, next, emitted;
    pthread_mutex_t lock;
    pthread_cond_t room, ready_one;
} flight;

typedef struct worker_arg {
    flight *f;
    void *state;
} worker_arg;

static void *slot_of(const flight *f, size_t k) {
    return f->slots + (k % f->window) * f->p->slot_size;
}

static void *worker(void *arg) {
    const worker_arg *a = arg;
    flight *f = a->f;
    pthread_mutex_lock(&f->lock);
    for (;;) {
        while (f->next < f->p->count && f->next >= f->emitted + f->window)
            pthread_cond_wait(&f->room, &f->lock);
        if (f->next >= f->p->count) break;
        const size_t k = f->next++;
        pthread_mutex_unlock(&f->lock);
        f->p->run(f->p->ctx, a->state, k, slot_of(f, k));
        pthread_mutex_lock(&f->lock);
        f->ready[k % f->window] = 1;
        if (k == f->emitted) pthread_cond_signal(&f->ready_one);
    }
    pthread_mutex_unlock(&f->lock);
    return NULL;
}

int ordered_pool_run(const ordered_pool *p) {
    const int asked = p->threads < 1 ? 1 : p->threads;
    /* Four a thread: enough that a slow item holds up none of the others
     * for long, few enough that the slots stay small. */
    flight f = {p,
                NULL,
                NULL,
                asked == 1 ? 1 : 4 * (size_t)asked,
                0,
                0,
                PTHREAD_MUTEX_INITIALIZER,
                PTHREAD_COND_INITIALIZER,
                PTHREAD_COND_INITIALIZER};
    f.slots = malloc(f.window * p->slot_size);
    f.ready = calloc(f.window, 1);
    pthread_t *ids = malloc((size_t)asked * sizeof *ids);
    worker_arg *args = malloc((size_t)asked * sizeof *args);
    int started = 0;
    if (f.slots == NULL || f.ready == NULL || ids == NULL || args == NULL) {
        free(f.slots), free(f.ready), free(ids), free(args);
        return 0;
    }
    for (int t = 0; asked > 1 && t < asked; ++t) {
        args[t].f = &f;
        args[t].state = (unsigned char *)p->states + (size_t)t * p->state_size;
        if (pthread_create(&ids[t], NULL, worker, &args[t]) != 0) break;
        ++started;
    }
    if (started == 0) {
        /* One thread asked, or none could be started: in turn, here. */
        for (size_t k = 0; k < p->count; ++k) {
            p->run(p->ctx, p->states, k, f.slots);
            p->done(p->ctx, k, f.slots);
        }
    } else {
        pthread_mutex_lock(&f.lock);
        while (f.emitted < p->count) {
            while (!f.ready[f.emitted % f.window]) pthread_cond_wait(&f.ready_one, &f.lock);
            pthread_mutex_unlock(&f.lock);
            p->done(p->ctx, f.emitted, slot_of(&f, f.emitted));
            pthread_mutex_lock(&f.lock);
            f.ready[f.emitted % f.window] = 0;
            ++f.emitted;
            pthread_cond_broadcast(&f.room);
        }
        pthread_mutex_unlock(&f.lock);
        for (int t = 0; t < started; ++t) pthread_join(ids[t], NULL);
    }
    free(f.slots), free(f.ready), free(ids), free(args);
    return started > 0 ? started : 1;
}
