/*
 * The board's main: clocks, peripherals, the application, the control tick,
 * then the background loop. The one application instance lives here, as a
 * static: the tick interrupt and the main loop share it only through the
 * app_* functions, which own the rules for that sharing (firmware/app.h).
 *
 * Build-time configuration: the control rate is the application's
 * (APP_CONTROL_HZ [1000], firmware/app_state.h); the peripherals' options
 * are board_main.h's.
 */
#include "app.h"
#include "board_main.h"
#include "hal.h"

static app the_app;

/* Context: control-timer interrupt. */
static void control_tick(void)
{
    app_control_tick(&the_app);
}

/* Clocks, peripherals, the application under its configuration, the
 * watchdog and the tick. Not inlined: the configuration's frame is gone
 * before the background loop runs, which bounds the stack. */
__attribute__((noinline)) static void bring_up(void)
{
    hal_clock_status clock;
    hal_clock_init(&clock);
    board_require(hal_servo_init(FW_PWM_HZ)); /* leaves the servo off */
    board_require(hal_encoder_init());
    board_require(hal_uart_init(FW_UART_BAUD));
    app_config cfg = app_config_default();
    /* The tick's overrun and health checks count cycles of the clock that
     * actually runs (16 MHz after a fallback). */
    cfg.sysclk_hz = clock.sysclk_hz;
    app_init(&the_app, &cfg);
    board_require(hal_watchdog_start(FW_WATCHDOG_MS));
    board_require(hal_tick_start(cfg.control_hz, control_tick));
}

int main(void)
{
    bring_up();
    for (;;) {
        app_background(&the_app);
        if (app_healthy(&the_app)) {
            hal_watchdog_refresh();
        }
        /* Sleep until the next interrupt: every event the background reacts
         * to (a tick, a received byte) is one. */
        hal_wait_for_interrupt();
    }
}
