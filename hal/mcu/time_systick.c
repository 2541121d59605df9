/* SPDX-License-Identifier: MIT */
/* hal/mcu time: SysTick (ARMv6-M and ARMv7-M) as a free-running 24-bit down counter, polled.
 * Registers: CSR +0 (ENABLE bit 0, TICKINT 1, CLKSOURCE 2), RVR +4, CVR +8. */
#include "qshade_mcu.h"

#define SYST_CSR 0x0u
#define SYST_RVR 0x4u
#define SYST_CVR 0x8u
#define SYST_MASK 0x00FFFFFFu

static inline volatile uint32_t *reg(uintptr_t base, uint32_t off)
{
    return (volatile uint32_t *)(base + off);
}

/* Count the ticks since the last reading: (last - now) mod 2^24, exact while less than one
 * counter period passed. us += whole microseconds, rem keeps the rest (< ticks_per_us <= 1000),
 * so no 64-bit division: one 32-bit division a call. */
static uint64_t systick_now_us(void *ctx)
{
    qs_mcu_systick *st = ctx;
    uint32_t v = *reg(st->base, SYST_CVR) & SYST_MASK;
    uint32_t ticks = ((st->last - v) & SYST_MASK) + st->rem; /* < 2^24 + 1000 */
    st->last = v;
    uint32_t whole = ticks / st->ticks_per_us;
    st->rem = ticks - whole * st->ticks_per_us;
    st->us += whole;
    return st->us;
}

static void systick_delay_us(void *ctx, uint32_t us)
{
    uint64_t end = systick_now_us(ctx) + us + 1u; /* +1: the current microsecond is partial */
    while (systick_now_us(ctx) < end) {
    }
}

qs_err qs_mcu_time_init(qs_mcu_systick *st, uintptr_t base, uint32_t core_hz, qs_hal_time *t)
{
    if (!st || !t || !base) return QS_EINVAL;
    if (core_hz == 0 || core_hz % 1000000u != 0 || core_hz > 1000000000u) return QS_ERANGE;
    st->base = base;
    st->ticks_per_us = core_hz / 1000000u;
    st->rem = 0;
    st->us = 0;
    *reg(base, SYST_CSR) = 0;                /* stop while reprogramming */
    *reg(base, SYST_RVR) = SYST_MASK;        /* period 2^24 ticks */
    *reg(base, SYST_CVR) = 0;                /* any write clears the counter */
    *reg(base, SYST_CSR) = (1u << 2) | 1u;   /* core clock, enabled, no interrupt */
    st->last = *reg(base, SYST_CVR) & SYST_MASK;
    t->ctx = st;
    t->delay_us = systick_delay_us;
    t->now_us = systick_now_us;
    return QS_OK;
}
