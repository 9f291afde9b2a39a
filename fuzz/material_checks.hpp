// What a material the readers return promises: parameters validate() accepts, and canonical JSON
// (material_to_json) that reads back as the same material.
#pragma once

#include <cmath>
#include <stdexcept>

#include "brdfkit/brdf/material.hpp"
#include "fuzz_support.hpp"

namespace brdfkit::fuzz {

inline void check_material(const Material& m, const std::string& source) {
  try {
    validate(m);  // every lobe (Material::lobes) and the lobes' structure
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "validate(): %s\n", e.what());
    require(false, "a material that was read passes validate()");
  }
  require(std::isfinite(m.params.gaussian_k), "the Gaussian's normalisation is finite");
  for (const MaterialParams<double>& l : m.lobes)
    require(std::isfinite(l.gaussian_k), "each lobe's Gaussian normalisation is finite");
  for (unsigned char c : m.name) require(c >= 0x20 && c != 0x7f, "a name is one line");
  const nlohmann::json j = material_to_json(m);
  require(material_to_json(material_from_json(j, source)) == j,
          "material_to_json reads back as the same material");
}

}  // namespace brdfkit::fuzz
