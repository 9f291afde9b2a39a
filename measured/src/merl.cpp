#include "brdfkit/measured/merl.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/huge_pages.hpp"
#include "brdfkit/core/io.hpp"
#include "brdfkit/core/parallel.hpp"

namespace brdfkit::measured {
namespace {

constexpr double kHalfPi = 0.5 * core::kPi;

Vec3<double> rotate_z(const Vec3<double>& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x - s * v.y, s * v.x + c * v.y, v.z};
}
Vec3<double> rotate_y(const Vec3<double>& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}

double fold_phi_d(double phi_d) {
  // reciprocity: f(phi_d) = f(phi_d + pi); MERL stores [0, pi)
  if (phi_d < 0) phi_d += core::kPi;
  if (phi_d >= core::kPi) phi_d -= core::kPi;
  return phi_d;
}

}  // namespace

std::string to_string(Quantity q) {
  return q == Quantity::brdf ? "brdf" : "brdf_cos";
}

HalfDiff half_diff(const Vec3<double>& wi, const Vec3<double>& wo) {
  Vec3<double> h = wi + wo;
  h /= std::sqrt(h.x * h.x + h.y * h.y + h.z * h.z);
  HalfDiff r;
  r.theta_h = std::atan2(std::sqrt(h.x * h.x + h.y * h.y), h.z);
  r.phi_h = std::atan2(h.y, h.x);
  const Vec3<double> d = rotate_y(rotate_z(wi, -r.phi_h), -r.theta_h);
  r.theta_d = std::atan2(std::sqrt(d.x * d.x + d.y * d.y), d.z);
  r.phi_d = std::atan2(d.y, d.x);
  return r;
}

void from_half_diff(double theta_h, double theta_d, double phi_d, Vec3<double>& wi,
                    Vec3<double>& wo) {
  const Vec3<double> d(std::sin(theta_d) * std::cos(phi_d), std::sin(theta_d) * std::sin(phi_d),
                       std::cos(theta_d));
  wi = rotate_y(d, theta_h);
  const Vec3<double> h(std::sin(theta_h), 0, std::cos(theta_h));
  wo = reflect_about(wi, h);
}

Merl::Merl() : data_(3 * kMerlSize, -1.0) {}
Merl::Merl(Unfilled) : data_(3 * kMerlSize) {}

namespace {
// Reads up to n bytes at offset (pread until n or the end of the file); the bytes read.
std::size_t read_at(int fd, void* out, std::size_t n, std::size_t offset) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r =
        ::pread(fd, static_cast<char*>(out) + got, n - got, static_cast<off_t>(offset + got));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += static_cast<std::size_t>(r);
  }
  return got;
}
// The same for a file without offsets (a pipe): read() until n or the end.
std::size_t read_next(int fd, void* out, std::size_t n) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::read(fd, static_cast<char*>(out) + got, n - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += static_cast<std::size_t>(r);
  }
  return got;
}
}  // namespace

