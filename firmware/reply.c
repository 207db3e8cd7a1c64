#include "reply.h"

#include <stddef.h>

#include "fw_commands.h"
#include "hal.h"
#include "telemetry.h"

void reply_text_ok(text_out *t, const char *what)
{
    text_init(t);
    text_str(t, "ok ");
    text_str(t, what);
}

void reply_text_error(text_out *t, int code, const char *what, int32_t detail)
{
    text_init(t);
    text_str(t, "err ");
    text_int(t, code);
    text_str(t, " ");
    text_str(t, command_error_name(code));
    text_str(t, ": ");
    text_str(t, what);
    if (detail != 0) {
        text_str(t, " ");
        text_int(t, detail);
    }
}

static const char *mode_name(servo_mode m)
{
    static const char *const names[] = {"off", "step", "chirp", "prbs", "hold"};
    return (unsigned)m < sizeof names / sizeof names[0] ? names[m] : "?";
}

static const char *reset_cause_name(uint32_t flags)
{
    /* Most telling first: a power-on sets brown-out and pin too, a
     * watchdog or software reset sets pin. */
    static const struct {
        uint32_t flag;
        const char *name;
    } causes[] = {
        {HAL_RESET_POWER_ON, "power-on"}, {HAL_RESET_BROWN_OUT, "brown-out"},
        {HAL_RESET_WATCHDOG, "watchdog"}, {HAL_RESET_WINDOW_WATCHDOG, "window-watchdog"},
        {HAL_RESET_SOFTWARE, "software"}, {HAL_RESET_LOW_POWER, "low-power"},
        {HAL_RESET_PIN, "pin"},
    };
    for (unsigned i = 0; i < sizeof causes / sizeof causes[0]; ++i) {
        if ((flags & causes[i].flag) != 0u) {
            return causes[i].name;
        }
    }
    return "unknown";
}

void reply_text_status(text_out *t, const reply_status_values *v)
{
    text_init(t);
    text_str(t, "ok status");
    text_str(t, v->image_tag);
    text_str(t, " mode=");
    text_str(t, mode_name(v->mode));
    text_str(t, " armed=");
    text_str(t, mode_name(v->armed));
    text_str(t, " faults=");
    text_hex(t, v->faults);
    if (v->block_error != NULL) {
        text_str(t, " block=");
        text_str(t, v->block_error);
    }
    text_field_uint(t, "shadow", v->shadow_active ? 1u : 0u);
    text_field_uint(t, "slot", v->slot);
    text_field_uint(t, "hz", v->control_hz);
    if (v->has_lookahead) {
        text_field_uint(t, "horizon", v->horizon_steps);
        text_field_uint(t, "stride", v->stride);
    }
    text_field_uint(t, "decimate", v->decimation);
    text_str(t, " phi=");
    text_hex(t, v->phi_bits);
    text_str(t, " rate=");
    text_hex(t, v->rate_bits);
    if (v->has_reset) {
        text_str(t, " reset=");
        text_str(t, reset_cause_name(v->reset_flags));
    }
}

void reply_text_counters(text_out *t, const reply_counter_values *v)
{
    text_init(t);
    text_str(t, "ok counters");
    text_field_uint(t, "ticks", v->ticks);
    text_field_uint(t, "sent", v->sent);
    text_field_uint(t, "dropped", v->dropped);
    text_field_uint(t, "jumps", v->enc_jumps);
    text_field_uint(t, "releases", v->releases);
    if (v->has_lookahead) {
        text_field_uint(t, "matured", v->lookahead_matured);
    }
    text_field_uint(t, "shadow_faults", v->shadow_faults);
    text_field_uint(t, "overruns", v->overruns);
    text_field_uint(t, "cycles_max", v->cycles_max);
    text_field_uint(t, "cmd_ok", v->cmd_ok);
    text_field_uint(t, "cmd_err", v->cmd_errors);
    text_field_uint(t, "rx_overflows", hal_uart_rx_overflows());
    text_field_uint(t, "reply_drops", v->reply_drops);
    if (v->has_reset) {
        text_field_uint(t, "restarts", v->restarts);
    }
}

bool reply_send(uint16_t *seq, const text_out *t, bool tick_writes_uart)
{
    uint8_t wire[TLM_WIRE_MAX];
    const size_t n = tlm_encode_reply((*seq)++, t->buf, t->len, wire);
    size_t queued;
    if (tick_writes_uart) {
        const uint32_t saved = hal_critical_enter_I();
        queued = hal_uart_write_I(wire, n);
        hal_critical_exit_I(saved);
    } else {
        queued = hal_uart_write_I(wire, n);
    }
    return queued == n;
}
