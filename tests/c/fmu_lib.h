/* Loader shim shared by the C hosts (cycle.c, crosscheck.c): open an FMU
 * binary and look up its fmi2* functions with dlopen/dlsym/dlclose on
 * POSIX (Linux x86_64 and aarch64) and LoadLibraryA/GetProcAddress/
 * FreeLibrary on Windows (mingw). Header-only; each host includes it once.
 *   fmu_lib_open(path)  -> nonzero on success, else prints why and returns 0
 *   fmu_sym(name)       -> the function; exits with status 2 if it is missing
 *   fmu_lib_close()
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

#endif
