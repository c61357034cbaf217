/* A minimal FMI importer for the tests: loads an FMU's shared library
 * (dlopen on Linux, LoadLibrary on Windows), runs it at a constant speed
 * with its default parameters (both faults) and prints the outputs every
 * 100 steps as the hex bits of the doubles, so that two platforms' runs
 * compare exactly as text.
 *
 *   fmu_loader LIBRARY 2|3 GUID-OR-TOKEN SECONDS RPM SPEED_VR BOOL_VR REAL_VR...
 *
 * The communication points are t_k = k * 1 ms; each step goes from t_k to
 * t_(k+1). The FMI types are declared here as the standard's headers do. */
#define __USE_MINGW_ANSI_STDIO 1
#include <inttypes.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
static void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static void *symbol(void *lib, const char *name) { return (void *)GetProcAddress((HMODULE)lib, name); }
#else
#include <dlfcn.h>
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(void *lib, const char *name) { return dlsym(lib, name); }
#endif

#define MAX_OUTPUTS 512

static void *lib;

static void *need(const char *name) {
    void *f = symbol(lib, name);
    if (!f) {
        fprintf(stderr, "missing symbol %s\n", name);
        exit(2);
    }
    return f;
}

static void print_row(double t, const double *x, size_t n, int contact) {
    uint64_t bits;
    memcpy(&bits, &t, 8);
    printf("%016" PRIx64, bits);
    for (size_t i = 0; i < n; i++) {
        memcpy(&bits, &x[i], 8);
        printf(" %016" PRIx64, bits);
    }
    printf(" %d\n", contact);
}

static void check(int status, const char *what) {
    if (status != 0) {
        fprintf(stderr, "%s returned status %d\n", what, status);
        exit(3);
    }
}

/* ---- FMI 2.0 ---- */
typedef void *fmi2Component;
typedef void (*fmi2Logger)(void *, const char *, int, const char *, const char *, ...);
typedef struct {
    fmi2Logger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, int);
    void *componentEnvironment;
} fmi2CallbackFunctions;

static void log_fmi2(void *env, const char *name, int status, const char *category, const char *message, ...) {
    (void)env;
    (void)name;
    fprintf(stderr, "[%d %s] %s\n", status, category, message);
}

/* The FMU's resources (FMI 2.0: a file URI, FMI 3.0: a path), from the
   environment variable FMU_RESOURCES; empty without it. */
static const char *resources(void) {
    const char *r = getenv("FMU_RESOURCES");
    return r ? r : "";
}

