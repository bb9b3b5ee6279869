// Reset and fault handlers, the vector table, and the three memory functions
// GCC may call: all a freestanding test image needs. No C library; no
// constructors run (library objects are trivially constructible).
#include <stddef.h>
#include <stdint.h>

#include "semihost.h"

extern "C" {

extern uint32_t __etext_data, __data_start, __data_end, __bss_start, __bss_end, __stack_top;
int main(int argc, char **argv);

// The stack below the handler's own frame is painted, so that the runner
// can report how deep it ever went (stack_high_water()).
constexpr uint32_t kPaint = 0xA5A5A5A5u;

[[noreturn]] void Reset_Handler(void) {
    const uint32_t *src = &__etext_data;
    for (uint32_t *dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
    for (uint32_t *dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
    // Up to 64 bytes below this frame's own stack pointer.
    const uintptr_t sp = reinterpret_cast<uintptr_t>(__builtin_frame_address(0)) - 64;
    for (uint32_t *p = &__bss_end; reinterpret_cast<uintptr_t>(p) < sp;) *p++ = kPaint;
    semihost_exit(main(0, nullptr));
}

uint32_t stack_high_water(void) {
    const uint32_t *p = &__bss_end;
    while (p < &__stack_top && *p == kPaint) ++p;
    return static_cast<uint32_t>(reinterpret_cast<uintptr_t>(&__stack_top) - reinterpret_cast<uintptr_t>(p));
}

[[noreturn]] void Fault_Handler(void) {
    semihost_write("fault\n");
    semihost_exit(99);
}

// SysTick's interrupt, taken only by a firmware that enables it (the
// whole-registration benchmark counts the timer's wraps): a weak default.
__attribute__((weak)) void SysTick_Handler(void) {}

__attribute__((section(".vectors"), used)) const void *const vectors[16] = {
    &__stack_top, reinterpret_cast<const void *>(Reset_Handler),
    reinterpret_cast<const void *>(Fault_Handler), reinterpret_cast<const void *>(Fault_Handler),
    reinterpret_cast<const void *>(Fault_Handler), reinterpret_cast<const void *>(Fault_Handler),
    reinterpret_cast<const void *>(Fault_Handler), nullptr, nullptr, nullptr, nullptr, nullptr,
    nullptr, nullptr, nullptr, reinterpret_cast<const void *>(SysTick_Handler),
};

// Byte loops; this file is compiled with -fno-tree-loop-distribute-patterns
// so that GCC does not turn them back into calls to themselves.
void *memcpy(void *dst, const void *src, size_t n) {
    unsigned char *d = static_cast<unsigned char *>(dst);
    const unsigned char *s = static_cast<const unsigned char *>(src);
    while (n--) *d++ = *s++;
    return dst;
}

void *memmove(void *dst, const void *src, size_t n) {
    unsigned char *d = static_cast<unsigned char *>(dst);
    const unsigned char *s = static_cast<const unsigned char *>(src);
    if (d < s) {
        while (n--) *d++ = *s++;
    } else {
        while (n--) d[n] = s[n];
    }
    return dst;
}

void *memset(void *dst, int c, size_t n) {
    unsigned char *d = static_cast<unsigned char *>(dst);
    while (n--) *d++ = static_cast<unsigned char>(c);
    return dst;
}

}  // extern "C"
