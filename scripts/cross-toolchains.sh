#!/usr/bin/env bash
# Installs the cross toolchains on Debian 12 (about 1.5 min; nothing to do
# when they are there). build-fmu builds every platform it finds one for;
# the test command calls this first, so its runs cover every platform.
#   win64:          mingw-w64 (linker), wine64 (runs the DLL and the tests)
#   aarch64 Linux:  the aarch64 gcc and libc (linker), qemu-user-static (runs)
#   both:           Debian's Rust 1.96 and its std sources, because rustup
#                   here cannot fetch other targets' std (`-Zbuild-std`
#                   builds it from those sources); where `rustup target add`
#                   works, build-fmu uses that instead
#   bindgen:        libclang for fmi-sys (the host's Rust tests, importers/)
# With --macos, also what the opt-in (untested) macOS build needs: zig and
# cargo-zigbuild (pinned, into .venv-zig/ of this checkout) and llvm-14
# (llvm-lipo joins the two slices; llvm-nm/objdump read them in the tests).
#   bash scripts/cross-toolchains.sh [--macos]
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 wine64 qemu-user-static
          gcc-aarch64-linux-gnu libc6-dev-arm64-cross libclang1-14 libclang-common-14-dev)
macos=false
[ "${1:-}" = --macos ] && macos=true && packages+=(llvm-14 python3-venv)
missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing the cross toolchains: ${missing[*]}"
  if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
if $macos && [ ! -x .venv-zig/bin/cargo-zigbuild ]; then
  echo "== installing zig and cargo-zigbuild into .venv-zig"
  python3 -m venv .venv-zig
  .venv-zig/bin/python -m pip install -q --disable-pip-version-check ziglang==0.17.0 cargo-zigbuild==0.24.0
fi
