// TetGen's self-intersection detection as a second opinion on the surface boundaries
// (consistency.hpp). TetGen ends its process on some bad input (SIGSEGV, SIGABRT: DESIGN.md
// section 8), so it runs in a child process and a crash becomes a failed check.
#include <tetgen.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <map>
#include <sstream>

#include "tviv/validate/consistency.hpp"

namespace tviv {

namespace {

struct CleanSurface {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> triangles;
  std::uint64_t dropped = 0;
};

// All points in one plane (exact predicate)? TetGen needs a 3D extent (it asserts otherwise).
bool coplanar(const CleanSurface& s) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  auto P = [&](int v) {
    const auto& p = s.points[static_cast<std::size_t>(v)];
    return K::Point_3(p[0], p[1], p[2]);
  };
  if (s.triangles.empty()) return true;
  const auto& t = s.triangles.front();  // not collinear (clean() removed those)
  for (std::size_t i = 0; i < s.points.size(); ++i)
    if (!CGAL::coplanar(P(t[0]), P(t[1]), P(t[2]), P(static_cast<int>(i)))) return false;
  return true;
}

CleanSurface clean(const TriMesh3& s) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  CleanSurface out;
  std::map<std::array<double, 3>, int> index;
  std::vector<int> remap(s.points.size());
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    auto [it, inserted] = index.try_emplace(s.points[i], static_cast<int>(out.points.size()));
    if (inserted) out.points.push_back(s.points[i]);
    remap[i] = it->second;
  }
  for (const auto& t : s.triangles) {
    const std::array<int, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
    auto P = [&](int v) {
      const auto& p = out.points[static_cast<std::size_t>(v)];
      return K::Point_3(p[0], p[1], p[2]);
    };
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2] || CGAL::collinear(P(r[0]), P(r[1]), P(r[2]))) {
      ++out.dropped;
      continue;
    }
    out.triangles.push_back(r);
  }
  return out;
}

// In the child: TetGen -d; returns the number of intersecting faces it reports.
int run_tetgen_detection(const CleanSurface& s) {
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(s.points.size());
  in.pointlist = new REAL[s.points.size() * 3];
  for (std::size_t i = 0; i < s.points.size(); ++i)
    for (int c = 0; c < 3; ++c) in.pointlist[3 * i + c] = s.points[i][c];
  in.numberoffacets = static_cast<int>(s.triangles.size());
  in.facetlist = new tetgenio::facet[s.triangles.size()];
  for (std::size_t f = 0; f < s.triangles.size(); ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3];
    for (int v = 0; v < 3; ++v) facet.polygonlist[0].vertexlist[v] = s.triangles[f][v];
  }
  char switches[] = "dQ";
  tetrahedralize(switches, &in, &out);
  return out.numberoftrifaces;
}

}  // namespace

ConsistencyCheck check_surface_self_intersections(const TriMesh3& surface,
                                                  const std::string& name) {
  ConsistencyCheck c;
  c.name = "tetgen:" + name;
  const CleanSurface s = clean(surface);
  c.checked = s.triangles.size();
  if (s.triangles.empty()) {
    c.skipped = true;
    c.detail = "empty surface (" + std::to_string(s.dropped) + " degenerate triangles left out)";
    return c;
  }
  if (coplanar(s)) {
    // A flat surface (e.g. a level set of a linear field through grid nodes) cannot intersect
    // itself transversally, and TetGen cannot take it; said so rather than failed.
    c.skipped = true;
    c.detail = std::to_string(s.triangles.size()) +
               " triangles all in one plane: no 3D extent for TetGen (" +
               std::to_string(s.dropped) + " degenerate triangles left out)";
    return c;
  }
  int fds[2];
  if (pipe(fds) != 0) {
    c.passed = false;
    c.failures = 1;
    c.detail = std::string("cannot create a pipe: ") + std::strerror(errno);
    return c;
  }
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    // TetGen prints to stdout even with Q on some paths; keep the parent's output clean.
    if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(3);
    int result = -1;
    try {
      result = run_tetgen_detection(s);
    } catch (...) {
      result = -2;  // TetGen throws ints on errors it does not abort on
    }
    const ssize_t w = write(fds[1], &result, sizeof result);
    _exit(w == sizeof result ? 0 : 4);
  }
  close(fds[1]);
  if (pid < 0) {
    close(fds[0]);
    c.passed = false;
    c.failures = 1;
    c.detail = std::string("cannot fork for TetGen: ") + std::strerror(errno);
    return c;
  }
  int result = -1;
  const ssize_t r = read(fds[0], &result, sizeof result);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  std::ostringstream d;
  d << s.triangles.size() << " triangles, " << s.points.size() << " points ("
    << s.dropped << " degenerate triangles left out)";
  if (r != sizeof result || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    c.passed = false;
    c.failures = 1;
    c.worst = WIFSIGNALED(status) ? "TetGen crashed with signal " + std::to_string(WTERMSIG(status))
                                  : "TetGen did not report a result";
  } else if (result < 0) {
    c.passed = false;
    c.failures = 1;
    c.worst = "TetGen stopped with an error on this surface";
  } else {
    c.failures = static_cast<std::uint64_t>(result);
    c.passed = result == 0;
    d << "; TetGen -d: " << result << " intersecting faces";
    if (result) c.worst = std::to_string(result) + " faces reported intersecting by TetGen";
  }
  c.detail = d.str();
  return c;
}

}  // namespace tviv
