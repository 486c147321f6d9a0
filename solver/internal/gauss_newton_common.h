// Small helpers shared by the Gauss-Newton minimizer's files: residual norms that do not hide a
// non-finite F, and the number formatting of the Summary's messages.
#pragma once

#include <Eigen/Core>
#include <cstdio>
#include <limits>
#include <string>

namespace sailtraj::internal {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

inline double MaxAbs(const Eigen::VectorXd& v) {
  return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff();
}

// NaN-propagating versions: a non-finite residual must not look small.
inline double MaxAbsOrNaN(const Eigen::VectorXd& v) { return v.allFinite() ? MaxAbs(v) : kNaN; }
inline double NormOrNaN(const Eigen::VectorXd& v) { return v.allFinite() ? v.norm() : kNaN; }

// printf-style formatting of one number ("%.3e", "%g", ...).
inline std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

}  // namespace sailtraj::internal