namespace {

/// The three int32 dimensions at the file's start, each the MERL grid's.
void check_merl_header(int fd, bool regular, const std::string& name) {
  std::int32_t dims[3];
  const std::size_t head =
      regular ? read_at(fd, dims, sizeof dims, 0) : read_next(fd, dims, sizeof dims);
  if (head != sizeof dims)
    throw core::InputError(name, "byte " + std::to_string(head + 1),
                           "truncated header: a MERL file starts with three int32 dimensions");
  const int expected[3] = {kMerlThetaH, kMerlThetaD, kMerlPhiD};
  const char* what[3] = {"theta_h", "theta_d", "phi_d"};
  for (int i = 0; i < 3; ++i)
    if (dims[i] != expected[i])
      throw core::InputError(name, "byte " + std::to_string(4 * i + 1),
                             std::string("dimension ") + what[i] + ": expected " +
                                 std::to_string(expected[i]) + ", found " +
                                 std::to_string(dims[i]));
}

/// The values after the header into data (bytes of them): a regular file of the right size
/// (`in_place`) in `parts` parts read in parallel, any other in sequence; refused where the file
/// is shorter or longer.
void read_merl_values(int fd, bool in_place, bool regular, double* data, std::size_t bytes,
                      int parts, const std::string& name) {
  std::size_t got = 0;
  bool extra = false;
  char c;
  if (in_place) {
    std::size_t part_got[2] = {0, 0}, part_want[2] = {0, 0};
    core::parallel_ranges(
        bytes, parts,
        [&](std::size_t b, std::size_t e, int k) {
          part_want[k] = e - b;
          part_got[k] = read_at(fd, reinterpret_cast<char*>(data) + b, e - b, 12 + b);
        },
        1 << 20);
    // a file that changed under us: as short as its first short part
    got = part_got[0] == part_want[0] ? part_want[0] + part_got[1] : part_got[0];
    extra = got == bytes && read_at(fd, &c, 1, 12 + bytes) == 1;
  } else {
    got = regular ? read_at(fd, data, bytes, 12) : read_next(fd, data, bytes);
    extra = got == bytes && (regular ? read_at(fd, &c, 1, 12 + bytes) : read_next(fd, &c, 1)) == 1;
  }
  if (got != bytes) {
    const std::size_t sample = got / sizeof(double);
    throw core::InputError(name, "byte " + std::to_string(12 + got + 1),
                           "truncated: expected " + std::to_string(kMerlFileBytes) +
                               " bytes, the data ends in channel " +
                               std::to_string(sample / kMerlSize) + " at sample " +
                               std::to_string(sample % kMerlSize));
  }
  if (extra)
    throw core::InputError(
        name, "byte " + std::to_string(kMerlFileBytes + 1),
        "trailing bytes after the " + std::to_string(kMerlFileBytes) + " of a MERL file");
}

/// The first non-finite value, if any, refused with its byte and bin (each part finds its
/// first; the lowest part's counts).
void check_merl_finite(const double* data, std::size_t n, int parts, const std::string& name) {
  std::size_t first[2] = {n, n};
  core::parallel_ranges(
      n, parts,
      [&](std::size_t b, std::size_t e, int k) {
        for (std::size_t i = b; i < e; ++i)
          if (!std::isfinite(data[i])) {
            first[k] = i;
            return;
          }
      },
      1 << 18);
  const std::size_t i = std::min(first[0], first[1]);
  if (i < n)
    throw core::InputError(
        name, "byte " + std::to_string(12 + 8 * i + 1),
        "non-finite value (channel " + std::to_string(i / kMerlSize) + ", theta_h " +
            std::to_string(i % kMerlSize / (kMerlThetaD * kMerlPhiD)) + ", theta_d " +
            std::to_string(i % (kMerlThetaD * kMerlPhiD) / kMerlPhiD) + ", phi_d " +
            std::to_string(i % kMerlPhiD) + ")");
}

}  // namespace

Merl Merl::read(const std::filesystem::path& file) {
  const std::string name = file.string();
  const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw core::InputError(name, "", "cannot open the file");
  core::note_input(file, fd);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  // a regular file of exactly the right size is read on two cores, each half into place; any
  // other (a pipe, a wrong size) in sequence, which finds where it ends
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  check_merl_header(fd, regular, name);
  Merl m{Unfilled{}};
  double* data = m.data_.data();
  const std::size_t bytes = m.data_.size() * sizeof(double);
  const int parts = std::thread::hardware_concurrency() < 2 ? 1 : 2;
  core::advise_huge_pages(data, bytes);
  core::populate_in_parallel(data, bytes, parts);  // the kernel zeroes the pages on both cores
  read_merl_values(fd, regular && static_cast<std::size_t>(st.st_size) == kMerlFileBytes, regular,
                   data, bytes, parts, name);
  check_merl_finite(data, m.data_.size(), parts, name);
  return m;
}

void Merl::write(const std::filesystem::path& file) const {
  std::string bytes(kMerlFileBytes, '\0');
  const std::int32_t dims[3] = {kMerlThetaH, kMerlThetaD, kMerlPhiD};
  std::memcpy(bytes.data(), dims, sizeof dims);
  std::memcpy(bytes.data() + 12, data_.data(), data_.size() * sizeof(double));
  core::write_file_atomically(file, bytes);
}

HalfDiff Merl::bin_centre(int i, int j, int k) {
  const double u = (i + 0.5) / kMerlThetaH;
  return {u * u * kHalfPi, 0.0, (j + 0.5) / kMerlThetaD * kHalfPi,
          (k + 0.5) / kMerlPhiD * core::kPi};
}

