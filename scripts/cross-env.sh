# Sourced by the cross-platform test scripts: how to run cargo for another
# target, and how to run its programs here (wine for win64, qemu for
# aarch64 Linux). Needs scripts/cross-toolchains.sh to have run.

WIN64=x86_64-pc-windows-gnu
AARCH64=aarch64-unknown-linux-gnu
QEMU_AARCH64=(qemu-aarch64-static -L /usr/aarch64-linux-gnu)
CLANG_INCLUDE=$(ls -d /usr/lib/llvm-*/lib/clang/*/include 2>/dev/null | sort -V | tail -n 1)

# cargo_for TRIPLE ARGS...: cargo for TRIPLE, by rustup's target where it has
# one, else by Debian's rustc building std from source (as build-fmu does).
cargo_for() {
  local triple=$1; shift
  local upper=${triple^^}; upper=${upper//-/_}
  local linker
  case $triple in
    "$WIN64") linker=x86_64-w64-mingw32-gcc ;;
    "$AARCH64") linker=aarch64-linux-gnu-gcc ;;
  esac
  local env=("CARGO_TARGET_${upper}_LINKER=$linker")
  # fmi-sys runs bindgen for the target: clang needs its own headers, and
  # the aarch64 libc's.
  case $triple in
    "$WIN64") env+=("BINDGEN_EXTRA_CLANG_ARGS_${triple//-/_}=-I$CLANG_INCLUDE"
                    "CARGO_TARGET_${upper}_RUNNER=${WINE[*]}") ;;
    "$AARCH64") env+=("BINDGEN_EXTRA_CLANG_ARGS_${triple//-/_}=--sysroot=/usr/aarch64-linux-gnu -I$CLANG_INCLUDE"
                      "CARGO_TARGET_${upper}_RUNNER=${QEMU_AARCH64[*]}") ;;
  esac
  if rustup target list --installed 2>/dev/null | grep -x "$triple" >/dev/null; then
    env "${env[@]}" cargo "$1" --target "$triple" "${@:2}"
  else
    env -u RUSTUP_TOOLCHAIN "${env[@]}" PATH="/usr/bin:$PATH" RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 \
      /usr/bin/cargo "$1" --target "$triple" -Zbuild-std=std,panic_unwind "${@:2}"
  fi
}

# wine_env (scripts/wine-env.sh): the private wine prefix with the
# test-only ProcessPrng stand-in.
source "$(dirname "${BASH_SOURCE[0]}")/wine-env.sh"
