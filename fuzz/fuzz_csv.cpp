// measured::read_csv: brdfkit CSV. Bad input must throw core::InputError; a table it returns must
// keep the promises of table.hpp.
#include <cstddef>
#include <cstdint>

#include "brdfkit/core/error.hpp"
#include "brdfkit/measured/formats.hpp"
#include "table_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = brdfkit::fuzz::write_input("input.csv", data, size);
  try {
    brdfkit::fuzz::check_table(brdfkit::measured::read_csv(file), "csv");
  } catch (const brdfkit::core::InputError&) {
  }
  return 0;
}
