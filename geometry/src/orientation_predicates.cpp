// The exact fallbacks of the orientation predicates (orientation_predicates.hpp): CGAL's
// filtered exact predicates, kept out of the header so that its includers do not pay for CGAL.
#include "tviv/geometry/orientation_predicates.hpp"

#include <CGAL/Epick_d.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace tviv {

int orient3d_exact(const std::array<double, 3>& p, const std::array<double, 3>& q,
                   const std::array<double, 3>& r, const std::array<double, 3>& s) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  auto pt = [](const std::array<double, 3>& x) { return K::Point_3(x[0], x[1], x[2]); };
  // CGAL::orientation is the sign of det[q - p, r - p, s - p], as orient3d.
  return static_cast<int>(CGAL::orientation(pt(p), pt(q), pt(r), pt(s)));
}

int orient4d_exact(const std::array<double, 4>& p0, const std::array<double, 4>& p1,
                   const std::array<double, 4>& p2, const std::array<double, 4>& p3,
                   const std::array<double, 4>& p4) {
  using K = CGAL::Epick_d<CGAL::Dimension_tag<4>>;
  using Point = K::Point_d;
  const std::array<Point, 5> q{Point(p0.begin(), p0.end()), Point(p1.begin(), p1.end()),
                               Point(p2.begin(), p2.end()), Point(p3.begin(), p3.end()),
                               Point(p4.begin(), p4.end())};
  // Orientation_d is the sign of det[p1 - p0, ..., p4 - p0], as orient4d.
  return static_cast<int>(K().orientation_d_object()(q.begin(), q.end()));
}

}  // namespace tviv
