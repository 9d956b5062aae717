#!/usr/bin/env bash
# Installs the Debian packages the build and the tests need, and only those that are missing.
# Idempotent and non-interactive; safe to run on every build.
set -euo pipefail

packages=(
  cmake make g++ pkg-config   # toolchain
  libeigen3-dev               # linear algebra and FFT of the CPU reference path
  libmatio-dev libhdf5-dev    # MATLAB .mat (v5, v7.3) and HDF5 captures
  libpng-dev                  # pictures
  libgtest-dev                # tests
  libvulkan-dev glslang-tools glslang-dev spirv-tools libvkfft-dev  # Vulkan engine, shaders, FFTs
  mesa-vulkan-drivers         # lavapipe: the software Vulkan device of CI and GPU-less machines
  vulkan-validationlayers     # validation layers, on in every GPU test
  vulkan-tools                # vulkaninfo, for diagnosing a device
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install_deps: need root or sudo to install ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
