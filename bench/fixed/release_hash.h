/*
 * A release of the fixed-point model folded into one 32-bit hash (FNV-1a
 * over every state, evaluation and flag word of every step), so that the
 * Cortex-M3 image and the host can show they compute the same bits.
 */
#ifndef BENCH_FIXED_RELEASE_HASH_H
#define BENCH_FIXED_RELEASE_HASH_H

#include <stdint.h>

#include "fixed/model_q.h"

/* The release angle of a preset: -1.12 for IC 1, -0.89 for IC 2. */
real_t release_angle(const char *preset);

/*
 * Release `preset` from its release angle for `steps` steps of dt_s with
 * the integrator, u = 0, in the caller's *s, with the geometry tabulated
 * into *geometry (NULL: computed). Returns 0 and the hash in *hash, or
 * the negative error of model_preset/model_q_init/model_q_geometry_make.
 */
int release_hash(model_q_state *s, model_q_geometry *geometry, const char *preset,
                 model_integrator integrator, double dt_s, uint32_t steps, uint32_t *hash);

/*
 * Every preset's release with both integrators, each hash given to put as
 * one line "hash PRESET euler|rk4[-table] xxxxxxxx\n" (the form the M3, the M0 and
 * the host print, tests/test_fixed_m3.sh compares). Returns 0 or the first
 * error of release_hash.
 */
int release_hashes_report(model_q_state *s, model_q_geometry *geometry, double dt_s,
                          uint32_t steps, void (*put)(const char *));

#endif
