/* Loader shim shared by the C hosts (cycle.c, crosscheck.c): open an FMU
 * binary and look up its fmi2* functions with dlopen/dlsym/dlclose on
 * POSIX (Linux x86_64 and aarch64) and LoadLibraryA/GetProcAddress/
 * FreeLibrary on Windows (mingw). Header-only; each host includes it once.
 *   fmu_lib_open(path)  -> nonzero on success, else prints why and returns 0
 *   fmu_sym(name)       -> the function; exits with status 2 if it is missing
 *   fmu_lib_close()
 *   fmu_api()           -> every fmi2* function the FMI 2.0 hosts call (fmi2_api,
 *                          Model Exchange's included; cycle3.c looks up its
 *                          fmi3* functions itself)
 * plus the FMI 2.0 types the hosts use, written out from the standard's
 * headers (fmi2TypesPlatform.h, default platform: fmi2Boolean is int,
 * fmi2ValueReference unsigned int), and M_PI, which strict C11 <math.h>
 * does not give. */
#ifndef FMU_LIB_H
#define FMU_LIB_H

/* mingw: the C99 printf/strtod of mingw-w64 (correctly rounded "%.17g"),
 * not msvcrt's. */
#if defined(_WIN32) && !defined(__USE_MINGW_ANSI_STDIO)
#define __USE_MINGW_ANSI_STDIO 1
#endif
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

typedef void *comp;
typedef void *fmustate;
typedef unsigned int vref;
typedef void (*logger_t)(void *, const char *, int, const char *, const char *, ...);
/* What fmi2NewDiscreteStates returns (fmi2FunctionTypes.h). */
typedef struct {
    int new_discrete_states_needed;
    int terminate_simulation;
    int nominals_changed;
    int values_changed;
    int next_event_time_defined;
    double next_event_time;
} event_info;

typedef struct {
    logger_t logger;
    void *(*allocate)(size_t, size_t);
    void (*free)(void *);
    void (*step_finished)(void *, int);
    void *env;
} callbacks;

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#ifdef _WIN32
#include <windows.h>
static HMODULE fmu_lib_;
static int fmu_lib_open(const char *path) {
    fmu_lib_ = LoadLibraryA(path);
    if (!fmu_lib_) fprintf(stderr, "LoadLibraryA(%s) failed: error %lu\n", path, (unsigned long)GetLastError());
    return fmu_lib_ != NULL;
}
static void *fmu_sym(const char *name) {
    /* FARPROC -> void *: a function pointer through an object pointer, as
     * dlsym does; fine on every Windows ABI. */
    void *f = (void *)(INT_PTR)GetProcAddress(fmu_lib_, name);
    if (!f) { fprintf(stderr, "missing %s\n", name); exit(2); }
    return f;
}
static void fmu_lib_close(void) { FreeLibrary(fmu_lib_); }
#else
#include <dlfcn.h>
static void *fmu_lib_;
static int fmu_lib_open(const char *path) {
    fmu_lib_ = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!fmu_lib_) fprintf(stderr, "%s\n", dlerror());
    return fmu_lib_ != NULL;
}
static void *fmu_sym(const char *name) {
    void *f = dlsym(fmu_lib_, name);
    if (!f) { fprintf(stderr, "missing %s\n", name); exit(2); }
    return f;
}
static void fmu_lib_close(void) { dlclose(fmu_lib_); }
#endif

/* The FMI 2.0 functions the hosts call, looked up once by fmu_api(). */
typedef struct {
    comp (*instantiate)(const char *, int, const char *, const char *, const callbacks *, int, int);
    void (*free_instance)(comp);
    int (*setup)(comp, int, double, double, int, double);
    int (*enter_init)(comp);
    int (*exit_init)(comp);
    int (*terminate)(comp);
    int (*reset)(comp);
    int (*set_real)(comp, const vref *, size_t, const double *);
    int (*get_real)(comp, const vref *, size_t, double *);
    int (*get_string)(comp, const vref *, size_t, const char **);
    int (*do_step)(comp, double, double, int);
    int (*get_state)(comp, fmustate *);
    int (*set_state)(comp, fmustate);
    int (*free_state)(comp, fmustate *);
    int (*state_size)(comp, fmustate, size_t *);
    int (*serialize)(comp, fmustate, char *, size_t);
    int (*deserialize)(comp, const char *, size_t, fmustate *);
    int (*dir_deriv)(comp, const vref *, size_t, const vref *, size_t, const double *, double *);
    int (*set_in_deriv)(comp, const vref *, size_t, const int *, const double *);
    int (*get_out_deriv)(comp, const vref *, size_t, const int *, double *);
    int (*enter_event_mode)(comp);
    int (*new_discrete_states)(comp, event_info *);
    int (*enter_continuous)(comp);
    int (*completed_step)(comp, int, int *, int *);
    int (*set_time)(comp, double);
    int (*set_states)(comp, const double *, size_t);
    int (*get_derivatives)(comp, double *, size_t);
    int (*get_indicators)(comp, double *, size_t);
    int (*get_states)(comp, double *, size_t);
    int (*get_nominals)(comp, double *, size_t);
} fmi2_api;

static inline fmi2_api fmu_api(void) {
    fmi2_api f;
    f.instantiate = fmu_sym("fmi2Instantiate");
    f.free_instance = fmu_sym("fmi2FreeInstance");
    f.setup = fmu_sym("fmi2SetupExperiment");
    f.enter_init = fmu_sym("fmi2EnterInitializationMode");
    f.exit_init = fmu_sym("fmi2ExitInitializationMode");
    f.terminate = fmu_sym("fmi2Terminate");
    f.reset = fmu_sym("fmi2Reset");
    f.set_real = fmu_sym("fmi2SetReal");
    f.get_real = fmu_sym("fmi2GetReal");
    f.get_string = fmu_sym("fmi2GetString");
    f.do_step = fmu_sym("fmi2DoStep");
    f.get_state = fmu_sym("fmi2GetFMUstate");
    f.set_state = fmu_sym("fmi2SetFMUstate");
    f.free_state = fmu_sym("fmi2FreeFMUstate");
    f.state_size = fmu_sym("fmi2SerializedFMUstateSize");
    f.serialize = fmu_sym("fmi2SerializeFMUstate");
    f.deserialize = fmu_sym("fmi2DeSerializeFMUstate");
    f.dir_deriv = fmu_sym("fmi2GetDirectionalDerivative");
    f.set_in_deriv = fmu_sym("fmi2SetRealInputDerivatives");
    f.get_out_deriv = fmu_sym("fmi2GetRealOutputDerivatives");
    f.enter_event_mode = fmu_sym("fmi2EnterEventMode");
    f.new_discrete_states = fmu_sym("fmi2NewDiscreteStates");
    f.enter_continuous = fmu_sym("fmi2EnterContinuousTimeMode");
    f.completed_step = fmu_sym("fmi2CompletedIntegratorStep");
    f.set_time = fmu_sym("fmi2SetTime");
    f.set_states = fmu_sym("fmi2SetContinuousStates");
    f.get_derivatives = fmu_sym("fmi2GetDerivatives");
    f.get_indicators = fmu_sym("fmi2GetEventIndicators");
    f.get_states = fmu_sym("fmi2GetContinuousStates");
    f.get_nominals = fmu_sym("fmi2GetNominalsOfContinuousStates");
    return f;
}

#endif
