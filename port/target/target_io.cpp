// The runner's output on the boards: semihosting.
#include <stdint.h>

#include "../runner.h"
#include "semihost.h"

extern "C" void runner_write(const char *text) { semihost_write(text); }

extern "C" uint32_t stack_high_water(void);

// The deepest the stack went, painted at reset (startup.cpp).
extern "C" void runner_platform_report(void) {
    runner_write("stack used: ");
    runner::write_int(stack_high_water());
    runner_write(" bytes\n");
}
