/* Items 0..count-1 run on worker threads, each thread with a state of its
 * own (batch's: a workspace and a scene), and handed back to the calling
 * thread one by one in their order, whatever order they finish in: the
 * caller prints them as if they had run one after the other. At most
 * `window` items are run ahead of the one the caller waits for, so that
 * the results held at once stay few however many items there are. */
#ifndef EVOREG_TOOL_ORDERED_POOL_H
#define EVOREG_TOOL_ORDERED_POOL_H

#include <stddef.h>

typedef struct ordered_pool {
    size_t count;
    int threads;  /* 1: every item on the calling thread, no thread started */
    void *states; /* threads of them, state_size bytes each */
    size_t state_size;
    size_t slot_size; /* what one item's run leaves for its `done` */
    /* On a worker: run item k with the thread's state into slot. */
    void (*run)(void *ctx, void *state, size_t k, void *slot);
    /* On the calling thread, k = 0, 1, ...: the slot run(k) filled. */
    void (*done)(void *ctx, size_t k, void *slot);
    void *ctx;
} ordered_pool;

/* Run every item: the threads that ran them (fewer than asked if the system
 * would start no more; with none, the calling thread runs them all), or 0
 * if there was no memory for the slots (nothing run). */
int ordered_pool_run(const ordered_pool *p);

#endif
