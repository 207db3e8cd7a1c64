/* The truth's rig integrated with events and a dense history (truth_sim.h). */
#include "truth_sim.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

enum { X1, X2, PHI, RATE, MOTOR, TWIST, TWIST_RATE, NSTATE };

/* Bearing states: sliding in the direction of the sign, stuck, or no
 * bearing friction at all (no events to find). */
enum { SLIDE_NEG = -1, STUCK = 0, SLIDE_POS = 1, NO_STICTION = 2 };

static const double GRAVITY = 9.80665;
static const double PI = 3.14159265358979323846;

typedef struct {
    double t;
    double y[NSTATE];
    double dl[NSTATE], dr[NSTATE]; /* derivative from the left / right */
} node;

typedef struct {
    const truth_rig *rig;
    double Q, lref, c, phi0;
    double sting_inertia, sting_damping;
    double span;                  /* how far back the history must reach */
    node *ring;
    size_t cap, first, count;
} sim;

truth_rig truth_rig_plain(void)
{
    truth_rig r;
    memset(&r, 0, sizeof r);
    r.wing = truth_wing_table2();
    r.step_s = 2e-5;
    r.sample_s = 1e-3;
    return r;
}

static node *node_at(const sim *s, size_t i) { return &s->ring[(s->first + i) % s->cap]; }

static int push_node(sim *s, const node *nd)
{
    while (s->count >= 2u && node_at(s, 1)->t < nd->t - s->span) {
        s->first = (s->first + 1u) % s->cap;
        --s->count;
    }
    if (s->count == s->cap) {
        node *bigger = malloc(2u * s->cap * sizeof *bigger);
        if (bigger == NULL) {
            return -2;
        }
        for (size_t i = 0; i < s->count; ++i) {
            bigger[i] = *node_at(s, i);
        }
        free(s->ring);
        s->ring = bigger;
        s->cap *= 2u;
        s->first = 0;
    }
    s->ring[(s->first + s->count) % s->cap] = *nd;
    ++s->count;
    return 0;
}

/* Component j of the state at time t <= the newest node: at rest before the
 * release, cubic Hermite between the nodes around t after it. */
