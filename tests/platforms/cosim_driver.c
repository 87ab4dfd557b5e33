/* A minimal plant + controller co-simulation driver in plain C, built for every platform the
 * FMUs ship (gcc for x86-64 Linux, x86_64-w64-mingw32-gcc for Windows, aarch64-linux-gnu-gcc
 * for aarch64 Linux) and run natively, under Wine and under qemu-aarch64. It loads the
 * binaries unpacked from the FMUs and prints the plant's outputs with exact bits (hex IEEE-754),
 * so that runs on different platforms can be compared bit for bit
 * (tests/python/test_platforms.py).
 *
 * Usage: cosim_driver CONFIG
 *
 * CONFIG is a text file of lines `key values...` written by the test:
 *   fmi 2|3
 *   plant LIBRARY INSTANCE_TOKEN RESOURCE_URI
 *   controller LIBRARY INSTANCE_TOKEN RESOURCE_URI
 *   step H                  communication step [s]
 *   stop T                  stop time [s]
 *   plant_to_controller N  vr vr ...  (N pairs: plant output vr, controller input vr)
 *   controller_to_plant N  vr vr ...  (N pairs: controller output vr, plant input vr)
 *   record N vr ...         plant outputs printed
 *   print_every K           print a row every K steps
 *   save_state T FILE       optional: at time T, serialize both FMUs' states to FILE
 *   load_state FILE         optional: after initialization, restore both states from FILE
 *                           and continue from the time stored in it
 *
 * Loop (Gauss-Seidel, both FMUs at the same communication points): read the plant outputs,
 * set the controller inputs, step the controller, read its outputs, set the plant inputs,
 * step the plant. Output: `row t v1 v2 ...` lines (values as 16 hex digits of their bits), then `hash H` over the bits of every
 * recorded value at every step (after the save time when save_state is given), `end t`.
 */
#define __USE_MINGW_ANSI_STDIO 1 /* C99 printf on Windows too */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdarg.h>
#include <stdbool.h>

#ifdef _WIN32
#include <windows.h>
static void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static void *symbol(void *lib, const char *name) { return (void *)GetProcAddress((HMODULE)lib, name); }
#else
#include <dlfcn.h>
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(void *lib, const char *name) { return dlsym(lib, name); }
#endif

#define MAX_VARS 128

static void die(const char *fmt, ...) {
    va_list args;
    va_start(args, fmt);
    fprintf(stderr, "cosim_driver: ");
    vfprintf(stderr, fmt, args);
    fprintf(stderr, "\n");
    va_end(args);
    exit(1);
}

