// Time series: opening (.pvd, .csv with Time and FILE columns, ParaView .series JSON, a list of
// files, one file) and writing (.pvd plus one file per step).
//
// Opening reads step 0 fully and only the grid of every other step (cheap for .vti: the header),
// checking each against step 0; values are read when a step is loaded (TimeStep::load), so a
// long series holds only the steps in use.
#include <pugixml.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include <unistd.h>  // access(): is the output folder writable

#include "io_common.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io_vtk.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

struct Entry {
  double time = 0;
  std::string spec;
  std::string where;  // location in the collection file
  std::string listed;     // the path as the collection lists it
  bool by_name = false;   // found by its file name beside the collection, not where listed
};

// A FILE entry of a collection, relative to the collection's folder. A path that is missing
// there is also looked for by its file name beside the collection (data sets copied flat, such
// as the viscous-fingers CSV whose paths keep the "run01/" folder of the original layout); the
// entry says so, and open_series turns that into one warning for the series.
Entry resolve(const fs::path& collection, double time, const std::string& name,
              const std::string& where) {
  fs::path p(name);
  if (p.is_relative()) p = collection.parent_path() / p;
  std::error_code ec;
  if (fs::exists(p, ec)) return {time, p.string(), where, name, false};
  const fs::path flat = collection.parent_path() / fs::path(name).filename();
  if (fs::exists(flat, ec)) return {time, flat.string(), where, name, true};
  throw InputError(collection.string(), where,
                   "file '" + name + "' not found (looked for " + p.string() + " and " +
                       flat.string() + ")");
}

// One line for the whole series however many steps were found by name: how many, and the first.
std::optional<std::string> by_name_warning(const std::string& collection,
                                           const std::vector<Entry>& entries) {
  std::size_t count = 0;
  const Entry* first = nullptr;
  for (const Entry& e : entries)
    if (e.by_name) {
      if (!first) first = &e;
      ++count;
    }
  if (!first) return std::nullopt;
  return collection + ": " + std::to_string(count) + " of " + std::to_string(entries.size()) +
         " listed paths not found where listed, used the file of the same name beside it (" +
         first->listed + " -> " + first->spec + (count > 1 ? ", ..." : "") + ")";
}

// The reader warnings of every step, each said once: a warning that several steps give alike
// (the same text after the file name) is said for the first step with the count of the others.
class StepWarnings {
 public:
  void add(const std::string& file, const std::vector<std::string>& warnings) {
    for (const std::string& w0 : warnings) {
      // Some readers name the file themselves (PLOT3D); strip it so that steps compare alike.
      const std::string prefix = file + ": ";
      const std::string w = w0.rfind(prefix, 0) == 0 ? w0.substr(prefix.size()) : w0;
      bool seen = false;
      for (Said& s : said_)
        if (s.text == w) {
          ++s.others;
          seen = true;
        }
      if (!seen) said_.push_back({w, file, 0});
    }
  }
  void into(TimeSeries& series) const {
    for (const Said& s : said_)
      series.add_warning(s.file + ": " + s.text +
                         (s.others ? " (and in " + std::to_string(s.others) + " more steps)" : ""));
  }

 private:
  struct Said {
    std::string text, file;
    std::size_t others = 0;
  };
  std::vector<Said> said_;
};

std::vector<Entry> read_pvd(const fs::path& pvd) {
  const std::string bytes = io::read_file(pvd);
  pugi::xml_document doc;
  const auto parsed = doc.load_buffer(bytes.data(), bytes.size());
  if (!parsed)
    throw InputError(pvd.string(), at_byte(static_cast<std::uint64_t>(parsed.offset)),
                     std::string("not valid XML (") + parsed.description() + ")");
  const pugi::xml_node root = doc.child("VTKFile");
  if (!root || std::string(root.attribute("type").as_string()) != "Collection")
    throw InputError(pvd.string(), at_byte(0), "expected <VTKFile type=\"Collection\">");
  std::vector<Entry> out;
  for (const pugi::xml_node& ds : root.child("Collection").children("DataSet")) {
    const std::string where = at_byte(static_cast<std::uint64_t>(ds.offset_debug()));
    const pugi::xml_attribute file = ds.attribute("file");
    if (!file) throw InputError(pvd.string(), where, "DataSet without a file attribute");
    if (ds.attribute("part").as_int(0) != 0)
      throw InputError(pvd.string(), where, "multi-part collections are not read (part != 0)");
    double t = 0;
    const std::string ts = ds.attribute("timestep").as_string("0");
    if (!io::parse_double(io::trim(ts), t))
      throw InputError(pvd.string(), where, "timestep '" + ts + "' is not a number");
    out.push_back(resolve(pvd, t, file.value(), where));
  }
  if (out.empty()) throw InputError(pvd.string(), "Collection", "no DataSet entries");
  return out;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) {
      out.push_back(io::trim(cur));
      cur.clear();
    } else cur += c;
  }
  out.push_back(io::trim(cur));
  return out;
}

