#include "semihost.h"

#include <stdint.h>

namespace {

int semihost_call(int operation, const void *argument) {
    register int r0 asm("r0") = operation;
    register const void *r1 asm("r1") = argument;
    asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

constexpr int kWrite0 = 0x04;        // SYS_WRITE0: a NUL-terminated string
constexpr int kExitExtended = 0x20;  // SYS_EXIT_EXTENDED: {reason, status}
constexpr uint32_t kApplicationExit = 0x20026;

}  // namespace

extern "C" void semihost_write(const char *text) { semihost_call(kWrite0, text); }

extern "C" void semihost_exit(int status) {
    const uint32_t block[2] = {kApplicationExit, static_cast<uint32_t>(status)};
    semihost_call(kExitExtended, block);
    for (;;) {
    }
}
