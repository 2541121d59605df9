/* SPDX-License-Identifier: MIT */
/* Fault image: executes an undefined instruction, so the startup's fault handler must report
 * it over semihosting ("FAULT ...") and exit with status 3 (semihost.c). run.sh checks both:
 * this is the proof that a crash in a test image fails the test instead of hanging. */
#include "fwt.h"

int main(void)
{
    fwt_out("info fault image: executing an undefined instruction");
#if defined(__riscv)
    __asm__ volatile("unimp");
#else
    __asm__ volatile(".short 0xde00"); /* UDF #0 (Thumb), valid on ARMv6-M and ARMv7-M */
#endif
    return 0;
}
