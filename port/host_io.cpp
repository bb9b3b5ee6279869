// The runner's output on the host build of the target tests.
#include <stdio.h>

#include "runner.h"

extern "C" void runner_write(const char *text) { fputs(text, stdout); }
