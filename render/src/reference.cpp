#include <algorithm>
#include <cmath>

#include "brdfkit/core/parallel.hpp"
#include "brdfkit/render/mesh.hpp"
#include "brdfkit/render/render.hpp"

namespace brdfkit::render {
namespace {

struct Hit {
  double t = 1e300;
  int object = -1;
  Vec3<double> n{0, 0, 1}, tangent{1, 0, 0}, geometric{0, 0, 1};
};

bool hit_sphere(const Object& o, const Vec3<double>& org, const Vec3<double>& d, double tmax,
                Hit& h) {
  const Vec3<double> oc = org - o.center;
  const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - o.radius * o.radius;
  const double disc = b * b - c;
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  // the nearer root without cancellation
  const double q = b > 0 ? -b - s : -b + s;
  double t0 = q, t1 = c / q;
  if (t0 > t1) std::swap(t0, t1);
  const double t = t0 > 1e-9 ? t0 : t1;
  if (!(t > 1e-9) || t >= tmax) return false;
  h.t = t;
  const Vec3<double> n = (org + d * t - o.center) / o.radius;
  h.n = h.geometric = n;
  // the tessellation's tangent d p / d phi = (-sin phi, 0, -cos phi) = (n.z, 0, -n.x) / sin theta
  const Vec3<double> tg(n.z, 0, -n.x);
  h.tangent = glm::length(tg) > 1e-12 ? glm::normalize(tg) : Vec3<double>(1, 0, 0);
  return true;
}

bool hit_plane(const Object& o, const Vec3<double>& org, const Vec3<double>& d, double tmax,
               Hit& h) {
  const double dn = glm::dot(d, o.normal);
  if (dn == 0) return false;
  const double t = glm::dot(o.center - org, o.normal) / dn;
  if (!(t > 1e-9) || t >= tmax) return false;
  const Vec3<double> q = org + d * t - o.center;
  const Vec3<double> b = glm::cross(o.normal, o.tangent);
  if (std::abs(glm::dot(q, o.tangent)) > 0.5 * o.size[0] ||
      std::abs(glm::dot(q, b)) > 0.5 * o.size[1])
    return false;
  h.t = t;
  h.n = h.geometric = o.normal;
  h.tangent = o.tangent;
  return true;
}

bool hit_mesh(const Triangles& m, const Vec3<double>& org, const Vec3<double>& d, double tmax,
              Hit& h) {
  // bounding-sphere cull, then every triangle (Moeller-Trumbore)
  const Vec3<double> oc = org - m.center;
  const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - m.radius * m.radius * 1.0001;
  if (c > 0 && (b > 0 || b * b - c < 0)) return false;
  bool any = false;
  for (std::size_t i = 0; i < m.p0.size(); ++i) {
    const Vec3<double> p = glm::cross(d, m.e2[i]);
    const double det = glm::dot(m.e1[i], p);
    if (std::abs(det) < 1e-300) continue;
    const double inv = 1 / det;
    const Vec3<double> s = org - m.p0[i];
    const double u = glm::dot(s, p) * inv;
    if (u < 0 || u > 1) continue;
    const Vec3<double> q = glm::cross(s, m.e1[i]);
    const double v = glm::dot(d, q) * inv;
    if (v < 0 || u + v > 1) continue;
    const double t = glm::dot(m.e2[i], q) * inv;
    if (!(t > 1e-9) || t >= std::min(tmax, h.t)) continue;
    h.t = t;
    h.n = glm::normalize(m.n0[i] * (1 - u - v) + m.n1[i] * u + m.n2[i] * v);
    h.geometric = glm::normalize(glm::cross(m.e1[i], m.e2[i]));
    if (glm::dot(h.geometric, h.n) < 0) h.geometric = -h.geometric;
    h.tangent =
        m.t0[i] * (1 - u - v) + m.t1[i] * u + m.t2[i] * v;  // as the rasterizer interpolates it
    any = true;
  }
  return any;
}

struct Tracer {
  const Scene& s;
  std::vector<Triangles> meshes;  // per object (empty for analytic ones)

