/*
 * Reset and the vector table of the STM32F205 (RM0033 table 20: 16 system
 * exceptions, then 81 device interrupts - the F405's list without its
 * FPU interrupt). A Cortex-M3 has no FPU: nothing to enable (the M4F's
 * hal/stm32f4/startup.c grants CP10/CP11 first), and no stack paint (this
 * image has no high-water mark): reset goes straight to the C run time
 * (hal/cortex-m/c_runtime.h).
 *
 * The drivers of this image use two device interrupts, USART1 (37) and
 * TIM5 (50); they and the system exceptions are weak aliases of
 * Default_Handler that a driver overrides by defining the name. Every
 * other device slot is Default_Handler itself: an interrupt nobody
 * enabled, and a fault, leave the servo off and halt (hal_halt_I).
 */
#include "chip.h"
#include "hal_halt.h"
#include "hal_servo.h"
#include "vectors.h"

CORTEX_M_SYSTEM_HANDLERS;
WEAK_HANDLER(USART1_IRQHandler);
WEAK_HANDLER(TIM5_IRQHandler);

#define DEVICE_IRQS 81
#define VECTOR_COUNT (16 + DEVICE_IRQS)

/* A device slot nobody claims (GNU C's range designators fill them). */
#define UNUSED_IRQ Default_Handler

__attribute__((section(".isr_vector"), used)) static const vector vectors[VECTOR_COUNT] = {
    CORTEX_M_SYSTEM_VECTORS,
    [16 ... 16 + IRQ_USART1 - 1] = UNUSED_IRQ,
    [16 + IRQ_USART1] = USART1_IRQHandler,
    [16 + IRQ_USART1 + 1 ... 16 + IRQ_TIM5 - 1] = UNUSED_IRQ,
    [16 + IRQ_TIM5] = TIM5_IRQHandler,
    [16 + IRQ_TIM5 + 1 ... 16 + DEVICE_IRQS - 1] = UNUSED_IRQ,
};
_Static_assert(sizeof vectors == 4u * (16u + 81u), "STM32F205 has 81 device interrupts");

__attribute__((noreturn)) void Reset_Handler(void)
{
    c_runtime_start();
}

void Default_Handler(void)
{
    hal_servo_off_I();
    hal_halt_I(HAL_HALT_UNEXPECTED_IRQ);
}
