#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: installs what is missing (apt), builds into
# build/ (Release) and then
#   ./run.sh demo      interpolates a built-in phantom: writes demo/sparse.nrrd -> demo/dense.nrrd
#   ./run.sh test      runs the whole test suite (what CI runs): the CTest tests of build/
#                      (valgrind memcheck of the command line included), then the sanitizer
#                      stage below
#   ./run.sh sanitize  only the sanitizer stage: builds build-asan (clang-14, AddressSanitizer +
#                      UndefinedBehaviorSanitizer, the libFuzzer harnesses) and runs its tests:
#                      the unit and end-to-end tests under the sanitizers, the fuzz corpora and
#                      regressions, and a short fuzzing run per harness (fixed seed and length)
#   ./run.sh build     only builds build/
set -euo pipefail
cd "$(dirname "$0")"
mode="${1:-demo}"

packages=(cmake make g++ libinsighttoolkit5-dev libvtk9-dev libtclap-dev nlohmann-json3-dev libgtest-dev libdcmtk-dev
          libxml2-utils clang-format-14 python3-dev python3-numpy python3-pytest pybind11-dev python3-vtk9 python3-nibabel python3-build python3-venv python3-setuptools
          clang-14 libclang-rt-14-dev llvm-14 valgrind)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "Installing: ${missing[*]}"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"

sanitizer_stage() {
  # The sanitizer build (doc/reliability.md): the tests and the tools they run, and the
  # fuzz harnesses; no Python package (numpy's extension cannot load under ASan) and no
  # benchmarks. -O1 with line tables keeps it quick and its reports readable. The reports are
  # symbolized by llvm-symbolizer (llvm-14), without which the suppressions cannot match.
  if ! command -v llvm-symbolizer-14 >/dev/null && ! command -v llvm-symbolizer >/dev/null; then
    echo "run.sh: the sanitizer stage needs llvm-symbolizer (Debian: apt install llvm-14)" >&2
    exit 1
  fi
  cmake -S . -B build-asan -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DDGI_SANITIZE=ON -DDGI_BUILD_FUZZERS=ON -DDGI_BUILD_PYTHON=OFF -DDGI_BUILD_BENCHMARKS=OFF
  # shellcheck source=/dev/null
  . build-asan/sanitizer-environment.sh
  cmake --build build-asan -j"$jobs"
  ctest --test-dir build-asan --output-on-failure -j"$jobs"
}

case "$mode" in
  build) ;;
  demo)
    mkdir -p demo
    build/bin/DiscGuidedInterpolationPhantom --shape y-branch --size 96 --every 8 demo/truth.nrrd demo/sparse.nrrd
    build/bin/DiscGuidedInterpolation demo/sparse.nrrd demo/dense.nrrd --surface demo/surface.vtk --report demo/report.json
    echo "Wrote demo/dense.nrrd (dense label map), demo/surface.vtk (closed surface) and demo/report.json (volumes)"
    echo "from demo/sparse.nrrd (every 8th slice of demo/truth.nrrd)."
    build/bin/DiscGuidedInterpolationEvaluate --truth demo/truth.nrrd --every 8 --methods shape,disc-aligned
    ;;
  test)
    start=$SECONDS
    ctest --test-dir build --output-on-failure -j"$jobs"
    echo "run.sh test: the build/ tests passed after $((SECONDS - start)) s; now the sanitizer stage (build-asan/)"
    sanitizer_stage
    echo "run.sh test: every test passed, the sanitizer stage included ($((SECONDS - start)) s after the build)"
    ;;
  sanitize)
    sanitizer_stage
    ;;
  *)
    echo "usage: $0 [demo|test|sanitize|build]" >&2
    exit 2
    ;;
esac
