/* SPDX-License-Identifier: MIT */
/* RV32 machine-mode startup (QEMU virt, -bios none): gp, sp, trap vector, copy .data from
 * its load image, zero .bss, main(), qs_board_exit(main's value). A trap (any exception or
 * interrupt: none are enabled) goes to qs_trap_c (trap.c) with mcause, mepc, mtval on a fresh
 * stack. Symbols from linker/riscv/virt.ld. */
    .section .text.init, "ax", @progbits
    .globl _start
_start:
    .option push
    .option norelax
    la gp, __global_pointer$
    .option pop
    la sp, _stack_top
    la t0, qs_trap_entry
    csrw mtvec, t0
    la a0, _data_load
    la a1, _data_start
    la a2, _data_end
1:  bgeu a1, a2, 2f
    lw t0, 0(a0)
    sw t0, 0(a1)
    addi a0, a0, 4
    addi a1, a1, 4
    j 1b
2:  la a1, _bss_start
    la a2, _bss_end
3:  bgeu a1, a2, 4f
    sw zero, 0(a1)
    addi a1, a1, 4
    j 3b
4:  call main
    call qs_board_exit
5:  j 5b

    .balign 4
    .globl qs_trap_entry
qs_trap_entry:
    csrr a0, mcause
    csrr a1, mepc
    csrr a2, mtval
    la sp, _stack_top
    call qs_trap_c
6:  j 6b
