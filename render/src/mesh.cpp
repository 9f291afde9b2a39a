#include "brdfkit/render/mesh.hpp"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <tuple>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/io.hpp"

namespace brdfkit::render {

void orthonormal_basis(const Vec3<double>& n, Vec3<double>& t, Vec3<double>& b) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z), c = n.x * n.y * a;
  t = {1 + sign * n.x * n.x * a, sign * c, -sign * n.x};
  b = {c, sign + n.y * n.y * a, -n.y};
}

namespace {

void push(std::vector<float>& v, const Vec3<double>& p) {
  v.push_back(static_cast<float>(p.x));
  v.push_back(static_cast<float>(p.y));
  v.push_back(static_cast<float>(p.z));
}

Mesh sphere(const Object& o) {
  Mesh m;
  const int np = o.segments_phi, nt = o.segments_theta;
  for (int j = 0; j <= nt; ++j)
    for (int i = 0; i <= np; ++i) {
      const double theta = core::kPi * j / nt, phi = 2 * core::kPi * i / np;
      const Vec3<double> n(std::sin(theta) * std::cos(phi), std::cos(theta),
                           -std::sin(theta) * std::sin(phi));
      push(m.position, o.center + o.radius * n);
      push(m.normal, n);
      push(m.tangent, Vec3<double>(-std::sin(phi), 0, -std::cos(phi)));
    }
  for (int j = 0; j < nt; ++j)
    for (int i = 0; i < np; ++i) {
      const unsigned a = static_cast<unsigned>(j * (np + 1) + i), b = a + 1,
                     c = a + static_cast<unsigned>(np + 1), d = c + 1;
      if (j > 0) m.index.insert(m.index.end(), {a, c, b});
      if (j < nt - 1) m.index.insert(m.index.end(), {b, c, d});
    }
  return m;
}

Mesh plane(const Object& o) {
  Mesh m;
  const Vec3<double> b = glm::cross(o.normal, o.tangent);
  for (double sy : {-0.5, 0.5})
    for (double sx : {-0.5, 0.5}) {
      push(m.position, o.center + o.tangent * (sx * o.size[0]) + b * (sy * o.size[1]));
      push(m.normal, o.normal);
      push(m.tangent, o.tangent);
    }
  // counter-clockwise seen from the side the normal points to
  m.index = {0, 1, 3, 0, 3, 2};
  return m;
}

namespace {

// Whether cell is a decimal number that tinyobjloader's own parser (tryParseDouble) reads as
// strtod does: [+-] digits [. digits] [(e|E) [+-] digits], a digit in the mantissa, and an
// exponent of at most 300 (leading zeros aside). tinyobjloader computes mantissa x 5^e x 2^e in
// an int exponent: one of 10 digits overflowed it (UB; fuzz_obj found "0e21474836480"), and
// from e ~ 442 on 0 x 5^e is NaN ("0e999" is 0 to strtod). strtod's hex floats ("0x10": 16)
// are 0 to tinyobjloader, and refused here too.
bool plain_decimal(const std::string& cell) {
  std::size_t i = 0, digits = 0;
  auto is_digit = [&](std::size_t k) {
    return k < cell.size() && cell[k] >= '0' && cell[k] <= '9';
  };
  if (i < cell.size() && (cell[i] == '+' || cell[i] == '-')) ++i;
  for (; is_digit(i); ++i) ++digits;
  if (i < cell.size() && cell[i] == '.')
    for (++i; is_digit(i); ++i) ++digits;
  if (digits == 0) return false;
  if (i < cell.size() && (cell[i] == 'e' || cell[i] == 'E')) {
    ++i;
    if (i < cell.size() && (cell[i] == '+' || cell[i] == '-')) ++i;
    if (!is_digit(i)) return false;
    while (i + 1 < cell.size() && cell[i] == '0' && is_digit(i + 1)) ++i;  // leading zeros
    int exponent = 0;
    for (std::size_t n = 0; is_digit(i); ++i, ++n) {
      if (n == 3) return false;  // 1000 or more
      exponent = exponent * 10 + (cell[i] - '0');
    }
    if (exponent > 300) return false;
  }
  return i == cell.size();
}

// tinyobjloader reads a number that does not parse (nan, inf, abc) as 0, so a broken mesh
// renders, and indexes its joint table with a vw line's id unchecked (UB). Its input is checked
// here first: each v, vn and vt value is a finite number, written as plain_decimal() says, vw
// lines are refused and t (tag) lines ignored. Returns the text (t lines made comments), which
// tinyobjloader then parses from memory, so that an mtllib line opens no file.
// Lines end where tinyobjloader ends them: at \n, \r or \r\n (a vw line after a lone \r, made
// by fuzz_obj, was read by tinyobjloader and not by a check that split at \n only).
std::string checked_obj_text(const std::filesystem::path& file) {
  std::string text = core::read_input_file(file, core::kMaxMeshBytes, "mesh");
  int n = 0;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t eol = std::min(text.find_first_of("\r\n", at), text.size());
    const std::string line = text.substr(at, eol - at);
    // a tag line (t name counts values: subdivision creases and the like, which brdfkit does not
    // use) is made a comment where tinyobjloader would read it (after spaces and tabs, "t" and a
    // space or tab): its float values go through the same parser, unchecked
    if (const std::size_t t = line.find_first_not_of(" \t");
        t != std::string::npos && line.compare(t, 1, "t") == 0 && t + 1 < line.size() &&
        (line[t + 1] == ' ' || line[t + 1] == '\t'))
      text[at + t] = '#';
    at = eol + (text.compare(eol, 2, "\r\n") == 0 ? 2 : 1);
    ++n;
    std::istringstream s(line);
    std::string key;
    if (!(s >> key)) continue;
    const std::string where = "line " + std::to_string(n);
    if (key == "vw")
      throw core::InputError(file.string(), where, "vw (skin weight) lines are not supported");
    if (key != "v" && key != "vn" && key != "vt") continue;
    std::string cell;
    int count = 0;
    while (s >> cell) {
      if (cell[0] == '#') break;
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (!plain_decimal(cell) || end != cell.c_str() + cell.size() || !std::isfinite(v) ||
          !(std::abs(v) <= 1e30))
        throw core::InputError(file.string(), where,
                               key + " value " + std::to_string(count + 1) +
                                   ": expected a finite decimal number (exponent within 300), "
                                   "found \"" +
                                   (cell.size() <= 24 ? cell : cell.substr(0, 24) + "...") + "\"");
      ++count;
    }
    const int need = key == "vt" ? 1 : 3;
    if (count < need)
      throw core::InputError(file.string(), where,
                             key + ": expected at least " + std::to_string(need) +
                                 " numbers, found " + std::to_string(count));
  }
  return text;
}

}  // namespace

