// Readers and writers for tabulated BRDF data. Every reader throws core::InputError naming the file
// and the line (text formats) or byte offset (binary) of the first problem: truncated files,
// wrong dimensions, NaN, negative dimensions and garbage text alike.
//
//  * ASTM E1392-96 text (the Cornell measurements): "KEY value" header lines, then
//    "VARS theta_i,phi_i,theta_s,phi_s,<values>" and comma-separated rows; angles in radians.
//    Value columns: spectral "NNNnm" (converted to XYZ and linear sRGB under D65, color.hpp),
//    "R,G,B" (linear), "X,Y,Z", or one grey column. Negative values are kept (and reported by
//    the checks): a real instrument reads small negatives near zero.
//  * brdfkit CSV: '#' comment lines, of which "# quantity: brdf|brdf_cos" and
//    "# angles: degrees|radians" (default degrees) are read; an optional header row; then
//    theta_i,phi_i,theta_o,phi_o and 1 (grey) or 3 (RGB) values per row. A negative value
//    marks a missing sample (as in MERL); NaN is an error.
//  * ALTA text (.dat/.alta, belcour/alta): "#DIM in out", "#PARAM_IN", "#PARAM_OUT" and
//    whitespace-separated rows. PARAM_IN ISOTROPIC_TL_TV_PROJ_DPHI (theta_l, theta_v cos dphi,
//    theta_v sin dphi; dphi = 0 is the retro-reflection side) or COS_TH (a theta_d = 0 slice);
//    PARAM_OUT INV_STERADIAN (f), INV_STERADIAN_COSINE_FACTOR (f cos theta_l) or RGB_COLOR.
//  * MERL .binary: merl.hpp.
#pragma once

#include <filesystem>

#include "brdfkit/measured/table.hpp"

namespace brdfkit::measured {

Table read_astm(const std::filesystem::path& file);
void write_astm(const Table& t, const std::filesystem::path& file);
Table read_csv(const std::filesystem::path& file);
void write_csv(const Table& t, const std::filesystem::path& file);
Table read_alta(const std::filesystem::path& file);

/// Any supported format, chosen by extension (.binary, .astm, .csv, .dat/.alta).
Table read_table(const std::filesystem::path& file);
bool is_measured_file(const std::filesystem::path& file);

/// Weights for fitting losses: per incidence direction, each outgoing sample gets the solid
/// angle of the hemisphere closer to it than to any other sample of that incidence (a
/// spherical Voronoi cell, on a 1-degree grid). Incidences with fewer than 8 samples, and
/// scattered data with one sample per incidence (uniform random sampling), keep weight 1.
void assign_solid_angle_weights(Table& t);

/// The spherical Voronoi cells of a set of outgoing directions on the upper hemisphere, on the
/// same 1-degree grid: each cell's solid angle, its projected solid angle (cos-weighted) and its
/// neighbours (the directions whose cells share an edge of the grid with it).
struct VoronoiCells {
  std::vector<double> solid_angle, projected;
  std::vector<std::vector<std::size_t>> neighbours;
};
VoronoiCells voronoi_cells(std::vector<Vec3<double>> wo);

}  // namespace brdfkit::measured
