#include "runner.h"

namespace runner {

namespace {

int passed = 0, failed = 0;
bool current_ok = true;

}  // namespace

void write_int(int64_t v) {
    char text[24];
    int at = 23;
    text[at] = '\0';
    const bool negative = v < 0;
    uint64_t u = negative ? 0 - static_cast<uint64_t>(v) : static_cast<uint64_t>(v);
    do {
        text[--at] = static_cast<char>('0' + u % 10);
        u /= 10;
    } while (u != 0);
    if (negative) text[--at] = '-';
    runner_write(text + at);
}

void check(bool ok, const char *what, const char *file, int line) {
    if (ok) return;
    current_ok = false;
    runner_write("  check failed: ");
    runner_write(what);
    runner_write(" at ");
    runner_write(file);
    runner_write(":");
    write_int(line);
    runner_write("\n");
}

void run(void (*test)(), const char *name) {
    current_ok = true;
    test();
    runner_write(current_ok ? "[ ok ] " : "[FAIL] ");
    runner_write(name);
    runner_write("\n");
    (current_ok ? passed : failed) += 1;
}

int finish() {
    if (runner_platform_report != nullptr) runner_platform_report();
    write_int(passed);
    runner_write(" passed, ");
    write_int(failed);
    runner_write(" failed\n");
    return failed == 0 ? 0 : 1;
}

}  // namespace runner
