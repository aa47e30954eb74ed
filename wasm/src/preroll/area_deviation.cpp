#include "area_deviation.h"

#include <algorithm>
#include <cmath>

namespace rigless::preroll {

void area_deviation(const Eigen::VectorXd& A0, const Eigen::VectorXd& A1, double t, const Eigen::VectorXd& A,
                    Eigen::VectorXd& dev) {
  dev.resize(A.size());
  for (Eigen::Index f = 0; f < A.size(); ++f) {
    const double ref = (1.0 - t) * A0[f] + t * A1[f];
    dev[f] = ref > 0 ? std::abs(A[f] - ref) / ref : 0.0;
  }
}

double quantile(Eigen::VectorXd x, double q) {
  if (x.size() == 0) return 0.0;
  const Eigen::Index k =
      std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::ceil(q * x.size())) - 1, 0, x.size() - 1);
  std::nth_element(x.data(), x.data() + k, x.data() + x.size());
  return x[k];
}

}  // namespace rigless::preroll
