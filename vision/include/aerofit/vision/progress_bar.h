// A one-line progress bar on stderr for long work (decoding, rendering),
// drawn only when stderr is a terminal so that logs stay clean.
#ifndef AEROFIT_VISION_PROGRESS_BAR_H_
#define AEROFIT_VISION_PROGRESS_BAR_H_

#include <chrono>
#include <string>

namespace aerofit {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();  // ends the line
  // done of total units; redrawn at most ten times a second.
  void Update(int done, int total);
  void Finish();

 private:
  std::string label_;
  bool enabled_ = false, drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace aerofit

#endif  // AEROFIT_VISION_PROGRESS_BAR_H_
