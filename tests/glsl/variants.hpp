// Every D x G x F combination (and Lambert), for the GLSL tests.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "brdfkit/brdf/material.hpp"

namespace brdfkit::test_support {

inline std::vector<Material> glsl_variants(const std::vector<double>& alphas) {
  std::vector<Material> out;
  int n = 0;
  for (double alpha : alphas)
    for (const char* dist : {"beckmann", "gaussian", "ggx"})
      for (const char* mask : {"v_cavity", "smith_separable", "smith_correlated"})
        for (const char* form : {"exact", "rational"})
          for (const char* fres :
               {R"({"type":"dielectric","eta":[1.5,1.4,1.33]})",
                R"({"type":"conductor","eta":[0.22,0.43,1.33],"k":[3.2,2.46,1.87]})",
                R"({"type":"schlick","f0":[0.04,0.5,0.9],"cosine":"h_dot_wi"})",
                R"({"type":"schlick","f0":0.04,"cosine":"n_dot_wo"})", R"({"type":"none"})",
                R"({"type":"f82_tint","f0":[0.95,0.64,0.54],"f82_tint":[0.99,0.9,0.8]})"}) {
            if (std::string(mask) == "v_cavity" && std::string(form) == "rational") continue;
            // GGX's Lambda has one (exact) form
            if (std::string(dist) == "ggx" && std::string(form) == "rational") continue;
            const bool aniso = std::string(dist) != "gaussian" && n % 3 == 0;
            std::string j = std::string(R"({"name":"v)") + std::to_string(n++) +
                            R"(","model":"cook_torrance","distribution":")" + dist + "\",";
            j += aniso ? R"("alpha_x":)" + std::to_string(alpha) + R"(,"alpha_y":)" +
                             std::to_string(alpha * 0.4) + ","
                       : R"("alpha":)" + std::to_string(alpha) + ",";
            j += std::string(R"("masking":")") + mask + "\",";
            if (std::string(mask) != "v_cavity")
              j += std::string(R"("smith_form":")") + form + "\",";
            j += std::string(R"("fresnel":)") + fres + R"(,"kd":[0.3,0.2,0.1],"ks":[0.7,0.8,0.9]})";
            if (n % 7 == 0) j.insert(j.size() - 1, R"(,"denominator":"pi")");
            out.push_back(parse_material(j, "variant.json"));
          }
  // two specular lobes (Material::lobes): different forms, the second anisotropic or a
  // Gaussian; each lobe's function sums into the material's
  for (double alpha : alphas) {
    const std::string a = std::to_string(alpha), b = std::to_string(std::min(1.0, 4 * alpha));
    out.push_back(parse_material(
        R"({"name":"two_lobes_)" + std::to_string(n++) +
            R"(","model":"cook_torrance","kd":[0.2,0.1,0.05],"lobes":[
        {"ks":0.8,"distribution":"ggx","alpha":)" +
            a + R"(,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5}},
        {"ks":[0.4,0.3,0.2],"distribution":"beckmann","alpha_x":)" +
            b + R"(,"alpha_y":)" + a +
            R"(,"masking":"smith_separable","fresnel":{"type":"conductor","eta":[0.22,0.43,1.33],"k":[3.2,2.46,1.87]}}]})",
        "two_lobes.json"));
    out.push_back(parse_material(
        R"({"name":"two_lobes_)" + std::to_string(n++) +
            R"(","model":"cook_torrance","kd":0,"lobes":[
        {"ks":0.5,"distribution":"beckmann","alpha":)" +
            a + R"(,"masking":"v_cavity","fresnel":{"type":"schlick","f0":[0.04,0.5,0.9]}},
        {"ks":0.3,"distribution":"gaussian","alpha":)" +
            b +
            R"(,"masking":"smith_correlated","smith_form":"rational","fresnel":{"type":"none"},"denominator":"pi"}]})",
        "two_lobes.json"));
  }
  out.push_back(
      parse_material(R"({"name":"lambert","model":"lambert","kd":[0.2,0.5,0.8]})", "lambert.json"));
  out.push_back(parse_material(
      R"({"name":"specular_only","model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"v_cavity","fresnel":{"type":"schlick","f0":0.04},"kd":0})",
      "spec.json"));
  return out;
}

}  // namespace brdfkit::test_support
