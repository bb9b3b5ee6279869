/* What the example firmware (find_part.c) needs from its board: text out,
 * an instruction counter and the stack's high-water mark. board_qemu.c
 * implements them on the emulated Cortex-M4 (semihosting, SysTick under
 * QEMU's -icount), board_host.c on the host (stdout; nothing counted). */
#ifndef EVOREG_EXAMPLE_BOARD_H
#define EVOREG_EXAMPLE_BOARD_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

void board_write(const char *text);
/* Instructions retired since the first call; 0 where none are counted. */
uint64_t board_instructions(void);
/* The deepest the stack has gone, in bytes; 0 where unknown. */
int64_t board_stack_used(void);

#ifdef __cplusplus
}
#endif

#endif
