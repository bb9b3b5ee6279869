/* The example's board on the host: stdout; nothing counted (callgrind
 * counts the host's instructions: make port-bench). */
#include <stdio.h>

#include "board.h"

void board_write(const char *text) { fputs(text, stdout); }

uint64_t board_instructions(void) { return 0; }

int64_t board_stack_used(void) { return 0; }
