#include "key_curve.h"

#include <algorithm>

#include "linear_blend.h"

namespace rigless::preroll {

void monotone_tangents(const std::vector<double>& times, const std::vector<KeyRows>& values,
                       std::vector<KeyRows>& tangents) {
  const size_t nk = values.size();
  tangents.assign(nk, KeyRows());
  if (nk < 2) {
    for (size_t k = 0; k < nk; ++k) tangents[k] = KeyRows::Zero(values[k].rows(), values[k].cols());
    return;
  }
  std::vector<KeyRows> secant(nk - 1);
  for (size_t k = 0; k + 1 < nk; ++k) secant[k] = (values[k + 1] - values[k]) / (times[k + 1] - times[k]);
  tangents[0] = secant[0];
  tangents[nk - 1] = secant[nk - 2];
  for (size_t k = 1; k + 1 < nk; ++k) {
    const double h0 = times[k] - times[k - 1], h1 = times[k + 1] - times[k];
    const double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;  // pchip's weights (w0 on the earlier secant)
    const KeyRows& a = secant[k - 1];
    const KeyRows& b = secant[k];
    KeyRows& m = tangents[k];
    m.resize(a.rows(), a.cols());
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      const double da = a.data()[i], db = b.data()[i];
      m.data()[i] = da * db > 0.0 ? (w0 + w1) / (w0 / da + w1 / db) : 0.0;
    }
  }
}

HermiteWeights hermite_weights(const std::vector<double>& times, double u) {
  HermiteWeights w;
  w.segment = key_segment(times, u, w.t);
  const double t = w.t, t2 = t * t, t3 = t2 * t;
  const double h = times[w.segment + 1] - times[w.segment];
  w.v0 = 2.0 * t3 - 3.0 * t2 + 1.0;
  w.m0 = (t3 - 2.0 * t2 + t) * h;
  w.v1 = -2.0 * t3 + 3.0 * t2;
  w.m1 = (t3 - t2) * h;
  return w;
}

}  // namespace rigless::preroll
