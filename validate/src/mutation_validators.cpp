// The validators of the mutation catalog (mutations.hpp): every check of validate/ and the image
// comparisons of render/, each wrapped as "subject -> pass / fail / not applicable". A new check
// is one entry of the list in mutation_validators().
#include <cmath>
#include <map>
#include <sstream>

#include "tviv/core/grid.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/validate/mutations.hpp"
#include "tviv/validate/table_checks.hpp"

namespace tviv {
namespace {

using Verdict = std::optional<ValidatorVerdict>;

// Every validator returns a CheckReport (check_report.hpp); its one-line summary is the detail.
Verdict of(const CheckReport& r) { return ValidatorVerdict{r.passed, r.summary()}; }

const MutationVolumeInput& volume_of(const MutationSubject& s) { return *s.volume; }

BoundaryClassifier classifier_of(const MutationSubject& s) {
  const MutationVolumeInput& v = volume_of(s);
  return BoundaryClassifier(v.context.grid, 0, 1, v.alpha, v.beta);
}

BoundaryPieces pieces_of(const MutationSubject& s) {
  return s.pieces ? *s.pieces : extract_boundary_pieces(s.mesh, classifier_of(s));
}

// --- Two checks that exist only here (no other validator reads what they read) -------------

// Boundary surfaces of the time slices against the slices themselves: at t1 and t2 every
// boundary triangle of the interval volume (a face used by one of its tetrahedra) is on the
// alpha surface, the beta surface or the grid's boundary; every triangle of the alpha (beta)
// surface is such a boundary triangle, lies on no other surface, and has f = alpha (beta) at its
// three points. Triangles are compared by exact point coordinates (the pieces copy the volume's
// points). Box grids only (the grid boundary is read off the bounding box).
ValidatorVerdict check_surfaces(const BoundaryPieces& p, const MutationVolumeInput& in) {
  using Tri = std::array<std::array<double, 3>, 3>;
  auto sorted_tri = [](std::array<std::array<double, 3>, 3> t) {
    std::sort(t.begin(), t.end());
    return t;
  };
  const auto box = relative_grid_bounds(in.series.grid(), p.volume_start.origin);  // as the pieces' points
  auto on_grid = [&](const Tri& t) {
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        bool all = true;
        for (const auto& q : t) all = all && q[a] == box[side][a];
        if (all) return true;
      }
    return false;
  };
  int failures = 0;
  std::string worst;
  auto fail = [&](const std::string& what) {
    if (failures++ == 0) worst = what;
  };
  auto one_time = [&](const TetMesh3& vol, const TriMesh3& alpha, const TriMesh3& beta,
                      const std::string& when) {
    std::map<Tri, int> faces;  // boundary triangles of the volume: used once
    for (const auto& t : vol.tets)
      for (int o = 0; o < 4; ++o) {
        Tri f;
        for (int i = 0, n = 0; i < 4; ++i)
          if (i != o) f[n++] = vol.points[t[i]];
        ++faces[sorted_tri(f)];
      }
    std::map<Tri, int> covered;  // how many surface triangles name each triangle
    auto add = [&](const TriMesh3& s, double level, const char* name) {
      for (std::size_t k = 0; k < s.triangles.size(); ++k) {
        Tri f;
        bool level_ok = true;
        for (int i = 0; i < 3; ++i) {
          f[i] = s.points[s.triangles[k][i]];
          if (!s.f.empty()) level_ok = level_ok && s.f[s.triangles[k][i]] == level;
        }
        f = sorted_tri(f);
        const auto it = faces.find(f);
        if (it == faces.end() || it->second != 1)
          fail(std::string(name) + " triangle " + std::to_string(k) + " at " + when +
               " is not a boundary triangle of the interval volume");
        if (!level_ok)
          fail(std::string(name) + " triangle " + std::to_string(k) + " at " + when +
               " has a point whose value is not " + name);
        if (covered[f]++) fail(std::string(name) + " triangle " + std::to_string(k) + " at " + when + " is on two surfaces");
      }
    };
    add(alpha, in.alpha, "alpha");
    add(beta, in.beta, "beta");
    for (const auto& [f, uses] : faces)
      if (uses == 1 && !covered.count(f) && !on_grid(f))
        fail("a boundary triangle of the interval volume at " + when +
             " is on no surface and not on the grid boundary");
  };
  one_time(p.volume_start, p.surface_alpha_start, p.surface_beta_start, "t1");
  one_time(p.volume_end, p.surface_alpha_end, p.surface_beta_end, "t2");
  return {failures == 0, failures ? std::to_string(failures) + " failures; first: " + worst
                                  : "surfaces at t1 and t2 bound the slices"};
}

// The time coordinate carried by the projected input points: t at point i (i below the 4D
// point count; decompose_simplices puts them first) equals the 4D point's time coordinate, bit
// for bit (it is copied). The Radon points' t is the mean of their fibre ends, not checked here.
ValidatorVerdict check_point_times(const SimplexMesh4& mesh, const ThickTetMesh& tets) {
  if (tets.t.size() < mesh.points.size()) return {false, "fewer projected points than 4D points"};
  std::uint64_t bad = 0, first = 0;
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    if (!(tets.t[i] == mesh.points[i][3]) && bad++ == 0) first = i;
  if (!bad) return {true, std::to_string(mesh.points.size()) + " projected points carry their t"};
  std::ostringstream os;
  os.precision(17);
  os << bad << " projected points with a wrong t; first: point " << first << ", t " << tets.t[first]
     << " instead of " << mesh.points[first][3];
  return {false, os.str()};
}

// --- Images --------------------------------------------------------------------------------

// PT and the CPU reference integrate the same model; on the display images they agree within
// 1e-3 (the bound tests/render/pt_accuracy_test.cpp asserts: float rasterisation against double
// rays), and a real defect (a missing tetrahedron, a wrong extinction) is far above it.
constexpr double kPtVsReference = 1e-3;

// Fibre samples: enough that every simplex of the projected volume (about 2 x 10^3 simplices
// here) has its shadow sampled several times, so that a defect in one simplex is seen with
// near certainty; the check's default (2000) is for large volumes, where it is statistical.
constexpr int kFibreSamples = 20000;

}  // namespace

