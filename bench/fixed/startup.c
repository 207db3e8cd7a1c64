/*
 * Reset and fault vectors of the bench image: copy .data, clear .bss, run
 * bench_main, report its status through semihosting. A fault ends the run
 * with a failure status instead of hanging QEMU.
 */
#include <stdint.h>
#include <string.h>

#include "semihost.h"

/* Linker-script symbols (bench/fixed/link.ld): addresses, not objects. */
extern uint32_t __data_start[], __data_end[], __data_load[], __bss_start[], __bss_end[], __stack_top[];

int bench_main(void);
void reset_handler(void);

static void fault_handler(void)
{
    sh_puts("bench: fault\n");
    sh_exit(1);
}

__attribute__((section(".isr_vector"), used)) static void (*const vectors[])(void) = {
    (void (*)(void))__stack_top, /* initial stack pointer */
    reset_handler,
    fault_handler, /* NMI */
    fault_handler, /* HardFault */
    fault_handler, /* MemManage */
    fault_handler, /* BusFault */
    fault_handler, /* UsageFault */
};

void reset_handler(void)
{
    memcpy(__data_start, __data_load, (size_t)((uintptr_t)__data_end - (uintptr_t)__data_start));
    memset(__bss_start, 0, (size_t)((uintptr_t)__bss_end - (uintptr_t)__bss_start));
    sh_exit(bench_main());
}
