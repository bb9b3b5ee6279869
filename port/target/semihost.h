// ARM semihosting (bkpt 0xAB on M-profile): text out and the exit status,
// which QEMU passes back to the shell.
#ifndef EVOREG_PORT_SEMIHOST_H
#define EVOREG_PORT_SEMIHOST_H

extern "C" {
void semihost_write(const char *text);
[[noreturn]] void semihost_exit(int status);
}

#endif
