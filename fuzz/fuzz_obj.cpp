// render::tessellate of a mesh object: OBJ through brdfkit's prechecks, then tinyobjloader (its
// implementation compiled into this target, tinyobj_instrumented.cpp). Bad input must throw
// core::InputError; a mesh it returns must be one the rasterizer and the reference can draw.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "brdfkit/core/error.hpp"
#include "brdfkit/render/mesh.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::render;
using fuzz::require;

Vec3<double> at(const std::vector<float>& v, std::size_t i) {
  return {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
}

void check(const Mesh& m) {
  const std::size_t n = m.vertices();
  require(!m.index.empty() && m.index.size() % 3 == 0, "whole triangles");
  require(m.position.size() == 3 * n && m.normal.size() == 3 * n && m.tangent.size() == 3 * n,
          "a position, normal and tangent per vertex");
  for (unsigned i : m.index) require(i < n, "indices name vertices");
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3<double> p = at(m.position, i), nn = at(m.normal, i), t = at(m.tangent, i);
    require(fuzz::finite(p) && std::abs(p.x) <= 1e6 && std::abs(p.y) <= 1e6 && std::abs(p.z) <= 1e6,
            "positions are finite and within 1e6");
    require(fuzz::unit(nn, 1e-5) && fuzz::unit(t, 1e-5), "normals and tangents are unit");
    require(std::abs(nn.x * t.x + nn.y * t.y + nn.z * t.z) <= 1e-5,
            "tangents are orthogonal to the normals");
  }
  const Triangles tri = triangles(m);
  require(tri.p0.size() == m.index.size() / 3, "one reference triangle per triangle");
  require(fuzz::finite(tri.center) && std::isfinite(tri.radius), "the triangles' bounds");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Object o;
  o.type = Object::Type::mesh;
  o.file = fuzz::write_input("input.obj", data, size);
  try {
    check(tessellate(o));
  } catch (const core::InputError&) {
  }
  return 0;
}