Mesh obj(const Object& o) {
  const std::string text = checked_obj_text(o.file);
  tinyobj::ObjReader reader;
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  // brdfkit's materials come from the scene: no .mtl is read (an empty material stream)
  if (!reader.ParseFromString(text, "", config)) {
    std::string msg = reader.Error();
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == '\r')) msg.pop_back();
    throw core::InputError(o.file.string(), "", msg.empty() ? "cannot read the OBJ file" : msg);
  }
  const auto& attrib = reader.GetAttrib();
  Mesh m;
  std::vector<Vec3<double>> normals;
  bool has_normals = true;
  for (const auto& shape : reader.GetShapes())
    for (const auto& idx : shape.mesh.indices) {
      if (idx.vertex_index < 0 ||
          3 * static_cast<std::size_t>(idx.vertex_index) + 2 >= attrib.vertices.size())
        throw core::InputError(o.file.string(), "shape \"" + shape.name + "\"",
                               "vertex index out of range");
      const float* v = &attrib.vertices[3 * static_cast<std::size_t>(idx.vertex_index)];
      const Vec3<double> p = o.translate + o.scale * Vec3<double>(v[0], v[1], v[2]);
      if (!(std::abs(p.x) <= 1e6 && std::abs(p.y) <= 1e6 && std::abs(p.z) <= 1e6))
        throw core::InputError(
            o.file.string(), "vertex " + std::to_string(idx.vertex_index + 1),
            "coordinates must be finite and within 1e6 after scale and translate");
      push(m.position, p);
      const float* n = idx.normal_index >= 0 && 3 * static_cast<std::size_t>(idx.normal_index) + 2 <
                                                    attrib.normals.size()
                           ? &attrib.normals[3 * static_cast<std::size_t>(idx.normal_index)]
                           : nullptr;
      const double nlen =
          n ? std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]) : 0;
      if (n && nlen > 1e-12 && std::isfinite(nlen)) {
        normals.push_back(Vec3<double>(n[0], n[1], n[2]) / nlen);
      } else {  // missing, zero or non-finite normals: computed from the faces
        has_normals = false;
        normals.push_back(Vec3<double>(0));
      }
      m.index.push_back(static_cast<unsigned>(m.index.size()));
    }
  if (m.index.empty()) throw core::InputError(o.file.string(), "", "the OBJ file has no faces");
  const std::size_t n = m.vertices();
  auto pos = [&](std::size_t i) {
    return Vec3<double>(m.position[3 * i], m.position[3 * i + 1], m.position[3 * i + 2]);
  };
  if (!has_normals) {
    // area-weighted normals of vertices that share a position
    std::map<std::tuple<float, float, float>, Vec3<double>> acc;
    for (std::size_t t = 0; t < n; t += 3) {
      const Vec3<double> fn = glm::cross(pos(t + 1) - pos(t), pos(t + 2) - pos(t));
      for (std::size_t k = 0; k < 3; ++k)
        acc[{m.position[3 * (t + k)], m.position[3 * (t + k) + 1], m.position[3 * (t + k) + 2]}] +=
            fn;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3<double> s = acc[{m.position[3 * i], m.position[3 * i + 1], m.position[3 * i + 2]}];
      normals[i] = glm::length(s) > 0 ? glm::normalize(s) : Vec3<double>(0, 1, 0);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    Vec3<double> t, b;
    orthonormal_basis(normals[i], t, b);
    push(m.normal, normals[i]);
    push(m.tangent, t);
  }
  return m;
}

}  // namespace

