/* Minimal Cortex-M startup: vector table, reset handler (copy .data, zero .bss, call main),
 * fault handlers that park the core. Freestanding; no libc. */
#include <stdint.h>

extern uint32_t _data_load[], _data_start[], _data_end[], _bss_start[], _bss_end[], _stack_top[];
int main(void);
void qs_reset_handler(void);
void qs_fault_handler(void);

void qs_fault_handler(void)
{
    for (;;) {
    }
}

void qs_reset_handler(void)
{
    for (uint32_t *s = _data_load, *d = _data_start; d < _data_end;) *d++ = *s++;
    for (uint32_t *d = _bss_start; d < _bss_end;) *d++ = 0;
    (void)main();
    for (;;) {
    }
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)_stack_top, qs_reset_handler, qs_fault_handler, qs_fault_handler,
    qs_fault_handler, qs_fault_handler, qs_fault_handler, 0, 0, 0, 0, qs_fault_handler,
    qs_fault_handler, 0, qs_fault_handler, qs_fault_handler};
