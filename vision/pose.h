#pragma once
// Rigid poses as Eigen::Isometry3d (metres, radians), named a_T_b: maps
// coordinates in frame b to frame a (camera_T_tag * p_tag = p_camera).
// At I/O edges they become OpenCV's Rodrigues vector + translation.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace fgc::vision {

// From OpenCV's rvec (Rodrigues, rad) and tvec (m).
Eigen::Isometry3d PoseFromRvecTvec(const cv::Vec3d& rvec, const cv::Vec3d& tvec);
// To OpenCV's rvec (Rodrigues, rad, |rvec| <= pi) and tvec (m).
void PoseToRvecTvec(const Eigen::Isometry3d& pose, cv::Vec3d* rvec, cv::Vec3d* tvec);
// Rotation vector (axis * angle, rad) of a rotation matrix.
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R);
Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& rvec);
// Interpolates a -> b at s in [0,1]: slerp for the rotation, linear for the translation.
Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s);

}  // namespace fgc::vision
