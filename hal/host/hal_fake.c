/* The host fakes behind the hal/ headers: state in file statics, host tests only. */
#include "hal_fake.h"
#include "uart_rx_loss.h"

#include <stdlib.h>
#include <string.h>

#include "hal_errors.h"

static struct {
    uint16_t encoder_raw;
    bool encoder_stuck;
    uint16_t encoder_frozen;
    int32_t encoder_glitch;
    uint32_t encoder_reads;

    int32_t duty;
    bool servo_enabled;
    uint32_t pwm_hz;

    uint8_t rx[HAL_FAKE_RX_CAP];
    uint32_t rx_head, rx_tail; /* bytes stored and taken since the reset */
    uint32_t rx_overflows;
    uart_rx_loss rx_loss;
    uint8_t *tx;
    size_t tx_len, tx_cap;
    size_t tx_room_limit, tx_room;

    bool clock_fell_back;
    uint32_t cycles, cycles_per_call;
    hal_tick_handler tick_handler;
    uint32_t tick_rate;
    uint32_t watchdog_refreshes;
    hal_reset_info reset;
    int critical_depth, critical_max;
} fake;

void hal_fake_reset(void)
{
    uint8_t *tx = fake.tx;
    const size_t cap = fake.tx_cap;
    memset(&fake, 0, sizeof fake);
    fake.tx = tx;
    fake.tx_cap = cap;
    fake.tx_room_limit = SIZE_MAX;
    fake.tx_room = SIZE_MAX;
    fake.cycles_per_call = 1u;
}

/* ---- encoder */
int hal_encoder_init(void)
{
    fake.encoder_raw = 0u;
    return HAL_OK;
}

uint16_t hal_encoder_count_I(void)
{
    fake.encoder_reads++;
    if (fake.encoder_stuck) {
        return fake.encoder_frozen;
    }
    const uint16_t raw = (uint16_t)(fake.encoder_raw + (uint16_t)fake.encoder_glitch);
    fake.encoder_glitch = 0;
    return raw;
}

void hal_fake_encoder_set(uint16_t raw)
{
    fake.encoder_raw = raw;
}

void hal_fake_encoder_set_position(int32_t counts)
{
    fake.encoder_raw = (uint16_t)(uint32_t)counts;
}

void hal_fake_encoder_stuck(bool stuck)
{
    fake.encoder_stuck = stuck;
    fake.encoder_frozen = fake.encoder_raw;
}

void hal_fake_encoder_glitch(int32_t counts)
{
    fake.encoder_glitch = counts;
}

uint32_t hal_fake_encoder_reads(void)
{
    return fake.encoder_reads;
}

/* ---- servo */
int hal_servo_init(uint32_t pwm_hz)
{
    if (pwm_hz == 0u || pwm_hz > 1000000u) {
        return HAL_EINVAL;
    }
    fake.pwm_hz = pwm_hz;
    fake.duty = 0;
    fake.servo_enabled = false;
    return HAL_OK;
}

void hal_servo_set_I(int32_t duty)
{
    if (duty > HAL_SERVO_DUTY_MAX) {
        duty = HAL_SERVO_DUTY_MAX;
    } else if (duty < -HAL_SERVO_DUTY_MAX) {
        duty = -HAL_SERVO_DUTY_MAX;
    }
    fake.duty = duty;
    fake.servo_enabled = true;
}

void hal_servo_off_I(void)
{
    fake.duty = 0;
    fake.servo_enabled = false;
}

int32_t hal_fake_servo_duty(void)
{
    return fake.duty;
}

bool hal_fake_servo_enabled(void)
{
    return fake.servo_enabled;
}

uint32_t hal_fake_servo_pwm_hz(void)
{
    return fake.pwm_hz;
}

/* ---- UART */
int hal_uart_init(uint32_t baud)
{
    return baud == 0u ? HAL_EINVAL : HAL_OK;
}

static void tx_append(const uint8_t *data, size_t len)
{
    if (fake.tx_len + len > fake.tx_cap) {
        size_t cap = fake.tx_cap == 0u ? 65536u : fake.tx_cap;
        while (cap < fake.tx_len + len) {
            cap *= 2u;
        }
        uint8_t *grown = realloc(fake.tx, cap);
        if (grown == NULL) {
            abort(); /* a test host out of memory: nothing sensible to fake */
        }
        fake.tx = grown;
        fake.tx_cap = cap;
    }
    memcpy(fake.tx + fake.tx_len, data, len);
    fake.tx_len += len;
}

