# Sourced by the cross-platform test scripts: how to run cargo for another
# target, and how to run its programs here (wine for win64, qemu for
# aarch64 Linux). Needs scripts/cross-toolchains.sh to have run.

WIN64=x86_64-pc-windows-gnu
AARCH64=aarch64-unknown-linux-gnu
WINE=/usr/lib/wine/wine64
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
                    "CARGO_TARGET_${upper}_RUNNER=$WINE") ;;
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

# wine_prefix DIR: a private wine prefix, made once, with the test-only
# ProcessPrng stand-in (tests/c/process_prng.c) in its system32. Rust's std
# imports ProcessPrng from bcryptprimitives.dll, which Windows 10 and later
# have and Wine 8 does not: without it no Rust DLL or program loads under
# wine. The stand-in is never shipped: the FMUs carry only ehsa's DLL.
wine_prefix() {
  export WINEPREFIX=$1 WINEDEBUG=-all
  local sys32=$WINEPREFIX/drive_c/windows/system32
  if [ ! -f "$sys32/bcryptprimitives.dll" ]; then
    "$WINE" wineboot -i >/dev/null 2>&1 </dev/null
    x86_64-w64-mingw32-gcc -shared -O2 -o "$sys32/bcryptprimitives.dll" tests/c/process_prng.c -lbcrypt
  fi
}
