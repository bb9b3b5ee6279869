// The runner's output on the boards: semihosting.
#include "../runner.h"
#include "semihost.h"

extern "C" void runner_write(const char *text) { semihost_write(text); }
