/* FOR TESTS UNDER WINE ONLY; never shipped in an FMU.
 *
 * Rust's standard library on Windows takes random bytes from ProcessPrng in
 * bcryptprimitives.dll, which Windows 10 and later have and Wine 8 does not. Built as
 * bcryptprimitives.dll and placed beside the test master, this makes the FMU DLLs load under
 * Wine. RtlGenRandom is exported by advapi32 as SystemFunction036. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x7fffffff ? 0x7fffffff : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
