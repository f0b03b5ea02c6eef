// Drawing and projecting on every rank (distributed.hpp, the contract): each rank consumes its
// own block of step pairs through the pipeline (DistributedRun::local_source), and only what
// the one-process run combines across pairs moves to rank 0: the pairs' depth images (added
// there in pair order, so the frame is the one-process frame bit for bit) or, for tviv
// project, the per-pair check reports (merged there in pair order).
#include <zlib.h>

#include <cstring>
#include <stdexcept>

#include "cli.hpp"
#include "distributed.hpp"
#include "scene_canvas.hpp"
#include "scene_runner.hpp"
#include "tviv/core/error.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::cli {

namespace {

constexpr int kTagImages = 16;

// Bytes of plain values (the ranks run the same binary on the same kind of machine).
struct Bytes {
  std::vector<std::uint8_t> data;
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    data.insert(data.end(), p, p + sizeof(T));
  }
  void put_bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    data.insert(data.end(), b, b + n);
  }
};

struct Reader {
  const std::vector<std::uint8_t>& data;
  std::size_t at = 0;
  void take(void* out, std::size_t n) {
    if (at + n > data.size()) throw std::runtime_error("distributed: truncated image message");
    std::memcpy(out, data.data() + at, n);
    at += n;
  }
  template <class T>
  T get() {
    T v;
    take(&v, sizeof v);
    return v;
  }
};

std::vector<std::uint8_t> deflate_bytes(const std::vector<std::uint8_t>& raw) {
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> out(size);
  // Level 1: most of a depth image outside its box is already cropped; what remains is floats.
  if (compress2(out.data(), &size, raw.data(), static_cast<uLong>(raw.size()), 1) != Z_OK)
    throw std::runtime_error("distributed: zlib could not compress a depth image");
  out.resize(size);
  return out;
}

std::vector<std::uint8_t> inflate_bytes(const std::uint8_t* data, std::size_t size, std::size_t raw_size) {
  std::vector<std::uint8_t> out(raw_size);
  uLongf n = static_cast<uLongf>(raw_size);
  if (uncompress(out.data(), &n, data, static_cast<uLong>(size)) != Z_OK || n != raw_size)
    throw std::runtime_error("distributed: a depth image did not decompress");
  return out;
}

// A pixel is empty when all four of its floats are +0.0 bit for bit: adding (or taking the
// maximum with) +0.0 leaves every accumulated value as it is, so cropping such pixels away and
// adding the box alone gives the bits of adding the whole image.
bool empty_pixel(const float* p) {
  static constexpr float zero[4] = {0, 0, 0, 0};
  return std::memcmp(p, zero, sizeof zero) == 0;
}

// One piece's depth image as a record: canvas, target, size, box [x0, x1) x [y0, y1), floats.
std::vector<std::uint8_t> image_record(std::size_t canvas, int target, const render::ImageF& image) {
  int x0 = image.width, x1 = 0, y0 = image.height, y1 = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (!empty_pixel(image.pixel(x, y))) {
        x0 = std::min(x0, x), x1 = std::max(x1, x + 1), y0 = std::min(y0, y), y1 = std::max(y1, y + 1);
      }
  if (x1 <= x0 || y1 <= y0) x0 = x1 = y0 = y1 = 0;
  Bytes b;
  b.put<std::uint32_t>(static_cast<std::uint32_t>(canvas));
  b.put<std::int32_t>(target);
  for (int v : {image.width, image.height, x0, x1, y0, y1}) b.put<std::int32_t>(v);
  for (int y = y0; y < y1; ++y)
    b.put_bytes(image.pixel(x0, y), std::size_t(x1 - x0) * 4 * sizeof(float));
  return b.data;
}

struct ImageRecord {
  std::size_t canvas = 0;
  int target = -1;
  render::ImageF image;
};

ImageRecord read_image_record(const std::vector<std::uint8_t>& raw) {
  Reader r{raw};
  ImageRecord out;
  out.canvas = r.get<std::uint32_t>();
  out.target = r.get<std::int32_t>();
  const int w = r.get<std::int32_t>(), h = r.get<std::int32_t>();
  const int x0 = r.get<std::int32_t>(), x1 = r.get<std::int32_t>();
  const int y0 = r.get<std::int32_t>(), y1 = r.get<std::int32_t>();
  if (w <= 0 || h <= 0 || x0 < 0 || x1 > w || y0 < 0 || y1 > h || x1 < x0 || y1 < y0)
    throw std::runtime_error("distributed: a depth image record is malformed");
  out.image = render::ImageF(w, h);
  for (int y = y0; y < y1; ++y) r.take(out.image.pixel(x0, y), std::size_t(x1 - x0) * 4 * sizeof(float));
  return out;
}

// What a rank drew for rank 0: its pieces' records in drawing order (pair order; per pair the
// canvases in order), compressed as they come so that a block of pairs is held small.
struct RankDrawing {
  struct Piece {
    std::uint64_t raw_size = 0;
    std::vector<std::uint8_t> compressed;
  };
  std::vector<Piece> pieces;
  std::uint64_t raw_bytes = 0, full_bytes = 0;  // cropped records; the whole images
};

}  // namespace