static void run2(const char *guid, int steps, double speed, unsigned speed_vr, unsigned bool_vr, const unsigned *vrs,
                 size_t n) {
    fmi2Component (*instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int,
                                 int) = need("fmi2Instantiate");
    int (*setup)(fmi2Component, int, double, double, int, double) = need("fmi2SetupExperiment");
    int (*enter)(fmi2Component) = need("fmi2EnterInitializationMode");
    int (*exit_init)(fmi2Component) = need("fmi2ExitInitializationMode");
    int (*set_real)(fmi2Component, const unsigned *, size_t, const double *) = need("fmi2SetReal");
    int (*get_real)(fmi2Component, const unsigned *, size_t, double *) = need("fmi2GetReal");
    int (*get_boolean)(fmi2Component, const unsigned *, size_t, int *) = need("fmi2GetBoolean");
    int (*do_step)(fmi2Component, double, double, int) = need("fmi2DoStep");
    void (*free_instance)(fmi2Component) = need("fmi2FreeInstance");
    fmi2CallbackFunctions cb = {log_fmi2, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("loader", 1, guid, resources(), &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate failed\n");
        exit(3);
    }
    check(setup(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
    check(enter(c), "fmi2EnterInitializationMode");
    check(exit_init(c), "fmi2ExitInitializationMode");
    double x[MAX_OUTPUTS];
    int contact;
    for (int k = 0; k <= steps; k++) {
        double t = k * 1e-3;
        if (k % 100 == 0) {
            check(get_real(c, vrs, n, x), "fmi2GetReal");
            check(get_boolean(c, &bool_vr, 1, &contact), "fmi2GetBoolean");
            print_row(t, x, n, contact);
        }
        if (k == steps) break;
        check(set_real(c, &speed_vr, 1, &speed), "fmi2SetReal");
        check(do_step(c, t, (k + 1) * 1e-3 - t, 1), "fmi2DoStep");
    }
    free_instance(c);
}

/* ---- FMI 3.0 ---- */
typedef void *fmi3Instance;
typedef void (*fmi3Log)(void *, int, const char *, const char *);

static void log_fmi3(void *env, int status, const char *category, const char *message) {
    (void)env;
    fprintf(stderr, "[%d %s] %s\n", status, category, message);
}

static void run3(const char *token, int steps, double speed, unsigned speed_vr, unsigned bool_vr, const unsigned *vrs,
                 size_t n) {
    fmi3Instance (*instantiate)(const char *, const char *, const char *, bool, bool, bool, bool, const unsigned *,
                                size_t, void *, fmi3Log, void *) = need("fmi3InstantiateCoSimulation");
    int (*enter)(fmi3Instance, bool, double, double, bool, double) = need("fmi3EnterInitializationMode");
    int (*exit_init)(fmi3Instance) = need("fmi3ExitInitializationMode");
    int (*set_float64)(fmi3Instance, const unsigned *, size_t, const double *, size_t) = need("fmi3SetFloat64");
    int (*get_float64)(fmi3Instance, const unsigned *, size_t, double *, size_t) = need("fmi3GetFloat64");
    int (*get_boolean)(fmi3Instance, const unsigned *, size_t, bool *, size_t) = need("fmi3GetBoolean");
    int (*do_step)(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *) = need("fmi3DoStep");
    void (*free_instance)(fmi3Instance) = need("fmi3FreeInstance");
    fmi3Instance c = instantiate("loader", token, resources(), false, false, false, false, NULL, 0, NULL, log_fmi3, NULL);
    if (!c) {
        fprintf(stderr, "fmi3InstantiateCoSimulation failed\n");
        exit(3);
    }
    check(enter(c, false, 0.0, 0.0, false, 0.0), "fmi3EnterInitializationMode");
    check(exit_init(c), "fmi3ExitInitializationMode");
    double x[MAX_OUTPUTS];
    bool contact, event, terminate, early;
    double last;
    for (int k = 0; k <= steps; k++) {
        double t = k * 1e-3;
        if (k % 100 == 0) {
            check(get_float64(c, vrs, n, x, n), "fmi3GetFloat64");
            check(get_boolean(c, &bool_vr, 1, &contact, 1), "fmi3GetBoolean");
            print_row(t, x, n, contact);
        }
        if (k == steps) break;
        check(set_float64(c, &speed_vr, 1, &speed, 1), "fmi3SetFloat64");
        check(do_step(c, t, (k + 1) * 1e-3 - t, true, &event, &terminate, &early, &last), "fmi3DoStep");
    }
    free_instance(c);
}

int main(int argc, char **argv) {
    if (argc < 9 || (size_t)(argc - 8) > MAX_OUTPUTS) {
        fprintf(stderr, "usage: %s LIBRARY 2|3 GUID SECONDS RPM SPEED_VR BOOL_VR REAL_VR...\n", argv[0]);
        return 1;
    }
    lib = open_library(argv[1]);
    if (!lib) {
        fprintf(stderr, "cannot load %s\n", argv[1]);
        return 2;
    }
    int steps = (int)(atof(argv[4]) / 1e-3 + 0.5);
    double speed = atof(argv[5]) * 3.14159265358979323846 / 30.0;
    unsigned speed_vr = (unsigned)atoi(argv[6]), bool_vr = (unsigned)atoi(argv[7]);
    unsigned vrs[MAX_OUTPUTS];
    size_t n = (size_t)(argc - 8);
    for (size_t i = 0; i < n; i++) vrs[i] = (unsigned)atoi(argv[8 + i]);
    if (argv[2][0] == '3')
        run3(argv[3], steps, speed, speed_vr, bool_vr, vrs, n);
    else
        run2(argv[3], steps, speed, speed_vr, bool_vr, vrs, n);
    return 0;
}
