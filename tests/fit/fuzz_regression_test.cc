// Inputs that once broke the observations reader, kept in
// tests/data/fuzz_regressions/observations/ (docs/HARDENING.md lists each
// bug). Each must now be read, or refused with InputError: another exception
// fails the test; a crash or, in the ASan build, a memory error fails the
// program.
#include <gtest/gtest.h>

#include <string>

#include "../../fuzz/fuzz_util.h"  // the fuzzers' auxiliary files and helpers
#include "aerofit/fit/observations.h"

namespace aerofit {
namespace {

TEST(FitFuzzRegression, ObservationInputsAreReadOrRefused) {
  fuzz::WriteAuxiliaryFiles();  // the scenario, camera and track files they name
  const auto inputs = fuzz::RegressionInputs(AEROFIT_TEST_DATA_DIR, "observations");
  ASSERT_FALSE(inputs.empty());
  for (const auto& input : inputs) {
    const std::string path = fuzz::CopyToWorkDir(input);
    EXPECT_EQ(fuzz::UnexpectedOutcome([&] { (void)LoadObservations(path); }), "") << input;
  }
}

}  // namespace
}  // namespace aerofit