std::vector<Entry> read_csv(const fs::path& csv) {
  std::istringstream in(io::read_file(csv));
  std::string line;
  std::uint64_t line_no = 0;
  int time_col = -1, file_col = -1;
  std::vector<Entry> out;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (io::trim(line).empty()) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (time_col < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const std::string h = io::lower(cells[i]);
        if (h == "time" && time_col < 0) time_col = static_cast<int>(i);
        if (h == "file" && file_col < 0) file_col = static_cast<int>(i);
      }
      if (time_col < 0 || file_col < 0)
        throw InputError(csv.string(), at_line(line_no),
                         "expected a header row with columns Time and FILE, found '" + line + "'");
      continue;
    }
    const std::string where = at_line(line_no);
    if (static_cast<int>(cells.size()) <= std::max(time_col, file_col))
      throw InputError(csv.string(), where,
                       "expected at least " + std::to_string(std::max(time_col, file_col) + 1) +
                           " columns, found " + std::to_string(cells.size()));
    double t;
    if (!io::parse_double(cells[time_col], t))
      throw InputError(csv.string(), where, "Time '" + cells[time_col] + "' is not a number");
    out.push_back(resolve(csv, t, cells[file_col], where));
  }
  if (time_col < 0) throw InputError(csv.string(), "", "empty CSV; expected Time and FILE columns");
  if (out.empty()) throw InputError(csv.string(), "", "no rows after the header");
  return out;
}

std::vector<Entry> read_series_json(const fs::path& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(io::read_file(file));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string(), at_byte(e.byte), "not valid JSON");
  }
  if (!j.is_object() || !j.contains("files") || !j["files"].is_array())
    throw InputError(file.string(), "", "expected a ParaView .series object with a 'files' array");
  std::vector<Entry> out;
  for (std::size_t i = 0; i < j["files"].size(); ++i) {
    const auto& f = j["files"][i];
    const std::string where = "files[" + std::to_string(i) + "]";
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string() || !f.contains("time") ||
        !f["time"].is_number())
      throw InputError(file.string(), where, "expected {\"name\": FILE, \"time\": NUMBER}");
    out.push_back(resolve(file, f["time"].get<double>(), f["name"].get<std::string>(), where));
  }
  if (out.empty()) throw InputError(file.string(), "files", "no entries");
  return out;
}

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string dims_text(const Index3& d) {
  return std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " + std::to_string(d[2]);
}

// "" when equal, else what differs.
std::string grid_difference(const Grid& a, const Grid& b) {
  if (a.index() != b.index())
    return "grid kind " + grid_kind_name(grid_kind(b)) + " differs from " +
           grid_kind_name(grid_kind(a));
  if (const auto* ga = std::get_if<RegularGrid>(&a)) {
    const auto& gb = std::get<RegularGrid>(b);
    if (ga->dims != gb.dims) return "dimensions " + dims_text(gb.dims) + " differ from " + dims_text(ga->dims);
    if (ga->origin != gb.origin) return "origin differs";
    if (ga->spacing != gb.spacing) return "spacing differs";
    return "";
  }
  const std::vector<Vec3>* pa;
  const std::vector<Vec3>* pb;
  if (const auto* ga = std::get_if<CurvilinearGrid>(&a)) {
    const auto& gb = std::get<CurvilinearGrid>(b);
    if (ga->dims != gb.dims) return "dimensions " + dims_text(gb.dims) + " differ from " + dims_text(ga->dims);
    pa = &ga->points;
    pb = &gb.points;
  } else {
    const auto& ta = std::get<TetrahedralGrid>(a);
    const auto& tb = std::get<TetrahedralGrid>(b);
    if (ta.points.size() != tb.points.size())
      return std::to_string(tb.points.size()) + " points differ from " + std::to_string(ta.points.size());
    if (ta.tets.size() != tb.tets.size())
      return std::to_string(tb.tets.size()) + " tetrahedra differ from " + std::to_string(ta.tets.size());
    for (std::size_t c = 0; c < ta.tets.size(); ++c)
      if (ta.tets[c] != tb.tets[c]) return "tetrahedron " + std::to_string(c) + " differs";
    pa = &ta.points;
    pb = &tb.points;
  }
  for (std::size_t i = 0; i < pa->size(); ++i)
    if ((*pa)[i] != (*pb)[i]) return "point " + std::to_string(i) + " differs";
  return "";
}

