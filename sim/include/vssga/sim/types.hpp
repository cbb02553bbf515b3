#pragma once
/// Fixed-size Eigen types used throughout the simulator. SI units everywhere.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <array>
#include <cstddef>

namespace vssga::sim {

/// Number of joints of every arm this simulator models.
inline constexpr std::size_t kJointCount = 6;

using Vector3 = Eigen::Matrix<double, 3, 1>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;
using Matrix4 = Eigen::Matrix<double, 4, 4>;
/// A joint-space vector (q [rad], qd [rad/s], qdd [rad/s^2] or tau [N m]).
using JointVector = Eigen::Matrix<double, 6, 1>;
/// A 6x6 joint-space or task-space matrix (M(q), J(q)).
using Matrix6 = Eigen::Matrix<double, 6, 6>;
/// A task-space 6-vector: linear part (rows 0-2) then angular part (rows 3-5).
using Vector6 = Eigen::Matrix<double, 6, 1>;

}  // namespace vssga::sim
