/* Test-only stand-in for Windows' bcryptprimitives.dll under Wine 8.
 * Rust's std (1.78 and later) imports ProcessPrng from that DLL, which
 * Windows 10 and later have and Wine 8 lacks, so without this no Rust DLL or
 * program loads under wine. It serves the same random bytes through
 * BCryptGenRandom. scripts/cross-env.sh builds it into the private wine
 * prefix of the tests; it is never put into an FMU. */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    return BCRYPT_SUCCESS(BCryptGenRandom(NULL, data, (ULONG)len, BCRYPT_USE_SYSTEM_PREFERRED_RNG));
}
