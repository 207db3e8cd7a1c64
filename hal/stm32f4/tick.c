/*
 * The control tick: a 32-bit timer's update interrupt (board.h: TIM5 on the
 * boards here) at rate_hz, with no
 * prescaler so that any rate dividing the timer clock is exact.
 */
#include "hal_tick.h"

#include <stddef.h>

#include "board.h"
#include "clock_tree.h"
#include "hal_errors.h"
#include "regs_core.h"

/* Above this the control law has less than 8400 cycles per tick. */
#define MAX_RATE_HZ 20000u

typedef struct {
    tim_regs *tim;
    rcc_gate gate;
    uint32_t irq;
    uint32_t priority;
} tick_config;

static const tick_config config = {
    .tim = BOARD_TICK_TIM,
    .gate = BOARD_TICK_GATE,
    .irq = BOARD_TICK_IRQ,
    .priority = BOARD_PRIO_TICK,
};

/* Written by hal_tick_start before the interrupt is enabled. */
static hal_tick_handler tick_handler;

void BOARD_TICK_HANDLER(void);

int hal_tick_start(uint32_t rate_hz, hal_tick_handler handler)
{
    const uint32_t timer_hz = board_timer_hz(config.gate.bus);
    if (handler == NULL || rate_hz == 0u || rate_hz > MAX_RATE_HZ || timer_hz % rate_hz != 0u) {
        return HAL_EINVAL;
    }
    tick_handler = handler;
    rcc_enable(config.gate);
    tim_regs *tim = config.tim;
    tim->CR1 = 0;
    tim->PSC = 0;
    tim->ARR = timer_hz / rate_hz - 1u;
    tim->CR1 = TIM_CR1_URS; /* only overflows raise the update flag */
    tim->EGR = TIM_EGR_UG;  /* load PSC and ARR now */
    tim->SR = 0;
    tim->DIER = TIM_DIER_UIE;
    nvic_enable_irq(config.irq, config.priority);
    tim->CR1 = TIM_CR1_URS | TIM_CR1_CEN;
    return HAL_OK;
}

void hal_tick_stop(void)
{
    config.tim->CR1 = 0;
    config.tim->DIER = 0;
    nvic_disable_irq(config.irq);
}

void BOARD_TICK_HANDLER(void)
{
    /* Clear first: the write must reach the timer before the exception
     * returns, or the interrupt fires again at once. */
    config.tim->SR = ~TIM_SR_UIF;
    (void)config.tim->SR;
    if (board_tick_begin_T != NULL && !board_tick_begin_T()) {
        return;
    }
    tick_handler();
}