bool draws_on_every_rank(const render::Scene& scene) {
  const bool auto_reference_tau = !(scene.tau > 0) && scene.tau_reference;
  return scene.volume && !scene.preview && !scene.needs_boundaries() && !auto_reference_tau;
}

void share_scene_drawing(DistributedRun& run, SceneRunOptions& options) {
  const World& world = run.world();
  options.source = run.local_source();
  if (!world.root()) options.progress = false;  // one progress line, rank 0's
  auto drawing = std::make_shared<RankDrawing>();
  // Rank 0's pairs come first in pair order: it adds them as it draws them; the others record.
  options.share_canvas = [drawing, &world](std::size_t canvas, SceneCanvas& c) {
    if (world.root()) return;
    c.record_pieces([drawing, canvas](int target, const render::ImageF& depth) {
      RankDrawing::Piece p;
      const std::vector<std::uint8_t> raw = image_record(canvas, target, depth);
      p.raw_size = raw.size();
      p.compressed = deflate_bytes(raw);
      drawing->raw_bytes += raw.size();
      drawing->full_bytes += depth.data.size() * sizeof(float);
      drawing->pieces.push_back(std::move(p));
    });
  };
  DistributedRun* r = &run;
  options.after_stream = [drawing, r](std::vector<std::unique_ptr<SceneCanvas>>& canvases,
                                      nlohmann::json& counts) {
    const World& world = r->world();
    // Every rank drew its pairs (or failed: then its error line, once, and every rank's exit).
    const World::Agreement agreed = world.agree(kExitOk, "", false);
    if (agreed.code != kExitOk || agreed.final_seen) throw ReportedFailure{agreed.code, agreed.final_seen};
    const std::uint64_t simplices = counts.value("simplices", std::uint64_t{0});
    const std::uint64_t tets = counts.value("tets", std::uint64_t{0});
    if (!world.root()) {
      Bytes b;
      b.put<std::uint64_t>(simplices);
      b.put<std::uint64_t>(tets);
      b.put<std::uint64_t>(drawing->pieces.size());
      b.put<std::uint64_t>(drawing->raw_bytes);
      b.put<std::uint64_t>(drawing->full_bytes);
      for (const auto& p : drawing->pieces) {
        b.put<std::uint64_t>(p.raw_size);
        b.put<std::uint64_t>(p.compressed.size());
        b.put_bytes(p.compressed.data(), p.compressed.size());
      }
      drawing->pieces.clear();
      world.send(0, kTagImages, b.data);
      r->gather_figures();
      throw RankDone{};
    }
    std::vector<nlohmann::json> per_rank(static_cast<std::size_t>(world.size()));
    per_rank[0] = {{"images", 0}, {"bytes_sent", 0}};
    std::uint64_t all_simplices = simplices, all_tets = tets, sent = 0, images = 0;
    for (int from = 1; from < world.size(); ++from) {
      const std::vector<std::uint8_t> message = world.receive(from, kTagImages);
      Reader m{message};
      all_simplices += m.get<std::uint64_t>();
      all_tets += m.get<std::uint64_t>();
      const auto n = m.get<std::uint64_t>(), raw = m.get<std::uint64_t>(), full = m.get<std::uint64_t>();
      for (std::uint64_t i = 0; i < n; ++i) {
        const auto raw_size = m.get<std::uint64_t>(), size = m.get<std::uint64_t>();
        if (m.at + size > message.size()) throw std::runtime_error("distributed: truncated image message");
        const ImageRecord rec = read_image_record(inflate_bytes(message.data() + m.at, size, raw_size));
        m.at += size;
        canvases.at(rec.canvas)->add_piece(rec.target, rec.image);
      }
      per_rank[static_cast<std::size_t>(from)] = {
          {"images", n}, {"bytes_sent", message.size()}, {"bytes_cropped", raw}, {"bytes_whole_images", full}};
      sent += message.size();
      images += n;
    }
    counts["simplices"] = all_simplices;
    if (counts.contains("tets")) counts["tets"] = all_tets;
    r->gather_figures();
    r->add_stage_figures(
        "drawing", std::move(per_rank),
        {{"method", "each rank draws its pairs; rank 0 adds every pair's depth image in pair order "
                    "(its own as it draws them, then each rank's, cropped to the nonzero box, zlib)"},
         {"images_received", images},
         {"bytes_sent", sent}});
  };
}

// --- tviv project ---

