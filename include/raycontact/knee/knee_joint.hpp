#pragma once
// The knee_r CustomJoint of the Lenhart 2015 / OpenSim JAM knee, shared by the gait example
// (custom_joint) and the CLI (--joint-zxy): one definition of the pose.
#include <Eigen/Geometry>

#include <raycontact/contact/pose.hpp>

namespace raycontact::knee {

/// The child frame in the parent frame: rotation Rz(-flexion) Rx(adduction) Ry(rotation)
/// (body-fixed; the model's flexion has coefficient -1), translated by `translation` in the parent
/// frame. Angles in radians, lengths in metres.
inline Pose<double> knee_joint_pose(double flexion, double adduction, double rotation,
                                    const Eigen::Vector3d& translation) {
  Pose<double> p = Pose<double>::Identity();
  p.translate(translation);
  p.rotate(Eigen::AngleAxisd(-flexion, Eigen::Vector3d::UnitZ()));
  p.rotate(Eigen::AngleAxisd(adduction, Eigen::Vector3d::UnitX()));
  p.rotate(Eigen::AngleAxisd(rotation, Eigen::Vector3d::UnitY()));
  return p;
}

}  // namespace raycontact::knee
