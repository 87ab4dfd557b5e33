/* A stand-in bcryptprimitives.dll for running the win64 binaries under Wine 8, FOR TESTS ONLY:
 * never ship it. Rust's standard library imports ProcessPrng from bcryptprimitives.dll, which
 * Windows 10 and later have and Wine 8 lacks. This one forwards to RtlGenRandom
 * (SystemFunction036 of advapi32). Built by scripts/wine-run with x86_64-w64-mingw32-gcc. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
