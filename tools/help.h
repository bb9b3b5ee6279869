/* The tool's help texts. Each is also a fenced block of the manual,
 * tools/evoreg.1.md (the overview is its SYNOPSIS and the README's usage
 * block); tests/test_tool_cli.c checks that the three agree. */
#ifndef EVOREG_TOOL_HELP_H
#define EVOREG_TOOL_HELP_H

/* The overview (`evoreg --help`). */
extern const char help_overview[];

/* The help of a command (`evoreg COMMAND --help`); NULL if unknown. */
const char *help_command(const char *command);

/* The commands that take option ("register and batch"); NULL if none. */
const char *help_option_commands(const char *option);

#endif
