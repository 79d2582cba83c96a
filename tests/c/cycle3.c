/* Plain C host of the FMI 3.0 interface, for scripts/valgrind.sh (memcheck)
 * and scripts/cross-test.sh (win64 under wine, aarch64 under qemu):
 * instantiate -> initialize -> simulate -> FMU state save/restore/
 * serialize/deserialize (and refused corrupted and truncated buffers) ->
 * directional, adjoint and output derivatives -> a function of an
 * interface not offered (refused, then reset) -> terminate -> free, twice,
 * on one FMU binary; then, given NZ STATES DERIVATIVES as for cycle.c, a
 * Model Exchange cycle (fmi3InstantiateModelExchange): the numbers of
 * states and indicators, fmi3UpdateDiscreteStates, explicit Euler steps
 * through the state calls, the derivatives' directional derivative, FMU
 * state, a Co-Simulation call and a state vector of the wrong length
 * refused. Exits non-zero if any call returns an unexpected status.
 * Optional IN1 IN2 OUT1 OUT2 DERIVS as for cycle.c. The FMI 3.0 types are
 * written out from fmi3PlatformTypes.h (fmi3Boolean is C bool); the loader
 * is fmu_lib.h's. */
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
typedef inst3 (*instantiate_me_t)(const char *, const char *, const char *, bool, bool, void *, log3_t);
typedef int (*vector_t)(inst3, double *, size_t);
typedef int (*set_vector_t)(inst3, const double *, size_t);
typedef int (*count_t)(inst3, size_t *);
typedef int (*update_t)(inst3, bool *, bool *, bool *, bool *, bool *, double *);
typedef int (*completed_t)(inst3, bool, bool *, bool *);
typedef int (*set_time_t)(inst3, double);

/* A comma-separated list of value references; their number (at most 16). */
static size_t refs(const char *text, uint32_t *out) {
    size_t n = 0;
    for (const char *p = text; *p && n < 16; n++) {
        char *end;
        out[n] = (uint32_t)strtoul(p, &end, 10);
        if (end == p) break;
        p = *end == ',' ? end + 1 : end;
    }
    return n;
}

