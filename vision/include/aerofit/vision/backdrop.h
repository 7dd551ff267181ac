// A procedural, static outdoor backdrop for rendered clips: sky with clouds
// above the camera's horizon, a tree line on it, textured grass below. Every
// scale of texture is present (the background model must cope with it).
#ifndef AEROFIT_VISION_BACKDROP_H_
#define AEROFIT_VISION_BACKDROP_H_

#include <cstdint>
#include <opencv2/core.hpp>

namespace aerofit {

// An 8-bit BGR image; `horizon_row` is the image row of the horizon (may be
// outside the image).
cv::Mat MakeBackdrop(cv::Size size, double horizon_row, std::uint64_t seed);

}  // namespace aerofit

#endif  // AEROFIT_VISION_BACKDROP_H_
