# Shared by the Quick start scripts: install missing Debian packages, configure, build.
# Source it; it sets ROOT and BUILD.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${ADRCSM_BUILD_DIR:-$ROOT/build}

ADRCSM_PACKAGES=(
  g++ cmake make pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev libmuparser-dev libboost-dev libnlopt-cxx-dev libeigen3-dev
  gnuplot-nox libopenmpi-dev openmpi-bin
  clang-14 libclang-rt-14-dev llvm-14
  python3 python3-dev python3-venv pybind11-dev python3-numpy python3-pytest python3-matplotlib
  libmatio-dev octave liboctave-dev octave-control
  doxygen libjs-mathjax
)

# apt-get install only the packages that are not installed yet; nothing when all are.
adrcsm_install_missing() {
  local missing=()
  for pkg in "${ADRCSM_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "adrcsm: installing missing Debian packages: ${missing[*]}" >&2
  local sudo=()
  [ "$(id -u)" -ne 0 ] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
}

adrcsm_build() {
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DADRCSM_WITH_MPI=ON >/dev/null
  cmake --build "$BUILD" -j "$(nproc)"
}

# The sanitizer and fuzzing build (scripts/sanitize.sh, scripts/fuzz.sh; docs/testing.md):
# clang, ADRCSM_SANITIZE_OPT (default -O1; scripts/test.sh uses -O0) with line tables,
# ADRCSM_SANITIZERS (default address,undefined: AddressSanitizer + UndefinedBehaviorSanitizer,
# every report fatal; fuzz.sh's fast mode uses undefined alone), warnings as errors, the
# libFuzzer harnesses of fuzz/.
SANITIZE_BUILD=${ADRCSM_SANITIZE_BUILD_DIR:-$ROOT/build-sanitize}
export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-/usr/lib/llvm-14/bin/llvm-symbolizer}

adrcsm_sanitize_configure() {
  CC=clang-14 CXX=clang++-14 cmake -S "$ROOT" -B "$SANITIZE_BUILD" -DCMAKE_BUILD_TYPE=Sanitize \
    -DCMAKE_CXX_FLAGS_SANITIZE="${ADRCSM_SANITIZE_OPT:--O1} -gline-tables-only" \
    -DCMAKE_C_FLAGS_SANITIZE="${ADRCSM_SANITIZE_OPT:--O1} -gline-tables-only" \
    -DADRCSM_SANITIZE="${ADRCSM_SANITIZERS:-address,undefined}" \
    -DADRCSM_WERROR=ON -DADRCSM_FUZZ=ON -DADRCSM_WITH_MPI=ON -DADRCSM_BUILD_BENCH=OFF \
    -DADRCSM_BUILD_EXAMPLES=OFF -DADRCSM_WITH_PYTHON=OFF -DMPIEXEC_EXECUTABLE="$ROOT/scripts/mpiexec-sanitize.sh" >/dev/null
}
