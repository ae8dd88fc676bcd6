#include "fgc/vision/pose.h"

namespace fgc::vision {

Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& rvec) {
  const double angle = rvec.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rvec / angle).toRotationMatrix();
}

Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

Eigen::Isometry3d PoseFromRvecTvec(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = RotationFromVector(Eigen::Vector3d(rvec[0], rvec[1], rvec[2]));
  T.translation() = Eigen::Vector3d(tvec[0], tvec[1], tvec[2]);
  return T;
}

void PoseToRvecTvec(const Eigen::Isometry3d& pose, cv::Vec3d* rvec, cv::Vec3d* tvec) {
  Eigen::Vector3d r = RotationVector(pose.rotation());
  *rvec = cv::Vec3d(r.x(), r.y(), r.z());
  const Eigen::Vector3d& t = pose.translation();
  *tvec = cv::Vec3d(t.x(), t.y(), t.z());
}

Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                  double s) {
  Eigen::Quaterniond qa(a.rotation()), qb(b.rotation());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = qa.slerp(s, qb).toRotationMatrix();
  T.translation() = (1 - s) * a.translation() + s * b.translation();
  return T;
}

}  // namespace fgc::vision
