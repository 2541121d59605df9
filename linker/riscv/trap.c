/* SPDX-License-Identifier: MIT */
/* RV32 trap reporting and the weak board hooks (the same ones as linker/cortex-m/startup.c):
 * qs_board_exit(code) after main, qs_board_fault(what, pc, a, b) on a trap with pc = mepc,
 * a = mtval, b = mcause. The weak versions park the hart; tests/firmware/semihost.c reports
 * over semihosting and exits QEMU non-zero. */
#include <stdint.h>

void qs_board_exit(int code);
void qs_board_fault(const char *what, uint32_t pc, uint32_t lr, uint32_t xpsr);
void qs_trap_c(uint32_t mcause, uint32_t mepc, uint32_t mtval);

__attribute__((weak)) void qs_board_exit(int code)
{
    (void)code;
    for (;;) {
    }
}

__attribute__((weak)) void qs_board_fault(const char *what, uint32_t pc, uint32_t lr, uint32_t xpsr)
{
    (void)what, (void)pc, (void)lr, (void)xpsr;
    for (;;) {
    }
}

static const char *cause_name(uint32_t c)
{
    if (c & 0x80000000u) return "interrupt";
    switch (c) {
    case 0: return "instruction address misaligned";
    case 1: return "instruction access fault";
    case 2: return "illegal instruction";
    case 3: return "breakpoint";
    case 4: return "load address misaligned";
    case 5: return "load access fault";
    case 6: return "store address misaligned";
    case 7: return "store access fault";
    case 11: return "ecall from M-mode";
    default: return "exception";
    }
}

void qs_trap_c(uint32_t mcause, uint32_t mepc, uint32_t mtval)
{
    qs_board_fault(cause_name(mcause), mepc, mtval, mcause);
    for (;;) {
    }
}
