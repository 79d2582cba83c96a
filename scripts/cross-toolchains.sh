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
#   bindgen:        libclang for fmi-sys (the Rust tests, every target)
set -euo pipefail
packages=(rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 wine64 qemu-user-static
          gcc-aarch64-linux-gnu libc6-dev-arm64-cross libclang1-14 libclang-common-14-dev)
missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "== installing the cross toolchains: ${missing[*]}"
if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
