// The vector and matrix types of every layer.
#pragma once

#include <Eigen/Core>

namespace postcapture {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

}  // namespace postcapture
