#include "brdfkit/measured/formats.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <tuple>
#include <vector>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/io.hpp"
#include "brdfkit/measured/color.hpp"
#include "brdfkit/measured/merl.hpp"

namespace brdfkit::measured {
namespace {

Vec3<double> dir(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

std::string excerpt(const std::string& s) {
  return s.size() <= 32 ? s : s.substr(0, 32) + "...";
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(trim(item));
  return out;
}

// Strict number parsing: the whole cell must be a finite number.
double number(const std::string& cell, const std::string& file, int line,
              const std::string& column) {
  std::size_t used = 0;
  double v;
  try {
    v = std::stod(cell, &used);
  } catch (const std::exception&) {
    throw core::InputError(
        file, "line " + std::to_string(line),
        "column \"" + excerpt(column) + "\": expected a number, found \"" + excerpt(cell) + "\"");
  }
  if (used != cell.size())
    throw core::InputError(
        file, "line " + std::to_string(line),
        "column \"" + excerpt(column) + "\": expected a number, found \"" + excerpt(cell) + "\"");
  if (!std::isfinite(v))
    throw core::InputError(
        file, "line " + std::to_string(line),
        "column \"" + excerpt(column) + "\": " + excerpt(cell) + " is not finite");
  return v;
}

// The same, for a cell viewed in its line (the CSV reader's): std::from_chars where it gives
// what std::stod gives (a normal number or zero, the whole cell read; from_chars reads neither
// a leading '+' nor a hexadecimal prefix, and stod refuses decimal subnormals as out of range),
// the std::string form otherwise, which also writes every error.
double number(std::string_view cell, const std::string& file, int line, const std::string& column) {
  double v = 0;
  const char* end = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(cell.data(), end, v);
  if (ec == std::errc() && ptr == end && (std::isnormal(v) || v == 0)) return v;
  return number(std::string(cell), file, line, column);
}

// An angle cell, in the file's unit: finite and within one turn either way.
template <class Cell>
double angle(const Cell& cell, double scale, const char* unit, const std::string& file, int line,
             const std::string& column) {
  const double a = number(cell, file, line, column);
  if (std::abs(a * scale) > 2 * core::kPi + 1e-9)
    throw core::InputError(file, "line " + std::to_string(line),
                           "column \"" + column + "\": angle " + excerpt(std::string(cell)) + unit +
                               " out of range (at most one turn either way)");
  return a;
}

// A description written into a header line: a control character (a newline in a material's
// name) would start a new header line or a data row, so each becomes a space.
std::string one_line(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return s;
}

std::ifstream open(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw core::InputError(file.string(), "", "is a directory, expected a file");
  std::ifstream in(file);
  if (!in) throw core::InputError(file.string(), "", "cannot open the file");
  core::note_input(file);
  return in;
}

/// A table's line is at most 1 MiB (a row of an ASTM file with 81 spectral columns is ~2 KB):
/// a file without newlines (/dev/zero) is an error at that line, not the end of memory.
constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;

/// std::getline, bounded by kMaxLineBytes; line_no is the number of the line being read.
bool read_line(std::istream& in, std::string& line, const std::string& file, int line_no) {
  line.clear();
  std::streambuf* sb = in.rdbuf();
  for (;;) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(line.empty() ? std::ios::eofbit | std::ios::failbit : std::ios::eofbit);
      return !line.empty();
    }
    if (c == '\n') return true;
    if (line.size() == kMaxLineBytes)
      throw core::InputError(file, "line " + std::to_string(line_no),
                             "longer than " + std::to_string(kMaxLineBytes) +
                                 " bytes (a table's line is at most that)");
    line.push_back(static_cast<char>(c));
  }
}

// read_line's lines without a copy each: the stream read in blocks, a line a view into the
// block (valid until the next call). The same lines, the same limit, the same error.
class LineReader {
 public:
  LineReader(std::istream& in, const std::string& file) : sb_(in.rdbuf()), file_(file) {}
  /// false at the end; line_no is the number of the line being read
  bool next(std::string_view& line, int line_no) {
    for (;;) {
      const char* from = buf_.data() + pos_;
      const std::size_t have = buf_.size() - pos_;
      const std::size_t look = std::min(have, kMaxLineBytes + 1);
      if (const void* nl = std::memchr(from, '\n', look)) {
        const std::size_t n = static_cast<std::size_t>(static_cast<const char*>(nl) - from);
        line = std::string_view(from, n);
        pos_ += n + 1;
        return true;
      }
      if (have > kMaxLineBytes) too_long(line_no);
      if (eof_) {
        if (have == 0) return false;
        line = std::string_view(from, have);
        pos_ = buf_.size();
        return true;
      }
      // keep the partial line, read the next block after it
      buf_.erase(0, pos_);
      pos_ = 0;
      const std::size_t old = buf_.size();
      buf_.resize(old + kBlock);
      const std::streamsize got =
          sb_->sgetn(buf_.data() + old, static_cast<std::streamsize>(kBlock));
      buf_.resize(old + static_cast<std::size_t>(std::max<std::streamsize>(got, 0)));
      eof_ = got < static_cast<std::streamsize>(kBlock);
    }
  }

