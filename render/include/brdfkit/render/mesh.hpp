// Triangle meshes for the rasterizer: a UV sphere, a plane, an OBJ file (tinyobjloader).
#pragma once

#include <vector>

#include "brdfkit/render/scene.hpp"

namespace brdfkit::render {

struct Mesh {
  std::vector<float> position, normal, tangent;  ///< xyz per vertex, world space
  std::vector<unsigned> index;                   ///< three per triangle
  std::size_t vertices() const { return position.size() / 3; }
};

/// The object's triangles in world space. Spheres: segments_phi x segments_theta quads with the
/// exact normal and tangent d p / d phi at each vertex. OBJ: the file's normals (or area-weighted
/// vertex normals), and a tangent from the normal (Duff et al. 2017's frame).
/// Throws core::InputError for an OBJ file that cannot be read.
Mesh tessellate(const Object& o);

/// A ray-triangle soup for the reference renderer (OBJ meshes only).
struct Triangles {
  std::vector<Vec3<double>> p0, e1, e2, n0, n1, n2, t0, t1, t2;
  Vec3<double> center{0};
  double radius = 0;
};
Triangles triangles(const Mesh& m);

/// A frame (t, b) with t x b = n for a unit n (Duff et al. 2017, "Building an orthonormal basis,
/// revisited").
void orthonormal_basis(const Vec3<double>& n, Vec3<double>& t, Vec3<double>& b);

}  // namespace brdfkit::render