static double history(const sim *s, double t, int j)
{
    if (t < 0.0 || s->count == 0u) {
        return j == PHI ? s->phi0 : 0.0;
    }
    size_t lo = 0, hi = s->count - 1u;
    if (t >= node_at(s, hi)->t) {
        return node_at(s, hi)->y[j];
    }
    if (t < node_at(s, 0)->t) {
        abort(); /* the ring was sized to reach back far enough: a bug */
    }
    while (hi - lo > 1u) {
        const size_t mid = lo + (hi - lo) / 2u;
        if (node_at(s, mid)->t <= t) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    const node *a = node_at(s, lo), *b = node_at(s, hi);
    const double h = b->t - a->t;
    const double u = (t - a->t) / h;
    const double u2 = u * u, u3 = u2 * u;
    return (2.0 * u3 - 3.0 * u2 + 1.0) * a->y[j] + (u3 - 2.0 * u2 + u) * h * a->dr[j] +
           (-2.0 * u3 + 3.0 * u2) * b->y[j] + (u3 - u2) * h * b->dl[j];
}

static double tones_at(const truth_tones *tn, double t)
{
    double sum = 0.0;
    for (size_t i = 0; i < tn->n; ++i) {
        sum += tn->tone[i].amp * sin(2.0 * PI * tn->tone[i].hz * t + tn->tone[i].phase);
    }
    return sum;
}

/* State derivative in bearing state mode; *other gets every torque on the
 * wing but the bearing's stick-slip friction (what the bearing must hold
 * to keep the wing stuck). */
static void rhs(const sim *s, double t, const double *y, int mode, double u_cmd, double *dy,
                double *other)
{
    const truth_rig *r = s->rig;
    const truth_wing *w = &r->wing;
    const double rate = mode == STUCK ? 0.0 : y[RATE];
    const double phi = y[PHI];
    const double p = s->lref * rate;
    const double p_delayed = s->lref * history(s, t - w->T_s, RATE);
    const double aero = w->I_w * s->Q * truth_roll_coefficient(w, phi, p, y[X1]);
    const double environment = aero - r->drag_Nms2 * rate * fabs(rate) -
                               r->mass_kg * GRAVITY * r->mass_radius_m * sin(phi + r->mass_angle_rad) +
                               tones_at(&r->tunnel, t);
    const double u_actual = r->motor_lag_s > 0.0 ? y[MOTOR] : u_cmd;
    double mount = -w->f_c * rate + u_actual;
    if (r->smooth_coulomb_Nm > 0.0) {
        mount -= r->smooth_coulomb_Nm * tanh(rate / r->smooth_coulomb_radps);
    }
    if (r->detent_Nm > 0.0) {
        mount -= r->detent_Nm * sin((double)r->detent_k * phi + r->detent_phase_rad);
    }
    *other = environment + mount;
    const double sliding = (mode == SLIDE_POS || mode == SLIDE_NEG) ? -r->bearing_running_Nm * mode : 0.0;
    const double accel = mode == STUCK ? 0.0 : (*other + sliding) / w->I_w;

    dy[X1] = s->c * y[X2];
    dy[X2] = -s->c * y[X1] + p + p_delayed;
    dy[PHI] = rate;
    dy[RATE] = accel;
    dy[MOTOR] = r->motor_lag_s > 0.0 ? (u_cmd - y[MOTOR]) / r->motor_lag_s : 0.0;
    if (r->sting_hz > 0.0) {
        /* The mount passes to the wing what is not aerodynamic or gravity;
         * the sting takes the reaction. */
        const double transmitted = w->I_w * accel - environment;
        dy[TWIST] = y[TWIST_RATE];
        dy[TWIST_RATE] = (-r->sting_stiffness_Nm * y[TWIST] - s->sting_damping * y[TWIST_RATE] -
                          transmitted + tones_at(&r->sting_buffet, t)) /
                         s->sting_inertia;
    } else {
        dy[TWIST] = 0.0;
        dy[TWIST_RATE] = 0.0;
    }
}

static void rk4(const sim *s, double t, const double *y, const double *k1, double h, int mode, double u,
                double *out)
{
    double k2[NSTATE], k3[NSTATE], k4[NSTATE], tmp[NSTATE], other;
    for (int j = 0; j < NSTATE; ++j) {
        tmp[j] = y[j] + 0.5 * h * k1[j];
    }
    rhs(s, t + 0.5 * h, tmp, mode, u, k2, &other);
    for (int j = 0; j < NSTATE; ++j) {
        tmp[j] = y[j] + 0.5 * h * k2[j];
    }
    rhs(s, t + 0.5 * h, tmp, mode, u, k3, &other);
    for (int j = 0; j < NSTATE; ++j) {
        tmp[j] = y[j] + h * k3[j];
    }
    rhs(s, t + h, tmp, mode, u, k4, &other);
    for (int j = 0; j < NSTATE; ++j) {
        out[j] = y[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
}

static double other_torque(const sim *s, double t, const double *y, double u)
{
    double dy[NSTATE], other;
    rhs(s, t, y, STUCK, u, dy, &other);
    return other;
}

static int sliding_mode(double other) { return other > 0.0 ? SLIDE_POS : SLIDE_NEG; }

/* Length in (0, h] of the step from (t, y) after which the bearing state
 * changes: the rate reaches zero while sliding, or the held torque exceeds
 * the break-away torque while stuck. Bisection to 1e-15 of the step. */
static double locate_event(const sim *s, double t, const double *y, const double *k1, double h, int mode,
                           double u)
{
    double lo = 0.0, hi = h, trial[NSTATE];
    for (int i = 0; i < 50; ++i) {
        const double mid = 0.5 * (lo + hi);
        rk4(s, t, y, k1, mid, mode, u, trial);
        const bool changed = mode == STUCK
                                 ? fabs(other_torque(s, t + mid, trial, u)) > s->rig->bearing_breakaway_Nm
                                 : mode * trial[RATE] <= 0.0;
        if (changed) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    return hi;
}

static double encoder_reading(const sim *s, double t, const double *y)
{
    const truth_rig *r = s->rig;
    double phi = y[PHI], twist = y[TWIST];
    if (r->transport_delay_s > 0.0) {
        phi = history(s, t - r->transport_delay_s, PHI);
        twist = history(s, t - r->transport_delay_s, TWIST);
    }
    const double angle = phi - twist; /* the encoder's body turns with the sting */
    /* Zero set at the index (angle 0): the eccentricity adds no offset there. */
    const double ecc = r->eccentricity_rad *
                       (sin(angle + r->eccentricity_phase_rad) - sin(r->eccentricity_phase_rad));
    return angle + ecc + r->encoder_offset_rad;
}

static bool rig_valid(const truth_rig *r)
{
    const double per_sample = r->sample_s / r->step_s;
    return r->step_s > 0.0 && r->sample_s > 0.0 && fabs(per_sample - round(per_sample)) < 1e-9 &&
           r->wing.T_s > 2.0 * r->step_s && r->wing.order >= 1u && r->wing.order <= TRUTH_MAX_ORDER &&
           r->bearing_running_Nm >= 0.0 &&
           (r->bearing_running_Nm == 0.0 || r->bearing_breakaway_Nm >= r->bearing_running_Nm) &&
           (r->smooth_coulomb_Nm == 0.0 || r->smooth_coulomb_radps > 0.0) && r->motor_lag_s >= 0.0 &&
           r->transport_delay_s >= 0.0 && (r->sting_hz == 0.0 || (r->sting_stiffness_Nm > 0.0 && r->sting_zeta > 0.0));
}

int truth_release(const truth_rig *rig, double phi0, const double *u_cmd, size_t n, double *measured,
                  double *phi_true, truth_run_stats *stats)
{
    if (!rig_valid(rig) || n == 0u) {
        return -1;
    }
    sim s;
    memset(&s, 0, sizeof s);
    s.rig = rig;
    s.Q = truth_wing_Q(&rig->wing);
    s.lref = truth_wing_lref(&rig->wing);
    s.c = PI / rig->wing.T_s;
    s.phi0 = phi0;
    s.span = fmax(rig->wing.T_s, rig->transport_delay_s) + 4.0 * rig->step_s;
    if (rig->sting_hz > 0.0) {
        const double omega = 2.0 * PI * rig->sting_hz;
        s.sting_inertia = rig->sting_stiffness_Nm / (omega * omega);
        s.sting_damping = 2.0 * rig->sting_zeta * omega * s.sting_inertia;
    }
    s.cap = (size_t)(s.span / rig->step_s) + 256u;
    s.ring = malloc(s.cap * sizeof *s.ring);
    if (s.ring == NULL) {
        return -2;
    }
    memset(stats, 0, sizeof *stats);
    const bool sticky = rig->bearing_breakaway_Nm > 0.0;

    node nd;
    memset(&nd, 0, sizeof nd);
    nd.y[PHI] = phi0;
    nd.y[TWIST_RATE] = rig->sting_jolt_rad * 2.0 * PI * rig->sting_hz;
    double u = u_cmd != NULL ? u_cmd[0] : 0.0;
    int mode = NO_STICTION;
    if (sticky) {
        const double other = other_torque(&s, 0.0, nd.y, u);
        mode = fabs(other) <= rig->bearing_breakaway_Nm ? STUCK : sliding_mode(other);
    }
    double other;
    rhs(&s, 0.0, nd.y, mode, u, nd.dr, &other);
    memcpy(nd.dl, nd.dr, sizeof nd.dl);
    int err = push_node(&s, &nd);
    double twist_sq = 0.0;
    size_t twist_n = 0;
    if (err == 0) {
        measured[0] = encoder_reading(&s, 0.0, nd.y);
        if (phi_true != NULL) {
            phi_true[0] = phi0;
        }
    }
    for (size_t k = 0; err == 0 && k + 1u < n; ++k) {
        u = u_cmd != NULL ? u_cmd[k] : 0.0;
        const double t_end = (double)(k + 1u) * rig->sample_s;
        node *last = node_at(&s, s.count - 1u);
        rhs(&s, last->t, last->y, mode, u, last->dr, &other); /* the command steps here */
        while (err == 0 && last->t < t_end - 1e-9 * rig->step_s) {
            const double t = last->t;
            double h = fmin(rig->step_s, t_end - t);
            if (t_end - t - h < 1e-6 * rig->step_s) {
                h = t_end - t;
            }
            /* The release's jump in acceleration comes back as a kink in the
             * delayed rate at T, 2T, 3T: a step must end there, or RK4 drops
             * to second order. */
            for (int j = 1; j <= 3; ++j) {
                const double kink = j * rig->wing.T_s;
                if (kink > t + 1e-6 * rig->step_s && kink < t + h - 1e-6 * rig->step_s) {
                    h = kink - t;
                }
            }
            double y1[NSTATE];
            rk4(&s, t, last->y, last->dr, h, mode, u, y1);
            int next = mode;
            if (sticky) {
                const bool change = mode == STUCK ? fabs(other_torque(&s, t + h, y1, u)) > rig->bearing_breakaway_Nm
                                                  : mode * y1[RATE] <= 0.0;
                if (change) {
                    h = locate_event(&s, t, last->y, last->dr, h, mode, u);
                    rk4(&s, t, last->y, last->dr, h, mode, u, y1);
                    y1[RATE] = 0.0;
                    const double held = other_torque(&s, t + h, y1, u);
                    if (mode != STUCK && fabs(held) <= rig->bearing_breakaway_Nm) {
                        next = STUCK;
                        ++stats->stick_events;
                    } else {
                        next = sliding_mode(held);
                        ++stats->slip_events;
                    }
                }
            }
            memset(&nd, 0, sizeof nd);
            nd.t = t + h;
            memcpy(nd.y, y1, sizeof nd.y);
            rhs(&s, nd.t, nd.y, mode, u, nd.dl, &other);
            if (next != mode) {
                rhs(&s, nd.t, nd.y, next, u, nd.dr, &other);
            } else {
                memcpy(nd.dr, nd.dl, sizeof nd.dr);
            }
            mode = next;
            err = push_node(&s, &nd);
            last = node_at(&s, s.count - 1u);
            twist_sq += last->y[TWIST] * last->y[TWIST];
            ++twist_n;
        }
        if (err != 0) {
            break;
        }
        measured[k + 1u] = encoder_reading(&s, t_end, last->y);
        if (phi_true != NULL) {
            phi_true[k + 1u] = last->y[PHI];
        }
        if (!isfinite(measured[k + 1u]) || fabs(last->y[PHI]) > 10.0) {
            err = -3;
        }
    }
    if (err == 0) {
        stats->sting_rms_rad = twist_n > 0u ? sqrt(twist_sq / (double)twist_n) : 0.0;
        stats->final_phi_rad = node_at(&s, s.count - 1u)->y[PHI];
    }
    free(s.ring);
    return err;
}

int truth_euler_reference(const truth_wing *w, double phi0, double dt, size_t n, double *phi)
{
    const size_t k = (size_t)lround(w->T_s / dt);
    double *line = calloc(k, sizeof *line);
    if (line == NULL || k == 0u) {
        free(line);
        return -2;
    }
    const double Q = truth_wing_Q(w), b = truth_wing_b(w), lref = truth_wing_lref(w);
    const double c = PI / w->T_s;
    double x1 = 0.0, x2 = 0.0, x3 = phi0, x4 = 0.0;
    phi[0] = x3;
    for (size_t i = 0; i < n; ++i) {
        const double p = lref * x4;
        const double p_delayed = line[i % k]; /* written k steps ago */
        line[i % k] = p;
        const double d1 = c * x2;
        const double d2 = -c * x1 + p + p_delayed;
        const double d4 = Q * truth_roll_coefficient(w, x3, p, x1) - b * x4;
        x1 += dt * d1;
        x2 += dt * d2;
        x3 += dt * x4;
        x4 += dt * d4;
        phi[i + 1u] = x3;
    }
    free(line);
    return 0;
}