bool Merl::at(std::size_t index, Rgb<double>& f) const {
  Rgb<double> v;  // f is left as it was where the bin is missing, not half-written
  for (int c = 0; c < 3; ++c) {
    v[c] = data_[c * kMerlSize + index];
    if (v[c] < 0) return false;
  }
  for (int c = 0; c < 3; ++c) f[c] = v[c] * kMerlScale[c];
  return true;
}

void Merl::set(std::size_t index, const Rgb<double>& f) {
  for (int c = 0; c < 3; ++c) data_[c * kMerlSize + index] = f[c] / kMerlScale[c];
}

void Merl::set_missing(std::size_t index) {
  for (int c = 0; c < 3; ++c) data_[c * kMerlSize + index] = -1;
}

bool Merl::lookup_nearest(const Vec3<double>& wi, const Vec3<double>& wo, Rgb<double>& f) const {
  if (wi.z <= 0 || wo.z <= 0) return false;
  const HalfDiff hd = half_diff(wi, wo);
  const int i = std::clamp(static_cast<int>(std::sqrt(hd.theta_h / kHalfPi) * kMerlThetaH), 0,
                           kMerlThetaH - 1);
  const int j =
      std::clamp(static_cast<int>(hd.theta_d / kHalfPi * kMerlThetaD), 0, kMerlThetaD - 1);
  const int k =
      std::clamp(static_cast<int>(fold_phi_d(hd.phi_d) / core::kPi * kMerlPhiD), 0, kMerlPhiD - 1);
  return at(index(i, j, k), f);
}

bool Merl::lookup_interpolated(const Vec3<double>& wi, const Vec3<double>& wo,
                               Rgb<double>& f) const {
  if (wi.z <= 0 || wo.z <= 0) return false;
  const HalfDiff hd = half_diff(wi, wo);
  // continuous index of the bin centres
  const double ui = std::sqrt(hd.theta_h / kHalfPi) * kMerlThetaH - 0.5;
  const double uj = hd.theta_d / kHalfPi * kMerlThetaD - 0.5;
  const double uk = fold_phi_d(hd.phi_d) / core::kPi * kMerlPhiD - 0.5;
  const int i0 = static_cast<int>(std::floor(ui)), j0 = static_cast<int>(std::floor(uj)),
            k0 = static_cast<int>(std::floor(uk));
  const double ti = ui - i0, tj = uj - j0, tk = uk - k0;
  Rgb<double> sum(0);
  double wsum = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const int i = std::clamp(i0 + a, 0, kMerlThetaH - 1),
                  j = std::clamp(j0 + b, 0, kMerlThetaD - 1);
        const int k = ((k0 + c) % kMerlPhiD + kMerlPhiD) % kMerlPhiD;
        const double w = (a ? ti : 1 - ti) * (b ? tj : 1 - tj) * (c ? tk : 1 - tk);
        Rgb<double> v;
        if (w > 0 && at(index(i, j, k), v)) {
          sum += v * w;
          wsum += w;
        }
      }
  if (!(wsum > 0)) return false;
  f = sum / wsum;
  return true;
}

Table Merl::to_table(const std::string& source) const {
  return make_table(source, nullptr);
}

Table Merl::to_table(const std::string& source, double cutoff_deg) const {
  if (!(cutoff_deg >= 0 && cutoff_deg <= 90))
    throw std::invalid_argument("Merl::to_table: the cut-off must be in [0, 90] deg, not " +
                                std::to_string(cutoff_deg));
  const double c = std::cos(cutoff_deg * core::kPi / 180);
  return make_table(source, &c);
}

