/* The tool's commands; each takes the arguments after its name and returns
 * the exit status (cli.h). */
#ifndef EVOREG_TOOL_COMMANDS_H
#define EVOREG_TOOL_COMMANDS_H

int cmd_register(int argc, char **argv);
int cmd_batch(int argc, char **argv);
int cmd_synth(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_demo(int argc, char **argv);

#endif
