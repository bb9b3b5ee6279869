/* The example's board: mps2-an386 (Cortex-M4) under qemu-system-arm.
 * Text goes out by semihosting; instructions are counted with SysTick,
 * which ticks at the 25 MHz system clock while QEMU's -icount shift=0
 * retires one instruction per ns: 40 instructions a tick (a real board
 * would read its cycle counter, DWT->CYCCNT, instead). Startup, the vector
 * table and the stack paint are port/target/startup.cpp's. */
#include "board.h"

#include "../target/semihost.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static volatile uint32_t wraps;
static int running;

/* The 24-bit counter's wraps (overrides startup.cpp's weak handler). */
void SysTick_Handler(void);
void SysTick_Handler(void) { wraps = wraps + 1u; }

void board_write(const char *text) { semihost_write(text); }

uint64_t board_instructions(void) {
    uint32_t w, v;
    if (!running) {
        SYST_RVR = 0xFFFFFFu;
        SYST_CVR = 0;
        SYST_CSR = 7; /* enable, interrupt, processor clock */
        while (SYST_CVR == 0) {
        }
        running = 1;
    }
    do {
        w = wraps;
        v = SYST_CVR;
    } while (w != wraps);
    return (((uint64_t)w << 24) + (0xFFFFFFu - v)) * 40u;
}

uint32_t stack_high_water(void); /* startup.cpp */

int64_t board_stack_used(void) { return stack_high_water(); }
