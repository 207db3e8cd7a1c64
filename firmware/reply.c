#include "reply.h"

#include <stddef.h>
#include <string.h>

#include "fw_commands.h"
#include "hal.h"
#include "telemetry.h"

void reply_text_ok(text_out *t, const char *what)
{
    text_init(t);
    text_str(t, "ok ");
    text_str(t, what);
}

void reply_text_error(text_out *t, int code, const char *what, int32_t detail,
                      const line_buffer *refused)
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
    if (refused != NULL) {
        reply_text_refused(t, refused);
    }
}

void reply_text_refused(text_out *t, const line_buffer *refused)
{
    char line[CMD_LINE_MAX + 1u];
    const size_t n = refused->ended_len < CMD_LINE_MAX ? refused->ended_len : CMD_LINE_MAX;
    memcpy(line, refused->buf, n);
    line[n] = '\0';
    text_str(t, " | ");
    text_str(t, line);
}

void reply_text_param(text_out *t, const char *key, float value)
{
    uint32_t bits;
    memcpy(&bits, &value, sizeof bits);
    text_init(t);
    text_str(t, "ok param ");
    text_str(t, key);
    text_str(t, " ");
    text_hex(t, bits);
}

/* Nine significant digits, d.dddddddde+XX: enough for any binary32 to
 * read back exactly (commands.c parses it), without printf. Scaled in
 * double, whose 53 bits carry the nine digits exactly. */
static void text_float(text_out *t, uint32_t bits)
{
    float f;
    memcpy(&f, &bits, sizeof f);
    if (f != f) {
        text_str(t, "nan");
        return;
    }
    if (f < 0.0f || (f == 0.0f && (bits >> 31) != 0u)) {
        text_str(t, "-");
        f = -f;
    }
    if (f > 3.4028235e38f) {
        text_str(t, "inf");
        return;
    }
    double v = (double)f;
    int exponent = 0;
    if (v != 0.0) {
        while (v >= 1e9) {
            v /= 10.0;
            exponent++;
        }
        while (v < 1e8) {
            v *= 10.0;
            exponent--;
        }
    }
    uint32_t digits = (uint32_t)(v + 0.5);
    if (digits >= 1000000000u) {
        digits /= 10u;
        exponent++;
    }
    exponent += v != 0.0 ? 8 : 0;
    char out[10];
    for (int i = 8; i >= 0; --i) {
        out[i] = (char)('0' + digits % 10u);
        digits /= 10u;
    }
    const char lead[2] = {out[0], '\0'};
    text_str(t, lead);
    text_str(t, ".");
    out[9] = '\0';
    text_str(t, out + 1);
    text_str(t, exponent < 0 ? "e-" : "e+");
    const int mag = exponent < 0 ? -exponent : exponent;
    if (mag < 10) {
        text_str(t, "0");
    }
    text_uint(t, (uint32_t)mag);
}

static void text_float_field(text_out *t, const char *key, uint32_t bits, bool as_bits)
{
    text_str(t, " ");
    text_str(t, key);
    text_str(t, "=");
    if (as_bits) {
        text_hex(t, bits);
    } else {
        text_float(t, bits);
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
    text_float_field(t, "phi", v->phi_bits, v->float_bits);
    text_float_field(t, "rate", v->rate_bits, v->float_bits);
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

static bool send_frame(uint16_t *seq, const char *text, size_t len, bool tick_writes_uart)
{
    uint8_t wire[TLM_WIRE_MAX];
    const size_t n = tlm_encode_reply((*seq)++, text, len, wire);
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

bool reply_send(uint16_t *seq, const text_out *t, bool tick_writes_uart)
{
    static const char continued[] = TLM_REPLY_CONTINUED;
    const size_t mark = sizeof continued - 1u;
    bool all = true;
    size_t at = 0u;
    do {
        char text[TLM_REPLY_TEXT_MAX];
        const size_t lead = at == 0u ? 0u : mark;
        memcpy(text, continued, lead);
        size_t take = t->len - at;
        if (take > TLM_REPLY_TEXT_MAX - lead) {
            /* up to the last space that fits: the frames cut between words */
            take = TLM_REPLY_TEXT_MAX - lead;
            size_t cut = take;
            while (cut > 0u && t->buf[at + cut] != ' ') {
                --cut;
            }
            take = cut > 0u ? cut : take;
        }
        memcpy(text + lead, t->buf + at, take);
        at += take;
        while (at < t->len && t->buf[at] == ' ') {
            ++at;
        }
        all = send_frame(seq, text, lead + take, tick_writes_uart) && all;
    } while (at < t->len);
    return all;
}
