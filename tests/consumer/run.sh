#!/usr/bin/env bash
# A downstream project (tests/consumer) against an installed aerofit; the
# ctest tests PackageConsumer and PackageConsumerWithoutVision.
#
#   run.sh installed BUILD SOURCE
#     Installs BUILD into a temporary prefix. With vision there: a consumer of
#     COMPONENTS fit vision (links both, and OpenCV), then one of COMPONENTS
#     fit alone from the same install, which must not search or link OpenCV,
#     and one of COMPONENTS camera, which must search neither Ceres nor OpenCV.
#     Without: the fit and camera consumers and their checks, and a configure
#     that asks for vision, which must fail with the package's message.
#   run.sh without-vision BUILD SOURCE CXX BUILD_TYPE
#     Builds the libraries alone (tools and tests off) with
#     -DAEROFIT_BUILD_VISION=OFF in BUILD/consumer-novision (kept between
#     runs, so that a rerun only relinks; ccache if present), installs them,
#     and runs the fit consumer and its checks against that install.
#
# The consumer is built with the environment's CXX and LDFLAGS
# (tools/run_tests.sh sets them for the sanitized build). Prints the time of
# each step.
set -euo pipefail
mode=$1; build=$2; source=$3
cxx=${4:-}; build_type=${5:-Release}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
start=$SECONDS
step() { echo "run.sh $mode: $1 (at $((SECONDS - start)) s)"; }
fail() { echo "run.sh $mode: FAILED: $1" >&2; exit 1; }

# consumer NAME PREFIX COMPONENTS: configures, builds and runs the consumer
# in $work/NAME (its verbose build log, with the link line, in
# $work/NAME.log).
configure_consumer() {
  cmake -S "$source/tests/consumer" -B "$work/$1" -DCMAKE_PREFIX_PATH="$2" \
    -DCMAKE_BUILD_TYPE=Release "-DAEROFIT_COMPONENTS=$3" ${cxx:+-DCMAKE_CXX_COMPILER="$cxx"}
}
consumer() {
  configure_consumer "$@" > "$work/$1.configure.log" 2>&1 ||
    { cat "$work/$1.configure.log"; fail "configure of the consumer of COMPONENTS $3"; }
  cmake --build "$work/$1" -j2 --verbose > "$work/$1.log" 2>&1 ||
    { cat "$work/$1.log"; fail "build of the consumer of COMPONENTS $3"; }
  "$work/$1/consumer" || fail "the consumer of COMPONENTS $3"
  step "consumer of COMPONENTS $3 built and run"
}

# opencv_traces NAME: what shows that the consumer in $work/NAME searched
# OpenCV (OpenCV_DIR in its cache) or links it (its link line, its NEEDED
# entries, ldd); nothing when it does neither.
opencv_traces() {
  grep -H '^OpenCV_DIR' "$work/$1/CMakeCache.txt" || true
  grep -E -- '-o consumer( |$)' "$work/$1.log" | grep -o '[^ ]*opencv[^ ]*' || true
  readelf -d "$work/$1/consumer" | grep -i 'NEEDED.*opencv' || true
  if command -v ldd > /dev/null; then ldd "$work/$1/consumer" | grep -i opencv || true; fi
}
expect_no_opencv() {
  local traces
  traces=$(opencv_traces "$1")
  [[ -z "$traces" ]] || fail "the consumer of COMPONENTS fit uses OpenCV:
$traces"
  step "the consumer of COMPONENTS fit neither searched nor links OpenCV"
}
expect_camera_alone() {  # COMPONENTS camera: neither Ceres nor OpenCV searched
  consumer camera "$1" "camera"
  if grep -H -E '^(Ceres|OpenCV)_DIR' "$work/camera/CMakeCache.txt"; then
    fail "COMPONENTS camera searched Ceres or OpenCV"
  fi
  step "the consumer of COMPONENTS camera searched neither Ceres nor OpenCV"
}
expect_opencv() {  # the check above can fail: it sees OpenCV where it is
  [[ -n "$(opencv_traces "$1")" ]] || fail "no trace of OpenCV in the consumer of vision"
}
expect_vision_refused() {
  if configure_consumer vision-refused "$1" "fit;vision" > "$work/refused.log" 2>&1; then
    fail "COMPONENTS fit vision was found in an install without vision"
  fi
  grep -q "aerofit component 'vision' is not in this install" "$work/refused.log" ||
    { cat "$work/refused.log"; fail "find_package failed, but not with the package's message"; }
  step "COMPONENTS fit vision refused by an install without vision"
}

