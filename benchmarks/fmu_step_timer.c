/* Times fmi2DoStep of an FMU's binary called from C (the reference for the times in FMPy
 * and libcosim): one instance, initialised with its start values, stepped STEPS times;
 * prints the median, p99 and maximum in microseconds. Used by benchmarks/fmu_step.py.
 * With INPUTS (a text file of STEPS rows of the FMU's inputs, value references 0 .. n-1)
 * each row is set before its step (the setting is not timed).
 *
 *     ./fmu_step_timer BINARY GUID PERIOD STEPS [INPUTS N_INPUTS] */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env; (void)name; (void)status; (void)category;
    va_list ap;
    va_start(ap, message);
    vfprintf(stderr, message, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

static int compare(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double now_us(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(lib, #name); if (!name) return 2

int main(int argc, char **argv) {
    if (argc != 5 && argc != 7) return 2;
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) return 2;
    LOAD(fmi2Instantiate); LOAD(fmi2SetupExperiment); LOAD(fmi2EnterInitializationMode);
    LOAD(fmi2ExitInitializationMode); LOAD(fmi2DoStep); LOAD(fmi2FreeInstance); LOAD(fmi2SetReal);
    double period = atof(argv[3]);
    int steps = atoi(argv[4]);
    int n_in = argc == 7 ? atoi(argv[6]) : 0;
    FILE *inputs = argc == 7 ? fopen(argv[5], "r") : NULL;
    if (argc == 7 && !inputs) return 2;
    double *row = malloc((n_in > 0 ? n_in : 1) * sizeof *row);
    fmi2ValueReference *vr = malloc((n_in > 0 ? n_in : 1) * sizeof *vr);
    for (int i = 0; i < n_in; ++i) vr[i] = (fmi2ValueReference)i;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("timer", fmi2CoSimulation, argv[2], "", &cb, fmi2False, fmi2False);
    if (!c || fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) || fmi2EnterInitializationMode(c))
        return 1;
    double *t = malloc(steps * sizeof *t);
    for (int k = 0; k < steps; ++k) {
        if (inputs) {
            for (int i = 0; i < n_in; ++i) if (fscanf(inputs, "%lf", &row[i]) != 1) return 2;
            if (fmi2SetReal(c, vr, n_in, row) != fmi2OK) return 1;
        }
        if (k == 0 && fmi2ExitInitializationMode(c)) return 1;
        double t0 = now_us();
        if (fmi2DoStep(c, k * period, period, fmi2True) != fmi2OK) return 1;
        t[k] = now_us() - t0;
    }
    qsort(t, steps, sizeof *t, compare);
    int p99 = (int)ceil(0.99 * steps) - 1;
    printf("%.3f %.3f %.3f\n", t[steps / 2], t[p99 < 0 ? 0 : p99], t[steps - 1]);
    fmi2FreeInstance(c);
    free(t); free(row); free(vr);
    if (inputs) fclose(inputs);
    return 0;
}
