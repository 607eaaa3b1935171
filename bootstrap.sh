#!/usr/bin/env bash
# Wagner set-up on Debian 12: installs the Debian packages that are missing, builds, and then
#   bash bootstrap.sh quickstart   runs the main analysis (scripts/cont/lee_airfoil.lua)
#   bash bootstrap.sh test         runs every test: the full suite in a normal build, then the
#                                  full suite again in an AddressSanitizer + UBSan build, then
#                                  every fuzz harness for 30 s (tests/fuzz/run.sh, clang)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

what=${1:-}
case "$what" in
  quickstart|test) ;;
  *) echo "usage: bash bootstrap.sh quickstart|test" >&2; exit 2 ;;
esac

# Everything Wagner needs, by Debian package name.
packages=(
  build-essential cmake pkg-config       # compiler and build system
  lua5.4 liblua5.4-dev                   # Lua 5.4 interpreter and headers
  libopenblas-dev liblapacke-dev         # BLAS/LAPACK (OpenBLAS) and the LAPACKE C interface
  libsundials-dev                        # SUNDIALS 6 (CVODE)
  libnlopt-dev                           # NLopt (optimisation of RFA lags)
  libfftw3-dev                           # FFTW3 (amplitude spectra of trajectories)
  libedit-dev                            # line editing for the REPL
  lua-busted lua-dkjson                  # Lua test runner; JSON output
  gnuplot-nox                            # figures (wagner.plot): PNG, SVG, PDF without a display
  python3-scipy                          # only for the benchmarks' SciPy baselines (scripts/bench)
  clang libclang-rt-14-dev               # only for the fuzz harnesses (libFuzzer, tests/fuzz)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
werror=OFF
[ "$what" = test ] && werror=ON   # the test builds must also be warning-free
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWG_WERROR=$werror >/dev/null
cmake --build build -j"$jobs"

if [ "$what" = quickstart ]; then
  # the main analysis: the Lee airfoil's LCO branch by continuation (Dimitriadis 2008 Fig. 2)
  exec ./build/wagner scripts/cont/lee_airfoil.lua
fi

echo "== test suite (RelWithDebInfo build) =="
(cd build && ctest --output-on-failure -j"$jobs")

echo "== test suite (AddressSanitizer + UndefinedBehaviorSanitizer build) =="
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DWG_SANITIZE=ON -DWG_WERROR=ON >/dev/null
cmake --build build-asan -j"$jobs"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
   UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j"$jobs")

echo "== fuzzing (libFuzzer, ASan + UBSan: tests/fuzz/run.sh, 30 s per harness) =="
bash tests/fuzz/run.sh 30
