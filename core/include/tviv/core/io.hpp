#pragma once
// Reading and writing grids with their arrays, and opening time series.
//
// Formats, chosen by extension unless ReadOptions::format says otherwise:
//   .vti .vts .vtu (VTK XML: ascii, inline base64, appended raw/base64, zlib, UInt32/UInt64
//   headers), .vtk (legacy: STRUCTURED_POINTS, STRUCTURED_GRID, UNSTRUCTURED_GRID; ASCII and
//   binary), PLOT3D (grid + Q or function file; a pair is written "GRID.xyz+SOLUTION.q"), .nrrd /
//   .nhdr (raw and gzip), .raw (dims and type given in ReadOptions).
// PLOT3D files are recognised by .xyz .x .g .grid .bin (grid) and .q .f .fun (solution), or by
// a "GRID+SOLUTION" spec. VTK cells: tetrahedra are read, quadratic tetrahedra are split into 8
// linear ones at their mid-edge nodes, wedges and pyramids into 3 and 2 (quadrilateral faces
// split through their smallest point id, so shared faces match), cells of dimension < 3 are
// skipped (Dataset::warnings), other 3D cells (hexahedra, voxels, ...) are an InputError naming
// the type.
// Series: .pvd, .csv (Time,FILE; a FILE path missing relative to the CSV is also looked up by
// its file name beside the CSV, and the series' warnings say so), ParaView's JSON .series, or
// files in order.
// Every failure throws tviv::InputError naming the file, the byte offset or line, and what was
// expected. Writers write atomically (temporary file, then rename).
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "tviv/core/dataset.hpp"
#include "tviv/core/time_series.hpp"

namespace tviv {

struct ReadOptions {
  std::string format;         // "" = from the extension; else vti, vts, vtu, vtk, plot3d, nrrd, raw
  // raw files:
  Index3 raw_dims{0, 0, 0};
  std::string raw_type = "float32";  // int8..uint64, float32, float64
  bool raw_big_endian = false;
  std::int64_t raw_header_bytes = 0;
  // PLOT3D:
  std::optional<bool> plot3d_big_endian;      // unset: detect
  std::optional<bool> plot3d_record_markers;  // unset: detect
  // Which arrays to decode: "" = all; else only the point array of this name (NAME or NAME:c),
  // and its absence is an InputError listing the arrays the file has.
  std::string array;
  bool grid_only = false;         // decode the grid only (still checks that `array` exists)
  bool allow_nonfinite = false;   // else NaN/Inf in any decoded array is an InputError
};

// Reads one file (or a PLOT3D "GRID+SOLUTION" pair) into a Dataset.
Dataset read_dataset(const std::string& spec, const ReadOptions& options = {});

// How write_dataset encodes, per format ("" = the format's default, marked *):
//   .vti .vts .vtu: zlib* (appended raw, zlib blocks), raw (appended, uncompressed), base64
//                   (inline, zlib), ascii;
//   .vtk:           binary* (big-endian, as the format defines), ascii;
//   .nrrd .nhdr:    raw*, gzip.
// Any other value is an InputError naming the file and the encodings its format has.
struct WriteOptions {
  std::string encoding;
};

// Writes by extension:
//   .vti (regular), .vts (curvilinear, or regular as points), .vtu (any grid; structured grids
//   are split into 6 tetrahedra per hexahedron along its 0-7 diagonal, which is conforming since
//   every cell uses the same pattern; cell arrays are repeated per piece): VTK XML, UInt64
//   headers, the machine's byte order -- what VTK and ParaView write and read by default
//   (io_vtk.hpp offers every encoding);
//   .vtk: legacy VTK 3.0, STRUCTURED_POINTS / STRUCTURED_GRID / UNSTRUCTURED_GRID (tetrahedra)
//   by grid kind, the first scalar as SCALARS and the other arrays as FIELD arrays;
//   .nrrd (attached) / .nhdr (detached header and its data file STEM.raw or STEM.raw.gz beside
//   it): one point array of a regular grid (more than one is an InputError asking to choose).
// Values are float32 where every value of an array is exactly a float, else float64, so that
// reading back is bit-identical. Every file is written atomically; a failure leaves none.
void write_dataset(const std::filesystem::path& file, const Dataset& data,
                   const WriteOptions& options = {});

// The files write_dataset(file, ..., options) creates: `file`, and for .nhdr its data file.
std::vector<std::filesystem::path> dataset_files(const std::filesystem::path& file,
                                                 const WriteOptions& options = {});

struct SeriesOptions {
  std::string array;      // scalar array to take from each step ("" = first scalar)
  ReadOptions read;
  bool allow_nonfinite = false;
};

// Opens a time series from:
//   - a .pvd collection;
//   - a .csv with columns Time and FILE (header row names them; paths relative to the CSV);
//   - several files given in order (times 0, 1, 2, ... unless `times` is given);
//   - one file (a single-step series).
// Every step's grid must equal step 0's; times must increase strictly.
TimeSeries open_series(const std::vector<std::string>& specs, const SeriesOptions& options = {},
                       const std::vector<double>& times = {});

// Writes a series as an index plus one file per step beside it (STEM_0000.vti ...), with the
// series' times; returns the step files written (not the index). The index is chosen by its
// extension: .pvd (a VTK collection), .csv (columns Time,FILE) or .series (ParaView's JSON),
// each read back by open_series. Steps are written as `step_extension` (.vti .vts .vtu .vtk
// .nrrd .nhdr; "" = .vti, .vts or .vtu by grid kind) with `options`. All or nothing: a failure
// part way removes the step files already written.
std::vector<std::filesystem::path> write_series(const std::filesystem::path& index,
                                                const TimeSeries& series,
                                                const std::string& step_extension = "",
                                                const WriteOptions& options = {});

// True for the extensions write_series writes an index as (.pvd, .csv, .series).
bool is_series_index(const std::filesystem::path& file);

// Writes `file` through a temporary file in the same folder, renamed into place only after
// `write` returned and the stream flushed without error. On any failure the temporary is
// removed, `file` is untouched, and InputError names `file`.
void write_file_atomically(const std::filesystem::path& file,
                           const std::function<void(std::ostream&)>& write);

}  // namespace tviv
