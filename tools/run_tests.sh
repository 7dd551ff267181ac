#!/usr/bin/env bash
# Set up, build everything and run the whole test suite under ctest.
#
# Hardening (docs/HARDENING.md), on in CI (CI=true) or with
# AEROFIT_HARDENING=1; AEROFIT_HARDENING=0 turns it off: first the format
# check (tools/check_format.sh, clang-format of .clang-format); after the Release
# suite, the whole suite again built with AddressSanitizer + UBSan (clang,
# -O1, in build-asan) under ctest with leak detection, halting on the first
# report; then every libFuzzer target for AEROFIT_FUZZ_SECONDS (default 10)
# seconds (tools/fuzz.sh, in build-fuzz). Under ASan two slow tests run at a
# reduced size (and without the Python module, which under ASan would need
# the runtime preloaded into the interpreter; it is tested in the Release
# suite): AEROFIT_MONTE_CARLO_FITS (60 of 400 fits), AEROFIT_SOAK_RUNS
# (60 of the soak's 300 command-line runs), and ten slow tests that add no
# code path to it are left to the Release suite (asan_skip below).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
phase() { echo "== run_tests.sh: $1 (at $(((SECONDS - start) / 60)) min $(((SECONDS - start) % 60)) s)"; }

if [[ "${CI:-}" == true ]]; then default_hardening=1; else default_hardening=0; fi
hardening=${AEROFIT_HARDENING:-$default_hardening}

bash tools/setup.sh
if [[ "$hardening" == 1 ]]; then
  phase "format check"
  bash tools/check_format.sh
fi
# Ninja when it is installed (tools/setup.sh installs it) and the build
# directory is new (a directory keeps the generator it was made with; so does
# a CMAKE_GENERATOR of the environment): Make builds a target only once the
# targets it depends on are linked, Ninja starts every file's compile as soon
# as its inputs exist, which keeps both cores busy where Make leaves one idle
# (docs/HARDENING.md, "Sanitizer run").
generator() {
  if [[ -z "${CMAKE_GENERATOR:-}" && ! -f "$1/CMakeCache.txt" ]] && command -v ninja > /dev/null; then
    echo "-GNinja"
  fi
}
phase "Release build"
# Through ccache when it is there (tools/setup.sh installs it): the test
# PackageConsumerWithoutVision builds the libraries again without vision,
# and finds them in the cache instead of compiling them a second time.
launcher=()
if command -v ccache > /dev/null && [[ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ]]; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build $(generator build) -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
cmake --build build -j"$(nproc)"
phase "Release tests"
ctest --test-dir build --output-on-failure -j"$(nproc)"
[[ "$hardening" == 1 ]] || exit 0

phase "ASan + UBSan build (build-asan)"
# A unity build of the libraries and programs (CMake batches a target's
# files into one compile, so Eigen, Ceres and OpenCV are parsed once per
# batch, not once per file; docs/HARDENING.md, "Sanitizer run"). The test
# programs and the tools' support library are not batched (their
# CMakeLists say why). File-local names must therefore be unique within a
# library: the Release build above is not a unity build, this one is.
cmake -S . -B build-asan $(generator build-asan) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-gline-tables-only -O1" -DAEROFIT_SANITIZE=ON \
  -DAEROFIT_BUILD_PYTHON=OFF -DCMAKE_UNITY_BUILD=ON > /dev/null
# The program and every test program (not the benchmarks): `... NAME` in
# Make's list of targets, `NAME: phony` in Ninja's.
mapfile -t targets < <(cmake --build build-asan --target help |
  sed -n 's/^\(\.\.\. \)\{0,1\}\([a-z_]*_tests\)\(: phony\)\{0,1\}$/\2/p')
cmake --build build-asan -j"$(nproc)" --target aerofit "${targets[@]}"

phase "ASan + UBSan tests"
# A sanitizer report ends the process with exit code 86, which no test
# expects (the command line's codes are 0, 1 and 2).
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:exitcode=86
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=86
export LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp:exitcode=86
if ! command -v llvm-symbolizer > /dev/null && [[ -x /usr/bin/llvm-symbolizer-14 ]]; then
  export ASAN_SYMBOLIZER_PATH=/usr/bin/llvm-symbolizer-14
fi
# The package consumer links the sanitized static libraries: same compiler,
# and the sanitizer runtimes.
# Left out here, having run in the Release suite, because they test no code
# path the sanitized suite does not already run and cost a fifth of its time:
# the README guide (each of its commands has its own command-line test), the
# package consumer (packaging, not memory), the two statistical checks of
# `aerofit video` on a rendered clip (the same track-and-fit path runs in
# VideoCommand.CalibrateFromTheBallsFlight and .AnArcTooShort...) and the
# tracker's sigma check on a rendered mp4 (its code runs in every tracker
# test), the two Monte Carlo checks of the sandwich sigma (20 fits each;
# its code, and the bootstrap's threads, run in the other Sandwich tests),
# the 100-fit coverage check of the sandwich sigma (its code runs in the
# other Sandwich tests), the plan's Monte Carlo of the two-camera frisbee (the other two designs run
# the same plan and Monte Carlo code), the help's `reproduce` example (the
# same command as ReproduceCli.RunsThePaperCases...) and the command-line
# comparison of the lumped and element discs (its fits and refusals run in
# LumpedFit.* and LumpedDisc.*), and the nuisance polish's check against six
# whole pooled fits (its polish, turned starts and report run in
# NuisancePolish.TheFitNoLongerDependsOnTheCoefficientsStart).
asan_skip='^(ReadmeGuide\.EveryCommandRunsInOrder$|PackageConsumer$|VideoCommand\.UncalibratedPhoneClip|VideoCommand\.KnownCamera|SigmaCheckTest\.RenderedMp4|SandwichCovariance\.AgreesWith|SandwichCovariance\.FollowsA|PlanMonteCarlo\.FrisbeeTwoCameras$|Subcommands/HelpExample\.WorksAsWritten/reproduce|FitCli\.TheLumpedDiscBesideTheElementModel$|LawFit\.RecoversASaturatingMagnusLawAndADragCrisis$|LawComparison\.ChoosesTheTrueLaws|SandwichCovariance\.RobustIntervalsCover|NuisancePolish\.AFlightWhoseDataDisagreeWithItsMeasuredAxisFindsItsBestMinimum$)'
CXX=clang++ LDFLAGS="-fsanitize=address,undefined" \
  AEROFIT_MONTE_CARLO_FITS=60 AEROFIT_SOAK_RUNS=60 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -E "$asan_skip"

phase "fuzzing"
bash tools/fuzz.sh "${AEROFIT_FUZZ_SECONDS:-10}"
phase "done"
