// One number formatter for messages, tables and reports: `significant` significant digits,
// shortest form (as %g, without trailing zeros), and "nan", "inf", "-inf" spelled out.
#pragma once

#include <cmath>
#include <sstream>
#include <string>

namespace brdfkit::core {

inline std::string format_number(double v, int significant = 6) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(significant);
  s << v;
  return s.str();
}

}  // namespace brdfkit::core
