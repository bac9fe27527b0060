#pragma once
// Numbers in messages: the one formatting of a value quoted back to the
// user in an error, a warning or a printed scenario, so that the same value
// reads the same everywhere.
#include <string>

namespace geoloc::scenes {

// `value` with at most `significant_digits` significant digits, as an
// ostream prints it by default (1.5, 0.001, 1e+06; no trailing zeros).
std::string MessageNumber(double value, int significant_digits);

}  // namespace geoloc::scenes
