/* A stand-in for Windows' bcryptprimitives.dll (Windows 8 and later), which
 * wine 8.0 (Debian 12) lacks: Rust's standard library imports ProcessPrng
 * from it to seed hash maps. Only the wine test puts it beside its loader;
 * the FMU's DLL imports the system's on Windows. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length); /* RtlGenRandom, advapi32 */

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG n = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, n)) return FALSE;
        data += n;
        length -= n;
    }
    return TRUE;
}