Mesh tessellate(const Object& o) {
  switch (o.type) {
    case Object::Type::sphere:
      return sphere(o);
    case Object::Type::plane:
      return plane(o);
    default:
      return obj(o);
  }
}

Triangles triangles(const Mesh& m) {
  Triangles t;
  auto v = [&](const std::vector<float>& a, unsigned i) {
    return Vec3<double>(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
  };
  Vec3<double> lo(1e300), hi(-1e300);
  for (std::size_t k = 0; k + 2 < m.index.size(); k += 3) {
    const unsigned a = m.index[k], b = m.index[k + 1], c = m.index[k + 2];
    t.p0.push_back(v(m.position, a));
    t.e1.push_back(v(m.position, b) - v(m.position, a));
    t.e2.push_back(v(m.position, c) - v(m.position, a));
    t.n0.push_back(v(m.normal, a));
    t.n1.push_back(v(m.normal, b));
    t.n2.push_back(v(m.normal, c));
    t.t0.push_back(v(m.tangent, a));
    t.t1.push_back(v(m.tangent, b));
    t.t2.push_back(v(m.tangent, c));
    for (unsigned i : {a, b, c}) {
      lo = glm::min(lo, v(m.position, i));
      hi = glm::max(hi, v(m.position, i));
    }
  }
  t.center = 0.5 * (lo + hi);
  t.radius = 0.5 * glm::length(hi - lo);
  return t;
}

}  // namespace brdfkit::render
