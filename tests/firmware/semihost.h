/* SPDX-License-Identifier: MIT */
/* tests/firmware/semihost.h - image support (not library code): semihosting on ARM (BKPT
 * 0xAB, Cortex-M) and RISC-V (slli/ebreak/srai), the board hooks of the startup code, and a
 * stack high-water mark. */
#ifndef QSHADE_TESTS_FIRMWARE_SEMIHOST_H
#define QSHADE_TESTS_FIRMWARE_SEMIHOST_H

#include <stdint.h>

/* SYS_WRITE0: a NUL-terminated string to the debugger console (QEMU: stderr, or the
 * semihosting chardev). */
void sh_write0(const char *s);
/* SYS_EXIT_EXTENDED(ADP_Stopped_ApplicationExit, code): QEMU exits with status code. */
void sh_exit(int code);

/* Fill the free stack (from the end of .bss to just below the current stack pointer) with a
 * pattern; fwt_stack_used() then gives the deepest use since, in bytes. */
void fwt_stack_paint(void);
uint32_t fwt_stack_used(void);

#endif