/* ---- FMI 2.0 (declared here, equal to fmi2FunctionTypes.h) ---- */
typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status;
typedef void (*fmi2CallbackLogger)(void *, const char *, fmi2Status, const char *, const char *, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

static void fmi2_logger(void *env, const char *name, fmi2Status status, const char *category, const char *message, ...) {
    (void)env;
    if (status > 1) fprintf(stderr, "[%s] %s: %s\n", name, category, message);
}

/* ---- FMI 3.0 (declared here, equal to fmi3FunctionTypes.h) ---- */
typedef void *fmi3Instance;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef int fmi3Status;
typedef void (*fmi3LogMessageCallback)(void *, fmi3Status, const char *, const char *);

static void fmi3_logger(void *env, fmi3Status status, const char *category, const char *message) {
    (void)env;
    if (status > 1) fprintf(stderr, "%s: %s\n", category, message);
}

/* One FMU: its functions, in either standard. */
typedef struct {
    int fmi;
    void *lib;
    void *instance;
    /* FMI 2.0 */
    fmi2Component (*instantiate2)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int);
    fmi2Status (*setup_experiment2)(fmi2Component, int, double, double, int, double);
    fmi2Status (*get_real2)(fmi2Component, const fmi2ValueReference *, size_t, double *);
    fmi2Status (*set_real2)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
    fmi2Status (*do_step2)(fmi2Component, double, double, int);
    fmi2Status (*deserialize2)(fmi2Component, const char *, size_t, fmi2FMUstate *);
    fmi2Status (*serialize2)(fmi2Component, fmi2FMUstate, char *, size_t);
    fmi2Status (*get_state2)(fmi2Component, fmi2FMUstate *);
    /* FMI 3.0 */
    fmi3Instance (*instantiate3)(const char *, const char *, const char *, bool, bool, bool, bool,
                                 const fmi3ValueReference *, size_t, void *, fmi3LogMessageCallback, void *);
    fmi3Status (*enter_init3)(fmi3Instance, bool, double, double, bool, double);
    fmi3Status (*get_f64_3)(fmi3Instance, const fmi3ValueReference *, size_t, double *, size_t);
    fmi3Status (*set_f64_3)(fmi3Instance, const fmi3ValueReference *, size_t, const double *, size_t);
    fmi3Status (*do_step3)(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *);
    fmi3Status (*deserialize3)(fmi3Instance, const uint8_t *, size_t, fmi3FMUState *);
    fmi3Status (*serialize3)(fmi3Instance, fmi3FMUState, uint8_t *, size_t);
    fmi3Status (*get_state3)(fmi3Instance, fmi3FMUState *);
    /* both */
    int (*enter_init)(void *, ...);
    fmi2Status (*exit_init)(void *);
    fmi2Status (*set_state)(void *, void *);
    fmi2Status (*state_size)(void *, void *, size_t *);
    fmi2Status (*terminate)(void *);
    void (*free_instance)(void *);
} Fmu;

static void *need(void *lib, const char *name) {
    void *f = symbol(lib, name);
    if (!f) die("function %s is missing", name);
    return f;
}

static void check(int status, const char *what) {
    if (status != 0) die("%s returned status %d", what, status);
}

