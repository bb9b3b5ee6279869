// The runner's output on the boards: semihosting.
#include <stdint.h>

#include "../runner.h"
#include "semihost.h"

extern "C" void runner_write(const char *text) { semihost_write(text); }

extern "C" uint32_t stack_high_water(void);
extern "C" uint32_t __bss_end, __stack_top;

// The deepest the stack went, painted at reset (startup.cpp). A stack that
// reached the last 16 bytes above .bss may have written over it (the
// images, the workspace): then nothing the tests saw can be trusted, and
// the run fails whatever they said.
extern "C" void runner_platform_report(void) {
    runner_write("stack used: ");
    const uint32_t used = stack_high_water();
    runner::write_int(used);
    runner_write(" bytes\n");
    const uint32_t room = uint32_t(reinterpret_cast<uintptr_t>(&__stack_top) - reinterpret_cast<uintptr_t>(&__bss_end));
    if (used + 16 > room) {
        runner_write("the stack reached .bss: the results are not valid\n");
        semihost_exit(1);
    }
}
