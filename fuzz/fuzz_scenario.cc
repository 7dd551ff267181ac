// libFuzzer target: scenario files (aerofit.scenario/1), through LoadScenario
// as `aerofit simulate` reads them, meshes by path included (m.obj, m.stl
// beside the input).
#include "aerofit/core/scenario.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  aerofit::fuzz::WriteAuxiliaryFiles();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = aerofit::fuzz::WriteInput("input.json", data, size);
  aerofit::fuzz::ExpectSuccessOrInputError([&] {
    const aerofit::Scenario s = aerofit::LoadScenario(path);
    // What a simulation derives from the file before it flies.
    const std::vector<double> times = s.SampleTimes();
    (void)times;
    (void)s.Model();
  });
  return 0;
}
