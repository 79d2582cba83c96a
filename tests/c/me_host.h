/* Model Exchange integration for the FMI 2.0 C hosts (crosscheck.c,
 * cycle.c): a fixed-step linearly implicit Rosenbrock method, ROS2
 * (Verwer, Spee, Blom and Hundsdorfer, SIAM J. Sci. Comput. 20(4), 1999):
 * second order and L-stable, so the stiff electrical and hydraulic modes
 * need no small step; second order with any matrix in place of the
 * Jacobian (a W-method), so the Jacobian the FMU gives by
 * fmi2GetDirectionalDerivative may be kept over several steps. After
 * each step the event indicators are compared with the step before's; on
 * a change of sign the host enters event mode and iterates the discrete
 * states (the event is located to within the step). An input the host
 * changes in a jump starts a fast transient (the generator current's
 * L/R): me_interval grades its steps from 2^-20 of the interval up, so
 * that the transient is resolved, not only damped. Header-only, after
 * fmu_lib.h; every call's status is counted in me_failures.
 *   me_parse(&m, NZ, "S1,S2,..", "D1,D2,..")  the model's layout (scripts/fmu-roles.sh's me_roles)
 *   me_settle(&fmi, c)                        event iteration, then continuous-time mode
 *   me_start(&fmi, c, &m)                     the event indicators to compare against
 *   me_interval(&fmi, c, &m, t, H, n)         from t to t + H (inputs as set): steps of at most H/n,
 *                                             the first ones graded, the Jacobian fresh at t */
#ifndef ME_HOST_H
#define ME_HOST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ME_MAX 16

typedef struct {
    int nx, nz;
    vref states[ME_MAX], derivatives[ME_MAX];
    double z[ME_MAX];
    double j[ME_MAX * ME_MAX]; /* the Jacobian of the state derivatives */
    double w[ME_MAX * ME_MAX]; /* I - gamma h J, LU-factored */
    int pivot[ME_MAX];
    int events;
} me_model;

static int me_failures;
#define ME_CHECK(call) do { int s_ = (call); if (s_ != 0) { fprintf(stderr, "%s:%d %s -> %d\n", __FILE__, __LINE__, #call, s_); me_failures++; } } while (0)

/* A comma-separated list of value references into out; their number. */
static int me_list(const char *text, vref *out) {
    int n = 0;
    for (const char *p = text; *p && n < ME_MAX; n++) {
        char *end;
        out[n] = (vref)strtoul(p, &end, 10);
        if (end == p) break;
        p = *end == ',' ? end + 1 : end;
    }
    return n;
}

static int me_parse(me_model *m, const char *nz, const char *states, const char *derivatives) {
    memset(m, 0, sizeof *m);
    m->nz = atoi(nz);
    m->nx = me_list(states, m->states);
    return m->nx > 0 && me_list(derivatives, m->derivatives) == m->nx && m->nz >= 0 && m->nz <= ME_MAX;
}

static void me_settle(const fmi2_api *f, comp c) {
    event_info info;
    for (int k = 0; k < 16; k++) {
        memset(&info, 0, sizeof info);
        ME_CHECK(f->new_discrete_states(c, &info));
        if (!info.new_discrete_states_needed) break;
    }
    if (info.new_discrete_states_needed || info.terminate_simulation) { fprintf(stderr, "the event iteration did not settle\n"); me_failures++; }
    ME_CHECK(f->enter_continuous(c));
}

static void me_start(const fmi2_api *f, comp c, me_model *m) {
    if (m->nz) ME_CHECK(f->get_indicators(c, m->z, (size_t)m->nz));
}

/* The Jacobian, one column per directional derivative of the state
 * derivatives along a state. */
static void me_jacobian(const fmi2_api *f, comp c, me_model *m) {
    const int n = m->nx;
    const double one = 1.0;
    double col[ME_MAX];
    for (int j = 0; j < n; j++) {
        ME_CHECK(f->dir_deriv(c, m->derivatives, (size_t)n, &m->states[j], 1, &one, col));
        for (int i = 0; i < n; i++) m->j[i * n + j] = col[i];
    }
}

