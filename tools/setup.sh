#!/usr/bin/env bash
# Installs what uavsec needs to build, test and run, from Debian's packages,
# and only what is missing (idempotent: a second run installs nothing).
# Runs as root, or through sudo when not root. `tools/setup.sh fuzz` adds the
# fuzzing toolchain (clang-16, libFuzzer; tests/fuzz).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libsundials-dev coinor-libipopt-dev libsdp-dev librandom123-dev
  libopenmpi-dev openmpi-bin liboctomap-dev libhwy-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-yaml python3-matplotlib
  # The Python module (python/, docs/python.md) and its tests.
  python3-dev pybind11-dev python3-pytest
  # GNU time (/usr/bin/time): peak memory in tools/growth_study.sh.
  time
  # Both BLAS/LAPACK builds Debian offers: the solver tests run under each
  # (tests/CMakeLists.txt, "BLAS variants"), whichever the system selects.
  libblas3 liblapack3 libopenblas0-pthread
)

# `tools/setup.sh fuzz`: also the fuzzing toolchain (the fuzz preset,
# tests/fuzz): clang-16 with libFuzzer and its sanitizers, and LLVM's OpenMP
# runtime, which SUNDIALS' CMake config asks for under clang.
# `tools/setup.sh coverage` adds LLVM's coverage tools too (llvm-cov-16,
# llvm-profdata-16: tools/fuzz_coverage.sh).
case "${1:-}" in
  fuzz) PACKAGES+=(clang-16 libclang-rt-16-dev libomp-16-dev) ;;
  coverage) PACKAGES+=(clang-16 libclang-rt-16-dev libomp-16-dev llvm-16) ;;
  "") ;;
  *) echo "setup.sh: unknown argument '$1' (fuzz, coverage or nothing)" >&2; exit 2 ;;
esac

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=()
if [ "$(id -u)" -ne 0 ]; then SUDO=(sudo); fi

# Installing OpenBLAS makes it the system's libblas.so.3 / liblapack.so.3
# when the alternatives are in auto mode (it has the higher priority; a
# manual choice apt leaves alone). uavsec's tests pick each BLAS
# themselves, so the user's other programs need not switch underfoot: a
# selection the install changed is set back to its previous file (with
# update-alternatives --set, i.e. pinned in manual mode), and said so.
declare -A before=()
while read -r name _mode value; do
  case "$name" in libblas.so.3-* | liblapack.so.3-*) before[$name]=$value ;; esac
done < <(update-alternatives --get-selections 2>/dev/null || true)

echo "setup: installing ${missing[*]}"
"${SUDO[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"

for name in "${!before[@]}"; do
  old=${before[$name]}
  now=$(update-alternatives --query "$name" 2>/dev/null | sed -n 's/^Value: //p' || true)
  if [ "$old" != "$now" ]; then
    echo "setup: keeping the system's $name at $old (the install had switched it to $now)"
    "${SUDO[@]}" update-alternatives --set "$name" "$old" >/dev/null
  fi
done
