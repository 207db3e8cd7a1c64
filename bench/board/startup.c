/*
 * Minimal start-up of the bench image: vector table, .data/.bss set-up,
 * FPU enabled, then bench_main(). Nothing here is shared with the firmware.
 */
#include <stdint.h>

#include "semihost.h"

extern uint32_t _data_start, _data_end, _data_load, _bss_start, _bss_end, _stack_top;

int bench_main(void);
void bench_reset(void);

static void bench_fault(void)
{
    semihost_write("bench: fault\n");
    semihost_exit(1);
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&_stack_top,
    bench_reset,
    bench_fault, /* NMI */
    bench_fault, /* HardFault */
    bench_fault, /* MemManage */
    bench_fault, /* BusFault */
    bench_fault, /* UsageFault */
};

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)

void bench_reset(void)
{
    const uint32_t *src = &_data_load;
    for (uint32_t *dst = &_data_start; dst < &_data_end;) {
        *dst++ = *src++;
    }
    for (uint32_t *dst = &_bss_start; dst < &_bss_end;) {
        *dst++ = 0u;
    }
    SCB_CPACR |= 0xFu << 20; /* CP10, CP11: full access to the FPU */
    __asm volatile("dsb\n\tisb" ::: "memory");
    semihost_exit(bench_main());
}
