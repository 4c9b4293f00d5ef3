#pragma once
// Reader for tests/data/example*.csv (independent reference solutions, see tests/data/README.md).

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <rcubic/mat3.hpp>
#include <rcubic/vec3.hpp>

namespace rcubic::test {

struct ReferenceRow {
  double t = 0;
  Vec3<double> V, dV, ddV;
  Mat3<double> x;
};

inline std::vector<ReferenceRow> read_reference(const std::string& file) {
  std::ifstream in(std::string(RCUBIC_TEST_DATA_DIR) + "/" + file);
  if (!in) throw std::runtime_error("cannot open reference file " + file);
  std::vector<ReferenceRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;  // comments and header
    std::istringstream ls(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(ls, cell, ','))
      v.push_back(std::stod(cell));
    if (v.size() != 19) throw std::runtime_error("bad reference row in " + file + ": " + line);
    ReferenceRow r;
    r.t = v[0];
    r.V = Vec3<double>{v[1], v[2], v[3]};
    r.dV = Vec3<double>{v[4], v[5], v[6]};
    r.ddV = Vec3<double>{v[7], v[8], v[9]};
    for (std::size_t i = 0; i < 9; ++i)
      r.x.m[i] = v[10 + i];
    rows.push_back(r);
  }
  return rows;
}

}  // namespace rcubic::test
