// The --size option of the commands that make or read images.
#ifndef AEROFIT_TOOLS_SUPPORT_SIZE_OPTION_H_
#define AEROFIT_TOOLS_SUPPORT_SIZE_OPTION_H_

#include <string>

namespace aerofit {

// "WIDTHxHEIGHT", each from 16 to 16384 px; InputError naming --size.
void ParseImageSize(const std::string& text, int* width, int* height);

}  // namespace aerofit

#endif  // AEROFIT_TOOLS_SUPPORT_SIZE_OPTION_H_
