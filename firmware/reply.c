#include "reply.h"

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

void reply_text_status_head(text_out *t, const char *image_tag, servo_mode mode,
                            servo_mode armed, uint32_t faults)
{
    text_init(t);
    text_str(t, "ok status");
    text_str(t, image_tag);
    text_str(t, " mode=");
    text_str(t, mode_name(mode));
    text_str(t, " armed=");
    text_str(t, mode_name(armed));
    text_str(t, " faults=");
    text_hex(t, faults);
}

void reply_text_command_counts(text_out *t, uint32_t cmd_ok, uint32_t cmd_errors,
                               uint32_t reply_drops)
{
    text_field_uint(t, "cmd_ok", cmd_ok);
    text_field_uint(t, "cmd_err", cmd_errors);
    text_field_uint(t, "rx_overflows", hal_uart_rx_overflows());
    text_field_uint(t, "reply_drops", reply_drops);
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
