/* The tool's bitmap font (5x7 pixels a glyph, one column of space after). */
#ifndef EVOREG_TOOL_FONT_H
#define EVOREG_TOOL_FONT_H

#include <stdint.h>

#define FONT_WIDTH 5
#define FONT_HEIGHT 7
#define FONT_ADVANCE 6 /* pixels from one glyph's left edge to the next's */

/* The rows of c's glyph (bit 4 = leftmost pixel); small letters give their
 * capitals and characters without a glyph give '?'. Never NULL. */
const uint8_t *font_glyph(char c);

#endif
