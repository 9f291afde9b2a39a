// The fit's options and templates (fit.hpp, options.hpp): threads, Ceres' solver options, the
// spellings of the loss and the robust loss, and the built-in model templates.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/residual.hpp"

namespace brdfkit::fit {

int resolved_threads(const FitOptions& o) {
  return o.threads > 0 ? o.threads
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ceres::Solver::Options solver_options(int threads, int max_iterations, double tolerance) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.num_threads = threads;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = tolerance;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = tolerance;
  so.logging_type = ceres::SILENT;
  if (std::getenv("BRDFKIT_CERES_TRACE")) {
    so.logging_type = ceres::PER_MINIMIZER_ITERATION;
    so.minimizer_progress_to_stdout = true;
  }
  // With bounds, Ceres' trust-region minimizer runs a projected Armijo line search on every
  // step (a cost and a full gradient, i.e. Jacobian, evaluation per trial; its own comment calls
  // it "not terribly effective", ceres-solver issue 187). The steps are still projected onto the
  // bounds without it; on a MERL polish it made 45 of 81 Jacobian evaluations.
  so.max_num_line_search_step_size_iterations = 0;
  return so;
}

std::string to_string(Loss l) {
  return l == Loss::ngan_l2 ? "ngan-l2" : l == Loss::log ? "log" : "cube-root";
}

Loss loss_from_string(const std::string& s) {
  if (s == "ngan-l2") return Loss::ngan_l2;
  if (s == "log") return Loss::log;
  if (s == "cube-root") return Loss::cube_root;
  throw std::invalid_argument("unknown loss \"" + s + "\" (ngan-l2 | log | cube-root)");
}

Robust robust_from_string(const std::string& s) {
  Robust r;
  if (s == "none") return r;
  const auto colon = s.find(':');
  const std::string kind = s.substr(0, colon);
  if (kind == "huber")
    r.kind = Robust::Kind::huber;
  else if (kind == "cauchy")
    r.kind = Robust::Kind::cauchy;
  else if (kind == "soft_l1")
    r.kind = Robust::Kind::soft_l1;
  else
    throw std::invalid_argument("unknown robust loss \"" + s +
                                "\" (none | huber:a | cauchy:a | soft_l1:a)");
  if (colon != std::string::npos) {
    // the whole scale must be a number: "huber:0.5junk" is a typo, not 0.5
    const std::string scale = s.substr(colon + 1);
    std::size_t used = 0;
    try {
      r.scale = std::stod(scale, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != scale.size()) r.scale = -1;
  }
  if (!(r.scale > 0 && std::isfinite(r.scale)))
    throw std::invalid_argument("robust loss \"" + s + "\": the scale must be a finite number > 0");
  return r;
}

std::string to_string(const Robust& r) {
  switch (r.kind) {
    case Robust::Kind::huber:
      return "huber:" + std::to_string(r.scale);
    case Robust::Kind::cauchy:
      return "cauchy:" + std::to_string(r.scale);
    case Robust::Kind::soft_l1:
      return "soft_l1:" + std::to_string(r.scale);
    default:
      return "none";
  }
}

Material default_template(const std::string& name) {
  Material m;
  if (name == "lambert") {
    m.name = "lambert_fit";
    m.params.model = Model::lambert;
    m.params.kd = Rgb<double>(0.5);
    m.params.ks = Rgb<double>(0);
    return m;
  }
  const bool ggx = name == "ggx";
  if (name == "cook-torrance" || name == "cook_torrance" || ggx) {
    m.name = ggx ? "ggx_fit" : "cook_torrance_fit";
    m.params.model = Model::cook_torrance;
    // the templates' terms by their JSON spellings, as a material file names them (and the
    // template names take the distribution's)
    m.params.distribution = term_from_json<Distribution>(ggx ? "ggx" : "beckmann").value();
    m.params.masking = term_from_json<Masking>("smith_correlated").value();
    m.params.fresnel = term_from_json<FresnelType>("dielectric").value();
    m.params.eta = Rgb<double>(1.5);
    m.params.kd = Rgb<double>(0.5);
    m.params.ks = Rgb<double>(0.5);
    m.params.alpha_x = m.params.alpha_y = 0.2;
    return m;
  }
  throw std::invalid_argument("unknown model template \"" + name +
                              "\" (lambert | cook-torrance | ggx | a material JSON file)");
}

}  // namespace brdfkit::fit
