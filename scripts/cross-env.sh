# Sourced by the cross-platform test scripts. The platforms are build-fmu's
# table (build-fmu/src/platform.rs), read here, never repeated:
#   platform_info NAME   sets P_TRIPLE, P_ARCHIVE (folder of its FMI 2.0
#                        archives under dist/), P_FMI2 (its binaries/ folder
#                        there), P_FMI3 (its FMI 3.0 platform tuple), P_LIB
#                        (library suffix), P_EXE (executable suffix), P_CC
#                        (its C compiler) and the array P_RUN (the command
#                        that runs its programs here; empty: natively)
#   cross_platforms      the names of the default platforms other than the
#                        host's: those whose programs run here under a runner
#   cargo_for NAME ARGS  cargo for NAME's target, with its toolchain, linker
#                        and runner (`build-fmu --cargo`)
# Needs scripts/cross-toolchains.sh to have run for the cross platforms.

# EHSA_BUILD_FMU: a build-fmu binary to run instead of `cargo run` (the test
# command sets it once built, so that its parallel steps do not queue on
# cargo's lock of the target folder).
build_fmu() {
  if [ -n "${EHSA_BUILD_FMU:-}" ]; then "$EHSA_BUILD_FMU" "$@"; else cargo run -q --release -p build-fmu -- "$@"; fi
}

platform_info() {
  local line name runner
  line=$(build_fmu --platforms | awk -F'\t' -v n="$1" '$1 == n')
  [ -n "$line" ] || { echo "unknown platform '$1' (build-fmu --platforms lists them)" >&2; return 2; }
  IFS=$'\t' read -r name P_TRIPLE P_ARCHIVE P_FMI2 P_FMI3 P_LIB P_EXE P_CC runner <<<"$line"
  [ "$P_EXE" != - ] || P_EXE=""
  case $runner in
    unavailable:*) echo "$name: $runner" >&2; return 1 ;;
    -) P_RUN=() ;;
    *) read -ra P_RUN <<<"$runner" ;;
  esac
  if [ "$name" = win64 ]; then wine_env "${P_RUN[0]}" "$P_CC"; P_RUN=("${WINE[@]}"); fi
}

cross_platforms() {
  build_fmu --platforms | awk -F'\t' '!/^#/ && $9 != "-" {print $1}'
}

cargo_for() { build_fmu --cargo "$@"; }

# wine_env (scripts/wine-env.sh): the private wine prefix with the
# test-only ProcessPrng stand-in.
source "$(dirname "${BASH_SOURCE[0]}")/wine-env.sh"
