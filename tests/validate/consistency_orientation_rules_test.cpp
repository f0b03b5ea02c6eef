// Two rules of the orientation check (consistency_orientation.cpp) that need the vertex values:
// the table's vertical simplices (flat at the table's own positions because they hold the alpha
// and the beta crossing of one edge) are judged a step towards the interpolated positions, a
// rule that can fail; and a zero-volume simplex is excused by its level-set vertices only when
// four of them span no more than a plane.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/orientation_predicates.hpp"
#include "tviv/validate/consistency.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

struct Volume {
  std::string name;
  TimeSeries series;
  SimplexMesh4 mesh;
  VolumeContext ctx;
};

Volume extracted(std::string name, const Grid& grid, std::vector<double> times, double alpha,
                 double beta, double (*f)(const Vec3&, double)) {
  Volume v;
  v.name = std::move(name);
  v.series = test::series_of(grid, times, f);
  ExtractOptions o;
  o.alpha = alpha;
  o.beta = beta;
  v.mesh = extract_interval_volume(v.series, ExtractTables{&test::cube4_table(), nullptr}, o);
  v.ctx = volume_context(v.series, 0, times.size() - 1, alpha, beta);
  return v;
}

// The extract-plateau stress family's field (stress_extract.cpp): blocks of 2 (= alpha) and 5
// (= beta) moving over time, 0 elsewhere; and the plateau fixture of the consistency tests
// (multiples of 4 with alpha 20, beta 40); and a smooth field.
std::vector<Volume> volumes() {
  RegularGrid g;
  g.dims = {6, 5, 4};
  g.spacing = {1, 1, 1};
  std::vector<Volume> out;
  out.push_back(extracted("extract-plateau", g, {0, 0.5, 2}, 2.0, 5.0, [](const Vec3& x, double t) {
    const double s = t == 0 ? 0 : t == 0.5 ? 1 : 2;
    if (x[0] >= 1 + s && x[0] <= 3 + s) return 2.0;
    if (x[1] >= 2) return 5.0;
    return 0.0;
  }));
  out.push_back(extracted("plateau-multiples-of-4", test::box(9), {0.0, 1.0}, 20, 40,
                          [](const Vec3& p, double t) {
                            return 4.0 * std::round(10.0 * (std::sin(4 * p[0] + t) *
                                                                std::cos(3 * p[1]) + p[2]));
                          }));
  // The extract-isovalue-ties family's kind of data: integers 0..4 with [1, 3], so that many
  // nodes sit exactly on an isovalue (a fixed hash of the node instead of its random digits).
  out.push_back(extracted("isovalue-ties", g, {0, 1, 2}, 1.0, 3.0, [](const Vec3& x, double t) {
    const auto h = static_cast<unsigned>(x[0] * 7 + x[1] * 13 + x[2] * 29 + t * 31);
    return static_cast<double>((h * 2654435761u >> 7) % 5);
  }));
  out.push_back(extracted("smooth", test::box(7), {0.0, 0.5}, 0.1, 0.9, [](const Vec3& p, double t) {
    return std::sin(5 * p[0] + 2 * t) + std::cos(4 * p[1]) * p[2] + 0.3 * t;
  }));
  return out;
}

// The first simplex holding the alpha and the beta crossing of one edge whose real points
// differ (a vertical simplex of the table the first-order rule decides), or -1.
std::int64_t vertical_simplex(const SimplexMesh4& m) {
  for (std::size_t s = 0; s < m.simplices.size(); ++s)
    for (int i = 0; i < 5; ++i)
      for (int j = i + 1; j < 5; ++j) {
        const VertexKey &a = m.keys[m.simplices[s][i]], &b = m.keys[m.simplices[s][j]];
        if (!a.is_node() && a.a == b.a && a.b == b.b && a.level != b.level &&
            m.points[m.simplices[s][i]] != m.points[m.simplices[s][j]])
          return static_cast<std::int64_t>(s);
      }
  return -1;
}

TEST(ConsistencyVertical, ExtractedVolumesPassAndAFlippedVerticalSimplexFails) {
  int flipped = 0;
  for (const Volume& v : volumes()) {
    VolumeCounts n;
    const ConsistencyCheck ok = check_simplex_orientations(v.mesh, v.ctx, &n);
    EXPECT_TRUE(ok.passed) << v.name << ": " << ok.detail << "; " << ok.worst;
    if (v.name != "smooth") EXPECT_GT(n.zero_forced, 0u) << v.name << ": plateaus make flat simplices";
    std::cout << v.name << ": " << ok.detail << "\n";
    const std::int64_t s = vertical_simplex(v.mesh);
    if (s < 0) continue;
    ++flipped;
    SimplexMesh4 m = v.mesh;
    std::swap(m.simplices[static_cast<std::size_t>(s)][3], m.simplices[static_cast<std::size_t>(s)][4]);
    VolumeCounts nf;
    const ConsistencyCheck bad = check_simplex_orientations(m, v.ctx, &nf);
    EXPECT_FALSE(bad.passed) << v.name << ": vertical simplex " << s << " flipped; " << bad.detail;
    EXPECT_EQ(bad.worst_index, s) << v.name << ": " << bad.worst;
    EXPECT_EQ(nf.wrong, n.wrong + 1) << v.name;
  }
  EXPECT_GE(flipped, 2) << "the fixtures should hold vertical simplices";
}


// Four alpha crossings in general position and a node, all moved into the hyperplane t = 0.25:
// zero volume, with four vertices on the alpha level set. The old rule ("four vertices on one
// isovalue") excused it; the four span a 3-space, so nothing about the data makes it flat.
TEST(ConsistencyZeroVolume, FourLevelSetVerticesInGeneralPositionAreNoExcuse) {
  const Volume v = volumes().back();  // smooth
  SimplexMesh4 m = v.mesh;
  std::int64_t found = -1;
  for (std::size_t s = 0; s < m.simplices.size() && found < 0; ++s) {
    std::vector<std::array<double, 3>> at_alpha;
    int nodes = 0;
    for (auto k : m.simplices[s]) {
      if (m.keys[k].is_node()) ++nodes;
      else if (m.keys[k].level == 0 && m.values[k] == v.ctx.alpha)
        at_alpha.push_back({m.points[k][0], m.points[k][1], m.points[k][2]});
    }
    if (nodes == 1 && at_alpha.size() == 4 &&
        orient3d(at_alpha[0], at_alpha[1], at_alpha[2], at_alpha[3]) != 0)
      found = static_cast<std::int64_t>(s);
  }
  ASSERT_GE(found, 0) << "no simplex of four alpha crossings and a node";
  const auto s = static_cast<std::size_t>(found);
  for (auto& k : m.simplices[s]) {  // its own copies of its points, all at t = 0.25
    m.points.push_back(m.points[k]);
    m.points.back()[3] = 0.25;
    m.keys.push_back(m.keys[k]);
    m.values.push_back(m.values[k]);
    k = static_cast<std::uint32_t>(m.points.size() - 1);
  }
  VolumeCounts n;
  const ConsistencyCheck c = check_simplex_orientations(m, v.ctx, &n);
  EXPECT_FALSE(c.passed) << c.detail;
  EXPECT_EQ(c.worst_index, found) << c.worst;
  EXPECT_EQ(n.zero, 1u);
  EXPECT_EQ(n.zero_forced, 0u);
}

}  // namespace
}  // namespace tviv
