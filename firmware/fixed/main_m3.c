/*
 * main of the FPU-less image (STM32F205, Cortex-M3): clocks, peripherals,
 * the fixed-point application (app_q.h), its control tick, then the
 * background loop - firmware/main.c's sequence with app_q in place of app.
 * Build-time options: board_main.h's.
 */
#include "board_main.h"
#include "fixed/app_q.h"
#include "hal.h"

static app_q the_app;

/* Context: control-timer interrupt; integer only (firmware_m3.mk checks
 * that no soft-float routine is reachable from TIM5_IRQHandler). */
static void control_tick(void)
{
    app_q_control_tick(&the_app);
}

/* firmware/main.c's bring_up, on app_q. */
__attribute__((noinline)) static void bring_up(void)
{
    hal_clock_status clock;
    hal_clock_init(&clock);
    board_require(hal_servo_init(FW_PWM_HZ));
    board_require(hal_encoder_init());
    board_require(hal_uart_init(FW_UART_BAUD));
    app_q_config cfg;
    board_require(app_q_config_default(&cfg));
    cfg.sysclk_hz = clock.sysclk_hz;
    /* A parameter set that would not convert latches APP_FAULT_PARAMS:
     * the board still runs, servo off, and status says so. */
    (void)app_q_init(&the_app, &cfg);
    board_require(hal_watchdog_start(FW_WATCHDOG_MS));
    board_require(hal_tick_start(cfg.control_hz, control_tick));
}

int main(void)
{
    bring_up();
    for (;;) {
        app_q_background(&the_app);
        if (app_q_healthy(&the_app)) {
            hal_watchdog_refresh();
        }
        hal_wait_for_interrupt();
    }
}
