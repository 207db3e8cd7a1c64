/* The emulated board's halt: servo off, then end the emulation with the
 * reason as exit status, so a fault fails the test at once instead of
 * hanging until the timeout. */
#include "hal_halt.h"

#include "hal_servo.h"
#include "semihost.h"

_Noreturn void hal_halt_I(enum hal_halt_reason reason)
{
    __asm volatile("cpsid i" ::: "memory");
    hal_servo_off_I();
    if (reason != HAL_HALT_DONE) {
        semihost_write0("roll-replay: halted on a fault or a failed initialisation\n");
    }
    semihost_exit((uint32_t)reason);
}
