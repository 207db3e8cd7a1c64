#include "fw_plant.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "host/hal_fake.h"
#include "text_out.h"

int fw_plant_init(fw_plant *pl, const char *preset, uint32_t control_hz, uint32_t substeps,
                  float phi0, uint32_t hold_ticks)
{
    int err = model_preset(preset, &pl->p);
    if (err != MODEL_OK) {
        return err;
    }
    pl->substeps = substeps;
    pl->hold_ticks = hold_ticks;
    pl->u_Nm = 0.0f;
    return model_init(&pl->s, &pl->p, 1.0 / ((double)control_hz * substeps), MODEL_INTEGRATOR_RK4,
                      phi0);
}

void fw_plant_step(fw_plant *pl)
{
    if (pl->hold_ticks > 0u) {
        pl->hold_ticks--;
        return;
    }
    for (uint32_t i = 0u; i < pl->substeps; ++i) {
        model_step(&pl->s, pl->u_Nm);
    }
}

int32_t fw_plant_counts(const fw_plant *pl)
{
    return (int32_t)lround((double)pl->s.x.phi * FW_PLANT_CPR / (2.0 * 3.14159265358979323846));
}

void fw_plant_loop_tick(fw_plant *pl, app *a)
{
    hal_fake_encoder_set_position(fw_plant_counts(pl));
    app_control_tick(a);
    app_background(a);
    pl->u_Nm = (float)hal_fake_servo_duty() / (float)HAL_SERVO_DUTY_MAX * a->cfg.full_scale_Nm;
    fw_plant_step(pl);
}

/* The last reply's text into last (cap bytes, terminated): a reply that
 * came as several frames joined back (reply.h), counted once. */
static void take_reply(const tlm_reply *reply, char *last, size_t cap, size_t *replies)
{
    const size_t mark = sizeof TLM_REPLY_CONTINUED - 1u;
    const bool continued =
        reply->len >= mark && memcmp(reply->text, TLM_REPLY_CONTINUED, mark) == 0;
    size_t at = continued ? strlen(last) : 0u;
    if (continued && at + 1u < cap) {
        last[at++] = ' ';
    }
    for (size_t i = continued ? mark : 0u; i < reply->len && at + 1u < cap; ++i) {
        last[at++] = reply->text[i];
    }
    last[at] = '\0';
    *replies += continued ? 0u : 1u;
}

static size_t decode_tx(tlm_record *out, size_t cap, size_t *replies, size_t *bad_frames,
                        char *last_reply, size_t last_cap)
{
    size_t len;
    const uint8_t *tx = hal_fake_uart_tx(&len);
    tlm_stream s;
    tlm_stream_init(&s);
    size_t n = 0u, r = 0u, bad = 0u;
    for (size_t i = 0u; i < len; ++i) {
        tlm_frame_kind kind;
        tlm_record rec;
        tlm_reply reply;
        uint64_t start;
        if (!tlm_stream_push(&s, tx[i], &kind, &rec, &reply, &start)) {
            continue;
        }
        if (kind == TLM_FRAME_RECORD) {
            if (n < cap) {
                out[n] = rec;
            }
            n++;
        } else if (kind == TLM_FRAME_REPLY) {
            take_reply(&reply, last_reply, last_cap, &r);
        } else {
            bad++;
        }
    }
    if (replies != NULL) {
        *replies = r;
    }
    if (bad_frames != NULL) {
        *bad_frames = bad;
    }
    return n < cap ? n : cap;
}

size_t fw_decode_tx(tlm_record *out, size_t cap, size_t *replies, size_t *bad_frames)
{
    char last[TEXT_OUT_MAX + 1] = "";
    return decode_tx(out, cap, replies, bad_frames, last, sizeof last);
}

void fw_last_reply(char *text, size_t cap)
{
    tlm_record none;
    text[0] = '\0';
    decode_tx(&none, 0u, NULL, NULL, text, cap);
}

typedef enum { MATCH_ALL, MATCH_START, MATCH_ANYWHERE } match_kind;

static bool reply_matches(const char *want, match_kind kind)
{
    char reply[TEXT_OUT_MAX + 1];
    fw_last_reply(reply, sizeof reply);
    const bool ok = kind == MATCH_ALL     ? strcmp(reply, want) == 0
                    : kind == MATCH_START ? strncmp(reply, want, strlen(want)) == 0
                                          : strstr(reply, want) != NULL;
    if (!ok) {
        static const char *const how[] = {"", "...", " somewhere"};
        fprintf(stderr, "  reply '%s', expected '%s'%s\n", reply, want, how[kind]);
    }
    return ok;
}

bool fw_reply_is(const char *want)
{
    return reply_matches(want, MATCH_ALL);
}

bool fw_reply_starts(const char *prefix)
{
    return reply_matches(prefix, MATCH_START);
}

bool fw_reply_has(const char *fragment)
{
    return reply_matches(fragment, MATCH_ANYWHERE);
}

void fw_ticks(app *a, int n)
{
    for (int k = 0; k < n; ++k) {
        app_control_tick(a);
        app_background(a);
    }
}

void fw_send(app *a, const char *line)
{
    hal_fake_uart_inject_str(line);
    for (int k = 0; k < 3; ++k) {
        app_background(a);
        app_control_tick(a);
    }
    app_background(a);
}