const std::vector<MutationValidator>& mutation_validators() {
  static const std::vector<MutationValidator> all = [] {
    using I = MutationInput;
    using S = const MutationSubject&;
    std::vector<MutationValidator> v;
    // Table checks (table_checks.hpp) on the tetrahedron interval table.
    v.push_back({"table.entries", I::table, "check_entries: codes, pseudo-manifold, boundary faces, no flat simplex", "",
                 [](S s) -> Verdict { return of(validate::check_entries(s.table)); }});
    v.push_back({"table.volumes", I::table, "check_volumes: entry volume = vol(R_alpha) - vol(R_beta), exact", "",
                 [](S s) -> Verdict { return of(validate::check_volumes(s.table)); }});
    v.push_back({"table.facets", I::table, "check_facet_consistency: neighbouring entries agree on shared facets", "",
                 [](S s) -> Verdict { return of(validate::check_facet_consistency(s.table)); }});
    v.push_back({"table.quality", I::table, "check_interpolated_quality: fraction inverted by interpolation",
                 "a measurement, not a pass/fail check: it reports how many simplices interpolated values invert "
                 "(it fails only above a maximum fraction the caller sets, none by default)",
                 [](S s) -> Verdict { return of(validate::check_interpolated_quality(s.table)); }});
    v.push_back({"table.compare", I::table, "compare_tables against the exact-kernel table: measure and boundary", "",
                 [](S s) -> Verdict { return of(validate::compare_tables(s.table, s.fixtures->reference_table)); }});
    // Consistency checks (consistency.hpp) on the extracted volume.
    v.push_back({"volume.facets", I::volume, "check_facets: every 3-face used twice oppositely or once on a boundary", "",
                 [](S s) -> Verdict { return of(check_facets(s.mesh, classifier_of(s))); }});
    v.push_back({"volume.orientations", I::volume, "check_simplex_orientations: exact sign of every simplex", "",
                 [](S s) -> Verdict { return of(check_simplex_orientations(s.mesh, volume_of(s).context)); }});
    v.push_back({"volume.total", I::volume, "check_total_volume against the closed form", "",
                 [](S s) -> Verdict {
                   const auto& in = volume_of(s);
                   if (!in.expected_volume) return std::nullopt;
                   constexpr double domain = 1.0;  // [0, 1]^3 x [0, 1], the fixtures' space-time box
                   return of(check_total_volume(s.mesh, *in.expected_volume, domain, in.expected_volume_what));
                 }});
    v.push_back({"volume.slice@t1", I::volume, "check_slice_at_step at the first step against the 3-cube table", "",
                 [](S s) -> Verdict {
                   const auto& in = volume_of(s);
                   return of(check_slice_at_step(s.mesh, in.series, 0, in.context, *s.fixtures->table3));
                 }});
    v.push_back({"volume.slice@t2", I::volume, "check_slice_at_step at the last step against the 3-cube table", "",
                 [](S s) -> Verdict {
                   const auto& in = volume_of(s);
                   return of(check_slice_at_step(s.mesh, in.series, 1, in.context, *s.fixtures->table3));
                 }});
    v.push_back({"volume.tetgen", I::volume, "TetGen self-intersection test of the four surfaces at t1 and t2", "",
                 [](S s) -> Verdict {
                   const BoundaryPieces p = pieces_of(s);
                   for (const auto& [surface, name] :
                        {std::pair{&p.surface_alpha_start, "alpha@t1"}, {&p.surface_beta_start, "beta@t1"},
                         {&p.surface_alpha_end, "alpha@t2"}, {&p.surface_beta_end, "beta@t2"}}) {
                     const ConsistencyCheck c = check_surface_self_intersections(*surface, name);
                     if (!c.passed) return of(c);
                   }
                   return ValidatorVerdict{true, "no self-intersection in the four surfaces"};
                 }});
    v.back().reads = [](S s) {
                   const BoundaryPieces p = pieces_of(s);
                   std::string bytes;
                   for (const TriMesh3* m : {&p.surface_alpha_start, &p.surface_beta_start, &p.surface_alpha_end, &p.surface_beta_end}) {
                     bytes.append(reinterpret_cast<const char*>(m->points.data()), m->points.size() * sizeof(m->points[0]));
                     bytes.append(reinterpret_cast<const char*>(m->triangles.data()), m->triangles.size() * sizeof(m->triangles[0]));
                     bytes.push_back('|');
                   }
                   return bytes;
                 };
    v.push_back({"volume.surfaces", I::volume, "the alpha and beta surfaces at t1, t2 bound the slices there", "",
                 [](S s) -> Verdict { return check_surfaces(pieces_of(s), volume_of(s)); }});
    // Thickness checks (thickness.hpp) on the projection along t.
    v.push_back({"projection.finite", I::projection, "check_finite: coordinates, t, dt finite, indices in range", "",
                 [](S s) -> Verdict { return of(check_finite(s.tets)); }});
    v.push_back({"projection.simplex-volume", I::projection, "check_simplex_volumes: sum of volume x mean dt = 4-volume", "",
                 [](S s) -> Verdict { return of(check_simplex_volumes(s.mesh, s.tets, s.fixtures->frame)); }});
    v.push_back({"projection.fibre", I::projection, "check_fibre_identity: summed dt = clipped fibre length", "",
                 [](S s) -> Verdict { return of(check_fibre_identity(s.mesh, s.tets, s.fixtures->frame, kFibreSamples, 1)); }});
    v.push_back({"projection.constant-thickness", I::projection,
                 "check_constant_thickness: summed dt = t2 - t1 in fully inside cells", "",
                 [](S s) -> Verdict {
                   return of(check_constant_thickness(s.mesh, s.tets, s.fixtures->constant_cells, 16, 1));
                 }});
    v.push_back({"projection.thick-vertex", I::projection,
                 "check_thick_vertices: one thick vertex per simplex, dt there = the simplex's fibre through it", "",
                 [](S s) -> Verdict { return of(check_thick_vertices(s.mesh, s.tets, s.fixtures->frame)); }});
    v.push_back({"projection.linear-thickness", I::projection,
                 "check_linear_thickness: summed dt = closed-form fibre of the linear field in every cell", "",
                 [](S s) -> Verdict {
                   return of(check_linear_thickness(s.mesh, s.tets, s.fixtures->linear_field, 16, 1));
                 }});
    v.push_back({"projection.point-times", I::projection, "projected input points carry their 4D time", "",
                 [](S s) -> Verdict { return check_point_times(s.mesh, s.tets); }});
    // Images (render/): the PT depth image against the CPU reference and against a re-render.
    v.push_back({"image.vs-reference", I::image, "PT display image vs the CPU reference integrator (max abs <= 1e-3)", "",
                 [](S s) -> Verdict {
                   const auto& fx = *s.fixtures;
                   const render::ImageF ref = render_volume(fx, s.tets, fx.tau, true);
                   const render::ImageMetrics m =
                       render::compare_images(render::tone_map(s.image), render::tone_map(ref));
                   std::ostringstream os;
                   os << "PT vs reference: max abs " << m.max_abs << " at (" << m.worst_x << ", "
                      << m.worst_y << "), PSNR " << m.psnr_db << " dB";
                   return ValidatorVerdict{m.max_abs <= kPtVsReference, os.str()};
                 }});
    v.push_back({"image.re-render", I::image, "PT depth image bit-identical to a fresh render (determinism)", "",
                 [](S s) -> Verdict {
                   const auto& fx = *s.fixtures;
                   const render::ImageF again = render_volume(fx, s.tets, fx.tau, false);
                   const render::ImageMetrics m = render::compare_images(s.image, again);
                   std::ostringstream os;
                   os << "re-render: max abs difference " << m.max_abs;
                   return ValidatorVerdict{again.data == s.image.data, os.str()};
                 }});
    return v;
  }();
  return all;
}

}  // namespace tviv
