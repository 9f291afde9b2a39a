// Neural-BRDF networks (Sztrajman et al. 2021, "Neural BRDF Representation and Importance
// Sampling", CGF 40(6); the encodings of MERL materials in the public asztr/Neural-BRDF
// repository, MIT licence): a Keras 2.2.4 Sequential model whose weights are an HDF5 file
// (<name>.h5, Keras save_weights) and whose architecture is <name>.json.
//
// The convention, read from that repository's training script (binary_to_nbrdf.py, coords.py)
// and its Mitsuba plugin (nbrdf_npy.cpp, nn.h):
//   * input: the Rusinkiewicz half and difference vectors with phi_h dropped,
//     x = (sin theta_h, 0, cos theta_h, d.x, d.y, d.z): h = normalize(wi + wo), and d = wi
//     rotated by -phi_h about n, then by -theta_h about the bitangent (y). wi is the light
//     direction: the plugin passes its wo (toward the light) as the first argument and weights
//     the result by that direction's cosine, and the training loss multiplies by wi.z.
//     phi_d spans [0, 2 pi): the network is not made reciprocal by construction.
//   * layers: Dense(21, ReLU), Dense(21, ReLU), Dense(3, linear), then exp(y) - 1, which the
//     plugin clamps at 0; Keras Dense is y = x W + b with W of shape [inputs, units].
//   * output: f per RGB channel in 1/sr, the cosine excluded (what MERL tabulates).
// brdfkit evaluates the float32 weights in double, and returns 0 when either direction is at or
// below the horizon (as the plugin does).
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include "brdfkit/brdf/brdf.hpp"

namespace brdfkit::measured {

/// The weights of the 6-21-21-3 network, row-major as Keras stores them ([inputs][units]).
struct NbrdfWeights {
  std::array<float, 6 * 21> w1;
  std::array<float, 21> b1;
  std::array<float, 21 * 21> w2;
  std::array<float, 21> b2;
  std::array<float, 21 * 3> w3;
  std::array<float, 3> b3;
};

/// The network's input for the pair (wi toward the light, wo toward the viewer).
std::array<double, 6> nbrdf_input(const Vec3<double>& wi, const Vec3<double>& wo);

/// The network's output for an input: max(exp(y) - 1, 0) per channel.
Rgb<double> nbrdf_forward(const NbrdfWeights& w, const std::array<double, 6>& x);

class NeuralBrdf : public Brdf {
 public:
  /// source: the file the weights came from, which an error names.
  NeuralBrdf(NbrdfWeights w, std::string name, std::string source = {})
      : w_(w), name_(std::move(name)), source_(std::move(source)) {}
  std::string name() const override { return name_; }
  /// Throws core::InputError naming the network and the directions where its output is not
  /// finite (exp(y) - 1 overflows).
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override;
  BrdfSample sample_direction(const Vec3<double>& wo, const Vec2<double>& u) const override {
    return cosine_sample_direction(wo, u);  // the default sample(), without its evaluation
  }
  /// The network was trained on isotropic MERL data, but nothing in it enforces isotropy (its
  /// input drops phi_h, so it is isotropic by construction: the check still runs).
  bool claims_isotropy() const override { return true; }
  const NbrdfWeights& weights() const { return w_; }

 private:
  NbrdfWeights w_;
  std::string name_;
  std::string source_;
};

/// Reads <path> (.h5, Keras weights); when <path> with .json next to it exists, its layer list
/// must be the architecture above. Throws core::InputError naming the file and the dataset,
/// attribute or JSON key at fault: not HDF5, a missing layer, a kernel or bias of the wrong
/// shape or type, a non-finite weight.
/// libhdf5 is called in a child process (fork; glibc's malloc is safe after fork, and the child
/// calls nothing but libhdf5): a fault of libhdf5's on a damaged file, or a child still running
/// after 10 s, is an InputError too ("libhdf5 failed on it"), not the caller's crash.
NeuralBrdf read_nbrdf(const std::filesystem::path& path);

/// Checks a Keras architecture sidecar (<name>.json) as read_nbrdf does: read as every brdfkit
/// JSON file is (at most 16 MB, 64 levels deep), its four layers the 6-21-21-3 network's. Throws
/// core::InputError naming the file and the key.
void check_nbrdf_sidecar(const std::filesystem::path& json_path);

/// Whether the file is a Neural-BRDF network (by its .h5 extension).
bool is_nbrdf_file(const std::filesystem::path& path);

}  // namespace brdfkit::measured