namespace {

constexpr int kTagTemporary = 17, kTagChecks = 18;

// A check report as CBOR (doubles kept bit for bit).
nlohmann::json check_json(const CheckReport& r) {
  return {{"name", r.name}, {"passed", r.passed}, {"skipped", r.skipped}, {"checked", r.checked},
          {"failures", r.failures}, {"skipped_items", r.skipped_items}, {"counts", r.counts},
          {"detail", r.detail}, {"worst", r.worst}, {"worst_kind", r.worst_kind},
          {"worst_index", r.worst_index}, {"worst_cell", r.worst_cell},
          {"worst_value", r.worst_value}, {"worst_ratio", r.worst_ratio},
          {"max_relative_error", r.max_relative_error}, {"fraction", r.fraction}};
}

CheckReport check_from_json(const nlohmann::json& j) {
  CheckReport r;
  r.name = j.at("name");
  r.passed = j.at("passed");
  r.skipped = j.at("skipped");
  r.checked = j.at("checked");
  r.failures = j.at("failures");
  r.skipped_items = j.at("skipped_items");
  r.counts = j.at("counts").get<std::map<std::string, std::uint64_t>>();
  r.detail = j.at("detail");
  r.worst = j.at("worst");
  r.worst_kind = j.at("worst_kind");
  r.worst_index = j.at("worst_index");
  r.worst_cell = j.at("worst_cell");
  r.worst_value = j.at("worst_value");
  r.worst_ratio = j.at("worst_ratio");
  r.max_relative_error = j.at("max_relative_error");
  r.fraction = j.at("fraction");
  return r;
}

}  // namespace

std::unique_ptr<PieceCollectionWriter> shared_piece_writer(const DistributedRun& run,
                                                           const std::string& pvd,
                                                           std::size_t pair_count) {
  const World& world = run.world();
  std::unique_ptr<PieceCollectionWriter> writer;
  int code = kExitOk;
  std::string line;
  if (world.root()) {
    try {
      writer = std::make_unique<PieceCollectionWriter>(pvd);
    } catch (const InputError& e) {
      code = kExitBadInput;
      line = std::string("tviv: ") + e.what();
    }
  }
  const World::Agreement agreed = world.agree(code, line, false);
  if (agreed.code != kExitOk || agreed.final_seen) throw ReportedFailure{agreed.code, agreed.final_seen};
  if (world.root()) {
    const std::string folder = writer->temporary_folder().string();
    const std::vector<std::uint8_t> bytes(folder.begin(), folder.end());
    for (int r = 1; r < world.size(); ++r) world.send(r, kTagTemporary, bytes);
    return writer;
  }
  const std::vector<std::uint8_t> bytes = world.receive(0, kTagTemporary);
  return PieceCollectionWriter::join(pvd, std::string(bytes.begin(), bytes.end()),
                                     rank_pairs(pair_count, world.rank(), world.size()).first);
}

void gather_projection(DistributedRun& run, std::vector<RecordedCheck>& recorded,
                       const std::function<void(std::size_t, const CheckReport&, std::int64_t)>& merge,
                       ProjectCounts& mine) {
  const World& world = run.world();
  const World::Agreement agreed = world.agree(kExitOk, "", false);
  if (agreed.code != kExitOk || agreed.final_seen) throw ReportedFailure{agreed.code, agreed.final_seen};
  if (!world.root()) {
    nlohmann::json checks = nlohmann::json::array();
    for (const RecordedCheck& c : recorded) checks.push_back({c.check, check_json(c.report), c.offset});
    const std::vector<std::uint8_t> cbor = nlohmann::json::to_cbor(checks);
    Bytes b;
    b.put(mine);
    b.put<std::uint64_t>(cbor.size());
    b.put_bytes(cbor.data(), cbor.size());
    world.send(0, kTagChecks, b.data);
    run.gather_figures();
    throw RankDone{};
  }
  std::vector<nlohmann::json> per_rank(static_cast<std::size_t>(world.size()));
  per_rank[0] = {{"pieces_written", mine.pieces}, {"bytes_sent", 0}};
  std::uint64_t sent = 0;
  for (int from = 1; from < world.size(); ++from) {
    const std::vector<std::uint8_t> message = world.receive(from, kTagChecks);
    Reader m{message};
    const auto theirs = m.get<ProjectCounts>();
    const auto size = m.get<std::uint64_t>();
    if (m.at + size > message.size()) throw std::runtime_error("distributed: truncated check message");
    const nlohmann::json checks =
        nlohmann::json::from_cbor(message.begin() + static_cast<std::ptrdiff_t>(m.at),
                                  message.begin() + static_cast<std::ptrdiff_t>(m.at + size));
    for (const auto& c : checks) merge(c.at(0).get<std::size_t>(), check_from_json(c.at(1)), c.at(2).get<std::int64_t>());
    accumulate(mine.stats, theirs.stats);
    mine.shortcut_differences += theirs.shortcut_differences;
    mine.constant_cells += theirs.constant_cells;
    per_rank[static_cast<std::size_t>(from)] = {
        {"pieces_written", theirs.pieces}, {"checks_sent", checks.size()}, {"bytes_sent", message.size()}};
    sent += message.size();
  }
  run.gather_figures();
  run.add_stage_figures(
      "projecting", std::move(per_rank),
      {{"method", "each rank projects, checks and writes its pairs' pieces into rank 0's temporary "
                  "folder; rank 0 merges the per-pair check reports in pair order and writes the .pvd"},
       {"bytes_sent", sent}});
}

}  // namespace tviv::cli
