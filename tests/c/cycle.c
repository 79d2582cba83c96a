/* Plain C host for scripts/valgrind.sh and scripts/cross-test.sh:
 * instantiate -> simulate -> FMU state save/restore/serialize/deserialize
 * (and a refused corrupted buffer) -> derivatives -> free, twice, on one
 * FMU binary; then a Model Exchange cycle: event iteration, integration
 * with me_host.h (directional derivatives for its Jacobian, events),
 * nominals, FMU state in continuous-time mode, a state vector of the wrong
 * length and a Co-Simulation call refused. Exits non-zero if any call
 * returns an unexpected status. The optional IN1 IN2 OUT1 OUT2 DERIVS
 * (scripts/fmu-roles.sh's fmu_roles) name the drive input, a second
 * input, two outputs, and whether input and output derivatives are offered
 * (else they must be refused); the default 0 1 3 4 1 is an absorber's. The
 * Model Exchange cycle runs when NZ STATES DERIVATIVES (me_roles) follow.
 * Builds with gcc on Linux (x86_64, aarch64) and with mingw for Windows;
 * types and loader in fmu_lib.h. */
#include "fmu_lib.h"
#include "me_host.h"
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void logger(void *env, const char *name, int status, const char *cat, const char *msg, ...) {
    (void)env;
    if (getenv("CYCLE_VERBOSE")) fprintf(stderr, "[%s %d %s] %s\n", name, status, cat, msg);
}

static int failures;
#define EXPECT(call, want) do { int s_ = (call); if (s_ != (want)) { fprintf(stderr, "%s:%d %s -> %d, want %d\n", __FILE__, __LINE__, #call, s_, want); failures++; } } while (0)

/* The Model Exchange cycle over `steps` intervals of 1 ms. */
static void model_exchange(const fmi2_api *fmi, const char *guid, int steps, me_model *m, vref v, const vref *outs) {
    callbacks cb = {logger, NULL, NULL, NULL, NULL};
    comp c = fmi->instantiate("valgrind-me", 0, guid, NULL, &cb, 0, 1);
    if (!c) { fprintf(stderr, "instantiate for Model Exchange failed\n"); failures++; return; }
    double nominal[ME_MAX], x[ME_MAX + 1], y[2], t = 0.0, h = 1e-3, w = 2 * M_PI * 2.0;
    EXPECT(fmi->get_nominals(c, nominal, (size_t)m->nx), 0);
    for (int i = 0; i < m->nx; i++)
        if (!(nominal[i] > 0)) { fprintf(stderr, "nominal %d = %g\n", i, nominal[i]); failures++; }
    EXPECT(fmi->setup(c, 1, 1e-6, 0.0, 0, 0.0), 0);
    EXPECT(fmi->enter_init(c), 0);
    EXPECT(fmi->exit_init(c), 0);
    EXPECT(fmi->do_step(c, 0.0, h, 1), 3); /* a Co-Simulation call: refused ... */
    EXPECT(fmi->reset(c), 0);             /* ... and the host starts again */
    EXPECT(fmi->setup(c, 1, 1e-6, 0.0, 0, 0.0), 0);
    EXPECT(fmi->enter_init(c), 0);
    EXPECT(fmi->exit_init(c), 0);
    me_settle(fmi, c);
    me_start(fmi, c, m);
    for (int k = 0; k < steps; k++, t += h) {
        double vel = 0.01 * w * cos(w * t);
        EXPECT(fmi->set_real(c, &v, 1, &vel), 0);
        me_interval(fmi, c, m, t, h, 1);
        EXPECT(fmi->get_real(c, outs, 2, y), 0);
        if (k % 50 == 25) {
            fmustate s = NULL, s2 = NULL;
            size_t n = 0;
            EXPECT(fmi->get_state(c, &s), 0);
            EXPECT(fmi->state_size(c, s, &n), 0);
            char *buf = malloc(n);
            EXPECT(fmi->serialize(c, s, buf, n), 0);
            EXPECT(fmi->deserialize(c, buf, n, &s2), 0);
            EXPECT(fmi->get_states(c, x, (size_t)m->nx), 0);
            EXPECT(fmi->set_states(c, x, (size_t)m->nx + 1), 3); /* wrong length: refused ... */
            EXPECT(fmi->reset(c), 0);
            EXPECT(fmi->set_state(c, s2), 0);                    /* ... and restored */
            free(buf);
            EXPECT(fmi->free_state(c, &s), 0);
            EXPECT(fmi->free_state(c, &s2), 0);
        }
    }
    EXPECT(fmi->terminate(c), 0);
    fmi->free_instance(c);
    failures += me_failures;
}

