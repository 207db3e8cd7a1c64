/*
 * The independent truth's rig: the paper's wing (truth_aero.h) on a bearing
 * with stick-slip, with the physics of its motor, encoder, sting and tunnel
 * written out as such (not as the project's candidate formulas), integrated
 * by RK4 at a step far finer than the project's, the delayed rate from a
 * dense history (cubic Hermite on the stored rate and acceleration), and
 * every change of the bearing's state (slip, stick, break-away) located as
 * an event inside the step.
 */
#ifndef TRUTH_SIM_H
#define TRUTH_SIM_H

#include <stddef.h>

#include "truth_aero.h"

#define TRUTH_MAX_TONES 24

/* sum of amp sin(2 pi hz t + phase) */
typedef struct {
    size_t n;
    struct {
        double amp, hz, phase;
    } tone[TRUTH_MAX_TONES];
} truth_tones;

typedef struct {
    truth_wing wing;
    double step_s;                 /* integrator step; divides sample_s */
    double sample_s;               /* log period (the servo command is held over it) */

    /* Bearing. Sliding: -running sign(phidot). When the rate reaches zero
     * and |every other torque| <= breakaway the wing sticks, until that
     * torque exceeds breakaway. breakaway 0: no bearing friction at all. */
    double bearing_running_Nm, bearing_breakaway_Nm;
    /* A well-run-in bearing without sticking: -T tanh(phidot / w). */
    double smooth_coulomb_Nm, smooth_coulomb_radps;
    /* Pressure drag of the wing's tips: -c2 phidot |phidot|. */
    double drag_Nms2;
    /* An off-axis mass m at radius r, at angle psi from the wing's zero:
     * gravity's torque -m g r sin(phi + psi). */
    double mass_kg, mass_radius_m, mass_angle_rad;
    /* Motor detent: -K sin(k phi + psi), k poles per revolution. */
    double detent_Nm, detent_phase_rad;
    unsigned detent_k;
    /* Tunnel unsteadiness on the wing (not logged). */
    truth_tones tunnel;
    /* Servo: actual torque lags the (logged) command, first order. */
    double motor_lag_s;

    /* Sting torsion mode (the encoder's housing turns with it): frequency,
     * damping ratio, stiffness; driven by the torque the wing's mount
     * transmits, by buffeting on the sting, and by the release's jolt. */
    double sting_hz, sting_zeta, sting_stiffness_Nm;
    truth_tones sting_buffet;
    double sting_jolt_rad;

    /* Encoder: disc mounted off-centre by eccentricity (angle error
     * ecc sin(angle + psi)), its zero off by offset; the reading reaches the
     * log transport_delay later. */
    double encoder_offset_rad, eccentricity_rad, eccentricity_phase_rad;
    double transport_delay_s;
} truth_rig;

/* A rig with the paper's wing (no coefficients yet) and nothing added;
 * step 0.02 ms, samples 1 ms. */
truth_rig truth_rig_plain(void);

/* What a run produced besides the measured angle. */
typedef struct {
    double sting_rms_rad;      /* RMS of the sting's torsion over the run */
    unsigned long stick_events, slip_events;
    double final_phi_rad;
} truth_run_stats;

/*
 * Releases the wing at rest at phi0 and integrates n samples; servo command
 * u_cmd[k] (NULL: none) held over [k, k+1) sample periods. Writes the angle
 * the encoder reports (before quantization) at every sample into measured
 * and, when phi_true is not NULL, the wing's true angle. Returns 0, -1 when
 * the configuration is invalid, -2 out of memory, -3 when the run diverged.
 */
int truth_release(const truth_rig *rig, double phi0, const double *u_cmd, size_t n,
                  double *measured, double *phi_true, truth_run_stats *stats);

/*
 * Forward Euler with the delay line of round(T/dt) samples: MODEL.md's
 * reference integrator, for checking this transcription against its
 * printed checkpoints. phi at every step into phi (n + 1 values).
 */
int truth_euler_reference(const truth_wing *w, double phi0, double dt, size_t n, double *phi);

#endif
