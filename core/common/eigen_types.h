#pragma once
// Eigen aliases used across modules (docs/conventions.md, section "Eigen").

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hgpt {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Mat23 = Eigen::Matrix<double, 2, 3>;
// A latent point of a GPDM (q = 3, paper section 3.1).
using LatentPoint = Eigen::Vector3d;

// Number of tracked points: five extremities and the pelvis (docs/design.md, section 2 "Data").
inline constexpr int kNumExtremities = 5;
inline constexpr int kNumTrackedPoints = 6;
// Five extremities relative to the pelvis, as 2-D points (columns).
using Extremities2D = Eigen::Matrix<double, 2, kNumExtremities>;
using Extremities3D = Eigen::Matrix<double, 3, kNumExtremities>;

}  // namespace hgpt
