// Reader of the KDL reference tables in refdata/kinematics/*.txt: one configuration per
// row, `idx, q1..qn, T (4x4 row-major), J (6 x n row-major)`.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace concerto::test {

struct KinematicsSample {
  Eigen::VectorXd q;
  Eigen::Matrix4d pose;
  Eigen::MatrixXd jacobian;  // 6 x n
};

// n: joint count. Returns an empty vector when a row does not have 1 + n + 16 + 6n numbers.
inline std::vector<KinematicsSample> read_kinematics_reference(const std::filesystem::path& file, int n) {
  std::vector<KinematicsSample> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) {
      char* end = nullptr;
      v.push_back(std::strtod(field.c_str(), &end));
      if (end == field.c_str()) return {};  // not a number: the table is malformed
    }
    if (static_cast<int>(v.size()) != 1 + n + 16 + 6 * n) return {};
    KinematicsSample s;
    s.q = Eigen::Map<const Eigen::VectorXd>(v.data() + 1, n);
    s.pose = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(v.data() + 1 + n);
    s.jacobian = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        v.data() + 1 + n + 16, 6, n);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace concerto::test
