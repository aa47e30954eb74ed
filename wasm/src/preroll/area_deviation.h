// Quality measures of an interpolated frame (seed figures 5.10-5.15): each face's area against
// the linear interpolation of its area between the two keys around the frame, and the enclosed
// volume against the linear interpolation of the keys' volumes.
#pragma once
#include <Eigen/Core>

#include "types.h"

namespace rigless::preroll {

// A0, A1  #F areas of the keys around the frame; t  position between them in [0, 1];
// A  #F areas of the frame; dev  #F (output) |A - lerp(A0, A1, t)| / lerp(A0, A1, t).
void area_deviation(const Eigen::VectorXd& A0, const Eigen::VectorXd& A1, double t, const Eigen::VectorXd& A,
                    Eigen::VectorXd& dev);

// The q-quantile (0..1, nearest rank) of x; 0 for an empty x. x is copied.
double quantile(Eigen::VectorXd x, double q);

}  // namespace rigless::preroll
