/*
 * What both board applications (app.h, float; fixed/app_q.h, Q) start
 * with and how they report faults: one header, so that the two images
 * answer `status` with the same bits and boot on the same rig.
 */
#ifndef FIRMWARE_APP_DEFAULTS_H
#define FIRMWARE_APP_DEFAULTS_H

#define APP_DEFAULT_PRESET "poly5_ic1"
#define APP_DEFAULT_COUNTS_PER_REV 16384u
/* Above anything the rig reaches (about 30 rad/s after a release from
 * -1.12 rad): 100 rad/s is 261 counts per 1 ms tick. */
#define APP_DEFAULT_MAX_RATE_RADPS 100.0f
/* The rate estimate's (float) or tracker's (Q) bandwidth. */
#define APP_DEFAULT_RATE_BANDWIDTH_RADPS 150.0f
#define APP_DEFAULT_TORQUE_LIMIT_NM 5.0f
#define APP_DEFAULT_FULL_SCALE_NM 5.0f

/* Latched faults: each holds the servo off until `reset`. The Q image
 * latches ENCODER, ESTIMATE (its evaluation saturated), PARAMS, LIMIT and
 * ENVELOPE (STUCK and TORQUE are the float guard's, safety.h). */
#define APP_FAULT_ENCODER    (1u << 0) /* ENCODER_FAULT_RUN rejected readings in a row */
#define APP_FAULT_ESTIMATE   (1u << 1) /* the estimate went non-finite */
#define APP_FAULT_PARAMS     (1u << 2) /* the active parameter set failed model_init
                                          (Q: would not convert), or the stored
                                          block was refused */
/* The safety guard's latches (safety.h), SAFETY_FAULT_* shifted up by 3. */
#define APP_FAULT_SAFETY_SHIFT 3u
#define APP_FAULT_LIMIT      (1u << 3) /* roll angle beyond the mechanical limits */
#define APP_FAULT_ENVELOPE   (1u << 4) /* X_vb outside the identified envelope */
#define APP_FAULT_STUCK      (1u << 5) /* encoder still while the model moved */
#define APP_FAULT_TORQUE     (1u << 6) /* the servo law gave a non-finite torque */

#endif