 private:
  [[noreturn]] void too_long(int line_no) const {
    throw core::InputError(
        file_, "line " + std::to_string(line_no),
        "longer than " + std::to_string(kMaxLineBytes) + " bytes (a table's line is at most that)");
  }
  static constexpr std::size_t kBlock = std::size_t{1} << 20;
  std::streambuf* sb_;
  const std::string& file_;
  std::string buf_;
  std::size_t pos_ = 0;
  bool eof_ = false;
};

std::string_view trim(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string_view::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// Calls cell(view) for each cell of s (trimmed), split as std::getline splits: an empty cell
// after the last separator is no cell. The two split()s below are its callers.
template <class F>
void for_each_cell(std::string_view s, char sep, F&& cell) {
  std::size_t from = 0;
  for (;;) {
    const std::size_t at = s.find(sep, from);
    const std::string_view c = s.substr(from, at == std::string_view::npos ? s.npos : at - from);
    if (at == std::string_view::npos) {
      if (!c.empty()) cell(trim(c));
      return;
    }
    cell(trim(c));
    from = at + 1;
  }
}

// split() without allocation: the first N cells into `out`, their number returned (all of
// them, also beyond N): the CSV reader's, whose rows have 5 or 7 cells.
template <std::size_t N>
std::size_t split(std::string_view s, char sep, std::array<std::string_view, N>& out) {
  std::size_t n = 0;
  for_each_cell(s, sep, [&](std::string_view c) {
    if (n < N) out[n] = c;
    ++n;
  });
  return n;
}

// The same into a vector kept across lines (an ASTM row has up to 81 spectral cells): no
// allocation once it has grown to a row's size.
void split(std::string_view s, char sep, std::vector<std::string_view>& out) {
  out.clear();
  for_each_cell(s, sep, [&](std::string_view c) { out.push_back(c); });
}

std::string fmt_cell(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

bool below_horizon(const Sample& s) {
  return !(s.wi.z > 0 && s.wo.z > 0);
}

struct AstmHeader {
  std::vector<std::string> vars;
  long num_points = -1;  ///< -1: not given
  std::map<std::string, std::string> keys;
};

/// The header lines up to and including VARS; line_no ends at the VARS line.
AstmHeader read_astm_header(std::ifstream& in, const std::string& file, int& line_no) {
  AstmHeader h;
  std::string line;
  while (read_line(in, line, file, line_no + 1)) {
    ++line_no;
    const std::string l = trim(line);
    if (l.empty()) continue;
    const auto sp = l.find_first_of(" \t");
    const std::string key = l.substr(0, sp),
                      value = sp == std::string::npos ? "" : trim(l.substr(sp));
    if (key == "VARS") {
      h.vars = split(value, ',');
      break;
    }
    if (key == "NUM_POINTS") {
      std::size_t used = 0;
      try {
        h.num_points = std::stol(value, &used);
      } catch (const std::exception&) {
        h.num_points = -2;
      }
      if (h.num_points < 0 || used != value.size() ||
          !std::isdigit(static_cast<unsigned char>(value[0])))
        throw core::InputError(
            file, "line " + std::to_string(line_no),
            "NUM_POINTS: expected a count >= 0, found \"" + excerpt(value) + "\"");
    }
    if (key.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZ_0123456789") != std::string::npos)
      throw core::InputError(file, "line " + std::to_string(line_no),
                             "expected a header line \"KEY value\" or \"VARS ...\", found \"" +
                                 l.substr(0, 40) + "\"");
    h.keys[key] = value;
  }
  if (h.vars.empty())
    throw core::InputError(file, "line " + std::to_string(line_no),
                           "no VARS line: not an ASTM E1392 file");
  if (h.vars.size() < 5 || h.vars[0] != "theta_i" || h.vars[1] != "phi_i" ||
      h.vars[2] != "theta_s" || h.vars[3] != "phi_s")
    throw core::InputError(
        file, "line " + std::to_string(line_no),
        "VARS must start with theta_i,phi_i,theta_s,phi_s and name at least one value column");
  return h;
}

/// What the value columns after the four angles hold.
struct AstmColumns {
  enum Mode { kSpectral, kRgb, kXyz, kGrey } mode;
  std::vector<std::string> names;
  std::vector<double> wavelengths;  ///< kSpectral: nm per column
};

AstmColumns astm_columns(const std::vector<std::string>& vars, const std::string& file,
                         int line_no) {
  AstmColumns c;
  c.names.assign(vars.begin() + 4, vars.end());
  bool spectral = true;
  for (const auto& v : c.names) {
    if (v.size() > 2 && v.substr(v.size() - 2) == "nm") {
      // a column that says it is a wavelength must be one the CIE tables cover, and only once
      const std::string nm = v.substr(0, v.size() - 2);
      std::size_t used = 0;
      double w = NAN;
      try {
        w = std::stod(nm, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != nm.size() || !std::isdigit(static_cast<unsigned char>(nm[0])) ||
          !(w >= 360 && w <= 830))
        throw core::InputError(
            file, "line " + std::to_string(line_no),
            "VARS: spectral column \"" + excerpt(v) + "\": expected a wavelength in [360, 830] nm");
      if (std::find(c.wavelengths.begin(), c.wavelengths.end(), w) != c.wavelengths.end())
        throw core::InputError(file, "line " + std::to_string(line_no),
                               "VARS: spectral column \"" + excerpt(v) + "\" appears twice");
      c.wavelengths.push_back(w);
    } else {
      spectral = false;
    }
  }
  if (!c.wavelengths.empty() && !spectral)
    throw core::InputError(file, "line " + std::to_string(line_no),
                           "VARS: spectral NNNnm columns mixed with other value columns");
  if (spectral) {
    c.mode = AstmColumns::kSpectral;
  } else if (c.names == std::vector<std::string>{"R", "G", "B"}) {
    c.mode = AstmColumns::kRgb;
  } else if (c.names == std::vector<std::string>{"X", "Y", "Z"}) {
    c.mode = AstmColumns::kXyz;
  } else if (c.names.size() == 1) {
    c.mode = AstmColumns::kGrey;
  } else {
    throw core::InputError(file, "line " + std::to_string(line_no),
                           "value columns must be NNNnm (spectral), R,G,B, X,Y,Z or one column");
  }
  return c;
}

/// One data row (its cells already counted against VARS) as a sample in linear RGB; v holds
/// the value cells (kept across rows).
Sample astm_sample(const std::vector<std::string_view>& cells, const std::vector<std::string>& vars,
                   const AstmColumns& c, const Colorimetry& cie, const std::string& colour,
                   const std::string& file, int line_no, std::vector<double>& v) {
  double a[4];
  for (int k = 0; k < 4; ++k) a[k] = angle(cells[k], 1.0, " rad", file, line_no, vars[k]);
  v.resize(c.names.size());
  for (std::size_t k = 0; k < c.names.size(); ++k)
    v[k] = number(cells[4 + k], file, line_no, c.names[k]);
  Sample s;
  s.wi = dir(a[0], a[1]);
  s.wo = dir(a[2], a[3]);
  switch (c.mode) {
    case AstmColumns::kSpectral:
      s.value = xyz_to_linear_srgb(cie.xyz(c.wavelengths, v));
      break;
    case AstmColumns::kRgb:
      s.value = {v[0], v[1], v[2]};
      break;
    case AstmColumns::kXyz:
      s.value = xyz_to_linear_srgb({v[0], v[1], v[2]});
      break;
    case AstmColumns::kGrey:
      s.value = Rgb<double>(v[0]);
      break;
  }
  // finite values near the largest double can sum to Inf in the conversion (then Inf - Inf)
  if (!(std::isfinite(s.value.x) && std::isfinite(s.value.y) && std::isfinite(s.value.z)))
    throw core::InputError(
        file, "line " + std::to_string(line_no),
        "the values are too large to convert to " + colour + ": the result is not finite");
  // Negative measurements (noise near zero) stay valid: the checks report them, the fitter
  // sees them as measured. Only directions below the horizon are masked.
  s.valid = !below_horizon(s);
  if (c.mode != AstmColumns::kGrey && c.mode != AstmColumns::kRgb) {
    const bool measured_negative = std::any_of(v.begin(), v.end(), [](double x) { return x < 0; });
    s.out_of_gamut = !measured_negative && (s.value.x < 0 || s.value.y < 0 || s.value.z < 0);
  }
  return s;
}

}  // namespace

Table read_astm(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in = open(path);
  Table t;
  t.source = file;
  t.format = "astm";
  int line_no = 0;
  const AstmHeader h = read_astm_header(in, file, line_no);
  t.description = h.keys.count("SAMPLE_NAME") ? h.keys.at("SAMPLE_NAME") : "";
  const AstmColumns c = astm_columns(h.vars, file, line_no);
  Colorimetry cie;
  if (c.mode == AstmColumns::kSpectral) cie = Colorimetry::load(data_dir() / "cie");
  t.channels = c.mode == AstmColumns::kGrey ? 1 : 3;
  t.colour = c.mode == AstmColumns::kSpectral ? "linear sRGB from spectra (CIE 1931 2 deg, D65)"
             : c.mode == AstmColumns::kRgb    ? "linear RGB as given"
             : c.mode == AstmColumns::kXyz    ? "linear sRGB from XYZ (IEC 61966-2-1)"
                                              : "grey";
  // the rows as views into blocks of the file (as read_csv reads them), after the header that
  // read_line took from the same stream buffer; room for NUM_POINTS rows, as many as the file
  // can hold (a row is at least "0,0,0,0,0\n"), so a NUM_POINTS of 1e15 asks for no memory
  if (h.num_points > 0) {
    std::error_code ec;
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (!ec)
      t.samples.reserve(static_cast<std::size_t>(
          std::min<std::uintmax_t>(static_cast<std::uintmax_t>(h.num_points), bytes / 10)));
  }
  LineReader lines(in, file);
  std::string_view line;
  std::vector<std::string_view> cells;
  std::vector<double> values;
  while (lines.next(line, line_no + 1)) {
    ++line_no;
    const std::string_view l = trim(line);
    if (l.empty()) continue;
    split(l, ',', cells);
    if (cells.size() != h.vars.size())
      throw core::InputError(file, "line " + std::to_string(line_no),
                             "expected " + std::to_string(h.vars.size()) +
                                 " comma-separated values (VARS), found " +
                                 std::to_string(cells.size()));
    t.samples.push_back(astm_sample(cells, h.vars, c, cie, t.colour, file, line_no, values));
  }
  if (h.num_points >= 0 && static_cast<long>(t.samples.size()) != h.num_points)
    throw core::InputError(file, "line " + std::to_string(line_no),
                           "NUM_POINTS says " + std::to_string(h.num_points) + ", the file has " +
                               std::to_string(t.samples.size()) + " rows (truncated?)");
  if (t.samples.empty())
    throw core::InputError(file, "line " + std::to_string(line_no), "no data rows");
  assign_solid_angle_weights(t);
  return t;
}

void write_astm(const Table& t, const std::filesystem::path& path) {
  std::ostringstream o;
  o.precision(10);
  o << "LAB_NAME brdfkit virtual gonioreflectometer\nSAMPLE_NAME "
    << (t.description.empty() ? "brdfkit" : one_line(t.description))
    << "\nMEAS_NAME BRDF\nNUM_POINTS " << t.samples.size()
    << "\nVARS theta_i,phi_i,theta_s,phi_s,R,G,B\n";
  for (const auto& s : t.samples) {
    const Rgb<double> v = s.valid ? s.value : Rgb<double>(-1);
    o << std::acos(std::clamp(s.wi.z, -1.0, 1.0)) << "," << std::atan2(s.wi.y, s.wi.x) << ","
      << std::acos(std::clamp(s.wo.z, -1.0, 1.0)) << "," << std::atan2(s.wo.y, s.wo.x) << "," << v.x
      << "," << v.y << "," << v.z << "\n";
  }
  core::write_file_atomically(path, o.str());
}

namespace {

/// A CSV comment line: "# quantity: brdf | brdf_cos", "# angles: degrees | radians" and
/// "# description: ..." set the table's; any other comment is skipped.
void read_csv_comment(std::string_view l, Table& t, bool& degrees, const std::string& file,
                      int line_no) {
  const auto colon = l.find(':');
  if (colon != std::string_view::npos) {
    const std::string key(trim(l.substr(1, colon - 1))), value(trim(l.substr(colon + 1)));
    if (key == "quantity") {
      if (value == "brdf")
        t.quantity = Quantity::brdf;
      else if (value == "brdf_cos")
        t.quantity = Quantity::brdf_cos;
      else
        throw core::InputError(file, "line " + std::to_string(line_no),
                               "quantity: expected brdf or brdf_cos, found \"" + value + "\"");
    } else if (key == "angles") {
      if (value == "degrees")
        degrees = true;
      else if (value == "radians")
        degrees = false;
      else
        throw core::InputError(file, "line " + std::to_string(line_no),
                               "angles: expected degrees or radians, found \"" + value + "\"");
    } else if (key == "description") {
      t.description = value;
    }
  }
}

}  // namespace

Table read_csv(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in = open(path);
  LineReader lines(in, file);
  Table t;
  t.source = file;
  t.format = "csv";
  bool degrees = true, header_seen = false;
  std::string_view line;
  int line_no = 0;
  std::vector<std::string> names{"theta_i", "phi_i", "theta_o", "phi_o", "value"};
  int columns = 0;
  std::array<std::string_view, 7> cells;
  while (lines.next(line, line_no + 1)) {
    ++line_no;
    const std::string_view l = trim(line);
    if (l.empty()) continue;
    if (l[0] == '#') {
      read_csv_comment(l, t, degrees, file, line_no);
      continue;
    }
    const std::size_t n = split(l, ',', cells);
    const char first = n > 0 && !cells[0].empty() ? cells[0][0] : '\0';
    if (!header_seen && n > 0 && !std::isdigit(static_cast<unsigned char>(first)) && first != '-' &&
        first != '.') {
      header_seen = true;
      if (n != 5 && n != 7)
        throw core::InputError(
            file, "line " + std::to_string(line_no),
            "header: expected theta_i,phi_i,theta_o,phi_o and 1 or 3 value columns, found " +
                std::to_string(n) + " columns");
      names.assign(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(n));
      columns = static_cast<int>(n);
      continue;
    }
    header_seen = true;
    if (columns == 0) {
      if (n != 5 && n != 7)
        throw core::InputError(
            file, "line " + std::to_string(line_no),
            "expected 5 (grey) or 7 (RGB) comma-separated values, found " + std::to_string(n));
      columns = static_cast<int>(n);
      if (names.size() != n) names = {"theta_i", "phi_i", "theta_o", "phi_o", "r", "g", "b"};
    }
    if (static_cast<int>(n) != columns)
      throw core::InputError(
          file, "line " + std::to_string(line_no),
          "expected " + std::to_string(columns) + " values, found " + std::to_string(n));
    double a[7];
    const double scale = degrees ? core::kPi / 180 : 1.0;
    for (int k = 0; k < 4; ++k)
      a[k] = angle(cells[static_cast<std::size_t>(k)], scale, degrees ? " deg" : " rad", file,
                   line_no, names[static_cast<std::size_t>(k)]);
    for (int k = 4; k < columns; ++k)
      a[k] = number(cells[static_cast<std::size_t>(k)], file, line_no,
                    names[static_cast<std::size_t>(k)]);
    Sample s;
    s.wi = dir(a[0] * scale, a[1] * scale);
    s.wo = dir(a[2] * scale, a[3] * scale);
    s.value = columns == 5 ? Rgb<double>(a[4]) : Rgb<double>(a[4], a[5], a[6]);
    s.valid = !(s.value.x < 0 || s.value.y < 0 || s.value.z < 0) && !below_horizon(s);
    t.samples.push_back(s);
  }
  if (t.samples.empty())
    throw core::InputError(file, "line " + std::to_string(line_no), "no data rows");
  t.channels = columns == 5 ? 1 : 3;
  t.colour = t.channels == 1 ? "grey" : "linear RGB as given";
  assign_solid_angle_weights(t);
  return t;
}

void write_csv(const Table& t, const std::filesystem::path& path) {
  std::ostringstream o;
  o.precision(10);
  o << "# brdfkit csv\n# quantity: " << to_string(t.quantity) << "\n# angles: degrees\n";
  if (!t.description.empty()) o << "# description: " << one_line(t.description) << "\n";
  o << "theta_i,phi_i,theta_o,phi_o,r,g,b\n";
  const double k = 180 / core::kPi;
  for (const auto& s : t.samples) {
    const Rgb<double> v = s.valid ? s.value : Rgb<double>(-1);
    o << std::acos(std::clamp(s.wi.z, -1.0, 1.0)) * k << "," << std::atan2(s.wi.y, s.wi.x) * k
      << "," << std::acos(std::clamp(s.wo.z, -1.0, 1.0)) * k << ","
      << std::atan2(s.wo.y, s.wo.x) * k << "," << v.x << "," << v.y << "," << v.z << "\n";
  }
  core::write_file_atomically(path, o.str());
}

namespace {

/// What an ALTA file's header says: #DIM din dout, #PARAM_IN, #PARAM_OUT.
struct AltaHeader {
  int din = -1, dout = -1;
  std::string pin, pout;
};

/// A "#" line of an ALTA file: #DIM, #PARAM_IN and #PARAM_OUT into h (refused after the first
/// data row, and where unsupported), #SAMPLE the table's description; others are skipped.
void read_alta_header_line(const std::string& l, AltaHeader& h, Table& t, const std::string& file,
                           int line_no) {
  std::istringstream s(l.substr(1));
  std::string key;
  s >> key;
  // rows already read were interpreted with the header as it was (channels, quantity)
  if (!t.samples.empty() && (key == "DIM" || key == "PARAM_IN" || key == "PARAM_OUT"))
    throw core::InputError(
        file, "line " + std::to_string(line_no),
        "#" + key + " after the first data row: the header comes before the data");
  if (key == "DIM") {
    std::string extra;
    if (!(s >> h.din >> h.dout) || (s >> extra) || h.din < 1 || h.din > 3 ||
        (h.dout != 1 && h.dout != 3))
      throw core::InputError(
          file, "line " + std::to_string(line_no),
          "#DIM: expected \"#DIM din dout\" with din 1 to 3 and dout 1 (grey) or 3 (RGB)");
  } else if (key == "PARAM_IN") {
    s >> h.pin;
    if (h.pin != "ISOTROPIC_TL_TV_PROJ_DPHI" && h.pin != "COS_TH")
      throw core::InputError(
          file, "line " + std::to_string(line_no),
          "#PARAM_IN: supported are ISOTROPIC_TL_TV_PROJ_DPHI and COS_TH, found \"" + h.pin + "\"");
  } else if (key == "PARAM_OUT") {
    s >> h.pout;
    if (h.pout != "INV_STERADIAN" && h.pout != "INV_STERADIAN_COSINE_FACTOR" &&
        h.pout != "RGB_COLOR")
      throw core::InputError(file, "line " + std::to_string(line_no),
                             "#PARAM_OUT: supported are INV_STERADIAN, INV_STERADIAN_COSINE_FACTOR "
                             "and RGB_COLOR, found \"" +
                                 h.pout + "\"");
  } else if (key == "SAMPLE") {
    std::getline(s, t.description);
    t.description = trim(t.description);
  }
}

/// One data row of an ALTA file: din inputs (COS_TH, or theta_l, theta_v cos dphi, theta_v sin
/// dphi) and dout values.
Sample alta_row(const std::string& l, const AltaHeader& h, const std::string& file, int line_no) {
  std::istringstream s(l);
  std::vector<std::string> cells;
  std::vector<double> v;
  for (std::string cell; s >> cell; cells.push_back(cell))
    v.push_back(number(cell, file, line_no, "column " + std::to_string(v.size() + 1)));
  if (static_cast<int>(v.size()) != h.din + h.dout)
    throw core::InputError(file, "line " + std::to_string(line_no),
                           "expected " + std::to_string(h.din + h.dout) +
                               " numbers (#DIM), found " + std::to_string(v.size()));
  Sample smp;
  if (h.pin == "COS_TH") {
    if (!(v[0] >= -1 && v[0] <= 1))
      throw core::InputError(file, "line " + std::to_string(line_no),
                             "column 1: COS_TH " + fmt_cell(v[0]) + " is outside [-1, 1]");
    const double th = std::acos(v[0]);
    smp.wi = smp.wo = dir(th, 0);
  } else {
    // theta_l, theta_v cos dphi, theta_v sin dphi (far beyond a turn, hypot() overflows to Inf)
    for (int k = 0; k < 3; ++k)
      angle(cells[k], 1.0, " rad", file, line_no, "column " + std::to_string(k + 1));
    const double tv = std::hypot(v[1], v[2]), dphi = std::atan2(v[2], v[1]);
    smp.wi = dir(v[0], 0);
    smp.wo = dir(tv, dphi);
  }
  smp.value =
      h.dout == 3 ? Rgb<double>(v[h.din], v[h.din + 1], v[h.din + 2]) : Rgb<double>(v[h.din]);
  smp.valid = !(smp.value.x < 0 || smp.value.y < 0 || smp.value.z < 0) && !below_horizon(smp);
  return smp;
}

}  // namespace

Table read_alta(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in = open(path);
  Table t;
  t.source = file;
  t.format = "alta";
  AltaHeader h;
  std::string line;
  int line_no = 0;
  while (read_line(in, line, file, line_no + 1)) {
    ++line_no;
    const std::string l = trim(line);
    if (l.empty()) continue;
    if (l[0] == '#') {
      read_alta_header_line(l, h, t, file, line_no);
      continue;
    }
    if (h.din < 0 || h.pin.empty())
      throw core::InputError(file, "line " + std::to_string(line_no),
                             "data before the #DIM and #PARAM_IN header lines");
    if (h.pout.empty()) {
      h.pout = h.dout == 3 ? "RGB_COLOR" : "INV_STERADIAN";
      t.description +=
          (t.description.empty() ? "" : "; ") + std::string("no #PARAM_OUT: read as ") + h.pout;
    }
    if ((h.pout == "RGB_COLOR") != (h.dout == 3))
      throw core::InputError(
          file, "line " + std::to_string(line_no),
          "#PARAM_OUT " + h.pout + " with #DIM dout " + std::to_string(h.dout) +
              ": RGB_COLOR has 3 output columns, INV_STERADIAN and INV_STERADIAN_COSINE_FACTOR 1");
    const int need_in = h.pin == "COS_TH" ? 1 : 3;
    if (h.din != need_in)
      throw core::InputError(file, "line " + std::to_string(line_no),
                             "#DIM says " + std::to_string(h.din) + " inputs, " + h.pin + " has " +
                                 std::to_string(need_in));
    t.samples.push_back(alta_row(l, h, file, line_no));
  }
  if (t.samples.empty())
    throw core::InputError(file, "line " + std::to_string(line_no), "no data rows");
  t.channels = h.dout == 3 ? 3 : 1;
  t.quantity = h.pout == "INV_STERADIAN_COSINE_FACTOR" ? Quantity::brdf_cos : Quantity::brdf;
  t.colour = t.channels == 1 ? "grey" : "linear RGB as given";
  assign_solid_angle_weights(t);
  return t;
}

bool is_measured_file(const std::filesystem::path& file) {
  const std::string e = file.extension().string();
  return e == ".binary" || e == ".astm" || e == ".csv" || e == ".dat" || e == ".alta";
}

Table read_table(const std::filesystem::path& file) {
  const std::string e = file.extension().string();
  try {
    if (e == ".binary") return Merl::read(file).to_table(file.string());
    if (e == ".astm") return read_astm(file);
    if (e == ".csv") return read_csv(file);
    if (e == ".dat" || e == ".alta") return read_alta(file);
  } catch (const std::bad_alloc&) {
    throw core::InputError(file.string(), "", "out of memory while reading it");
  }
  throw core::InputError(
      file.string(), "",
      "unknown data format \"" + e + "\" (expected .binary, .astm, .csv, .dat or .alta)");
}

namespace {

// The nearest of a set of unit vectors (largest dot product; the lowest index among equals) by a
// 3-d tree, so that N samples cost O((cells + N) log N) instead of O(cells N).
class NearestDirection {
 public:
  explicit NearestDirection(std::vector<Vec3<double>> points)
      : p_(std::move(points)), order_(p_.size()) {
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
    build(0, order_.size(), 0);
  }

  std::size_t nearest(const Vec3<double>& d) const {
    std::size_t best = 0;
    double best_dot = -2;
    search(0, order_.size(), 0, d, best, best_dot);
    return best;
  }

 private:
  static constexpr std::size_t kLeaf = 8;

  void build(std::size_t lo, std::size_t hi, int axis) {
    if (hi - lo <= kLeaf) return;
    const std::size_t mid = lo + (hi - lo) / 2;
    std::nth_element(order_.begin() + static_cast<std::ptrdiff_t>(lo),
                     order_.begin() + static_cast<std::ptrdiff_t>(mid),
                     order_.begin() + static_cast<std::ptrdiff_t>(hi),
                     [&](std::size_t a, std::size_t b) { return p_[a][axis] < p_[b][axis]; });
    build(lo, mid, (axis + 1) % 3);
    build(mid + 1, hi, (axis + 1) % 3);
  }

  void consider(std::size_t k, const Vec3<double>& d, std::size_t& best, double& best_dot) const {
    const auto& o = p_[k];
    const double dt = o.x * d.x + o.y * d.y + o.z * d.z;
    if (dt > best_dot || (dt == best_dot && k < best)) best_dot = dt, best = k;
  }

  void search(std::size_t lo, std::size_t hi, int axis, const Vec3<double>& d, std::size_t& best,
              double& best_dot) const {
    if (hi - lo <= kLeaf) {
      for (std::size_t i = lo; i < hi; ++i) consider(order_[i], d, best, best_dot);
      return;
    }
    const std::size_t mid = lo + (hi - lo) / 2;
    consider(order_[mid], d, best, best_dot);
    const double gap = d[axis] - p_[order_[mid]][axis];
    const int next = (axis + 1) % 3;
    if (gap < 0)
      search(lo, mid, next, d, best, best_dot);
    else
      search(mid + 1, hi, next, d, best, best_dot);
    // a point across the plane is at least |gap| away, so its dot is at most 1 - gap^2 / 2
    // (for unit vectors; the 1e-9 covers their rounding)
    if (gap * gap <= 2 + 1e-9 - 2 * best_dot) {
      if (gap < 0)
        search(mid + 1, hi, next, d, best, best_dot);
      else
        search(lo, mid, next, d, best, best_dot);
    }
  }

  std::vector<Vec3<double>> p_;
  std::vector<std::size_t> order_;
};

}  // namespace

VoronoiCells voronoi_cells(std::vector<Vec3<double>> wo) {
  constexpr int nt = 90, np = 360;  // 1-degree cells, each given to the nearest direction
  const std::size_t n = wo.size();
  VoronoiCells v;
  v.solid_angle.assign(n, 0);
  v.projected.assign(n, 0);
  v.neighbours.assign(n, {});
  if (n == 0) return v;
  const NearestDirection nearest(std::move(wo));
  std::vector<std::size_t> owner(static_cast<std::size_t>(nt) * np);
  for (int a = 0; a < nt; ++a) {
    const double th0 = 0.5 * core::kPi * a / nt, th1 = 0.5 * core::kPi * (a + 1) / nt,
                 th = 0.5 * (th0 + th1);
    const double cell = (std::cos(th0) - std::cos(th1)) * 2 * core::kPi / np;
    const double pcell =
        0.5 * (std::cos(th0) * std::cos(th0) - std::cos(th1) * std::cos(th1)) * 2 * core::kPi / np;
    for (int b = 0; b < np; ++b) {
      const double ph = 2 * core::kPi * (b + 0.5) / np;
      const std::size_t best = nearest.nearest(dir(th, ph));
      owner[static_cast<std::size_t>(a) * np + b] = best;
      v.solid_angle[best] += cell;
      v.projected[best] += pcell;
    }
  }
  // neighbours: grid cells side by side (phi wraps; the first ring's cells all meet at the pole)
  auto link = [&](std::size_t x, std::size_t y) {
    if (x == y) return;
    v.neighbours[x].push_back(y);
    v.neighbours[y].push_back(x);
  };
  for (int a = 0; a < nt; ++a)
    for (int b = 0; b < np; ++b) {
      const std::size_t here = owner[static_cast<std::size_t>(a) * np + b];
      link(here, owner[static_cast<std::size_t>(a) * np + (b + 1) % np]);
      if (a + 1 < nt) link(here, owner[static_cast<std::size_t>(a + 1) * np + b]);
    }
  std::vector<std::size_t> pole(owner.begin(), owner.begin() + np);
  std::sort(pole.begin(), pole.end());
  pole.erase(std::unique(pole.begin(), pole.end()), pole.end());
  for (std::size_t x : pole)
    for (std::size_t y : pole) link(x, y);
  for (auto& nb : v.neighbours) {
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  return v;
}

void assign_solid_angle_weights(Table& t) {
  // group by incidence direction (to 1e-6): sorted by (direction, index), a group is a run,
  // its samples in file order. A std::map of vectors took most of read_csv's time on 1e6
  // random directions, every sample its own group (bench_fit BM_CsvRead: 3.03 s, 0.40 s now)
  struct Keyed {
    std::tuple<long, long, long> key;
    std::size_t i;
  };
  std::vector<Keyed> keyed(t.samples.size());
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    const auto& w = t.samples[i].wi;
    keyed[i] = {{std::lround(w.x * 1e6), std::lround(w.y * 1e6), std::lround(w.z * 1e6)}, i};
  }
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return a.key != b.key ? a.key < b.key : a.i < b.i;
  });
  for (std::size_t a = 0, b = 0; a < keyed.size(); a = b) {
    while (b < keyed.size() && keyed[b].key == keyed[a].key) ++b;
    if (b - a < 8) continue;
    std::vector<Vec3<double>> wo(b - a);
    for (std::size_t k = a; k < b; ++k) wo[k - a] = t.samples[keyed[k].i].wo;
    const VoronoiCells v = voronoi_cells(std::move(wo));
    for (std::size_t k = a; k < b; ++k)
      t.samples[keyed[k].i].weight = v.solid_angle[k - a],
      t.samples[keyed[k].i].projected_weight = v.projected[k - a];
  }
}

}  // namespace brdfkit::measured
