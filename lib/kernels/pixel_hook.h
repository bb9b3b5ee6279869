// Test builds only (make test's budget test): every pixel the kernels
// compare is reported, so that a test can count the work independently of
// the run's own accounting. The library proper has no hook.
#ifndef EVOREG_PIXEL_HOOK_H
#define EVOREG_PIXEL_HOOK_H

#include <stdint.h>

#ifdef EVOREG_PIXEL_HOOK
extern "C" void evoreg_pixel_hook(uint64_t pixels);
#define EVOREG_COUNT_PIXELS_(n) evoreg_pixel_hook(n)
#else
#define EVOREG_COUNT_PIXELS_(n) ((void)0)
#endif

#endif
