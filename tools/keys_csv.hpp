#pragma once
// The keyframe CSV of rcubic-spline, "t,qw,qx,qy,qz" with scalar-first quaternions, or
// "t,qw,qx,qy,qz,px,py,pz" with positions too (a pose spline): read by --keys and written by
// --knots-out (so that a written file read back is the same keyframes).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <istream>
#include <string>
#include <utility>
#include <vector>

#include <rcubic/error.hpp>
#include <rcubic/spline.hpp>
#include <rcubic/vec3.hpp>

#include "cli_args.hpp"

namespace rcubic::spline_tool {

using rcubic::cli::usage_error;

inline constexpr const char* kKeysHeader = "t,qw,qx,qy,qz";
inline constexpr const char* kPoseKeysHeader = "t,qw,qx,qy,qz,px,py,pz";
/// How far |q| may be from 1 without --normalise (the library's keyframe tolerance; the
/// message below says 1e-6).
inline constexpr double kUnitTolerance = 1e-6;

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// q off unit by more than kUnitTolerance: q / |q| with `normalize` (computed as
/// (q / max|q_i|) / |q / max|q_i||, so that tiny and huge q do not under- or overflow), and
/// otherwise an error that suggests --normalise. Other q are left to the library (which
/// checks them and rejects non-finite ones).
inline std::array<double, 4> unit_quaternion(std::array<double, 4> q, bool normalize,
                                             const std::string& where) {
  double m = 0;
  for (double c : q) {
    if (!std::isfinite(c)) return q;  // the library rejects it, naming the keyframe
    m = std::max(m, std::abs(c));
  }
  if (!(m > 0)) throw usage_error(where + ": the zero quaternion is not a rotation");
  double scaled = 0;  // |q / m|^2, in [1, 4]: no under- or overflow
  for (double c : q)
    scaled += (c / m) * (c / m);
  const double n = m * std::sqrt(scaled);  // |q|, inf only if it really overflows
  if (std::abs(n - 1) <= kUnitTolerance) return q;
  if (!normalize) {
    throw usage_error(where + ": " + rcubic::detail::describe("|q|", n) +
                      " is not 1 within 1e-6 (pass --normalise to normalise it)");
  }
  for (double& c : q)
    c = (c / m) / std::sqrt(scaled);
  return q;
}

/// The keyframes of a --keys file, and their positions if it has the px,py,pz columns.
struct KeysFile {
  std::vector<rcubic::Keyframe> keys;
  std::vector<rcubic::Vec3<double>> positions;  ///< empty for t,qw,qx,qy,qz
};

/// Reads "t,qw,qx,qy,qz" rows, or "t,qw,qx,qy,qz,px,py,pz" rows after that header; blank lines
/// are skipped, anything else malformed is an error naming the line. With `normalize`,
/// quaternions off unit by more than 1e-6 are normalised. Positions are checked by the library.
inline KeysFile read_keys(std::istream& in, const std::string& name, bool normalize) {
  std::string line;
  std::size_t line_no = 0;
  bool header = false;
  bool poses = false;
  std::vector<double> times;
  std::vector<std::array<double, 4>> quats;
  std::vector<rcubic::Vec3<double>> positions;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string row = trim(line);
    if (row.empty()) continue;
    if (!header) {
      std::string compact;
      for (char c : row) {
        if (c != ' ' && c != '\t') compact += c;
      }
      if (compact != kKeysHeader && compact != kPoseKeysHeader) {
        throw usage_error(name + ": line " + std::to_string(line_no) + ": expected the header " +
                          kKeysHeader + " (or " + kPoseKeysHeader + "), got '" + row + "'");
      }
      header = true;
      poses = compact == kPoseKeysHeader;
      continue;
    }
    std::vector<double> v;
    std::size_t start = 0;
    const std::string where = name + " line " + std::to_string(line_no);
    while (true) {
      const std::size_t comma = row.find(',', start);
      v.push_back(rcubic::cli::parse_number(
          trim(row.substr(start, comma == std::string::npos ? std::string::npos : comma - start)),
          where));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    const std::size_t fields = poses ? 8 : 5;
    if (v.size() != fields) {
      throw usage_error(where + ": expected " + std::to_string(fields) + " fields " +
                        (poses ? kPoseKeysHeader : kKeysHeader) + ", got " +
                        std::to_string(v.size()));
    }
    if (!times.empty() && !(v[0] > times.back())) {
      throw usage_error(where + ": " + rcubic::detail::describe("t", v[0]) +
                        " is not after the previous keyframe's " +
                        rcubic::detail::describe("t", times.back()) +
                        " (times must be strictly increasing)");
    }
    times.push_back(v[0]);
    quats.push_back(unit_quaternion({v[1], v[2], v[3], v[4]}, normalize, where));
    if (poses) positions.push_back(rcubic::Vec3<double>{v[5], v[6], v[7]});
  }
  if (in.bad()) throw usage_error(name + ": read error");
  if (!header) throw usage_error(name + ": empty (expected the header t,qw,qx,qy,qz)");
  return KeysFile{rcubic::keyframes_from_quaternions(times, quats), std::move(positions)};
}

/// Makes q the sign of the previous quaternion (q and -q are the same rotation), so that a
/// printed stream is continuous; the first one (prev = 1) gets qw >= 0.
inline void continue_sign(std::array<double, 4>& q, const std::array<double, 4>& prev) {
  const double d = q[0] * prev[0] + q[1] * prev[1] + q[2] * prev[2] + q[3] * prev[3];
  if (d < 0) {
    for (double& c : q)
      c = -c;
  }
}

/// Appends v with 17 significant digits (enough to read back the same double), after a comma
/// unless `first`.
inline void put(std::string& out, double v, bool first = false) {
  char buf[32];
  if (!first) out += ',';
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out += buf;
}

/// The spline's knots as the --keys CSV: its times and keyframe rotations, the quaternion
/// signs continuous from row to row, and the positions of a pose spline.
template <class Spline>
std::string format_keys(const Spline& spline) {
  constexpr bool poses = requires {
    spline.keyframe_position(0);
  };
  std::string text = std::string(poses ? kPoseKeysHeader : kKeysHeader) + "\n";
  const auto t = spline.times();
  std::array<double, 4> prev{1, 0, 0, 0};
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::array<double, 4> q = spline.keyframe(i).quaternion();
    continue_sign(q, prev);
    prev = q;
    put(text, t[i], true);
    for (double c : q)
      put(text, c);
    if constexpr (poses) {
      for (std::size_t k = 0; k < 3; ++k)
        put(text, spline.keyframe_position(i)[k]);
    }
    text += '\n';
  }
  return text;
}

}  // namespace rcubic::spline_tool
