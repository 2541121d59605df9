/* SPDX-License-Identifier: MIT */
/* Image support for the tests/firmware images (not library code): semihosting calls, the
 * platform output of the test set (fwt_out), the board hooks qs_board_exit / qs_board_fault
 * (weak in linker/cortex-m/startup.c and linker/riscv/trap.c) and the stack high-water mark.
 * Exit status: main's value; 3 after a fault (reported as "FAULT <what> pc=... a=... b=...":
 * Cortex-M a = stacked LR, b = xPSR; RISC-V a = mtval, b = mcause). */
#include "semihost.h"

#include <stddef.h>
#include "fwt.h"

#define SYS_WRITE0 0x04u
#define SYS_EXIT_EXTENDED 0x20u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

#if defined(__riscv)
/* QEMU recognises the semihosting ebreak only between these two instructions, uncompressed
 * and on one page: its own 16-byte aligned function. */
uint32_t sh_call(uint32_t op, const void *arg);
__asm__(".section .text.sh_call, \"ax\", @progbits\n"
        ".balign 16\n"
        ".globl sh_call\n"
        "sh_call:\n"
        ".option push\n"
        ".option norvc\n"
        "slli zero, zero, 0x1f\n"
        "ebreak\n"
        "srai zero, zero, 7\n"
        ".option pop\n"
        "ret\n");
#elif defined(__arm__)
static uint32_t sh_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}
#else
#error "semihost.c: ARM or RISC-V only"
#endif

void sh_write0(const char *s) { (void)sh_call(SYS_WRITE0, s); }

void sh_exit(int code)
{
    const uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)code};
    (void)sh_call(SYS_EXIT_EXTENDED, block);
    for (;;) {
    }
}

void fwt_out(const char *s)
{
    char buf[200];
    size_t n = 0;
    while (*s && n + 2 < sizeof buf) buf[n++] = *s++;
    buf[n++] = '\n';
    buf[n] = 0;
    sh_write0(buf);
}

void qs_board_exit(int code);
void qs_board_fault(const char *what, uint32_t pc, uint32_t lr, uint32_t xpsr);

void qs_board_exit(int code) { sh_exit(code); }

void qs_board_fault(const char *what, uint32_t pc, uint32_t lr, uint32_t xpsr)
{
    fwt_line l;
    fwt_line_start(&l, "FAULT ");
    fwt_line_str(&l, what);
    fwt_line_str(&l, " pc=");
    fwt_line_hex(&l, pc);
    fwt_line_str(&l, " a=");
    fwt_line_hex(&l, lr);
    fwt_line_str(&l, " b=");
    fwt_line_hex(&l, xpsr);
    fwt_line_emit(&l);
    sh_exit(3);
}

/* ---- stack high-water mark ---------------------------------------------------------------- */

extern uint32_t _stack_limit[], _stack_top[];
#define STACK_PATTERN 0x5a17c0deu

static uint32_t *stack_pointer(void)
{
    uint32_t *sp;
#if defined(__riscv)
    __asm__ volatile("mv %0, sp" : "=r"(sp));
#else
    __asm__ volatile("mov %0, sp" : "=r"(sp));
#endif
    return sp;
}

void fwt_stack_paint(void)
{
    volatile uint32_t *p = _stack_limit, *end = stack_pointer() - 32;
    while (p < end) *p++ = STACK_PATTERN;
}

uint32_t fwt_stack_used(void)
{
    const volatile uint32_t *p = _stack_limit;
    while (p < _stack_top && *p == STACK_PATTERN) p++;
    return (uint32_t)((uintptr_t)_stack_top - (uintptr_t)p);
}