size_t hal_uart_write_I(const uint8_t *data, size_t len)
{
    const size_t n = len < fake.tx_room ? len : fake.tx_room;
    tx_append(data, n);
    if (fake.tx_room != SIZE_MAX) {
        fake.tx_room -= n;
    }
    return n;
}

size_t hal_uart_read_byte(uint8_t *byte, uint32_t *loss)
{
    if (fake.rx_head == fake.rx_tail) {
        return 0u;
    }
    *byte = fake.rx[fake.rx_tail % HAL_FAKE_RX_CAP];
    *loss = uart_rx_loss_take(&fake.rx_loss, fake.rx_tail);
    fake.rx_tail++;
    return 1u;
}

uint32_t hal_uart_rx_overflows(void)
{
    return fake.rx_overflows;
}

size_t hal_fake_uart_inject(const uint8_t *data, size_t len)
{
    size_t n = 0u;
    for (; n < len && fake.rx_head - fake.rx_tail < HAL_FAKE_RX_CAP; ++n) {
        fake.rx[fake.rx_head % HAL_FAKE_RX_CAP] = data[n];
        fake.rx_head++;
    }
    if (n < len) {
        fake.rx_overflows += (uint32_t)(len - n);
        uart_rx_loss_note(&fake.rx_loss, fake.rx_head, HAL_UART_RX_OVERFLOW);
    }
    return n;
}

void hal_fake_uart_inject_damaged(uint32_t cause)
{
    uart_rx_loss_note(&fake.rx_loss, fake.rx_head, cause);
}

size_t hal_fake_uart_inject_str(const char *s)
{
    return hal_fake_uart_inject((const uint8_t *)s, strlen(s));
}

void hal_fake_uart_tx_room(size_t room)
{
    fake.tx_room_limit = room;
    fake.tx_room = room;
}

const uint8_t *hal_fake_uart_tx(size_t *len)
{
    *len = fake.tx_len;
    return fake.tx;
}

void hal_fake_uart_tx_clear(void)
{
    fake.tx_len = 0u;
}

void hal_fake_uart_drain(void)
{
    fake.tx_room = fake.tx_room_limit;
}

/* ---- clock, cycles, tick, watchdog, critical sections */
void hal_clock_init(hal_clock_status *status)
{
    status->fell_back = fake.clock_fell_back;
    status->sysclk_hz = fake.clock_fell_back ? 16000000u : 168000000u;
}

void hal_fake_clock_fallback(bool fell_back)
{
    fake.clock_fell_back = fell_back;
}

void hal_wait_for_interrupt(void)
{
}

uint32_t hal_cycles_I(void)
{
    fake.cycles += fake.cycles_per_call;
    return fake.cycles;
}

void hal_fake_cycles_per_call(uint32_t cycles)
{
    fake.cycles_per_call = cycles;
}

void hal_fake_cycles_advance(uint32_t cycles)
{
    fake.cycles += cycles;
}

int hal_tick_start(uint32_t rate_hz, hal_tick_handler handler)
{
    if (rate_hz == 0u || rate_hz > 100000u || handler == NULL) {
        return HAL_EINVAL;
    }
    fake.tick_rate = rate_hz;
    fake.tick_handler = handler;
    return HAL_OK;
}

void hal_tick_stop(void)
{
    fake.tick_handler = NULL;
}

void hal_fake_tick_fire(void)
{
    if (fake.tick_handler != NULL) {
        fake.tick_handler();
    }
}

uint32_t hal_fake_tick_rate(void)
{
    return fake.tick_rate;
}

int hal_watchdog_start(uint32_t timeout_ms)
{
    return timeout_ms == 0u ? HAL_EINVAL : HAL_OK;
}

void hal_watchdog_refresh(void)
{
    fake.watchdog_refreshes++;
}

hal_reset_info hal_reset_cause(void)
{
    return fake.reset;
}

void hal_fake_set_reset_cause(uint32_t flags, uint32_t restarts)
{
    fake.reset = (hal_reset_info){flags, restarts};
}

uint32_t hal_fake_watchdog_refreshes(void)
{
    return fake.watchdog_refreshes;
}

uint32_t hal_critical_enter_I(void)
{
    fake.critical_depth++;
    if (fake.critical_depth > fake.critical_max) {
        fake.critical_max = fake.critical_depth;
    }
    return (uint32_t)(fake.critical_depth - 1);
}

void hal_critical_exit_I(uint32_t saved)
{
    fake.critical_depth = (int)saved;
}

int hal_fake_critical_depth(void)
{
    return fake.critical_depth;
}

int hal_fake_critical_max_depth(void)
{
    return fake.critical_max;
}
