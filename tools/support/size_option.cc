#include "support/size_option.h"

#include <sstream>

#include "aerofit/core/error.h"

namespace aerofit {

void ParseImageSize(const std::string& text, int* width, int* height) {
  std::stringstream in(text);
  char x = 0;
  std::string rest;
  if (!(in >> *width) || !(in >> x) || (x != 'x' && x != 'X') || !(in >> *height) || (in >> rest) ||
      *width < 16 || *height < 16 || *width > 16384 || *height > 16384) {
    throw InputError("--size '" + text + "': expected WIDTHxHEIGHT, e.g. 1280x720");
  }
}

}  // namespace aerofit
