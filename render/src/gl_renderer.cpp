// GlRenderer: one frame's draw calls. The parts live in render/src/gl/: the OSMesa context and
// framebuffers (context), the shader programs by key (shader_programs; sources in
// render/shaders/), the CPU classification (cpu_classification), the persistent buffers
// (pt_buffers) and the moments resolve (moments).
#include "tviv/render/gl_renderer.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "gl/context.hpp"
#include "gl/cpu_classification.hpp"
#include "gl/moments.hpp"
#include "gl/pt_buffers.hpp"
#include "gl/shader_programs.hpp"

namespace tviv::render {

using namespace gl;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Tetrahedra per draw call: llvmpipe rasterises one batch (after glFlush) while the next is
// classified and set up. On the CPU path a batch's buffer ranges are never rewritten within a
// frame; on the geometry-shader path the indices go through a ring of kIndexRingSlots batches,
// a slot rewritten only after the fence of the draw that read it (the points stay whole: any
// batch may name any point). The ring holds 4 MB whatever the frame's size, where one range per
// tetrahedron held 16 B x 1.5 per tetrahedron (100 MB for a 4.2 M-tetrahedron step pair).
constexpr std::size_t kBatchTets = std::size_t(1) << 16;
constexpr std::size_t kIndexRingSlots = 4;
// CPU covering triangles: a batch of kCoverBatchTets tetrahedra per ring slot (up to 6 corners
// of 76 B each: 14.9 MB a slot), written in chunks of kCoverChunkTets, each chunk's corners packed
// from the chunk's own start so that the chunks are filled in parallel and drawn in order by one
// glMultiDrawArrays (same corners in the same order at any thread count).
constexpr std::size_t kCoverBatchTets = std::size_t(1) << 15;
constexpr std::size_t kCoverChunkTets = 1024;
constexpr std::size_t kCoverChunks = kCoverBatchTets / kCoverChunkTets;
// A quadrilateral silhouette is drawn as two triangles instead of one covering triangle when the
// covering triangle would shade more than this many pixels outside it: on llvmpipe a triangle
// costs about as much as 13 fragments (bench/RESULTS.md, session 8), so below that the extra
// fragments are cheaper than the second triangle. (Speed only: both cover the silhouette.)
constexpr double kSplitQuadExtraPixels = 16.0;
constexpr int kMaxKnots = kMaxShaderKnots;

}  // namespace

struct GlRenderer::Impl {
  OsMesaContext context;  // first: destroyed last, after every object made in it
  int width = 0, height = 0;
  Framebuffers framebuffers;
  ShaderPrograms programs;
  PtBuffers buffers;
  std::vector<float> readback;
  std::vector<glm::dvec3> ndc;  // CPU covering triangles: every point of the frame in NDC
  // The index ring's fences (geometry-shader path): slot k's last draw, or 0.
  std::array<GLsync, kIndexRingSlots> ring_fence{};
  std::size_t ring_next = 0;
  void wait_ring_slot(std::size_t slot) {
    if (!ring_fence[slot]) return;
    glClientWaitSync(ring_fence[slot], GL_SYNC_FLUSH_COMMANDS_BIT, GLuint64(60) * 1000000000);
    glDeleteSync(ring_fence[slot]);
    ring_fence[slot] = nullptr;
  }
  void clear_ring() {
    for (GLsync& f : ring_fence)
      if (f) glDeleteSync(f), f = nullptr;
    ring_next = 0;
  }
};

GlRenderer::GlRenderer(int width, int height) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw std::invalid_argument("GlRenderer: image size out of range");
  impl_ = std::make_unique<Impl>();
  Impl& g = *impl_;
  g.width = width;
  g.height = height;
  g.framebuffers.make(width, height);
  g.programs.build();
  g.buffers.create();
  glProvokingVertex(GL_FIRST_VERTEX_CONVENTION);  // flat attributes come from the thick vertex
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("OpenGL setup failed");
}

GlRenderer::~GlRenderer() {
  impl_->context.make_current();
  impl_->clear_ring();
  impl_->framebuffers.release();
  impl_->programs.release();
  impl_->buffers.release();
}