/* The Model Exchange cycle: `steps` explicit Euler steps of 1 us. */
static void model_exchange(const char *token, int steps, size_t nz, const char *state_list, const char *derivative_list, uint32_t v) {
    instantiate_me_t instantiate = (instantiate_me_t)fmu_sym("fmi3InstantiateModelExchange");
    void (*free_instance)(inst3) = (void (*)(inst3))fmu_sym("fmi3FreeInstance");
    enter_init_t enter_init = (enter_init_t)fmu_sym("fmi3EnterInitializationMode");
    call_t exit_init = (call_t)fmu_sym("fmi3ExitInitializationMode");
    call_t enter_ct = (call_t)fmu_sym("fmi3EnterContinuousTimeMode");
    call_t enter_event_mode = (call_t)fmu_sym("fmi3EnterEventMode");
    call_t terminate = (call_t)fmu_sym("fmi3Terminate");
    call_t reset = (call_t)fmu_sym("fmi3Reset");
    floats_t set_float64 = (floats_t)fmu_sym("fmi3SetFloat64");
    do_step_t do_step = (do_step_t)fmu_sym("fmi3DoStep");
    count_t n_states = (count_t)fmu_sym("fmi3GetNumberOfContinuousStates");
    count_t n_indicators = (count_t)fmu_sym("fmi3GetNumberOfEventIndicators");
    update_t update = (update_t)fmu_sym("fmi3UpdateDiscreteStates");
    completed_t completed = (completed_t)fmu_sym("fmi3CompletedIntegratorStep");
    set_time_t set_time = (set_time_t)fmu_sym("fmi3SetTime");
    vector_t get_states = (vector_t)fmu_sym("fmi3GetContinuousStates");
    vector_t get_derivatives = (vector_t)fmu_sym("fmi3GetContinuousStateDerivatives");
    vector_t get_indicators = (vector_t)fmu_sym("fmi3GetEventIndicators");
    vector_t get_nominals = (vector_t)fmu_sym("fmi3GetNominalsOfContinuousStates");
    set_vector_t set_states = (set_vector_t)fmu_sym("fmi3SetContinuousStates");
    deriv_t dir_deriv = (deriv_t)fmu_sym("fmi3GetDirectionalDerivative");
    state_t get_state = (state_t)fmu_sym("fmi3GetFMUState");
    set_state_t set_state = (set_state_t)fmu_sym("fmi3SetFMUState");
    state_t free_state = (state_t)fmu_sym("fmi3FreeFMUState");

    uint32_t states[16], derivatives[16];
    const size_t nx = refs(state_list, states);
    if (nx == 0 || refs(derivative_list, derivatives) != nx || nz > 16) { fprintf(stderr, "bad NZ STATES DERIVATIVES\n"); failures++; return; }
    inst3 c = instantiate("cycle3-me", token, NULL, false, true, NULL, log3);
    if (!c) { fprintf(stderr, "fmi3InstantiateModelExchange failed\n"); failures++; return; }
    size_t count = 0;
    EXPECT(n_states(c, &count), 0);
    if (count != nx) { fprintf(stderr, "fmi3GetNumberOfContinuousStates: %zu, the description has %zu\n", count, nx); failures++; }
    EXPECT(n_indicators(c, &count), 0);
    if (count != nz) { fprintf(stderr, "fmi3GetNumberOfEventIndicators: %zu, the description has %zu\n", count, nz); failures++; }
    EXPECT(enter_init(c, true, 1e-6, 0.0, false, 0.0), 0);
    EXPECT(exit_init(c), 0);
    bool need = true, stop = true, nominals = true, values = true, timed = true;
    double next = 0.0, x[17], dx[16], z[16], jx[16], nominal[16], t = 0.0, h = 1e-6, w = 2 * M_PI * 2.0, one = 1.0;
    EXPECT(update(c, &need, &stop, &nominals, &values, &timed, &next), 0);
    if (need || stop || nominals || values || timed) { fprintf(stderr, "fmi3UpdateDiscreteStates asks for more\n"); failures++; }
    EXPECT(enter_ct(c), 0);
    EXPECT(get_nominals(c, nominal, nx), 0);
    for (int k = 0; k < steps; k++, t += h) {
        double vel = 0.01 * w * cos(w * t);
        EXPECT(set_float64(c, &v, 1, &vel, 1), 0);
        EXPECT(get_states(c, x, nx), 0);
        EXPECT(get_derivatives(c, dx, nx), 0);
        for (size_t i = 0; i < nx; i++) x[i] += h * dx[i];
        EXPECT(set_time(c, t + h), 0);
        EXPECT(set_states(c, x, nx), 0);
        bool enter = true, end = true;
        EXPECT(completed(c, true, &enter, &end), 0);
        if (enter || end) { fprintf(stderr, "fmi3CompletedIntegratorStep asks for an event\n"); failures++; }
        if (nz) EXPECT(get_indicators(c, z, nz), 0);
        if (k % 100 == 50) {
            void *s = NULL;
            EXPECT(dir_deriv(c, derivatives, nx, states, 1, &one, 1, jx, nx), 0);
            EXPECT(enter_event_mode(c), 0); /* an event iteration mid-run ... */
            EXPECT(update(c, &need, &stop, &nominals, &values, &timed, &next), 0);
            EXPECT(enter_ct(c), 0);          /* ... and back */
            EXPECT(get_state(c, &s), 0);
            EXPECT(set_states(c, x, nx + 1), 3); /* wrong length: refused ... */
            EXPECT(reset(c), 0);
            EXPECT(set_state(c, s), 0);          /* ... and restored */
            EXPECT(do_step(c, t, h, true, &need, &stop, &values, &next), 3); /* a Co-Simulation call */
            EXPECT(reset(c), 0);
            EXPECT(set_state(c, s), 0);
            EXPECT(free_state(c, &s), 0);
        }
    }
    EXPECT(terminate(c), 0);
    free_instance(c);
}

int main(int argc, char **argv) {
    if (argc != 4 && argc != 9 && argc != 12) {
        fprintf(stderr, "usage: cycle3 LIB INSTANTIATION_TOKEN STEPS [IN1 IN2 OUT1 OUT2 DERIVS [NZ STATES DERIVATIVES]]\n");
        return 2;
    }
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
    const int custom = argc >= 9;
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
    if (argc == 12) model_exchange(argv[2], steps, (size_t)atoi(argv[9]), argv[10], argv[11], v);
    fmu_lib_close();
    if (messages == 0) { fprintf(stderr, "no logger message arrived (the refusals log)\n"); failures++; }
    if (failures) fprintf(stderr, "%d unexpected results\n", failures);
    return failures ? 1 : 0;
}
