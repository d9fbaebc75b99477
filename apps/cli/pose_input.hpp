#pragma once
// Pose input of the `raycontact contact` command: 4x4 pose files, checked and refused with the
// reason (--joint-zxy uses raycontact/knee/knee_joint.hpp).
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SVD>

#include <raycontact/contact/pose.hpp>
#include <raycontact/core/error.hpp>
#include <raycontact/core/warning.hpp>

namespace raycontact::cli {

/// The bottom row of a pose file must be 0 0 0 1 to this (absolute) tolerance.
constexpr double kBottomRowTolerance = 1e-9;
/// max |R^T R - I| up to which the rotation is taken as it is.
constexpr double kRotationExact = 1e-9;
/// ... and up to which it is re-orthonormalised (nearest rotation, by SVD) with a warning: a
/// rotation written with 3 or more decimals is within it; beyond it the file is refused.
constexpr double kRotationClose = 5e-3;

/// Measured values in messages, 3 significant digits (the library's short_number).
inline std::string number_text(double v) { return short_number(v); }

/// Parses the text of a pose file: 16 numbers, a row-major 4x4 casting-to-target transform whose
/// translation is in `length_scale` units (1 for metres, 1e-3 for millimetres). Refuses (Error
/// naming `name`) anything that is not a rigid motion; appends to `warnings` what it repaired.
inline Pose<double> parse_pose_text(const std::string& text, const std::string& name,
                                    double length_scale, std::vector<std::string>& warnings) {
  std::istringstream in(text);
  Eigen::Matrix4d m;
  std::string token;
  int count = 0;
  while (in >> token) {
    if (count == 16)
      throw Error(name + ": unexpected '" + token + "' after the 16 numbers of the 4x4 matrix");
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(token, &used);
    } catch (...) {
      used = 0;
    }
    if (used != token.size())
      throw Error(name + ": '" + token + "' is not a number (number " + std::to_string(count + 1) +
                  " of 16)");
    m(count / 4, count % 4) = v;
    ++count;
  }
  if (count != 16)
    throw Error(name + ": expected 16 numbers (a row-major 4x4 matrix), got " +
                std::to_string(count));
  if (!m.allFinite()) throw Error(name + ": pose has NaN or Inf entries");
  const Eigen::RowVector4d bottom = m.row(3);
  if (!((bottom - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= kBottomRowTolerance)) {
    const bool transposed = m.col(3).head<3>().cwiseAbs().maxCoeff() <= kBottomRowTolerance &&
                            std::abs(m(3, 3) - 1) <= kBottomRowTolerance;
    throw Error(name + ": the bottom row is " + number_text(bottom[0]) + " " +
                number_text(bottom[1]) + " " + number_text(bottom[2]) + " " +
                number_text(bottom[3]) + ", not 0 0 0 1" +
                (transposed ? ": the matrix looks transposed (column-major, translation in the "
                              "bottom row); write it row-major"
                            : ""));
  }
  Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double det = R.determinant();
  if (!(det > 0))
    throw Error(name + ": the 3x3 block has determinant " + number_text(det) +
                ": a reflection (mirror) or singular matrix, not a rotation");
  const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(err <= kRotationClose))
    throw Error(name + ": the 3x3 block is not a rotation: max |R^T R - I| = " + number_text(err) +
                " (tolerance " + number_text(kRotationClose) + ")");
  if (err > kRotationExact) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    R = svd.matrixU() * svd.matrixV().transpose();
    warnings.push_back(name + ": rotation re-orthonormalised (max |R^T R - I| was " +
                       number_text(err) + ", e.g. a matrix written with few decimals)");
  }
  Pose<double> pose = Pose<double>::Identity();
  pose.linear() = R;
  pose.translation() = m.topRightCorner<3, 1>() * length_scale;
  return pose;
}

}  // namespace raycontact::cli
