/*
 * A board image that fails on purpose, for qemu-test: the semihosting
 * command line names the failure, and the fault path must leave the servo
 * off and end the emulation with the matching hal_halt_reason.
 *   fault    an undefined instruction: UsageFault is disabled, so it
 *            escalates to HardFault (status 3)
 *   irq      an enabled interrupt nobody handles (WWDG, IRQ 0): the
 *            weak default handler (status 4)
 *   return   main returns (status 5)
 */
#include <string.h>

#include "chip.h"
#include "hal_servo.h"
#include "semihost.h"

#define WWDG_IRQ 0u

int main(void)
{
    static char cmdline[64];
    if (semihost_cmdline(cmdline, sizeof cmdline) != 0) {
        return 0;
    }
    const char *what = strrchr(cmdline, ' ');
    what = what != NULL ? what + 1 : cmdline;
    if (hal_servo_init(20000u) != 0) {
        return 0;
    }
    hal_servo_set_I(HAL_SERVO_DUTY_MAX / 2);
    if (strcmp(what, "fault") == 0) {
        __asm volatile("udf #0");
    } else if (strcmp(what, "irq") == 0) {
        nvic_enable_irq(WWDG_IRQ, 1u);
        NVIC->ISPR[0] = 1u << WWDG_IRQ;
        __asm volatile("dsb\n\tisb" ::: "memory");
    }
    return 0;
}