const GlInfo& GlRenderer::info() const { return impl_->context.info(); }
int GlRenderer::width() const { return impl_->width; }
int GlRenderer::height() const { return impl_->height; }

void GlRenderer::resize(int width, int height) {
  if (width == impl_->width && height == impl_->height) return;
  impl_->context.make_current();
  impl_->width = width;
  impl_->height = height;
  impl_->framebuffers.make(width, height);
}

void GlRenderer::render(const DrawList& list, const Camera& camera, ImageF& image, PtStats* stats) {
  Impl& g = *impl_;
  if (camera.width != g.width || camera.height != g.height)
    throw std::invalid_argument("GlRenderer::render: camera size differs from the renderer's");
  PtStats local_stats;
  PtStats& st = stats ? *stats : local_stats;
  st = PtStats{};
  g.context.make_current();
  // Every position sent to OpenGL is relative to the camera's target, subtracted in double, and
  // so is the camera: float world coordinates of a grid at 2^30 would be rounded to 128 units
  // (and a 1e-9 cell far from the origin to nothing). What is visible lies around the target, so
  // the differences are as small as the view and float keeps them to its relative precision.
  const glm::dvec3 centre = camera.target;
  Camera local_camera = camera;
  local_camera.eye -= centre;
  local_camera.target = glm::dvec3(0.0);
  const glm::dmat4 vp = local_camera.view_proj();
  const glm::mat4 vpf(vp);
  const bool perspective = camera.projection == Projection::perspective;
  const bool use_ray =
      list.variant == PtVariant::ray || (list.variant == PtVariant::exact && perspective);
  // cpu_covering takes the CPU's covering triangles for the orthographic ray variant, else the
  // geometry shader (program_key).
  const bool cover_cpu = program_key(list.variant, list.classification, camera.projection, 0).path ==
                         PtPath::cpu_covering_triangle;
  const bool gs = list.classification != PtClassification::cpu && !cover_cpu;
  // The ray variant on the covering-triangle paths interpolates what is affine in the pixel
  // instead of intersecting per fragment: orthographic, the ray parameters at the four face
  // planes; perspective, the barycentric rates along the ray (the eye's barycentrics are flat).
  const bool ray_gs = use_ray && (gs || cover_cpu), ortho_ray = ray_gs && !perspective;
  // The accumulation passes: moments of the colour map's pieces where they apply (gl/moments.hpp),
  // else one pass with the colour in the shader.
  MomentPlan plan = ray_gs ? plan_moments(list) : MomentPlan{};
  if (plan.passes.empty()) plan.passes.push_back(MomentPass{});
  const bool grouped = !plan.order.empty();  // tetrahedra drawn in pass order, not mesh order
  st.moment_pieces = plan.moment_pieces();

  glViewport(0, 0, g.width, g.height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE);
  glBlendEquation(list.compositing == Compositing::maximum ? GL_MAX : GL_FUNC_ADD);
  glClearColor(0, 0, 0, 0);

  // Camera frame for the ray variant.
  const glm::dvec3 fwd = local_camera.forward();
  const glm::dvec3 right = glm::normalize(glm::cross(fwd, camera.up));
  const glm::dvec3 up = glm::cross(right, fwd);
  const double aspect = double(camera.width) / camera.height;
  const double half_h = perspective ? std::tan(glm::radians(camera.fovy_degrees) / 2.0)
                                    : camera.ortho_half_height;
  // Orthographic rays start on the near plane (so s >= 0 inside the view volume).
  const glm::dvec3 ray_eye =
      perspective ? local_camera.eye : local_camera.eye + fwd * camera.near_plane;

  // Every volume of the frame gets its own range of the persistent buffers, so no range is
  // rewritten while a draw that reads it may still be queued.
  std::size_t total_tets = 0, total_points = 0;
  std::vector<std::size_t> tet_offsets, point_offsets;
  for (const VolumeItem& item : list.volumes) {
    const ThickTetMesh& mesh = *item.mesh;
    if (mesh.t.size() != mesh.points.size() || mesh.dt.size() != mesh.points.size())
      throw std::invalid_argument("ThickTetMesh: t and dt need one value per point");
    tet_offsets.push_back(total_tets);
    point_offsets.push_back(total_points);
    total_tets += mesh.tets.size();
    total_points += mesh.points.size();
  }
  if (cover_cpu) {
    g.buffers.reserve_cover(kIndexRingSlots * kCoverBatchTets * kCoverVerticesPerTet);
    if (g.ndc.size() < total_points) g.ndc.resize(total_points);
  } else if (gs) {
    if (total_points > std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("GlRenderer: too many points for 32-bit indices");
    g.buffers.reserve_gs(total_points, kIndexRingSlots * kBatchTets);  // the ring, whatever the frame
  } else {
    if (total_tets * kVerticesPerTet > std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("GlRenderer: too many tetrahedra for 32-bit indices");
    g.buffers.reserve_cpu(total_tets, use_ray);
  }

  Clock::time_point t0;
  auto set_uniforms = [&](GLuint program, const VolumeItem& item, const MomentPass& pass,
                          std::size_t tet_offset) {
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "u_vp"), 1, GL_FALSE, glm::value_ptr(vpf));
    glUniform1f(glGetUniformLocation(program, "u_tau"), float(item.tau));
    const int knots = std::min<int>(kMaxKnots, int(item.colours.colours.size()));
    std::vector<float> kt(kMaxKnots, 0.0f), kc(kMaxKnots * 3, 1.0f);
    for (int i = 0; i < knots; ++i) {
      kt[i] = i < int(item.colours.times.size()) ? float(item.colours.times[i]) : 0.0f;
      for (int c = 0; c < 3; ++c) kc[i * 3 + c] = item.colours.colours[i][c];
    }
    std::vector<float> kinv(kMaxKnots, 0.0f);
    for (int i = 0; i + 1 < knots; ++i) {
      const double width = double(kt[i + 1]) - double(kt[i]);
      kinv[i] = width > 0 ? float(1.0 / width) : 1e30f;  // equal knots: a step
    }
    glUniform1fv(glGetUniformLocation(program, "u_knot_inv"), kMaxKnots, kinv.data());
    glUniform1i(glGetUniformLocation(program, "u_knots"), std::max(1, knots));
    glUniform1fv(glGetUniformLocation(program, "u_knot_t"), kMaxKnots, kt.data());
    glUniform3fv(glGetUniformLocation(program, "u_knot_c"), kMaxKnots, kc.data());
    glUniform1f(glGetUniformLocation(program, "u_piece_split"), pass.piece_split);
    if (ortho_ray) {
      // NDC depth per world unit along the view direction (row 2 of the view-projection).
      const double depth_rate = vp[0][2] * fwd.x + vp[1][2] * fwd.y + vp[2][2] * fwd.z;
      glUniform1f(glGetUniformLocation(program, "u_dt_scale"),
                  float(item.tau / std::abs(depth_rate)));
    } else if (use_ray) {
      const glm::vec3 e(ray_eye), f(fwd), r(right * half_h * aspect), u(up * half_h);
      glUniform3fv(glGetUniformLocation(program, "u_eye"), 1, glm::value_ptr(e));
      glUniform3fv(glGetUniformLocation(program, "u_forward"), 1, glm::value_ptr(f));
      glUniform3fv(glGetUniformLocation(program, "u_right"), 1, glm::value_ptr(r));
      glUniform3fv(glGetUniformLocation(program, "u_up"), 1, glm::value_ptr(u));
      glUniform2f(glGetUniformLocation(program, "u_viewport"), float(g.width), float(g.height));
      glUniform1i(glGetUniformLocation(program, "u_ortho"), perspective ? 0 : 1);
      if (list.classification == PtClassification::cpu) glBindBufferRange(GL_SHADER_STORAGE_BUFFER, 0, g.buffers.ssbo.id,
                                 GLintptr(tet_offset * sizeof(RayTet)),
                                 GLsizeiptr(std::max<std::size_t>(1, item.mesh->tets.size()) * sizeof(RayTet)));
    }
  };
  auto write_points = [&](std::size_t v) {
    const ThickTetMesh& mesh = *list.volumes[v].mesh;
    const glm::dvec3 shift = mesh_shift(mesh, centre);
    t0 = Clock::now();
    if (cover_cpu) {
      glm::dvec3* ndc = g.ndc.data() + point_offsets[v];
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.points.size(), 16384),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                            const glm::dvec4 c = vp * glm::dvec4(relative_to(mesh.points[i], shift), 1.0);
                            ndc[i] = glm::dvec3(c) / c.w;
                          }
                        });
      st.classify_s += seconds_since(t0);
      return;
    }
    GsPoint* pts = g.buffers.gs_vbo.as<GsPoint>() + point_offsets[v];
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.points.size(), 16384),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          const glm::dvec3 q = relative_to(mesh.points[i], shift);
                          pts[i] = GsPoint{float(q.x), float(q.y), float(q.z),
                                           float(mesh.t[i]), float(mesh.dt[i])};
                        }
                      });
    st.classify_s += seconds_since(t0);
  };
  // Geometry shader: four indices per tetrahedron, positions [begin, end) of the volume's draw
  // order (plan.order, or the mesh's), in batches that llvmpipe rasterises while the next is
  // written.
  auto draw_gs = [&](std::size_t v, std::size_t begin, std::size_t end) {
    const ThickTetMesh& mesh = *list.volumes[v].mesh;
    const std::uint32_t point_offset = std::uint32_t(point_offsets[v]);
    const std::uint32_t* order = grouped ? plan.order[v].data() : nullptr;
    for (std::size_t first = begin; first < end; first += kBatchTets) {
      const std::size_t count = std::min(kBatchTets, end - first);
      const std::size_t slot = g.ring_next++ % kIndexRingSlots;
      t0 = Clock::now();
      g.wait_ring_slot(slot);
      std::uint32_t* idx = g.buffers.gs_ebo.as<std::uint32_t>() + slot * kBatchTets * 4;
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 16384),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                            const auto& tet = mesh.tets[order ? order[first + i] : first + i];
                            for (int k = 0; k < 4; ++k)
                              idx[i * 4 + k] = std::uint32_t(tet[k] + point_offset);
                          }
                        });
      st.classify_s += seconds_since(t0);
      t0 = Clock::now();
      glDrawElements(GL_LINES_ADJACENCY, GLsizei(count * 4), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(slot * kBatchTets * 4 * sizeof(std::uint32_t)));
      g.ring_fence[slot] = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
      glFlush();
      st.upload_draw_s += seconds_since(t0);
    }
    // The triangle count is decided in the shader; it is not read back (a query would stall).
  };
  // CPU covering triangles: positions [begin, end) of the volume's draw order, a batch per ring
  // slot, drawn while the next is written.
  const double split_area =  // a pixel has NDC area (2 / width) (2 / height)
      kSplitQuadExtraPixels * 4.0 / (double(g.width) * double(g.height));
  auto draw_cover = [&](std::size_t v, std::size_t begin, std::size_t end) {
    const VolumeItem& item = list.volumes[v];
    const ThickTetMesh& mesh = *item.mesh;
    const glm::dvec3* ndc = g.ndc.data() + point_offsets[v];
    const std::uint32_t* order = grouped ? plan.order[v].data() : nullptr;
    const double depth_rate = vp[0][2] * fwd.x + vp[1][2] * fwd.y + vp[2][2] * fwd.z;
    const double dt_scale = item.tau / std::abs(depth_rate);
    std::array<GLint, kCoverChunks> firsts;
    std::array<GLsizei, kCoverChunks> counts;
    for (std::size_t first = begin; first < end; first += kCoverBatchTets) {
      const std::size_t count = std::min(kCoverBatchTets, end - first);
      const std::size_t chunks = (count + kCoverChunkTets - 1) / kCoverChunkTets;
      const std::size_t slot = g.ring_next++ % kIndexRingSlots;
      t0 = Clock::now();
      g.wait_ring_slot(slot);
      const std::size_t slot_vertex = slot * kCoverBatchTets * kCoverVerticesPerTet;
      CoverVertex* corners = g.buffers.cover_vbo.as<CoverVertex>() + slot_vertex;
      tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
        const std::size_t chunk_first = c * kCoverChunkTets;
        const std::size_t chunk_end = std::min(count, chunk_first + kCoverChunkTets);
        CoverVertex* out = corners + chunk_first * kCoverVerticesPerTet;
        int n = 0;
        for (std::size_t i = chunk_first; i != chunk_end; ++i) {
          const auto& tet = mesh.tets[order ? order[first + i] : first + i];
          CoverInput in;
          for (int k = 0; k < 4; ++k) {
            in.ndc[k] = ndc[tet[k]];
            in.t[k] = mesh.t[tet[k]];
            in.dt[k] = mesh.dt[tet[k]];
          }
          n += cover_tet(in, dt_scale, split_area, out + n);
        }
        firsts[c] = GLint(slot_vertex + chunk_first * kCoverVerticesPerTet);
        counts[c] = GLsizei(n);
      });
      st.classify_s += seconds_since(t0);
      for (std::size_t c = 0; c < chunks; ++c) st.triangles += std::size_t(counts[c]) / 3;
      t0 = Clock::now();
      glMultiDrawArrays(GL_TRIANGLES, firsts.data(), counts.data(), GLsizei(chunks));
      g.ring_fence[slot] = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
      glFlush();
      st.upload_draw_s += seconds_since(t0);
    }
  };
  auto draw_cpu = [&](std::size_t v) {
    const ThickTetMesh& mesh = *list.volumes[v].mesh;
    const std::size_t tet_offset = tet_offsets[v], n = mesh.tets.size();
    const glm::dvec3 shift = mesh_shift(mesh, centre);
    glBindVertexArray(g.buffers.vao);
    PtVertex* verts = g.buffers.vbo.as<PtVertex>() + tet_offset * kVerticesPerTet;
    std::uint32_t* idx = g.buffers.ebo.as<std::uint32_t>() + tet_offset * kIndicesPerTet;
    RayTet* rays = use_ray ? g.buffers.ssbo.as<RayTet>() + tet_offset : nullptr;
    for (std::size_t first = 0; first < n; first += kBatchTets) {
      const std::size_t count = std::min(kBatchTets, n - first);
      t0 = Clock::now();
      std::atomic<std::size_t> triangles{0};
      tbb::parallel_for(tbb::blocked_range<std::size_t>(first, first + count, 4096),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          std::size_t local = 0;
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                            local += std::size_t(classify_tet(
                                mesh, i, shift, vp, std::uint32_t(i),
                                std::uint32_t(tet_offset + i), verts + i * kVerticesPerTet,
                                idx + i * kIndicesPerTet));
                            if (rays) ray_tet(mesh, i, shift, rays[i]);
                          }
                          triangles += local;
                        });
      st.triangles += triangles.load();
      st.classify_s += seconds_since(t0);
      t0 = Clock::now();
      glDrawElements(GL_TRIANGLES, GLsizei(count * kIndicesPerTet), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>((tet_offset + first) * kIndicesPerTet *
                                                   sizeof(std::uint32_t)));
      glFlush();
      st.upload_draw_s += seconds_since(t0);
    }
  };

  for (const VolumeItem& item : list.volumes) st.tets += item.mesh->tets.size();
  if (grouped)  // every pass may draw from every volume: all points first
    for (std::size_t v = 0; v < list.volumes.size(); ++v) write_points(v);
  if (image.width != g.width || image.height != g.height) image = ImageF(g.width, g.height);
  bool first_pass = true;
  for (std::size_t p = 0; p < plan.passes.size(); ++p) {
    const MomentPass& pass = plan.passes[p];
    if (grouped && plan.pass_tets(p) == 0) continue;
    const GLuint program = g.programs.pt(
        program_key(list.variant, list.classification, camera.projection, pass.pieces));
    glBindFramebuffer(GL_FRAMEBUFFER, g.framebuffers.fbo(pass.pieces == 1 ? Framebuffers::rg32f
                                                                          : Framebuffers::rgba32f));
    glClear(GL_COLOR_BUFFER_BIT);
    for (std::size_t v = 0; v < list.volumes.size(); ++v) {
      const VolumeItem& item = list.volumes[v];
      set_uniforms(program, item, pass, tet_offsets[v]);
      if (cover_cpu) {
        glBindVertexArray(g.buffers.cover_vao);
        if (grouped) {
          draw_cover(v, plan.pass_begin[v][p], plan.pass_begin[v][p + 1]);
          if (pass.pieces == 0) st.shader_colour_tets += plan.pass_begin[v][p + 1] - plan.pass_begin[v][p];
        } else {
          write_points(v);
          draw_cover(v, 0, item.mesh->tets.size());
        }
        continue;
      }
      if (!gs) {
        draw_cpu(v);
        continue;
      }
      glBindVertexArray(g.buffers.gs_vao);
      if (grouped) {
        draw_gs(v, plan.pass_begin[v][p], plan.pass_begin[v][p + 1]);
        if (pass.pieces == 0) st.shader_colour_tets += plan.pass_begin[v][p + 1] - plan.pass_begin[v][p];
      } else {
        write_points(v);
        draw_gs(v, 0, item.mesh->tets.size());
      }
    }

    // Boundary surfaces (never with moments): each crossing adds opacity_depth x shade to the
    // optical depth.
    for (const SurfaceItem& item : list.surfaces) {
      const TriMesh3& mesh = *item.mesh;
      std::vector<float> buf(mesh.triangles.size() * 12);
      const glm::dvec3 shift = mesh_shift(mesh, centre);
      tbb::parallel_for(std::size_t(0), mesh.triangles.size(), [&](std::size_t i) {
        const auto& tri = mesh.triangles[i];
        glm::dvec3 q[3];
        for (int k = 0; k < 3; ++k) q[k] = relative_to(mesh.points[tri[k]], shift);
        const glm::dvec3 nrm = glm::cross(q[1] - q[0], q[2] - q[0]);
        const double len = glm::length(nrm);
        const double shade = len > 0 ? 0.3 + 0.7 * std::abs(glm::dot(nrm / len, fwd)) : 0.0;
        for (int k = 0; k < 3; ++k) {
          float* vtx = &buf[i * 12 + k * 4];
          vtx[0] = float(q[k].x), vtx[1] = float(q[k].y), vtx[2] = float(q[k].z);
          vtx[3] = float(shade * item.opacity_depth);
        }
      });
      t0 = Clock::now();
      glUseProgram(g.programs.surface());
      glUniformMatrix4fv(glGetUniformLocation(g.programs.surface(), "u_vp"), 1, GL_FALSE,
                         glm::value_ptr(vpf));
      glUniform3f(glGetUniformLocation(g.programs.surface(), "u_colour"), item.colour[0],
                  item.colour[1], item.colour[2]);
      glBindVertexArray(g.buffers.surface_vao);
      glBindBuffer(GL_ARRAY_BUFFER, g.buffers.surface_vbo);
      glBufferData(GL_ARRAY_BUFFER, buf.size() * sizeof(float), buf.data(), GL_STREAM_DRAW);
      glDrawArrays(GL_TRIANGLES, 0, GLsizei(mesh.triangles.size() * 3));
      st.surface_triangles += mesh.triangles.size();
      st.upload_draw_s += seconds_since(t0);
    }

    t0 = Clock::now();
    glFinish();
    g.clear_ring();  // every draw has completed
    st.upload_draw_s += seconds_since(t0);
    t0 = Clock::now();
    const int channels = pass.pieces == 1 ? 2 : 4;
    g.readback.resize(std::size_t(g.width) * g.height * channels);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, g.width, g.height, channels == 2 ? GL_RG : GL_RGBA, GL_FLOAT,
                 g.readback.data());
    resolve_pass(g.readback, g.width, g.height, list.volumes.empty() ? ColorMap{} : list.volumes.front().colours,
                 pass, first_pass, image);
    st.readback_s += seconds_since(t0);
    ++st.passes;
    first_pass = false;
  }
  if (first_pass) std::fill(image.data.begin(), image.data.end(), 0.0f);  // (no pass drew)
  glBindVertexArray(0);
  if (const GLenum err = glGetError(); err != GL_NO_ERROR)
    throw std::runtime_error("OpenGL error " + std::to_string(err) + " while rendering");
}

ImageF GlRenderer::render(const DrawList& list, const Camera& camera, PtStats* stats) {
  ImageF image;
  render(list, camera, image, stats);
  return image;
}

}  // namespace tviv::render
