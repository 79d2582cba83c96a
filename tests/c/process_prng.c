/* TEST-ONLY stand-in for bcryptprimitives.dll, never shipped in an FMU.
 *
 * Why it exists: Rust's standard library (>= 1.78) on Windows gets its
 * random bytes (HashMap seeds) from ProcessPrng in bcryptprimitives.dll,
 * which Windows 10+ has but Wine 8 does not, so under Wine a Rust DLL such
 * as the FMUs' win64 binary fails to load at all. scripts/wine-env.sh builds
 * this file with mingw into the private test Wine prefix's system32 so the
 * win64 binaries can be run there; on real Windows the system DLL is used.
 *
 * ProcessPrng (documented as always succeeding) over BCryptGenRandom with
 * the system-preferred RNG, which Wine implements.
 *   x86_64-w64-mingw32-gcc -shared -o bcryptprimitives.dll process_prng.c -lbcrypt */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        ULONG chunk = len > 0x40000000 ? 0x40000000 : (ULONG)len;
        if (!BCRYPT_SUCCESS(BCryptGenRandom(NULL, data, chunk, BCRYPT_USE_SYSTEM_PREFERRED_RNG))) return FALSE;
        data += chunk;
        len -= chunk;
    }
    return TRUE;
}
