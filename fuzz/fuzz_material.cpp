// parse_material: material JSON, read from memory (parse_material is the entry point
// load_material reads files through). Bad input must throw core::InputError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "brdfkit/brdf/material.hpp"
#include "brdfkit/core/error.hpp"
#include "material_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    brdfkit::fuzz::check_material(brdfkit::parse_material(text, "fuzz.json"), "fuzz.json");
  } catch (const brdfkit::core::InputError&) {
  }
  return 0;
}
