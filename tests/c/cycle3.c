/* Plain C host of the FMI 3.0 interface, for scripts/valgrind.sh (memcheck)
 * and scripts/cross-test.sh (win64 under wine, aarch64 under qemu):
 * instantiate -> initialize -> simulate -> FMU state save/restore/
 * serialize/deserialize (and refused corrupted and truncated buffers) ->
 * directional, adjoint and output derivatives -> a function of an
 * interface not offered (refused, then reset) -> terminate -> free, twice,
 * on one FMU binary. Exits non-zero if any call returns an unexpected
 * status. Optional IN1 IN2 OUT1 OUT2 DERIVS as for cycle.c. The FMI 3.0 types are written out from fmi3PlatformTypes.h
 * (fmi3Boolean is C bool); the loader is fmu_lib.h's. */
#include "fmu_lib.h"
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *inst3;
typedef void (*log3_t)(void *, int, const char *, const char *);

static int messages;
static void log3(void *env, int status, const char *cat, const char *msg) {
    (void)env;
    messages++;
    if (getenv("CYCLE_VERBOSE")) fprintf(stderr, "[%d %s] %s\n", status, cat, msg);
}

static int failures;
#define EXPECT(call, want) do { int s_ = (call); if (s_ != (want)) { fprintf(stderr, "%s:%d %s -> %d, want %d\n", __FILE__, __LINE__, #call, s_, want); failures++; } } while (0)

typedef inst3 (*instantiate_t)(const char *, const char *, const char *, bool, bool, bool, bool, const uint32_t *, size_t, void *, log3_t, void *);
typedef int (*enter_init_t)(inst3, bool, double, double, bool, double);
typedef int (*call_t)(inst3);
typedef int (*floats_t)(inst3, const uint32_t *, size_t, double *, size_t);
typedef int (*do_step_t)(inst3, double, double, bool, bool *, bool *, bool *, double *);
typedef int (*state_t)(inst3, void **);
typedef int (*set_state_t)(inst3, void *);
typedef int (*size_t_t)(inst3, void *, size_t *);
typedef int (*serialize_t)(inst3, void *, uint8_t *, size_t);
typedef int (*deserialize_t)(inst3, const uint8_t *, size_t, void **);
typedef int (*deriv_t)(inst3, const uint32_t *, size_t, const uint32_t *, size_t, const double *, size_t, double *, size_t);
typedef int (*out_deriv_t)(inst3, const uint32_t *, size_t, const int32_t *, double *, size_t);

