/*
 * The model as the plant for firmware tests: a release from rest, stepped
 * at a finer step than the firmware's (so the firmware's own integrator
 * error shows), read through an ideal quadrature encoder, and the app run
 * on it through the fake HAL.
 */
#ifndef TESTS_FW_PLANT_H
#define TESTS_FW_PLANT_H

#include <stdbool.h>
#include <stdint.h>

#include "app.h"
#include "model.h"

#define FW_PLANT_CPR 16384

typedef struct {
    model_params p;
    model_state s;
    uint32_t substeps;  /* model steps per control period */
    uint32_t hold_ticks;/* control periods still held at rest before release */
    float u_Nm;         /* torque applied over the coming period */
} fw_plant;

/* preset at rest at phi0, released after hold_ticks control periods of
 * control_hz, integrated with RK4 at 1 / (control_hz * substeps).
 * Returns 0 or a model error. */
int fw_plant_init(fw_plant *pl, const char *preset, uint32_t control_hz, uint32_t substeps,
                  float phi0, uint32_t hold_ticks);

/* One control period with the torque pl->u_Nm. */
void fw_plant_step(fw_plant *pl);

/* The encoder count for the current angle (nearest). */
int32_t fw_plant_counts(const fw_plant *pl);

/* One control period of the loop: the encoder reads the plant, the app
 * ticks, the servo duty becomes the plant's torque, the plant moves. */
void fw_plant_loop_tick(fw_plant *pl, app *a);



#include <stddef.h>

#include "telemetry.h"

/* Decode every telemetry record the app has sent so far (fake UART) into
 * out[0..cap); returns how many. Replies go to *replies (may be NULL). */
size_t fw_decode_tx(tlm_record *out, size_t cap, size_t *replies, size_t *bad_frames);

/* The text of the last reply sent (terminated), "" if none; a reply sent
 * as several frames (reply.h) joined back, and counted once by
 * fw_decode_tx. */
void fw_last_reply(char *text, size_t cap);

/* The last reply is `want`, starts with it, or contains it; when not, the
 * reply and what was expected go to stderr. */
bool fw_reply_is(const char *want);
bool fw_reply_starts(const char *prefix);
bool fw_reply_has(const char *fragment);

/* n control periods, each followed by a main-loop pass. */
void fw_ticks(app *a, int n);

/* A command line into the UART, then three main-loop passes and ticks
 * (one request in flight at a time), and a last main-loop pass, which
 * frames the last tick. */
void fw_send(app *a, const char *line);
#endif
