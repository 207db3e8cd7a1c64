/*
 * The board's main: clocks, peripherals, the application, the control tick,
 * then the background loop. The one application instance lives here, as a
 * static: the tick interrupt and the main loop share it only through the
 * app_* functions, which own the rules for that sharing (firmware/app.h).
 *
 * Build-time configuration (defaults in brackets): the control rate is the
 * application's (APP_CONTROL_HZ [1000], firmware/app_state.h); FW_PWM_HZ
 * [20000], FW_UART_BAUD [921600], FW_WATCHDOG_MS [100].
 */
#include "app.h"
#include "hal.h"
#include "hal_errors.h"
#include "hal_halt.h"

#ifndef FW_PWM_HZ
#define FW_PWM_HZ 20000u
#endif
/* 921600 baud moves 92 kB/s: room for a frame of ~90 bytes every 1 ms. */
#ifndef FW_UART_BAUD
#define FW_UART_BAUD 921600u
#endif
/* Ten missed ticks at 1 kHz: long enough for a slow background pass, short
 * enough that a hung loop stops the servo within a tenth of a second. */
#ifndef FW_WATCHDOG_MS
#define FW_WATCHDOG_MS 100u
#endif

static app the_app;

/* Context: control-timer interrupt. */
static void control_tick(void)
{
    app_control_tick(&the_app);
}

static void require(int status)
{
    if (status != HAL_OK) {
        hal_halt_I(HAL_HALT_INIT);
    }
}

int main(void)
{
    hal_clock_status clock;
    hal_clock_init(&clock);
    require(hal_servo_init(FW_PWM_HZ)); /* leaves the servo off */
    require(hal_encoder_init());
    require(hal_uart_init(FW_UART_BAUD));
    app_init(&the_app);
    /* The tick's overrun and health checks count cycles of the clock that
     * actually runs (16 MHz after a fallback). */
    the_app.cfg.sysclk_hz = clock.sysclk_hz;
    require(hal_watchdog_start(FW_WATCHDOG_MS));
    require(hal_tick_start(the_app.cfg.control_hz, control_tick));
    for (;;) {
        app_background(&the_app);
        if (app_healthy(&the_app)) {
            hal_watchdog_refresh();
        }
        /* Sleep until the next interrupt: every event the background reacts
         * to (a tick, a received byte) is one. */
        __asm volatile("wfi");
    }
}
