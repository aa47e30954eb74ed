// Array types of the pre-roll module, libigl-style: V is a #V by 3 list of vertex positions
// (one row per vertex), F a #F by 3 list of counter-clockwise triangle indices into V.
// Doubles inside: the Poisson solve must reproduce the example shapes to ~1e-10.
#pragma once
#include <Eigen/Core>

namespace rigless::preroll {

using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  // #V by 3
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;        // #F by 3

}  // namespace rigless::preroll
