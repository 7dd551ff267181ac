// The benchmarks' CPU clock.
#ifndef AEROFIT_TOOLS_BENCH_CPU_CLOCK_H_
#define AEROFIT_TOOLS_BENCH_CPU_CLOCK_H_

#include <ctime>

namespace aerofit {

// CPU seconds of every thread of the process (OpenCV's, the decoder's, the
// bootstrap's): the work done, where wall time also counts the machine's
// other load.
inline double ProcessCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace aerofit

#endif  // AEROFIT_TOOLS_BENCH_CPU_CLOCK_H_
