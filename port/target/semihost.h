/* ARM semihosting (bkpt 0xAB on M-profile): text out and the exit status,
 * which QEMU passes back to the shell. C and C++. */
#ifndef EVOREG_PORT_SEMIHOST_H
#define EVOREG_PORT_SEMIHOST_H

#ifdef __cplusplus
extern "C" {
#endif

void semihost_write(const char *text);
__attribute__((noreturn)) void semihost_exit(int status);

#ifdef __cplusplus
}
#endif

#endif
