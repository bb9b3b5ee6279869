// EVOREG_ASSERT(condition): an internal invariant, one that no input can
// break. Off in release builds (nothing is evaluated); on when the library
// is built with -DEVOREG_CHECKED (the sanitizer and budget test builds),
// where a broken one traps. A build may define EVOREG_ASSERT itself, e.g. to
// log on firmware. A failure an input could cause is a status instead.
#ifndef EVOREG_INVARIANT_H
#define EVOREG_INVARIANT_H

#ifndef EVOREG_ASSERT
#ifdef EVOREG_CHECKED
#define EVOREG_ASSERT(condition) ((condition) ? (void)0 : __builtin_trap())
#else
#define EVOREG_ASSERT(condition) ((void)0)
#endif
#endif

#endif
