/* Instantiates an FMU's binary twice, each time initialising it, stepping, saving and
 * restoring its state, resetting it and stepping again, then freeing it: run under
 * valgrind by tests/fmu/test_fmu_memory.py, which asks for no leak and no invalid access.
 *
 *     ./lifecycle BINARY GUID PERIOD STEPS */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env; (void)category;
    va_list ap;
    va_start(ap, message);
    printf("[%s %d] ", name, (int)status);
    vprintf(message, ap);
    printf("\n");
    va_end(ap);
}

#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(lib, #name); if (!name) return 2

int main(int argc, char **argv) {
    if (argc != 5) return 2;
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    LOAD(fmi2Instantiate); LOAD(fmi2SetupExperiment); LOAD(fmi2EnterInitializationMode);
    LOAD(fmi2ExitInitializationMode); LOAD(fmi2DoStep); LOAD(fmi2Reset); LOAD(fmi2FreeInstance);
    LOAD(fmi2Terminate); LOAD(fmi2GetFMUstate); LOAD(fmi2SetFMUstate); LOAD(fmi2FreeFMUstate);
    double period = atof(argv[3]);
    int steps = atoi(argv[4]), failed = 0;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    for (int round = 0; round < 2; ++round) {
        fmi2Component c = fmi2Instantiate("lifecycle", fmi2CoSimulation, argv[2], "", &cb, fmi2False, fmi2False);
        if (!c) return 1;
        for (int pass = 0; pass < 2; ++pass) {
            failed |= fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK;
            failed |= fmi2EnterInitializationMode(c) != fmi2OK;
            failed |= fmi2ExitInitializationMode(c) != fmi2OK;
            fmi2FMUstate saved = NULL;
            for (int k = 0; k < steps; ++k) {
                failed |= fmi2DoStep(c, k * period, period, fmi2True) != fmi2OK;
                if (k == steps / 2) failed |= fmi2GetFMUstate(c, &saved) != fmi2OK;
            }
            failed |= fmi2DoStep(c, steps * period, period / 2, fmi2True) != fmi2Error;   /* refused */
            failed |= fmi2SetFMUstate(c, saved) != fmi2OK;
            failed |= fmi2FreeFMUstate(c, &saved) != fmi2OK;
            failed |= fmi2Terminate(c) != fmi2OK;
            failed |= fmi2Reset(c) != fmi2OK;
        }
        fmi2FreeInstance(c);
    }
    dlclose(lib);
    printf("%s\n", failed ? "a call failed" : "ok");
    return failed;
}
