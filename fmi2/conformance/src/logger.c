/* An fmi2CallbackLogger that formats the message and hands it to Rust. */
#include <stdarg.h>
#include <stdio.h>

void fmi2_conformance_record(void *sink, unsigned int status, const char *category, const char *message);

void fmi2_conformance_logger(void *componentEnvironment, const char *instanceName, unsigned int status,
                             const char *category, const char *message, ...) {
    char buffer[8192];
    va_list args;
    (void)instanceName;
    va_start(args, message);
    vsnprintf(buffer, sizeof buffer, message, args);
    va_end(args);
    fmi2_conformance_record(componentEnvironment, status, category ? category : "", buffer);
}