static void load(Fmu *fmu, int fmi, const char *path, const char *name, const char *token, const char *resources) {
    memset(fmu, 0, sizeof *fmu);
    fmu->fmi = fmi;
    fmu->lib = open_library(path);
    if (!fmu->lib) die("cannot load %s", path);
    void *l = fmu->lib;
    if (fmi == 2) {
        static const fmi2CallbackFunctions callbacks = {fmi2_logger, calloc, free, NULL, NULL};
        *(void **)&fmu->instantiate2 = need(l, "fmi2Instantiate");
        *(void **)&fmu->setup_experiment2 = need(l, "fmi2SetupExperiment");
        *(void **)&fmu->get_real2 = need(l, "fmi2GetReal");
        *(void **)&fmu->set_real2 = need(l, "fmi2SetReal");
        *(void **)&fmu->do_step2 = need(l, "fmi2DoStep");
        *(void **)&fmu->deserialize2 = need(l, "fmi2DeSerializeFMUstate");
        *(void **)&fmu->serialize2 = need(l, "fmi2SerializeFMUstate");
        *(void **)&fmu->get_state2 = need(l, "fmi2GetFMUstate");
        *(void **)&fmu->enter_init = need(l, "fmi2EnterInitializationMode");
        *(void **)&fmu->exit_init = need(l, "fmi2ExitInitializationMode");
        *(void **)&fmu->set_state = need(l, "fmi2SetFMUstate");
        *(void **)&fmu->state_size = need(l, "fmi2SerializedFMUstateSize");
        *(void **)&fmu->terminate = need(l, "fmi2Terminate");
        *(void **)&fmu->free_instance = need(l, "fmi2FreeInstance");
        fmu->instance = fmu->instantiate2(name, 1 /* fmi2CoSimulation */, token, resources, &callbacks, 0, 0);
        if (!fmu->instance) die("fmi2Instantiate of %s failed", path);
        check(fmu->setup_experiment2(fmu->instance, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
        check(((fmi2Status(*)(void *))fmu->enter_init)(fmu->instance), "fmi2EnterInitializationMode");
    } else {
        *(void **)&fmu->instantiate3 = need(l, "fmi3InstantiateCoSimulation");
        *(void **)&fmu->enter_init3 = need(l, "fmi3EnterInitializationMode");
        *(void **)&fmu->get_f64_3 = need(l, "fmi3GetFloat64");
        *(void **)&fmu->set_f64_3 = need(l, "fmi3SetFloat64");
        *(void **)&fmu->do_step3 = need(l, "fmi3DoStep");
        *(void **)&fmu->deserialize3 = need(l, "fmi3DeserializeFMUState");
        *(void **)&fmu->serialize3 = need(l, "fmi3SerializeFMUState");
        *(void **)&fmu->get_state3 = need(l, "fmi3GetFMUState");
        *(void **)&fmu->exit_init = need(l, "fmi3ExitInitializationMode");
        *(void **)&fmu->set_state = need(l, "fmi3SetFMUState");
        *(void **)&fmu->state_size = need(l, "fmi3SerializedFMUStateSize");
        *(void **)&fmu->terminate = need(l, "fmi3Terminate");
        *(void **)&fmu->free_instance = need(l, "fmi3FreeInstance");
        fmu->instance = fmu->instantiate3(name, token, resources, false, false, false, false, NULL, 0, NULL, fmi3_logger, NULL);
        if (!fmu->instance) die("fmi3InstantiateCoSimulation of %s failed", path);
        check(fmu->enter_init3(fmu->instance, false, 0.0, 0.0, false, 0.0), "fmi3EnterInitializationMode");
    }
}

static void get_values(Fmu *f, const unsigned *vrs, size_t n, double *values) {
    if (n == 0) return;
    if (f->fmi == 2) check(f->get_real2(f->instance, vrs, n, values), "fmi2GetReal");
    else check(f->get_f64_3(f->instance, vrs, n, values, n), "fmi3GetFloat64");
}

static void set_values(Fmu *f, const unsigned *vrs, size_t n, const double *values) {
    if (n == 0) return;
    if (f->fmi == 2) check(f->set_real2(f->instance, vrs, n, values), "fmi2SetReal");
    else check(f->set_f64_3(f->instance, vrs, n, values, n), "fmi3SetFloat64");
}

static void do_step(Fmu *f, double t, double h) {
    if (f->fmi == 2) {
        check(f->do_step2(f->instance, t, h, 1), "fmi2DoStep");
    } else {
        bool event = false, terminate = false, early = false;
        double last = 0.0;
        check(f->do_step3(f->instance, t, h, true, &event, &terminate, &early, &last), "fmi3DoStep");
    }
}

/* Serializes the FMU's current state; returns a malloc'ed buffer of *size bytes. */
static unsigned char *serialize(Fmu *f, size_t *size) {
    void *state = NULL;
    if (f->fmi == 2) check(f->get_state2(f->instance, &state), "fmi2GetFMUstate");
    else check(f->get_state3(f->instance, &state), "fmi3GetFMUState");
    check(f->state_size(f->instance, state, size), "SerializedFMUStateSize");
    unsigned char *bytes = malloc(*size);
    if (!bytes) die("out of memory for a state of %zu bytes", *size);
    if (f->fmi == 2) check(f->serialize2(f->instance, state, (char *)bytes, *size), "fmi2SerializeFMUstate");
    else check(f->serialize3(f->instance, state, bytes, *size), "fmi3SerializeFMUState");
    return bytes;
}

static void restore(Fmu *f, const unsigned char *bytes, size_t size) {
    void *state = NULL;
    if (f->fmi == 2) check(f->deserialize2(f->instance, (const char *)bytes, size, &state), "fmi2DeSerializeFMUstate");
    else check(f->deserialize3(f->instance, bytes, size, &state), "fmi3DeserializeFMUState");
    check(f->set_state(f->instance, state), "SetFMUState");
}

static uint64_t bits_of(double v) {
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    return bits;
}

static uint64_t fnv1a(uint64_t h, double v) {
    uint64_t bits = bits_of(v);
    for (int i = 0; i < 8; i++) {
        h ^= (bits >> (8 * i)) & 0xff;
        h *= 0x100000001b3ULL;
    }
    return h;
}

static size_t read_vrs(FILE *in, unsigned *vrs, size_t count) {
    for (size_t i = 0; i < count; i++)
        if (fscanf(in, "%u", &vrs[i]) != 1) die("config: expected %zu value references", count);
    return count;
}

int main(int argc, char **argv) {
    if (argc != 2) die("usage: cosim_driver CONFIG");
    FILE *in = fopen(argv[1], "r");
    if (!in) die("cannot open %s", argv[1]);
    int fmi = 0, print_every = 50;
    char lib[2][1024] = {{0}}, token[2][256] = {{0}}, resources[2][1024] = {{0}};
    char save_file[1024] = {0}, load_file[1024] = {0};
    double h = 0.0, stop = 0.0, save_time = -1.0;
    unsigned p2c[2 * MAX_VARS], c2p[2 * MAX_VARS], rec[MAX_VARS];
    size_t n_p2c = 0, n_c2p = 0, n_rec = 0, n;
    char key[64];
    while (fscanf(in, "%63s", key) == 1) {
        if (!strcmp(key, "fmi")) { if (fscanf(in, "%d", &fmi) != 1) die("config: fmi"); }
        else if (!strcmp(key, "plant") || !strcmp(key, "controller")) {
            int k = !strcmp(key, "controller");
            if (fscanf(in, "%1023s %255s %1023s", lib[k], token[k], resources[k]) != 3) die("config: %s", key);
        }
        else if (!strcmp(key, "step")) { if (fscanf(in, "%lf", &h) != 1) die("config: step"); }
        else if (!strcmp(key, "stop")) { if (fscanf(in, "%lf", &stop) != 1) die("config: stop"); }
        else if (!strcmp(key, "print_every")) { if (fscanf(in, "%d", &print_every) != 1) die("config: print_every"); }
        else if (!strcmp(key, "plant_to_controller") || !strcmp(key, "controller_to_plant") || !strcmp(key, "record")) {
            if (fscanf(in, "%zu", &n) != 1 || n > MAX_VARS) die("config: %s count", key);
            if (!strcmp(key, "record")) n_rec = read_vrs(in, rec, n);
            else if (!strcmp(key, "plant_to_controller")) n_p2c = read_vrs(in, p2c, 2 * n) / 2;
            else n_c2p = read_vrs(in, c2p, 2 * n) / 2;
        }
        else if (!strcmp(key, "save_state")) { if (fscanf(in, "%lf %1023s", &save_time, save_file) != 2) die("config: save_state"); }
        else if (!strcmp(key, "load_state")) { if (fscanf(in, "%1023s", load_file) != 1) die("config: load_state"); }
        else die("config: unknown key %s", key);
    }
    fclose(in);
    if ((fmi != 2 && fmi != 3) || h <= 0.0 || stop <= 0.0) die("config: fmi, step and stop are required");

    unsigned p_out[MAX_VARS], c_in[MAX_VARS], c_out[MAX_VARS], p_in[MAX_VARS];
    for (size_t i = 0; i < n_p2c; i++) { p_out[i] = p2c[2 * i]; c_in[i] = p2c[2 * i + 1]; }
    for (size_t i = 0; i < n_c2p; i++) { c_out[i] = c2p[2 * i]; p_in[i] = c2p[2 * i + 1]; }
    double buf[MAX_VARS], row[MAX_VARS];

    Fmu plant, controller;
    load(&plant, fmi, lib[0], "plant", token[0], resources[0]);
    load(&controller, fmi, lib[1], "controller", token[1], resources[1]);
    /* Initialization Mode: the controller sees the plant's initial outputs, the plant the
     * controller's first command. */
    get_values(&plant, p_out, n_p2c, buf);
    set_values(&controller, c_in, n_p2c, buf);
    get_values(&controller, c_out, n_c2p, buf);
    set_values(&plant, p_in, n_c2p, buf);
    check(plant.exit_init(plant.instance), "ExitInitializationMode (plant)");
    check(controller.exit_init(controller.instance), "ExitInitializationMode (controller)");

    /* The state file, the same on every platform: int64 step, uint64 sizes of the plant's and
     * the controller's serialized states (little-endian on all three platforms), the states. */
    int64_t k0 = 0;
    if (load_file[0]) {
        FILE *f = fopen(load_file, "rb");
        if (!f) die("cannot open %s", load_file);
        uint64_t sizes[2];
        if (fread(&k0, sizeof k0, 1, f) != 1 || fread(sizes, sizeof sizes, 1, f) != 1) die("%s: bad header", load_file);
        unsigned char *bytes[2];
        for (int i = 0; i < 2; i++) {
            if (sizes[i] > ((uint64_t)1 << 30)) die("%s: state size %" PRIu64 " is implausible", load_file, sizes[i]);
            bytes[i] = malloc((size_t)sizes[i]);
            if (!bytes[i] || fread(bytes[i], 1, (size_t)sizes[i], f) != sizes[i]) die("%s: truncated", load_file);
        }
        fclose(f);
        restore(&plant, bytes[0], (size_t)sizes[0]);
        restore(&controller, bytes[1], (size_t)sizes[1]);
        free(bytes[0]);
        free(bytes[1]);
    }

    uint64_t hash = 0xcbf29ce484222325ULL;
    int64_t steps = (int64_t)(stop / h + 0.5);
    int64_t save_step = save_time >= 0.0 ? (int64_t)(save_time / h + 0.5) : -1;
    for (int64_t k = k0; k < steps; k++) {
        double t = (double)k * h;
        if (k == save_step) {
            size_t sizes[2];
            unsigned char *bytes[2] = {serialize(&plant, &sizes[0]), serialize(&controller, &sizes[1])};
            uint64_t header_sizes[2] = {sizes[0], sizes[1]};
            FILE *f = fopen(save_file, "wb");
            if (!f) die("cannot write %s", save_file);
            fwrite(&k, sizeof k, 1, f);
            fwrite(header_sizes, sizeof header_sizes, 1, f);
            fwrite(bytes[0], 1, sizes[0], f);
            fwrite(bytes[1], 1, sizes[1], f);
            fclose(f);
            free(bytes[0]);
            free(bytes[1]);
            hash = 0xcbf29ce484222325ULL; /* the hash covers the steps after the save */
        }
        get_values(&plant, p_out, n_p2c, buf);
        set_values(&controller, c_in, n_p2c, buf);
        do_step(&controller, t, h);
        get_values(&controller, c_out, n_c2p, buf);
        set_values(&plant, p_in, n_c2p, buf);
        do_step(&plant, t, h);
        get_values(&plant, rec, n_rec, row);
        for (size_t i = 0; i < n_rec; i++) hash = fnv1a(hash, row[i]);
        if ((k + 1) % print_every == 0) {
            printf("row %.6f", (double)(k + 1) * h);
            for (size_t i = 0; i < n_rec; i++) printf(" %016" PRIx64, bits_of(row[i]));
            printf("\n");
        }
    }
    printf("hash %016" PRIx64 "\n", hash);
    printf("end %.6f\n", (double)steps * h);
    check(plant.terminate(plant.instance), "Terminate (plant)");
    check(controller.terminate(controller.instance), "Terminate (controller)");
    plant.free_instance(plant.instance);
    controller.free_instance(controller.instance);
    return 0;
}
