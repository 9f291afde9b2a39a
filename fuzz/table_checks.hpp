// What every measured-data reader promises about a Table it returns (formats.hpp, table.hpp).
#pragma once

#include <string>

#include "brdfkit/measured/table.hpp"
#include "fuzz_support.hpp"

namespace brdfkit::fuzz {

inline void check_table(const measured::Table& t, const std::string& format) {
  require(t.format == format, "Table::format names the reader");
  require(!t.samples.empty(), "a table that was read has samples (no data rows is an error)");
  require(t.channels == 1 || t.channels == 3, "channels is 1 or 3");
  for (const measured::Sample& s : t.samples) {
    require(unit(s.wi, 1e-9) && unit(s.wo, 1e-9), "wi and wo are unit vectors");
    require(finite(s.value), "values are finite (NaN and Inf are errors)");
    require(!s.valid || (s.wi.z > 0 && s.wo.z > 0), "a valid sample is above the horizon");
    require(t.channels == 3 || (s.value.x == s.value.y && s.value.y == s.value.z),
            "grey data has the same value in every channel");
    require(std::isfinite(s.weight) && s.weight >= 0, "weights are finite and >= 0");
    require(std::isfinite(s.projected_weight) && s.projected_weight >= 0,
            "projected weights are finite and >= 0");
  }
}

}  // namespace brdfkit::fuzz