Table Merl::make_table(const std::string& source, const double* cos_cutoff) const {
  Table t;
  t.source = source;
  t.format = "merl";
  t.quantity = Quantity::brdf;
  t.colour = "linear RGB (MERL's channel scales)";
  const int parts = std::thread::hardware_concurrency() < 2 ? 1 : 2;
  const double dtd = kHalfPi / kMerlThetaD, dpd = core::kPi / kMerlPhiD;
  // the sines and cosines of the bin centres' angles, once per angle (each of the 1.46M bins
  // took eight): the same values from_half_diff(bin_centre()) computes, in the same arithmetic
  double sth[kMerlThetaH], cth[kMerlThetaH], std_[kMerlThetaD], ctd[kMerlThetaD], spd[kMerlPhiD],
      cpd[kMerlPhiD];
  for (int i = 0; i < kMerlThetaH; ++i) {
    const double a = bin_centre(i, 0, 0).theta_h;
    sth[i] = std::sin(a), cth[i] = std::cos(a);
  }
  for (int j = 0; j < kMerlThetaD; ++j) {
    const double a = bin_centre(0, j, 0).theta_d;
    std_[j] = std::sin(a), ctd[j] = std::cos(a);
  }
  for (int k = 0; k < kMerlPhiD; ++k) {
    const double a = bin_centre(0, 0, k).phi_d;
    spd[k] = std::sin(a), cpd[k] = std::cos(a);
  }
  // bin (i, j, k) as a sample; with a cut-off, whether a fit keeps it (fitted_sample)
  auto bin = [&](int i, int j, int k, Sample& s) {
    const double a = static_cast<double>(i) / kMerlThetaH,
                 b = static_cast<double>(i + 1) / kMerlThetaH;
    const double dth = (b * b - a * a) * kHalfPi;
    // from_half_diff: d rotated about y by theta_h, reflected about h
    const Vec3<double> d(std_[j] * cpd[k], std_[j] * spd[k], ctd[j]);
    s.wi = Vec3<double>(cth[i] * d.x + sth[i] * d.z, d.y, -sth[i] * d.x + cth[i] * d.z);
    s.wo = reflect_about(s.wi, Vec3<double>(sth[i], 0, cth[i]));
    s.value = Rgb<double>(0);  // a missing bin's value stays 0 (at() leaves it as it finds it)
    s.valid = at(index(i, j, k), s.value) && s.wi.z > 0 && s.wo.z > 0;
    // dwi dwo = 4 cos(theta_d) sin(theta_d) sin(theta_h) dtheta_d dphi_d dtheta_h
    // dphi_h, phi_h over 2 pi, x 2 for the folded phi_d
    s.weight = 4 * ctd[j] * std_[j] * sth[i] * dtd * dpd * dth * 2 * core::kPi * 2;
    return !cos_cutoff || fitted_sample(s, *cos_cutoff);
  };
  // where each row of theta_h starts in the table: kMerlThetaD x kMerlPhiD bins a row, or, with
  // a cut-off, the bins a fit keeps (counted on both cores first, so that each row is then
  // written in place, in to_table's order, with no copy)
  std::vector<std::size_t> start(kMerlThetaH + 1, 0);
  if (cos_cutoff) {
    core::parallel_ranges(
        kMerlThetaH, parts,
        [&](std::size_t i0, std::size_t i1, int) {
          Sample s;
          for (int i = static_cast<int>(i0); i < static_cast<int>(i1); ++i)
            for (int j = 0; j < kMerlThetaD; ++j)
              for (int k = 0; k < kMerlPhiD; ++k) start[i + 1] += bin(i, j, k, s);
        },
        1);
  } else {
    for (int i = 0; i < kMerlThetaH; ++i) start[i + 1] = kMerlThetaD * kMerlPhiD;
  }
  for (int i = 0; i < kMerlThetaH; ++i) start[i + 1] += start[i];
  const std::size_t n = start.back();
  t.samples.reserve(n);
  core::advise_huge_pages(t.samples.data(), n * sizeof(Sample));
  core::populate_in_parallel(t.samples.data(), n * sizeof(Sample), parts);
  t.samples.resize(n);
  // rows of theta_h on two threads (a user's fit reads one table)
  core::parallel_ranges(
      kMerlThetaH, parts,
      [&](std::size_t i0, std::size_t i1, int) {
        Sample s;  // a bin the cut-off drops must not be written over the next row's first
        for (int i = static_cast<int>(i0); i < static_cast<int>(i1); ++i) {
          std::size_t at = start[i];
          for (int j = 0; j < kMerlThetaD; ++j)
            for (int k = 0; k < kMerlPhiD; ++k)
              if (bin(i, j, k, s)) t.samples[at++] = s;
        }
      },
      1);
  return t;
}

std::size_t Merl::valid_count() const {
  std::size_t n = 0;
  Rgb<double> f;
  for (std::size_t i = 0; i < kMerlSize; ++i) n += at(i, f);
  return n;
}

Rgb<double> MerlBrdf::eval(const Vec3<double>& wi, const Vec3<double>& wo) const {
  Rgb<double> f(0);
  if (!m_.lookup_interpolated(wi, wo, f)) return Rgb<double>(0);
  return f;
}

}  // namespace brdfkit::measured