  explicit Tracer(const Scene& scene) : s(scene) {
    for (const auto& o : s.objects)
      meshes.push_back(o.type == Object::Type::mesh ? triangles(tessellate(o)) : Triangles{});
  }
  bool intersect(const Vec3<double>& org, const Vec3<double>& d, double tmax, Hit& best,
                 int skip = -1) const {
    bool any = false;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      if (static_cast<int>(i) == skip) continue;
      Hit h;
      h.t = std::min(tmax, best.t);
      const Object& o = s.objects[i];
      const bool hit = o.type == Object::Type::sphere  ? hit_sphere(o, org, d, h.t, h)
                       : o.type == Object::Type::plane ? hit_plane(o, org, d, h.t, h)
                                                       : hit_mesh(meshes[i], org, d, h.t, h);
      if (hit && h.t < best.t) {
        best = h;
        best.object = static_cast<int>(i);
        any = true;
      }
    }
    return any;
  }
};

// The least distance from a sphere's centre to the raster's facets (their planes, so never
// more), less float rounding: the facets lie between it and the radius.
double facet_inradius(const Object& o) {
  double in = o.radius;
  const Triangles f = triangles(tessellate(o));
  for (std::size_t i = 0; i < f.p0.size(); ++i) {
    const Vec3<double> n = glm::cross(f.e1[i], f.e2[i]);
    const double len = glm::length(n);
    if (len > 0) in = std::min(in, std::abs(glm::dot(o.center - f.p0[i], n)) / len);
  }
  return in - 1e-6 * o.radius;
}

}  // namespace

std::vector<unsigned char> light_visible(const Scene& s, std::size_t light,
                                         const std::vector<Vec3<double>>& points,
                                         const std::vector<int>& objects) {
  const Tracer tracer(s);
  Vec3<double> bc;
  double br;
  s.bounds(bc, br);
  const Light& l = s.lights.at(light);
  std::vector<unsigned char> out(points.size());
  core::parallel_for(static_cast<int>(points.size()), [&](int i) {
    const Vec3<double>& p = points[static_cast<std::size_t>(i)];
    const int ob = objects[static_cast<std::size_t>(i)];
    Vec3<double> wi;
    Rgb<double> e;
    light_at(l, p, wi, e);
    const double tmax = l.type == Light::Type::point ? glm::length(l.position - p) : 1e300;
    // a sphere or a plane cannot shade its own points that face the light (convex): it is left
    // out of their shadow ray, so a point on the raster's tessellated surface, a little inside
    // the exact sphere, is not taken for occluded; a mesh can, and its ray starts off the surface
    const bool convex = ob >= 0 && static_cast<std::size_t>(ob) < s.objects.size() &&
                        s.objects[static_cast<std::size_t>(ob)].type != Object::Type::mesh;
    Hit occ;
    out[static_cast<std::size_t>(i)] =
        !tracer.intersect(p + wi * (1e-6 * br), wi, tmax, occ, convex ? ob : -1);
  });
  return out;
}

std::vector<double> first_surface_depth(const Scene& s, std::size_t light,
                                        const std::vector<Vec3<double>>& targets,
                                        std::vector<double>* cos_hit,
                                        std::vector<unsigned char>* grazing) {
  const Tracer tracer(s);
  Vec3<double> bc;
  double br;
  s.bounds(bc, br);
  const Light& l = s.lights.at(light);
  std::vector<double> out(targets.size());
  if (cos_hit) cos_hit->assign(targets.size(), 1.0);
  if (grazing) grazing->assign(targets.size(), 0);
  std::vector<double> inradius(s.objects.size(), 0.0);  // spheres only, and only for `grazing`
  if (grazing)
    for (std::size_t i = 0; i < s.objects.size(); ++i)
      if (s.objects[i].type == Object::Type::sphere) inradius[i] = facet_inradius(s.objects[i]);
  core::parallel_for(static_cast<int>(targets.size()), [&](int i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Vec3<double>& q = targets[k];
    Hit hit;
    Vec3<double> d;
    if (l.type == Light::Type::point) {
      d = glm::normalize(q - l.position);
      out[k] = tracer.intersect(l.position, d, 1e300, hit) ? hit.t : INFINITY;
    } else {
      d = glm::normalize(l.direction);
      const Vec3<double> o = q - d * (4 * br + glm::length(q - bc));
      out[k] = tracer.intersect(o, d, 1e300, hit) ? glm::dot(o + d * hit.t, d) : INFINITY;
    }
    if (cos_hit && std::isfinite(out[k])) (*cos_hit)[k] = std::abs(glm::dot(hit.geometric, d));
    if (grazing && std::isfinite(out[k]) && hit.object >= 0) {
      // the ray meets the exact sphere closer to its rim than the facets reach: the raster's
      // sphere may not be there at all, and the map then holds what lies behind it
      const Object& o = s.objects[static_cast<std::size_t>(hit.object)];
      if (o.type == Object::Type::sphere) {
        const Vec3<double> org = l.type == Light::Type::point ? l.position : q - d * (4 * br);
        const Vec3<double> oc = o.center - org;
        const double h = glm::length(oc - d * glm::dot(oc, d));
        (*grazing)[k] = h >= inradius[static_cast<std::size_t>(hit.object)];
      }
    }
  });
  return out;
}

