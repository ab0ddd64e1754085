#!/usr/bin/env bash
# Installs exactly the Debian 12 packages prism needs. Idempotent: when every package is
# already installed it returns in well under a second without touching apt. Fails loudly
# (non-zero exit, the missing package named) when a package cannot be had.
set -euo pipefail

packages=(
  # toolchain
  cmake g++ make pkg-config
  # Vulkan: loader, headers, lavapipe (CPU device), validation layers, shader compiler
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools
  # SPIR-V optimizer library (specialization constants applied before the driver)
  spirv-tools
  # windowing (prism-view only), math; a virtual X display, window automation and a small window
  # manager (jwm: minimizing is the window manager's business) for its tests
  libglfw3-dev libglm-dev xvfb xauth xdotool jwm
  # the benchmark's speed-against-error pictures
  gnuplot-nox
  # images
  libopenimageio-dev openimageio-tools libopenexr-dev
  # JSON scenes, CLI parsing, OBJ and glTF meshes, tests
  nlohmann-json3-dev libcli11-dev libtinyobjloader-dev libtinygltf-dev libgtest-dev
  # fuzzing (scripts/fuzz.sh): clang with libFuzzer and the sanitizer runtimes, llvm-symbolizer
  clang libclang-rt-14-dev llvm
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq || { echo "setup: apt-get update failed" >&2; exit 1; }
if ! $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null; then
  echo "setup: apt-get install failed for: ${missing[*]}" >&2
  exit 1
fi
for p in "${missing[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || { echo "setup: package '$p' could not be installed" >&2; exit 1; }
done
echo "setup: done" >&2
