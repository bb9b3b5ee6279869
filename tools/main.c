/* evoreg - the host tool: dispatches to the commands. Talks to the library
 * only through evoreg.h. Exit status: 0 ok, 1 registration failed or no
 * (reliable, complete) match, 2 bad usage or bad input. */
#include <stdio.h>
#include <string.h>

#include "../include/evoreg.h"
#include "cli.h"
#include "commands.h"
#include "help.h"

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
} command;

static const command commands[] = {
    {"register", cmd_register},
    {"batch", cmd_batch},
    {"synth", cmd_synth},
    {"bench", cmd_bench},
    {"demo", cmd_demo},
};

static int version(void) {
    const int v = evoreg_version();
    printf("evoreg %d.%d.%d (library %d.%d.%d)\n", EVOREG_VERSION_MAJOR, EVOREG_VERSION_MINOR,
           EVOREG_VERSION_PATCH, v / 10000, v / 100 % 100, v % 100);
    return EXIT_OK;
}

int main(int argc, char **argv) {
    if (argc >= 2 && strcmp(argv[1], "--version") == 0) return version();
    if (argc >= 2 && cli_is_help(argv[1])) {
        fputs(help_overview, stdout);
        return EXIT_OK;
    }
    for (size_t k = 0; argc >= 2 && k < sizeof commands / sizeof commands[0]; ++k) {
        if (strcmp(argv[1], commands[k].name) != 0) continue;
        /* --help and --version anywhere after the command, the first one
         * given deciding, whatever else is there. */
        for (int i = 2; i < argc; ++i) {
            if (strcmp(argv[i], "--version") == 0) return version();
            if (cli_is_help(argv[i])) {
                fputs(help_command(argv[1]), stdout);
                return EXIT_OK;
            }
        }
        return commands[k].run(argc - 2, argv + 2);
    }
    if (argc < 2) return cli_error(NULL, "no command given; try 'evoreg --help'");
    return cli_error(NULL, "%s: unknown command; try 'evoreg --help'", argv[1]);
}