int main(int argc, char **argv) {
    if (argc != 4 && argc != 9 && argc != 12) {
        fprintf(stderr, "usage: cycle LIB GUID STEPS [IN1 IN2 OUT1 OUT2 DERIVS [NZ STATES DERIVATIVES]]\n");
        return 2;
    }
    if (!fmu_lib_open(argv[1])) return 2;
    const fmi2_api fmi = fmu_api();

    callbacks cb = {logger, NULL, NULL, NULL, NULL};
    int steps = atoi(argv[3]);
    const int custom = argc >= 9;
    const vref v = custom ? (vref)atoi(argv[4]) : 0, knowns[2] = {v, custom ? (vref)atoi(argv[5]) : 1};
    const vref outs[2] = {custom ? (vref)atoi(argv[6]) : 3, custom ? (vref)atoi(argv[7]) : 4};
    const int derivs = custom ? atoi(argv[8]) : 1;
    for (int round = 0; round < 2; round++) {
        comp c = fmi.instantiate("valgrind", 1, argv[2], NULL, &cb, 0, 1);
        if (!c) { fprintf(stderr, "instantiate failed\n"); return 1; }
        EXPECT(fmi.setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
        EXPECT(fmi.enter_init(c), 0);
        EXPECT(fmi.exit_init(c), 0);
        const int one = 1;
        double y[2], d[2], t = 0.0, h = 1e-3, w = 2 * M_PI * 2.0;
        for (int k = 0; k < steps; k++, t += h) {
            double vel = 0.01 * w * cos(w * t), acc = -0.01 * w * w * sin(w * t), dv[2] = {1.0, 0.0};
            EXPECT(fmi.set_real(c, &v, 1, &vel), 0);
            if (round == 1 && derivs) EXPECT(fmi.set_in_deriv(c, &v, 1, &one, &acc), 0);
            EXPECT(fmi.do_step(c, t, h, 1), 0);
            EXPECT(fmi.get_real(c, outs, 2, y), 0);
            if (k % 100 == 50) {
                fmustate s = NULL, s2 = NULL;
                size_t n = 0;
                EXPECT(fmi.get_state(c, &s), 0);
                EXPECT(fmi.get_state(c, &s), 0); /* overwrite in place */
                EXPECT(fmi.state_size(c, s, &n), 0);
                char *buf = malloc(n);
                EXPECT(fmi.serialize(c, s, buf, n), 0);
                EXPECT(fmi.deserialize(c, buf, n, &s2), 0);
                EXPECT(fmi.set_state(c, s2), 0);
                EXPECT(fmi.dir_deriv(c, outs, 2, knowns, 2, dv, d), 0);
                EXPECT(fmi.get_out_deriv(c, outs, 1, &one, d), derivs ? 0 : 3); /* refused: not offered */
                const char *name = NULL;
                const vref id_ref = 0xffffffffu;
                EXPECT(fmi.get_string(c, &id_ref, 1, &name), 3); /* unknown reference: error ... */
                EXPECT(fmi.reset(c), 0);                         /* ... and the master resets */
                EXPECT(fmi.set_state(c, s), 0);                  /* back where we were */
                buf[n / 2] ^= 1;
                fmustate bad = NULL;
                EXPECT(fmi.deserialize(c, buf, n, &bad), 3);      /* refused, nothing allocated */
                EXPECT(fmi.reset(c), 0);
                EXPECT(fmi.set_state(c, s2), 0);
                EXPECT(fmi.deserialize(c, buf, n - 1, &bad), 3);  /* truncated */
                EXPECT(fmi.reset(c), 0);
                EXPECT(fmi.set_state(c, s2), 0);
                free(buf);
                EXPECT(fmi.free_state(c, &s), 0);
                EXPECT(fmi.free_state(c, &s2), 0);
            }
        }
        EXPECT(fmi.terminate(c), 0);
        fmi.free_instance(c);
    }
    me_model m;
    if (argc == 12) {
        if (!me_parse(&m, argv[9], argv[10], argv[11])) { fprintf(stderr, "bad NZ STATES DERIVATIVES\n"); return 2; }
        model_exchange(&fmi, argv[2], steps / 4, &m, v, outs);
    }
    fmu_lib_close();
    if (failures) fprintf(stderr, "%d unexpected statuses\n", failures);
    return failures ? 1 : 0;
}
