// Inputs that once broke a vision reader (camera files, in aerofit's JSON or
// OpenCV's YAML/XML/JSON, and track files), kept in
// tests/data/fuzz_regressions/<reader>/ (docs/HARDENING.md lists each bug).
// Each must now be read, or refused with InputError: another exception fails
// the test; a crash (the original bugs were stack overflows, in OpenCV's
// parsers for the camera files) or, in the ASan build, a memory error fails
// the program.
#include <gtest/gtest.h>

#include <string>

#include "../../fuzz/fuzz_util.h"  // helpers shared with the fuzzers
#include "aerofit/vision/camera_model.h"
#include "aerofit/vision/track.h"

namespace aerofit {
namespace {

TEST(VisionFuzzRegression, CameraInputsAreReadOrRefused) {
  int n = 0;
  for (const char* reader : {"camera_json", "camera_yaml"}) {
    for (const auto& input : fuzz::RegressionInputs(AEROFIT_TEST_DATA_DIR, reader)) {
      const std::string path = fuzz::CopyToWorkDir(input);
      // As the fuzzer does: an accepted camera must also write back.
      EXPECT_EQ(fuzz::UnexpectedOutcome([&] { (void)CameraJson(LoadCamera(path)).dump(); }), "")
          << input;
      ++n;
    }
  }
  EXPECT_GT(n, 0);
}

TEST(VisionFuzzRegression, TrackInputsAreReadOrRefused) {
  const auto inputs = fuzz::RegressionInputs(AEROFIT_TEST_DATA_DIR, "track");
  ASSERT_FALSE(inputs.empty());
  for (const auto& input : inputs) {
    const std::string path = fuzz::CopyToWorkDir(input);
    EXPECT_EQ(fuzz::UnexpectedOutcome([&] { (void)TrackJson(LoadTrack(path)).dump(); }), "")
        << input;
  }
}

}  // namespace
}  // namespace aerofit