int main(int argc, char **argv) {
    if (argc != 4 && argc != 9) { fprintf(stderr, "usage: cycle3 LIB INSTANTIATION_TOKEN STEPS [IN1 IN2 OUT1 OUT2 DERIVS]\n"); return 2; }
    if (!fmu_lib_open(argv[1])) return 2;
    instantiate_t instantiate = (instantiate_t)fmu_sym("fmi3InstantiateCoSimulation");
    void (*free_instance)(inst3) = (void (*)(inst3))fmu_sym("fmi3FreeInstance");
    enter_init_t enter_init = (enter_init_t)fmu_sym("fmi3EnterInitializationMode");
    call_t exit_init = (call_t)fmu_sym("fmi3ExitInitializationMode");
    call_t terminate = (call_t)fmu_sym("fmi3Terminate");
    call_t reset = (call_t)fmu_sym("fmi3Reset");
    call_t enter_event_mode = (call_t)fmu_sym("fmi3EnterEventMode");
    floats_t set_float64 = (floats_t)fmu_sym("fmi3SetFloat64");
    floats_t get_float64 = (floats_t)fmu_sym("fmi3GetFloat64");
    do_step_t do_step = (do_step_t)fmu_sym("fmi3DoStep");
    state_t get_state = (state_t)fmu_sym("fmi3GetFMUState");
    set_state_t set_state = (set_state_t)fmu_sym("fmi3SetFMUState");
    state_t free_state = (state_t)fmu_sym("fmi3FreeFMUState");
    size_t_t state_size = (size_t_t)fmu_sym("fmi3SerializedFMUStateSize");
    serialize_t serialize = (serialize_t)fmu_sym("fmi3SerializeFMUState");
    deserialize_t deserialize = (deserialize_t)fmu_sym("fmi3DeserializeFMUState");
    deriv_t dir_deriv = (deriv_t)fmu_sym("fmi3GetDirectionalDerivative");
    deriv_t adj_deriv = (deriv_t)fmu_sym("fmi3GetAdjointDerivative");
    out_deriv_t out_deriv = (out_deriv_t)fmu_sym("fmi3GetOutputDerivatives");

    int steps = atoi(argv[3]);
    const int custom = argc == 9;
    const uint32_t v = custom ? (uint32_t)atoi(argv[4]) : 0, knowns[2] = {v, custom ? (uint32_t)atoi(argv[5]) : 1};
    const uint32_t outs[2] = {custom ? (uint32_t)atoi(argv[6]) : 3, custom ? (uint32_t)atoi(argv[7]) : 4};
    const int derivs = custom ? atoi(argv[8]) : 1;
    for (int round = 0; round < 2; round++) {
        inst3 c = instantiate("cycle3", argv[2], NULL, false, true, false, false, NULL, 0, NULL, log3, NULL);
        if (!c) { fprintf(stderr, "fmi3InstantiateCoSimulation failed\n"); return 1; }
        EXPECT(enter_init(c, false, 0.0, 0.0, round == 1, 10.0), 0);
        EXPECT(exit_init(c), 0);
        const int32_t orders[2] = {1, 1};
        double y[2], d[2], t = 0.0, h = 1e-3, w = 2 * M_PI * 2.0, last = 0.0;
        bool event = true, stop = true, early = true;
        for (int k = 0; k < steps; k++, t = (k) * h) {
            double vel = 0.01 * w * cos(w * t), seed[2] = {1.0, 0.5};
            EXPECT(set_float64(c, &v, 1, &vel, 1), 0);
            EXPECT(do_step(c, t, h, true, &event, &stop, &early, &last), 0);
            if (event || stop || early || fabs(last - (t + h)) > 1e-12) { fprintf(stderr, "fmi3DoStep outputs at step %d\n", k); failures++; }
            EXPECT(get_float64(c, outs, 2, y, 2), 0);
            if (k % 100 == 50) {
                void *s = NULL, *s2 = NULL, *bad = NULL;
                size_t n = 0;
                EXPECT(get_state(c, &s), 0);
                EXPECT(get_state(c, &s), 0); /* overwrite in place */
                EXPECT(state_size(c, s, &n), 0);
                uint8_t *buf = malloc(n);
                EXPECT(serialize(c, s, buf, n), 0);
                EXPECT(deserialize(c, buf, n, &s2), 0);
                EXPECT(set_state(c, s2), 0);
                EXPECT(dir_deriv(c, outs, 2, knowns, 2, seed, 2, d, 2), 0);
                EXPECT(adj_deriv(c, outs, 2, knowns, 2, seed, 2, d, 2), 0);
                EXPECT(out_deriv(c, outs, 2, orders, d, 2), derivs ? 0 : 3); /* refused: not offered */
                EXPECT(enter_event_mode(c), 3); /* no event mode: refused ... */
                EXPECT(reset(c), 0);            /* ... and the importer resets */
                EXPECT(set_state(c, s), 0);     /* back where we were */
                buf[n / 2] ^= 1;
                EXPECT(deserialize(c, buf, n, &bad), 3); /* corrupted: refused, nothing allocated */
                EXPECT(reset(c), 0);
                EXPECT(set_state(c, s2), 0);
                EXPECT(deserialize(c, buf, n - 1, &bad), 3); /* truncated */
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
    if (messages == 0) { fprintf(stderr, "no logger message arrived (the refusals log)\n"); failures++; }
    if (failures) fprintf(stderr, "%d unexpected results\n", failures);
    return failures ? 1 : 0;
}