void camera_ray(const Camera& c, double x, double y, Vec3<double>& origin, Vec3<double>& dir) {
  const Vec3<double> f = glm::normalize(c.target - c.position);
  const Vec3<double> r = glm::normalize(glm::cross(f, c.up));
  const Vec3<double> u = glm::cross(r, f);
  const double th = std::tan(c.fov_y_deg * core::kPi / 360), aspect = double(c.width) / c.height;
  const double nx = 2 * x / c.width - 1, ny = 1 - 2 * y / c.height;
  origin = c.position;
  dir = glm::normalize(f + r * (nx * th * aspect) + u * (ny * th));
}

Rgb<double> shade(const Scene& s, const ShadingTables& t, int material, const Material& m,
                  const Frame& f, const Vec3<double>& p, const Vec3<double>& wo, unsigned visible) {
  Rgb<double> radiance(0);
  const Vec3<double> wo_l = f.to_local(wo);
  for (std::size_t l = 0; l < s.lights.size(); ++l) {
    if (!(visible >> l & 1u)) continue;
    Vec3<double> wi;
    Rgb<double> e;
    light_at(s.lights[l], p, wi, e);
    const Vec3<double> wi_l = f.to_local(wi);
    if (wi_l.z <= 0) continue;
    radiance += eval_material(m, wi_l, wo_l) * wi_l.z * e;
  }
  return radiance + environment_term(s, t, material, m, f, wo);
}

RenderBuffers render_reference(const Scene& s, const ShadingTables& t) {
  const int w = s.camera.width, h = s.camera.height;
  RenderBuffers out;
  out.color = Image(w, h, 3);
  out.position = Image(w, h, 4);
  out.normal = Image(w, h, 4);
  out.tangent = Image(w, h, 4);
  out.visibility = Image(w, h, 1);
  const Tracer tracer(s);
  Vec3<double> bc;
  double br;
  s.bounds(bc, br);
  std::vector<int> material_of(s.objects.size());
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    material_of[i] =
        static_cast<int>(std::find(t.materials.begin(), t.materials.end(), s.objects[i].material) -
                         t.materials.begin());
  auto row = [&](int y) {
    for (int x = 0; x < w; ++x) {
      Vec3<double> org, d;
      camera_ray(s.camera, x + 0.5, y + 0.5, org, d);
      Hit hit;
      Rgb<double> c = s.background;
      if (!tracer.intersect(org, d, 1e300, hit)) {
        if (s.environment)
          c = sample_bilinear(s.environment->radiance, latlong_uv(d)) * s.environment->scale;
        for (int k = 0; k < 3; ++k) out.color.at(x, y)[k] = static_cast<float>(c[k]);
        continue;
      }
      const Vec3<double> p = org + d * hit.t;
      const Frame f = make_frame(hit.n, hit.tangent);
      unsigned visible = 0;
      for (std::size_t l = 0; l < s.lights.size(); ++l) {
        const Light& light = s.lights[l];
        bool lit = true;
        if (light.shadows) {
          Vec3<double> wi;
          Rgb<double> e;
          light_at(light, p, wi, e);
          const double tmax =
              light.type == Light::Type::point ? glm::length(light.position - p) : 1e300;
          const Vec3<double> o2 =
              p + hit.geometric * (1e-7 * br) * (glm::dot(wi, hit.geometric) >= 0 ? 1.0 : -1.0);
          Hit occ;
          lit = !tracer.intersect(o2, wi, tmax, occ);
        }
        if (lit) visible |= 1u << l;
      }
      const int mi = material_of[static_cast<std::size_t>(hit.object)];
      c = shade(s, t, mi, s.materials.at(s.objects[static_cast<std::size_t>(hit.object)].material),
                f, p, -d, visible);
      float* px = out.color.at(x, y);
      for (int k = 0; k < 3; ++k) px[k] = static_cast<float>(c[k]);
      float* pp = out.position.at(x, y);
      float* pn = out.normal.at(x, y);
      float* pt = out.tangent.at(x, y);
      for (int k = 0; k < 3; ++k) {
        pp[k] = static_cast<float>(p[k]);
        pn[k] = static_cast<float>(f.n[k]);
        pt[k] = static_cast<float>(f.t[k]);
      }
      pp[3] = static_cast<float>(hit.object + 1);
      pn[3] = static_cast<float>(mi);
      out.visibility.at(x, y)[0] = static_cast<float>(visible);
    }
  };
  core::parallel_for(h, row);
  return out;
}

}  // namespace brdfkit::render