case "$mode" in
  installed)
    cmake --install "$build" --prefix "$work/prefix" > /dev/null
    step "installed $build"
    # The installed program, where the build has it: `aerofit` runs, and
    # finds aerofit-fit (its fitting commands), aerofit-video (its video
    # commands) and the plot module relative to itself.
    if [[ -x "$build/tools/aerofit" ]]; then
      "$work/prefix/bin/aerofit" --version > /dev/null || fail "the installed aerofit --version"
      "$work/prefix/bin/aerofit" fit --help | grep -q 'Fit elemental coefficients' ||
        fail "the installed aerofit did not run its fitting commands (fit --help)"
      "$work/prefix/bin/aerofit" simulate "$source/datasets/paper/F1.json" --out "$work/F1.json" \
        --plot "$work/F1.png" 2> /dev/null || fail "the installed aerofit simulate --plot"
      [[ -s "$work/F1.png" ]] || fail "the installed aerofit simulate --plot wrote no figure"
      if [[ -x "$build/tools/aerofit-video" ]]; then
        "$work/prefix/bin/aerofit" track --help | grep -q 'Track a flying object' ||
          fail "the installed aerofit did not run its video commands (track --help)"
        "$work/prefix/bin/aerofit" --help | grep -q '^  track ' ||
          fail "the installed aerofit --help does not list track"
      fi
      step "the installed aerofit runs, with its fitting and video commands (where built) and figures"
    fi
    if [[ -n "$(find "$work/prefix" -name aerofit-vision-targets.cmake)" ]]; then
      consumer full "$work/prefix" "fit;vision"
      expect_opencv full
      consumer fit "$work/prefix" "fit"
      expect_no_opencv fit
      expect_camera_alone "$work/prefix"
    else
      consumer fit "$work/prefix" "fit"
      expect_no_opencv fit
      expect_camera_alone "$work/prefix"
      expect_vision_refused "$work/prefix"
    fi
    ;;
  without-vision)
    libs=$build/consumer-novision
    launcher=()
    if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
    cmake -S "$source" -B "$libs" -DCMAKE_BUILD_TYPE="$build_type" \
      ${cxx:+-DCMAKE_CXX_COMPILER="$cxx"} "${launcher[@]}" -DAEROFIT_BUILD_VISION=OFF \
      -DAEROFIT_BUILD_TOOLS=OFF -DAEROFIT_BUILD_TESTS=OFF > "$work/libs.configure.log" 2>&1 ||
      { cat "$work/libs.configure.log"; fail "configure with AEROFIT_BUILD_VISION=OFF"; }
    if grep -H '^OpenCV_DIR' "$libs/CMakeCache.txt"; then
      fail "the configure with AEROFIT_BUILD_VISION=OFF searched OpenCV"
    fi
    step "configured $libs (AEROFIT_BUILD_VISION=OFF, libraries only)"
    cmake --build "$libs" -j"$(nproc)" > "$work/libs.log" 2>&1 ||
      { cat "$work/libs.log"; fail "build with AEROFIT_BUILD_VISION=OFF"; }
    step "built the libraries"
    cmake --install "$libs" --prefix "$work/prefix" > /dev/null
    [[ ! -e "$work/prefix/include/aerofit/vision" ]] || fail "vision headers in the install"
    consumer fit "$work/prefix" "fit"
    expect_no_opencv fit
    expect_vision_refused "$work/prefix"
    ;;
  *)
    fail "unknown mode (installed or without-vision)"
    ;;
esac