std::string first_scalar_name(const Dataset& d, const std::string& source) {
  for (const DataArray& a : d.point_arrays)
    if (a.components == 1) return a.name;
  select_scalar(d, "", source);  // throws, listing what there is
  return "";
}

}  // namespace

TimeSeries open_series(const std::vector<std::string>& specs, const SeriesOptions& options,
                       const std::vector<double>& times) {
  if (specs.empty()) throw InputError("", "series", "no files given");
  std::vector<Entry> entries;
  std::string collection;  // the file that lists the steps, if any
  const std::string ext = specs.size() == 1 ? io::lower(fs::path(specs[0]).extension().string()) : "";
  if (ext == ".pvd" || ext == ".csv" || ext == ".series") {
    collection = specs[0];
    if (!times.empty())
      throw InputError(collection, "times", "times are given by the collection; do not pass them too");
    entries = ext == ".pvd" ? read_pvd(collection) : ext == ".csv" ? read_csv(collection)
                                                                  : read_series_json(collection);
  } else {
    if (!times.empty() && times.size() != specs.size())
      throw InputError(specs[0], "times",
                       std::to_string(times.size()) + " times given for " +
                           std::to_string(specs.size()) + " files");
    for (std::size_t k = 0; k < specs.size(); ++k)
      // No time given: the 0-based index, as ParaView gives a file series (time_series.hpp).
      entries.push_back({times.empty() ? double(k) : times[k], specs[k], "step " + std::to_string(k + 1),
                         specs[k], false});
  }
  for (std::size_t k = 1; k < entries.size(); ++k) {
    const std::string& source = collection.empty() ? entries[k].spec : collection;
    if (!std::isfinite(entries[k].time) || !(entries[k].time > entries[k - 1].time))
      throw InputError(source, entries[k].where,
                       "times must increase strictly: step " + std::to_string(k + 1) + " (t = " +
                           number_text(entries[k].time) + ") after step " + std::to_string(k) +
                           " (t = " + number_text(entries[k - 1].time) + ")");
  }
  if (!std::isfinite(entries[0].time))
    throw InputError(collection.empty() ? entries[0].spec : collection, entries[0].where,
                     "time is NaN or infinite");

  ReadOptions read = options.read;
  read.array = options.array;
  read.allow_nonfinite = options.allow_nonfinite;
  read.grid_only = false;
  Dataset first = read_dataset(entries[0].spec, read);
  StepWarnings warnings;
  warnings.add(entries[0].spec, first.warnings);
  std::string array = options.array.empty() ? first_scalar_name(first, entries[0].spec) : options.array;
  read.array = array;
  // One file without a given time: its own time (FieldData TimeValue, PLOT3D Q header) if any.
  if (specs.size() == 1 && collection.empty() && times.empty() && first.has_time)
    entries[0].time = first.time;
  auto grid = std::make_shared<const Grid>(std::move(first.grid));
  first = Dataset{};

  std::vector<TimeStep> steps;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const std::string spec = entries[k].spec;
    if (k > 0) {
      ReadOptions header = read;
      header.grid_only = true;
      const Dataset d = read_dataset(spec, header);
      warnings.add(spec, d.warnings);
      const std::string diff = grid_difference(*grid, d.grid);
      if (!diff.empty())
        throw InputError(spec, "grid", diff + " in step 1 (" + entries[0].spec + ")");
    }
    steps.push_back(TimeStep{entries[k].time, spec, [spec, read, grid, array] {
                               const Dataset d = read_dataset(spec, read);
                               const std::string diff = grid_difference(*grid, d.grid);
                               if (!diff.empty())
                                 throw InputError(spec, "grid", diff + " in step 1 (changed since the series was opened)");
                               return select_scalar(d, array, spec);
                             }});
  }
  TimeSeries series(grid, std::move(steps), array);
  series.set_allow_nonfinite(options.allow_nonfinite);
  if (const auto w = by_name_warning(collection, entries)) series.add_warning(*w);
  warnings.into(series);
  return series;
}

