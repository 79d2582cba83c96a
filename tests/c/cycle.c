/* Plain C host for scripts/valgrind.sh: instantiate -> simulate -> FMU
 * state save/restore/serialize/deserialize (and a refused corrupted buffer)
 * -> derivatives -> free, on one FMU binary. Exits non-zero if any call
 * returns an unexpected status. Builds with gcc on Linux (x86_64,
 * aarch64) and with mingw for Windows; types and loader in fmu_lib.h. */
#include "fmu_lib.h"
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

int main(int argc, char **argv) {
    if (argc != 4) { fprintf(stderr, "usage: cycle LIB GUID STEPS\n"); return 2; }
    if (!fmu_lib_open(argv[1])) return 2;
    comp (*instantiate)(const char *, int, const char *, const char *, const callbacks *, int, int) = fmu_sym("fmi2Instantiate");
    void (*free_instance)(comp) = fmu_sym("fmi2FreeInstance");
    int (*setup)(comp, int, double, double, int, double) = fmu_sym("fmi2SetupExperiment");
    int (*enter_init)(comp) = fmu_sym("fmi2EnterInitializationMode");
    int (*exit_init)(comp) = fmu_sym("fmi2ExitInitializationMode");
    int (*terminate)(comp) = fmu_sym("fmi2Terminate");
    int (*reset)(comp) = fmu_sym("fmi2Reset");
    int (*set_real)(comp, const vref *, size_t, const double *) = fmu_sym("fmi2SetReal");
    int (*get_real)(comp, const vref *, size_t, double *) = fmu_sym("fmi2GetReal");
    int (*get_string)(comp, const vref *, size_t, const char **) = fmu_sym("fmi2GetString");
    int (*do_step)(comp, double, double, int) = fmu_sym("fmi2DoStep");
    int (*get_state)(comp, fmustate *) = fmu_sym("fmi2GetFMUstate");
    int (*set_state)(comp, fmustate) = fmu_sym("fmi2SetFMUstate");
    int (*free_state)(comp, fmustate *) = fmu_sym("fmi2FreeFMUstate");
    int (*state_size)(comp, fmustate, size_t *) = fmu_sym("fmi2SerializedFMUstateSize");
    int (*serialize)(comp, fmustate, char *, size_t) = fmu_sym("fmi2SerializeFMUstate");
    int (*deserialize)(comp, const char *, size_t, fmustate *) = fmu_sym("fmi2DeSerializeFMUstate");
    int (*dir_deriv)(comp, const vref *, size_t, const vref *, size_t, const double *, double *) = fmu_sym("fmi2GetDirectionalDerivative");
    int (*set_in_deriv)(comp, const vref *, size_t, const int *, const double *) = fmu_sym("fmi2SetRealInputDerivatives");
    int (*get_out_deriv)(comp, const vref *, size_t, const int *, double *) = fmu_sym("fmi2GetRealOutputDerivatives");

    callbacks cb = {logger, NULL, NULL, NULL, NULL};
    int steps = atoi(argv[3]);
    for (int round = 0; round < 2; round++) {
        comp c = instantiate("valgrind", 1, argv[2], NULL, &cb, 0, 1);
        if (!c) { fprintf(stderr, "instantiate failed\n"); return 1; }
        EXPECT(setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
        EXPECT(enter_init(c), 0);
        EXPECT(exit_init(c), 0);
        const vref v = 0, outs[2] = {3, 4}, knowns[2] = {0, 1};
        const int one = 1;
        double y[2], d[2], t = 0.0, h = 1e-3, w = 2 * M_PI * 2.0;
        for (int k = 0; k < steps; k++, t += h) {
            double vel = 0.01 * w * cos(w * t), acc = -0.01 * w * w * sin(w * t), dv[2] = {1.0, 0.0};
            EXPECT(set_real(c, &v, 1, &vel), 0);
            if (round == 1) EXPECT(set_in_deriv(c, &v, 1, &one, &acc), 0);
            EXPECT(do_step(c, t, h, 1), 0);
            EXPECT(get_real(c, outs, 2, y), 0);
            if (k % 100 == 50) {
                fmustate s = NULL, s2 = NULL;
                size_t n = 0;
                EXPECT(get_state(c, &s), 0);
                EXPECT(get_state(c, &s), 0); /* overwrite in place */
                EXPECT(state_size(c, s, &n), 0);
                char *buf = malloc(n);
                EXPECT(serialize(c, s, buf, n), 0);
                EXPECT(deserialize(c, buf, n, &s2), 0);
                EXPECT(set_state(c, s2), 0);
                EXPECT(dir_deriv(c, outs, 2, knowns, 2, dv, d), 0);
                EXPECT(get_out_deriv(c, outs, 1, &one, d), 0);
                const char *name = NULL;
                const vref id_ref = 0xffffffffu;
                EXPECT(get_string(c, &id_ref, 1, &name), 3); /* unknown reference: error ... */
                EXPECT(reset(c), 0);                         /* ... and the master resets */
                EXPECT(set_state(c, s), 0);                  /* back where we were */
                buf[n / 2] ^= 1;
                fmustate bad = NULL;
                EXPECT(deserialize(c, buf, n, &bad), 3);      /* refused, nothing allocated */
                EXPECT(reset(c), 0);
                EXPECT(set_state(c, s2), 0);
                EXPECT(deserialize(c, buf, n - 1, &bad), 3);  /* truncated */
                EXPECT(reset(c), 0);
                EXPECT(set_state(c, s2), 0);
                free(buf);
                EXPECT(free_state(c, &s), 0);
                EXPECT(free_state(c, &s2), 0);
            }
        }
        EXPECT(terminate(c), 0);
        free_instance(c);
    }
    fmu_lib_close();
    if (failures) fprintf(stderr, "%d unexpected statuses\n", failures);
    return failures ? 1 : 0;
}
