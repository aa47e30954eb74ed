// A C1 curve through key values: monotone piecewise-cubic Hermite per coordinate (Fritsch and
// Butland 1984, the tangents of Matlab's pchip), timed by the keys' parameters. Where a coordinate
// keeps its direction across a key the curve passes it with a weighted harmonic mean of the two
// secant slopes, so velocity is continuous there; where it turns (or holds) its slope is zero, so
// the curve never overshoots a key. The end slopes are the end secants: with two keys the curve
// is the straight line between them.
#pragma once
#include <Eigen/Core>
#include <vector>

namespace rigless::preroll {

using KeyRows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// times  #K strictly increasing; values  #K matrices of one shape (rows: items, columns: their
// coordinates); tangents  #K matrices of that shape (output): d value / d time at each key.
void monotone_tangents(const std::vector<double>& times, const std::vector<KeyRows>& values,
                       std::vector<KeyRows>& tangents);

// The cubic Hermite basis at u in the key segment holding it (u clamped to the keys' range):
// value = v0 * P[segment] + m0 * M[segment] + v1 * P[segment + 1] + m1 * M[segment + 1]
// with P the values and M the tangents (m0, m1 include the segment's length).
struct HermiteWeights {
  int segment = 0;
  double t = 0.0;  // position in the segment, 0..1
  double v0 = 1.0, m0 = 0.0, v1 = 0.0, m1 = 0.0;
};
HermiteWeights hermite_weights(const std::vector<double>& times, double u);

}  // namespace rigless::preroll
