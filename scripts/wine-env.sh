# Sourced by test scripts that run win64 binaries under Wine (not run on
# its own):
#   source scripts/wine-env.sh; wine_env [WINE64 CC]; "${WINE[@]}" prog.exe ARGS...
# WINE64 is the wine loader and CC the win64 C compiler (default: both from
# the win64 row of build-fmu's platform table). wine_env sets up a private Wine prefix once (EHSA_WINEPREFIX, default
# target/wineprefix of this checkout) and exports WINEPREFIX, WINEDEBUG and
# WINEDLLOVERRIDES; WINE is the command to run a program with. It installs
# the test-only bcryptprimitives.dll stand-in (tests/c/process_prng.c: Rust
# std's ProcessPrng, which Wine 8 lacks) into the prefix's system32, rebuilt
# when the source is newer. to_winpath turns a Unix path into a Wine Z:
# path for LoadLibraryA.

wine_env() {
  local repo
  repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  local loader="${1:-}" cc="${2:-}"
  if [ -z "$loader" ]; then
    read -r cc loader < <(cargo run -q --release -p build-fmu -- --platforms | awk -F'\t' '$1 == "win64" { print $8, $9 }')
  fi
  WINE=("${EHSA_WINE:-$loader}")
  [ -x "${WINE[0]}" ] || { echo "wine-env: no wine64 loader (${WINE[0]}; apt-get install wine64)" >&2; return 1; }
  command -v "$cc" >/dev/null || { echo "wine-env: the win64 C compiler $cc is not found" >&2; return 1; }
  export WINEPREFIX="${EHSA_WINEPREFIX:-$repo/target/wineprefix}"
  export WINEDEBUG=-all
  # n,b: our stand-in first (Wine 8 has no builtin of that name anyway);
  # mscoree/mshtml disabled so wineboot does not offer Mono/Gecko installs.
  export WINEDLLOVERRIDES="bcryptprimitives=n,b;mscoree,mshtml="
  local sys32="$WINEPREFIX/drive_c/windows/system32"
  if [ ! -f "$WINEPREFIX/system.reg" ]; then
    echo "== wine-env: creating Wine prefix $WINEPREFIX" >&2
    mkdir -p "$WINEPREFIX"
    "${WINE[0]}" wineboot --init >/dev/null 2>&1
    "$(dirname "${WINE[0]}")/wineserver" -w 2>/dev/null || true
    [ -d "$sys32" ] || { echo "wine-env: wineboot did not create $sys32" >&2; return 1; }
  fi
  local src="$repo/tests/c/process_prng.c" dll="$sys32/bcryptprimitives.dll"
  if [ ! -f "$dll" ] || [ "$src" -nt "$dll" ]; then
    "$cc" -O2 -Wall -Wextra -shared -o "$dll" "$src" -lbcrypt
  fi
}

to_winpath() {
  local p
  p="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
  printf 'Z:%s\n' "${p//\//\\}"
}
