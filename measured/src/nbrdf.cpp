#include "brdfkit/measured/nbrdf.hpp"

#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <span>
#include <vector>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/format.hpp"
#include "brdfkit/core/io.hpp"
#include "brdfkit/core/json_reader.hpp"

namespace brdfkit::measured {

std::array<double, 6> nbrdf_input(const Vec3<double>& wi, const Vec3<double>& wo) {
  const Vec3<double> h = glm::normalize(wi + wo);
  // sin, cos of theta_h and phi_h from the components (no trigonometric calls)
  const double st = std::sqrt(h.x * h.x + h.y * h.y), ct = h.z;
  const double cp = st > 0 ? h.x / st : 1.0, sp = st > 0 ? h.y / st : 0.0;
  // d = wi rotated by -phi_h about z, then by -theta_h about y
  const Vec3<double> t(cp * wi.x + sp * wi.y, -sp * wi.x + cp * wi.y, wi.z);
  const Vec3<double> d(ct * t.x - st * t.z, t.y, st * t.x + ct * t.z);
  return {st, 0.0, ct, d.x, d.y, d.z};
}

Rgb<double> NeuralBrdf::eval(const Vec3<double>& wi, const Vec3<double>& wo) const {
  if (!(wi.z > 0 && wo.z > 0)) return Rgb<double>(0);
  const Rgb<double> f = nbrdf_forward(w_, nbrdf_input(wi, wo));
  // finite weights give a finite y; exp(y) - 1 overflows above y = 709.78 (weights scaled by
  // 1e30 do that). A NaN or infinity is an error, never a missing sample.
  if (!(std::isfinite(f.x) && std::isfinite(f.y) && std::isfinite(f.z))) [[unlikely]] {
    auto v = [](const Vec3<double>& d) {
      return "(" + core::format_number(d.x, 6) + ", " + core::format_number(d.y, 6) + ", " +
             core::format_number(d.z, 6) + ")";
    };
    throw core::InputError(source_.empty() ? name_ : source_, "wi " + v(wi) + ", wo " + v(wo),
                           "the network's output is not finite (exp(y) - 1 overflows a double)");
  }
  return f;
}

bool is_nbrdf_file(const std::filesystem::path& path) {
  return path.extension() == ".h5";
}

namespace {

// HDF5 handles, closed on scope exit
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

std::string shape_text(const std::vector<hsize_t>& dims) {
  std::string s = "[";
  for (std::size_t i = 0; i < dims.size(); ++i)
    s += (i ? ", " : "") + std::to_string(static_cast<unsigned long long>(dims[i]));
  return s + "]";
}

/// Reads dataset `name` (float, exactly `shape`) into out.
void read_dataset(hid_t file, const std::string& path, const std::string& name,
                  const std::vector<hsize_t>& shape, std::span<float> out) {
  const std::string where = "dataset \"" + name + "\"";
  if (H5Lexists(file, name.substr(0, name.find('/')).c_str(), H5P_DEFAULT) <= 0 ||
      H5Lexists(file, name.substr(0, name.rfind('/')).c_str(), H5P_DEFAULT) <= 0 ||
      H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
    throw core::InputError(path, where, "missing: not the 6-21-21-3 Neural-BRDF network");
  const Handle ds{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) throw core::InputError(path, where, "cannot be opened as a dataset");
  const Handle type{H5Dget_type(ds.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_FLOAT)
    throw core::InputError(path, where, "expected floating-point weights");
  const Handle space{H5Dget_space(ds.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> dims(rank > 0 ? static_cast<std::size_t>(rank) : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  if (dims != shape)
    throw core::InputError(path, where,
                           "expected shape " + shape_text(shape) + ", found " + shape_text(dims));
  if (H5Dread(ds.id, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw core::InputError(path, where, "cannot be read (damaged file?)");
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]))
      throw core::InputError(
          path, where, "weight " + std::to_string(i) + " is not finite: " + std::to_string(out[i]));
}

bool is_used_layer(const std::string& name) {
  return name == "dense_1" || name == "dense_2" || name == "dense_3";
}

/// A layer the reader does not use is refused, not ignored: Keras loads a file into the
/// 6-21-21-3 model only when the file has exactly its layers (a fourth Dense layer would make it
/// a different function). Every root group other than dense_1..3 must be empty (the Lambda
/// layer's, which has no weights), and so must every other name in the root's "layer_names".
void check_no_other_layer(hid_t file, const std::string& path) {
  auto weightless = [&](const std::string& name) {
    if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) return true;
    const Handle g{H5Gopen2(file, name.c_str(), H5P_DEFAULT), H5Gclose};  // fails: not a group
    H5G_info_t gi{};
    return g.id >= 0 && H5Gget_info(g.id, &gi) >= 0 && gi.nlinks == 0;
  };
  auto refuse = [&](const std::string& where, const std::string& name) {
    throw core::InputError(path, where,
                           "layer \"" + core::excerpt(name) +
                               "\" is not one of the 6-21-21-3 network's (dense_1, dense_2, "
                               "dense_3 and a Lambda layer without weights): Keras would not load "
                               "this file into that model");
  };
  H5G_info_t root{};
  if (H5Gget_info(file, &root) < 0) throw core::InputError(path, "", "cannot list its groups");
  for (hsize_t i = 0; i < root.nlinks && i < 4096; ++i) {
    char name[256] = {};
    const ssize_t length = H5Lget_name_by_idx(file, ".", H5_INDEX_NAME, H5_ITER_INC, i, name,
                                              sizeof name, H5P_DEFAULT);
    if (length < 0) throw core::InputError(path, "", "cannot list its groups");
    if (static_cast<std::size_t>(length) >= sizeof name) refuse("group " + std::to_string(i), name);
    if (!is_used_layer(name) && !weightless(name))
      refuse("group \"" + core::excerpt(name) + "\"", name);
  }
  if (root.nlinks > 4096) throw core::InputError(path, "", "more than 4096 root groups");
  if (H5Aexists(file, "layer_names") <= 0) return;
  const std::string where = "attribute \"layer_names\"";
  const Handle a{H5Aopen(file, "layer_names", H5P_DEFAULT), H5Aclose};
  const Handle type{H5Aget_type(a.id), H5Tclose};
  const Handle space{H5Aget_space(a.id), H5Sclose};
  const hssize_t n = H5Sget_simple_extent_npoints(space.id);
  if (a.id < 0 || H5Tget_class(type.id) != H5T_STRING || n < 0 || n > 64)
    throw core::InputError(path, where, "expected at most 64 layer names");
  std::vector<std::string> names;
  if (H5Tis_variable_str(type.id) > 0) {
    std::vector<char*> v(static_cast<std::size_t>(n), nullptr);
    const Handle mem{H5Tcopy(H5T_C_S1), H5Tclose};
    H5Tset_size(mem.id, H5T_VARIABLE);
    if (H5Aread(a.id, mem.id, v.data()) < 0) throw core::InputError(path, where, "cannot be read");
    for (char* c : v) {
      names.emplace_back(c ? c : "");
      H5free_memory(c);
    }
  } else {
    const std::size_t size = H5Tget_size(type.id);
    if (size == 0 || size > 256)
      throw core::InputError(path, where, "expected names of 1-256 bytes");
    std::vector<char> buf(size * static_cast<std::size_t>(n));
    if (H5Aread(a.id, type.id, buf.data()) < 0)
      throw core::InputError(path, where, "cannot be read");
    for (hssize_t i = 0; i < n; ++i) {
      const char* c = buf.data() + static_cast<std::size_t>(i) * size;
      names.emplace_back(c, strnlen(c, size));
    }
  }
  for (const std::string& name : names)
    if (!is_used_layer(name) && !weightless(name)) refuse(where, name);
}

/// The six datasets, read in this process.
NbrdfWeights read_weights(const std::string& file) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported here, not on stderr
  if (H5Fis_hdf5(file.c_str()) <= 0)
    throw core::InputError(file, "byte 1", "not an HDF5 file (no HDF5 signature)");
  const Handle f{H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (f.id < 0) throw core::InputError(file, "", "cannot be opened as HDF5 (damaged file?)");
  NbrdfWeights w;
  read_dataset(f.id, file, "dense_1/dense_1/kernel:0", {6, 21}, w.w1);
  read_dataset(f.id, file, "dense_1/dense_1/bias:0", {21}, w.b1);
  read_dataset(f.id, file, "dense_2/dense_2/kernel:0", {21, 21}, w.w2);
  read_dataset(f.id, file, "dense_2/dense_2/bias:0", {21}, w.b2);
  read_dataset(f.id, file, "dense_3/dense_3/kernel:0", {21, 3}, w.w3);
  read_dataset(f.id, file, "dense_3/dense_3/bias:0", {3}, w.b3);
  check_no_other_layer(f.id, file);
  return w;
}

/// What the reading process sends back: the weights, or the InputError it threw.
struct Reply {
  int status = 0;  // 0: the weights, 1: an InputError
  char where[256] = {};
  char detail[768] = {};
  NbrdfWeights w;
};

void copy_text(char* to, std::size_t size, const std::string& from) {
  const std::size_t n = std::min(size - 1, from.size());
  std::memcpy(to, from.data(), n);
  to[n] = 0;
}

/// read_weights in a child process (fork), so that libhdf5's own faults on a damaged file (the
/// fuzz.nbrdf target found a segmentation fault in H5Dread within 30 s) end the child, not the
/// caller: any end of the child other than its reply is reported as an InputError. The parent
/// never calls libhdf5.
NbrdfWeights read_weights_isolated(const std::string& file) {
  int fd[2];
  if (::pipe(fd) != 0)
    throw std::runtime_error("read_nbrdf: pipe: " + std::string(std::strerror(errno)));
  std::fflush(nullptr);  // nothing buffered is written twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd[0]), ::close(fd[1]);
    throw std::runtime_error("read_nbrdf: fork: " + std::string(std::strerror(errno)));
  }
  if (pid == 0) {
    // the child: a fault ends it by its signal (no handler of the parent's runs), a loop in
    // libhdf5 after 10 s (a network is read in milliseconds; the fuzz targets allow an input
    // 60 s); _exit, so that no exit handler of the parent's runs either
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(sig, SIG_DFL);
    ::alarm(10);
    ::close(fd[0]);
    Reply r;
    try {
      r.w = read_weights(file);
    } catch (const core::InputError& e) {
      r.status = 1;
      copy_text(r.where, sizeof r.where, e.where());
      // the message without its "file: where: " prefix
      const std::string what = e.what();
      const std::size_t skip = file.size() + 2 + (e.where().empty() ? 0 : e.where().size() + 2);
      copy_text(r.detail, sizeof r.detail, what.size() > skip ? what.substr(skip) : what);
    } catch (...) {
      ::_exit(3);
    }
    const char* p = reinterpret_cast<const char*>(&r);
    for (std::size_t left = sizeof r; left > 0;) {
      const ssize_t n = ::write(fd[1], p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ::_exit(4);
      p += n, left -= static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }
  ::close(fd[1]);
  Reply r;
  std::size_t got = 0;
  char* p = reinterpret_cast<char*>(&r);
  while (got < sizeof r) {
    const ssize_t n = ::read(fd[0], p + got, sizeof r - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd[0]);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  if (got != sizeof r || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
    throw core::InputError(
        file, "",
        "libhdf5 failed on it (" +
            (WIFSIGNALED(st) ? "killed by signal " + std::to_string(WTERMSIG(st))
                             : "exit status " + std::to_string(WEXITSTATUS(st))) +
            "): a damaged HDF5 file");
  r.where[sizeof r.where - 1] = r.detail[sizeof r.detail - 1] = 0;
  if (r.status != 0) throw core::InputError(file, r.where, r.detail);
  return r.w;
}

}  // namespace

/// The sidecar architecture, if present: Dense 21 relu, Dense 21 relu, Dense 3 linear, Lambda.
/// Read as every brdfkit JSON file is (core::load_json: at most 16 MB and 64 levels deep, byte
/// offsets in its errors); every key it checks is named with what was expected and found.
void check_nbrdf_sidecar(const std::filesystem::path& json_path) {
  const std::string file = json_path.string();
  const core::json j = core::load_json(json_path);
  auto fail = [&](const std::string& key, const std::string& what) {
    throw core::InputError(file, key.empty() ? "" : "key \"" + key + "\"", what);
  };
  // the member `key` of the object `o` (at `path`), which must be there
  auto member = [&](const core::json& o, const std::string& path,
                    const std::string& key) -> const core::json& {
    const std::string at = path.empty() ? key : path + "." + key;
    if (!o.is_object())
      fail(path, "expected a JSON object with \"" + key + "\", found " + core::type_name(o));
    const auto it = o.find(key);
    if (it == o.end()) fail(at, "missing (a Keras model's architecture has it)");
    return *it;
  };
  auto expect_string = [&](const core::json& v, const std::string& path, const std::string& want) {
    if (!v.is_string() || v.get<std::string>() != want)
      fail(path, "expected \"" + want + "\", found " + core::type_name(v));
  };
  if (!j.is_object())
    fail("", "expected a Keras model (a JSON object), found " + core::type_name(j));
  const core::json& layers = member(member(j, "", "config"), "config", "layers");
  if (!layers.is_array() || layers.size() != 4)
    fail("config.layers", "expected the 4 layers of the 6-21-21-3 Neural-BRDF network, found " +
                              core::type_name(layers));
  const int units[3] = {21, 21, 3};
  const char* activation[3] = {"relu", "relu", "linear"};
  for (int l = 0; l < 3; ++l) {
    const std::string at = "config.layers[" + std::to_string(l) + "]";
    const core::json& layer = layers[static_cast<std::size_t>(l)];
    expect_string(member(layer, at, "class_name"), at + ".class_name", "Dense");
    const core::json& c = member(layer, at, "config");
    const core::json& u = member(c, at + ".config", "units");
    if (!u.is_number_integer() || u.get<long long>() != units[l])
      fail(at + ".config.units",
           "expected the integer " + std::to_string(units[l]) + ", found " + core::type_name(u));
    expect_string(member(c, at + ".config", "activation"), at + ".config.activation",
                  activation[l]);
    const core::json& b = member(c, at + ".config", "use_bias");
    if (!b.is_boolean() || !b.get<bool>())
      fail(at + ".config.use_bias", "expected true, found " + core::type_name(b));
  }
  expect_string(member(layers[3], "config.layers[3]", "class_name"), "config.layers[3].class_name",
                "Lambda");
}

NeuralBrdf read_nbrdf(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw core::InputError(file, "", "no such file");
  core::note_input(path);
  const NbrdfWeights w = read_weights_isolated(file);
  const std::filesystem::path sidecar = std::filesystem::path(path).replace_extension(".json");
  if (std::filesystem::exists(sidecar, ec)) check_nbrdf_sidecar(sidecar);
  return NeuralBrdf(w, path.stem().string(), file);
}

}  // namespace brdfkit::measured
