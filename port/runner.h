// The on-target test runner: the same test source runs on the host and on
// the emulated boards, with no C library. Each test function calls CHECK;
// run() counts a test as passed when all its checks held, and finish()
// prints "N passed, N failed" and returns the exit status.
#ifndef EVOREG_PORT_RUNNER_H
#define EVOREG_PORT_RUNNER_H

#include <stdint.h>

// Provided by the platform: write a NUL-terminated string, and (optional,
// weak) report platform figures before the summary line.
extern "C" void runner_write(const char *text);
extern "C" void runner_platform_report(void) __attribute__((weak));

namespace runner {

void write_int(int64_t v);
void check(bool ok, const char *what, const char *file, int line);
void run(void (*test)(), const char *name);
int finish();

}  // namespace runner

#define CHECK(cond) runner::check((cond), #cond, __FILE__, __LINE__)
#define CHECK_EQ(a, b) runner::check((a) == (b), #a " == " #b, __FILE__, __LINE__)

#endif
