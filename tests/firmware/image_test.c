/* SPDX-License-Identifier: MIT */
/* Test image: the firmware test set (fwt.h) over semihosting; exit status 0 when every line
 * was produced without failure, 1 otherwise (3 after a fault, see semihost.c). The run
 * script compares the lines with the host program's. FWT_IMAGE_FLAGS: FWT_SET_SMALL for the
 * 16 KB micro:bit image. */
#include "fwt.h"
#include "semihost.h"

#ifndef FWT_IMAGE_FLAGS
#define FWT_IMAGE_FLAGS 0u
#endif

extern uint32_t _stack_limit[], _stack_top[];

int main(void)
{
    fwt_stack_paint();
    unsigned fails = fwt_run(FWT_IMAGE_FLAGS);
    uint32_t used = fwt_stack_used();
    fwt_line l;
    fwt_line_start(&l, "info stack-bytes ");
    fwt_line_dec(&l, used);
    fwt_line_emit(&l);
    /* the painted area reached the end of .bss: the stack may have overwritten it */
    if (used + 64 >= (uint32_t)((uintptr_t)_stack_top - (uintptr_t)_stack_limit)) {
        fwt_out("FAIL stack: the stack reached .bss (no room left in RAM)");
        return 1;
    }
    return fails ? 1 : 0;
}
