#include "geoloc/scenes/message_number.h"

#include <sstream>

namespace geoloc::scenes {

std::string MessageNumber(double value, int significant_digits) {
  std::ostringstream out;
  out.precision(significant_digits);
  out << value;
  return out.str();
}

}  // namespace geoloc::scenes
