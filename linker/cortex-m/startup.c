/* SPDX-License-Identifier: MIT */
/* Cortex-M startup (ARMv6-M, ARMv7-M and ARMv8-M mainline: M0+, M3, M4, M7, M33, M55),
 * freestanding, no libc.
 *
 * Vector table (.vectors, first in FLASH): initial SP = _stack_top, the reset handler, the
 * system exceptions (ARMv8-M's SecureFault in slot 7, reserved on ARMv6-M and ARMv7-M) and 32
 * external interrupts. The reset handler enables the FPU in an FPU or MVE build (__ARM_FP or
 * __ARM_FEATURE_MVE: -mfloat-abi=softfp or hard; MVE uses the FP registers, CPACR gates both),
 * copies .data from its flash load image, zeroes .bss, calls main() and hands its return value to qs_board_exit(). Every fault and unexpected exception or interrupt goes to one handler that
 * reads the stacked PC, LR and xPSR and calls qs_board_fault(). Both hooks are weak here (they
 * park the core, which is right for a board without a debugger); a test image or board
 * support package overrides them, e.g. tests/firmware/semihost.c reports over semihosting and
 * exits QEMU with a non-zero status. Symbols from linker/cortex-m/qshade_sections.ld. */
#include <stdint.h>

extern uint32_t _data_load[], _data_start[], _data_end[], _bss_start[], _bss_end[], _stack_top[];
int main(void);
void qs_reset_handler(void);
void qs_exception_entry(void);
void qs_exception_c(const uint32_t *frame, uint32_t ipsr);
void qs_board_exit(int code);
void qs_board_fault(const char *what, uint32_t pc, uint32_t lr, uint32_t xpsr);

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

/* The copy and clear loops stay loops in any build: with optimization and without
 * -ffreestanding the compiler would call memcpy/memset, which may not exist and whose .data and
 * .bss are not ready yet. */
#if defined(__clang__)
__attribute__((no_builtin("memcpy", "memset")))
#elif defined(__GNUC__)
__attribute__((optimize("no-tree-loop-distribute-patterns")))
#endif
void qs_reset_handler(void)
{
#if defined(__ARM_FP) || defined(__ARM_FEATURE_MVE)
    /* An FPU or MVE build (-mfloat-abi=softfp or hard): full access to CP10/CP11 (CPACR) before
     * any code runs, since the compiler may keep 64-bit integers in FPU registers or vectorize
     * integer loops with MVE. */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm volatile("dsb\n"
                   "isb" ::: "memory");
#endif
    for (uint32_t *s = _data_load, *d = _data_start; d < _data_end;) *d++ = *s++;
    for (uint32_t *d = _bss_start; d < _bss_end;) *d++ = 0;
    qs_board_exit(main());
    for (;;) {
    }
}

/* Exception number (IPSR) to a name: 2 NMI, 3 HardFault, 4 MemManage, 5 BusFault,
 * 6 UsageFault, 7 SecureFault (ARMv8-M), 11 SVCall, 12 DebugMon, 14 PendSV, 15 SysTick, 16+ IRQ. */
static const char *exception_name(uint32_t n)
{
    switch (n) {
    case 2: return "NMI";
    case 3: return "HardFault";
    case 4: return "MemManage";
    case 5: return "BusFault";
    case 6: return "UsageFault";
    case 7: return "SecureFault";
    case 11: return "SVCall";
    case 12: return "DebugMon";
    case 14: return "PendSV";
    case 15: return "SysTick";
    default: return n >= 16 ? "IRQ" : "reserved exception";
    }
}

/* frame: the exception stack frame r0, r1, r2, r3, r12, lr, pc, xpsr. */
void qs_exception_c(const uint32_t *frame, uint32_t ipsr)
{
    qs_board_fault(exception_name(ipsr & 0x1ffu), frame[6], frame[5], frame[7]);
    for (;;) {
    }
}

/* Pick the stack the frame was pushed on (EXC_RETURN bit 2), read IPSR, go to C. Thumb-1 only,
 * so it assembles for ARMv6-M too. */
__attribute__((naked)) void qs_exception_entry(void)
{
    __asm volatile("movs r0, #4\n"
                   "mov r1, lr\n"
                   "tst r0, r1\n"
                   "beq 1f\n"
                   "mrs r0, psp\n"
                   "b 2f\n"
                   "1: mrs r0, msp\n"
                   "2: mrs r1, ipsr\n"
                   "ldr r2, =qs_exception_c\n"
                   "bx r2\n"
                   ".ltorg\n");
}

#define QS_EXC qs_exception_entry
__attribute__((section(".vectors"), used)) static void (*const vectors[16 + 32])(void) = {
    (void (*)(void))(uintptr_t)_stack_top, qs_reset_handler,
    QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, 0, 0, 0, QS_EXC, QS_EXC, 0, QS_EXC, QS_EXC,
    QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC,
    QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC,
    QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC,
    QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC, QS_EXC};
