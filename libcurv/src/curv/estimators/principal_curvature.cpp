#include "curv/estimators/principal_curvature.h"

#include <limits>

namespace curv {

CurvatureMatrices to_matrices(const CurvatureField& field) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const auto n = static_cast<Eigen::Index>(field.vertices.size());
  const bool se = field.standard_error.size() == field.vertices.size() && n > 0;
  CurvatureMatrices m;
  m.PD1.resize(n, 3);
  m.PD2.resize(n, 3);
  m.PV1.resize(n);
  m.PV2.resize(n);
  m.N.resize(n, 3);
  m.D.resize(n, field.has_derivatives ? 4 : 0);
  m.status.resize(n);
  m.SE.resize(n, se ? 2 : 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const VertexCurvature& v = field.vertices[static_cast<size_t>(i)];
    const bool has = status_has_estimate(v.status);
    m.status(i) = static_cast<int>(v.status);
    const Vec3 none = Vec3::Constant(kNaN);
    m.N.row(i) = (v.normal.allFinite() ? v.normal : Vec3(Vec3::Zero())).transpose();
    m.PD1.row(i) = (has ? v.d1 : none).transpose();
    m.PD2.row(i) = (has ? v.d2 : none).transpose();
    m.PV1(i) = has ? v.k1 : kNaN;
    m.PV2(i) = has ? v.k2 : kNaN;
    for (int k = 0; k < m.D.cols(); ++k) m.D(i, k) = has ? v.dcurv[static_cast<size_t>(k)] : kNaN;
    for (int k = 0; k < m.SE.cols(); ++k)
      m.SE(i, k) = has ? static_cast<double>(
                             field.standard_error[static_cast<size_t>(i)][static_cast<size_t>(k)])
                       : kNaN;
  }
  return m;
}

}  // namespace curv
