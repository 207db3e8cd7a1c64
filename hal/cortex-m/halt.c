/* The board's halt: servo off, interrupts masked, wait. A started
 * independent watchdog then resets the chip into the safe state (servo off
 * is the default after reset) and hal_reset_cause() reports it;
 * without one, the core waits for a debugger, which can still read the
 * fault registers. A loop rather than an immediate reset, so that a fault
 * cannot turn into a silent reset storm. */
#include "hal_halt.h"

#include "hal_servo.h"

_Noreturn void hal_halt_I(enum hal_halt_reason reason)
{
    (void)reason;
    __asm volatile("cpsid i" ::: "memory");
    hal_servo_off_I();
    for (;;) {
        __asm volatile("wfi");
    }
}