bool is_series_index(const fs::path& file) {
  const std::string ext = io::lower(file.extension().string());
  return ext == ".pvd" || ext == ".csv" || ext == ".series";
}

namespace {

std::string shortest_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The index of a written series, in the format its extension names (each read by open_series).
void write_series_index(const fs::path& index,
                        const std::vector<std::pair<double, std::string>>& entries) {
  const std::string ext = io::lower(index.extension().string());
  if (ext == ".pvd") {
    write_pvd(index, entries);
    return;
  }
  std::string text;
  if (ext == ".csv") {
    text = "Time,FILE\n";
    for (const auto& [time, file] : entries) {
      // read_csv splits at commas outside double quotes (and takes no quote inside a name).
      const bool quote = file.find(',') != std::string::npos;
      text += shortest_text(time) + "," + (quote ? "\"" + file + "\"" : file) + "\n";
    }
  } else {
    nlohmann::json j = {{"file-series-version", "1.0"}, {"files", nlohmann::json::array()}};
    for (const auto& [time, file] : entries) j["files"].push_back({{"name", file}, {"time", time}});
    text = j.dump(2) + "\n";
  }
  write_file_atomically(index, [&](std::ostream& out) { out.write(text.data(), text.size()); });
}

}  // namespace

std::vector<fs::path> write_series(const fs::path& index, const TimeSeries& series,
                                   const std::string& step_extension, const WriteOptions& options) {
  std::string ext = step_extension;
  if (ext.empty()) {
    switch (grid_kind(series.grid())) {
      case GridKind::Regular: ext = ".vti"; break;
      case GridKind::Curvilinear: ext = ".vts"; break;
      case GridKind::Tetrahedral: ext = ".vtu"; break;
    }
  }
  if (!ext.empty() && ext[0] != '.') ext = "." + ext;
  if (!is_series_index(index))
    throw InputError(index.string(), "",
                     "a series is written as a .pvd, .csv or .series index with one file per step");
  // Checked before any step is written, naming the series rather than a step file.
  const std::string step_ext = io::lower(ext);
  if (step_ext != ".vti" && step_ext != ".vts" && step_ext != ".vtu" && step_ext != ".vtk" &&
      step_ext != ".nrrd" && step_ext != ".nhdr")
    throw InputError(index.string(), "step format",
                     "cannot write steps as '" + ext + "'; expected vti, vts, vtu, vtk, nrrd or nhdr");
  const fs::path folder = index.has_parent_path() ? index.parent_path() : fs::path(".");
  // Checked before the first step file, so that the error names the series the user asked
  // for (the index), not a step file name they never typed.
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(index.string(), "", "output folder '" + folder.string() + "' does not exist");
  if (::access(folder.c_str(), W_OK) != 0)
    throw InputError(index.string(), "", "output folder '" + folder.string() + "' is not writable");
  const std::string stem = index.stem().string();
  std::vector<fs::path> files;    // the step files (returned)
  std::vector<fs::path> created;  // and the files they come with (a .nhdr's data file)
  // A failure part way (disk full, interrupted read of a step) removes the step files already
  // written: a series is all there or not there.
  struct RemoveOnFailure {
    std::vector<fs::path>& files;
    bool done = false;
    ~RemoveOnFailure() {
      if (done) return;
      std::error_code ignored;
      for (const fs::path& f : files) fs::remove(f, ignored);
    }
  } remove_on_failure{created};
  std::vector<std::pair<double, std::string>> entries;
  const std::string name = series.array_name().empty() ? "values" : series.array_name();
  for (std::size_t k = 0; k < series.step_count(); ++k) {
    char number[32];
    std::snprintf(number, sizeof number, "_%04zu", k);
    const std::string file_name = stem + number + ext;
    Dataset d;
    d.grid = series.grid();
    d.point_arrays.push_back({name, 1, series.values(k)});
    d.time = series.time(k);
    d.has_time = true;
    const std::vector<fs::path> made = dataset_files(folder / file_name, options);
    write_dataset(folder / file_name, d, options);
    created.insert(created.end(), made.begin(), made.end());
    files.push_back(folder / file_name);
    entries.emplace_back(series.time(k), file_name);
  }
  write_series_index(index, entries);
  remove_on_failure.done = true;
  return files;
}

}  // namespace tviv