/* W = I - gamma h J, factored in place with partial pivoting. */
static void me_factor(me_model *m, double gh) {
    const int n = m->nx;
    for (int i = 0; i < n * n; i++) m->w[i] = (i % (n + 1) == 0) - gh * m->j[i];
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(m->w[i * n + k]) > fabs(m->w[p * n + k])) p = i;
        m->pivot[k] = p;
        for (int j = 0; j < n; j++) { double t = m->w[k * n + j]; m->w[k * n + j] = m->w[p * n + j]; m->w[p * n + j] = t; }
        for (int i = k + 1; i < n; i++) {
            double l = m->w[i * n + k] /= m->w[k * n + k];
            for (int j = k + 1; j < n; j++) m->w[i * n + j] -= l * m->w[k * n + j];
        }
    }
}

/* b := W^-1 b with the factors of me_factor. */
static void me_solve(const me_model *m, double *b) {
    const int n = m->nx;
    for (int k = 0; k < n; k++) { double t = b[k]; b[k] = b[m->pivot[k]]; b[m->pivot[k]] = t; }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < i; j++) b[i] -= m->w[i * n + j] * b[j];
    for (int i = n - 1; i >= 0; i--) {
        for (int j = i + 1; j < n; j++) b[i] -= m->w[i * n + j] * b[j];
        b[i] /= m->w[i * n + i];
    }
}

/* One step of h from t; W is factored for this h. */
static void me_step(const fmi2_api *f, comp c, me_model *m, double t, double h) {
    const size_t n = (size_t)m->nx;
    double y[ME_MAX], k1[ME_MAX], k2[ME_MAX], y1[ME_MAX], z[ME_MAX];
    ME_CHECK(f->get_states(c, y, n));
    ME_CHECK(f->get_derivatives(c, k1, n));
    me_solve(m, k1);
    for (size_t i = 0; i < n; i++) y1[i] = y[i] + h * k1[i];
    ME_CHECK(f->set_time(c, t + h));
    ME_CHECK(f->set_states(c, y1, n));
    ME_CHECK(f->get_derivatives(c, k2, n));
    for (size_t i = 0; i < n; i++) k2[i] -= 2.0 * k1[i];
    me_solve(m, k2);
    for (size_t i = 0; i < n; i++) y1[i] = y[i] + 1.5 * h * k1[i] + 0.5 * h * k2[i];
    ME_CHECK(f->set_states(c, y1, n));
    int enter = 1, stop = 1;
    ME_CHECK(f->completed_step(c, 1, &enter, &stop));
    if (enter || stop) { fprintf(stderr, "fmi2CompletedIntegratorStep asked for an event at t = %g\n", t + h); me_failures++; }
    if (!m->nz) return;
    ME_CHECK(f->get_indicators(c, z, (size_t)m->nz));
    for (int i = 0; i < m->nz; i++) {
        if ((z[i] > 0) != (m->z[i] > 0)) {
            ME_CHECK(f->enter_event_mode(c));
            me_settle(f, c);
            m->events++;
            ME_CHECK(f->get_indicators(c, z, (size_t)m->nz));
            break;
        }
    }
    memcpy(m->z, z, sizeof z);
}

static void me_interval(const fmi2_api *f, comp c, me_model *m, double t, double span, int n) {
    const double gamma = 1.0 + 1.0 / sqrt(2.0), longest = span / n;
    double h = ldexp(span, -20), done = 0.0, factored = 0.0;
    me_jacobian(f, c, m);
    while (done < span) {
        if (h > longest) h = longest;
        if (span - done < 1.5 * h) h = span - done; /* the last step ends the interval */
        if (h != factored) me_factor(m, gamma * h);
        factored = h;
        me_step(f, c, m, t + done, h);
        done = span - done - h <= 0.0 ? span : done + h;
        h *= 2.0;
    }
}

#endif
