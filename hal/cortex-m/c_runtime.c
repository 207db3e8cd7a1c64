#include "c_runtime.h"

#include "hal_servo.h"

void HardFault_Handler(void)
{
    hal_servo_off_I();
    hal_halt_I(HAL_HALT_FAULT);
}
