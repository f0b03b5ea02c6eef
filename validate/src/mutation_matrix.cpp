// The matrix "mutation x validator" (mutations.hpp) and its text, Markdown and JSON forms.
#include <nlohmann/json.hpp>

#include <chrono>
#include <map>
#include <sstream>

#include "tviv/validate/mutations.hpp"

namespace tviv {

const char* to_string(MutationStage s) {
  switch (s) {
    case MutationStage::table: return "table";
    case MutationStage::volume: return "volume";
    case MutationStage::slice: return "slice";
    case MutationStage::boundary: return "boundary";
    case MutationStage::projection: return "projection";
    case MutationStage::image: return "image";
  }
  return "?";
}

const char* to_string(MutationInput i) {
  switch (i) {
    case MutationInput::table: return "table";
    case MutationInput::volume: return "volume";
    case MutationInput::projection: return "projection";
    case MutationInput::image: return "image";
  }
  return "?";
}

const char* to_string(MutationCell c) {
  switch (c) {
    case MutationCell::not_applicable: return "n/a";
    case MutationCell::caught: return "caught";
    case MutationCell::missed: return "missed";
  }
  return "?";
}

std::size_t MutationMatrix::caught_by(std::size_t m) const {
  std::size_t n = 0;
  for (MutationCell c : cells[m]) n += c == MutationCell::caught;
  return n;
}

std::size_t MutationMatrix::catches(std::size_t v) const {
  std::size_t n = 0;
  for (const auto& row : cells) n += row[v] == MutationCell::caught;
  return n;
}

std::vector<std::string> MutationMatrix::uncaught_mutations() const {
  std::vector<std::string> out;
  for (std::size_t m = 0; m < mutations.size(); ++m)
    if (caught_by(m) == 0) out.push_back(mutations[m]);
  return out;
}

std::vector<std::string> MutationMatrix::blind_validators() const {
  std::vector<std::string> out;
  const auto& all = mutation_validators();
  for (std::size_t v = 0; v < validators.size(); ++v)
    if (catches(v) == 0 && all[v].silent_reason.empty()) out.push_back(validators[v]);
  return out;
}

bool MutationMatrix::passed() const {
  return uncaught_mutations().empty() && blind_validators().empty() && baseline_failures.empty();
}

MutationMatrix run_mutation_matrix(std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  MutationMatrix mx;
  const auto fx = make_mutation_fixtures();
  mx.inputs.push_back("table: the tetrahedron's interval table, " + std::to_string(fx->table.entries.size()) + " entries");
  for (const MutationVolumeInput* in : {&fx->linear, &fx->plateau})
    mx.inputs.push_back("volume:" + in->name + ": " + std::to_string(in->mesh.simplices.size()) +
                        " 4-simplices, 6^3 grid on [0,1]^3, t in {0, 1}");
  mx.inputs.push_back("projection: a 3^3 block of cells of the linear volume along t, " + std::to_string(fx->tets.tets.size()) +
                      " tetrahedra, " + std::to_string(fx->constant_cells.size()) + " fully inside cells");
  mx.inputs.push_back("image: " + std::to_string(fx->image.width) + "x" + std::to_string(fx->image.height) +
                      " PT depth image of the projection");
  const auto& validators = mutation_validators();
  for (const auto& v : validators) mx.validators.push_back(v.name);
  // Each validator's verdict on each correct input, computed once.
  std::map<std::pair<std::string, std::size_t>, bool> baseline;
  auto input_key = [](const Mutation& m) {
    return std::string(to_string(m.input)) + (m.input == MutationInput::volume ? ":" + m.volume : "");
  };
  std::map<std::string, MutationSubject> correct;
  for (const Mutation& m : mutation_catalog()) {
    mx.mutations.push_back(m.name);
    const std::string key = input_key(m);
    if (!correct.count(key)) correct.emplace(key, correct_subject(fx, m.input, m.volume));
    const MutationSubject& good = correct.at(key);
    const MutationSubject bad = m.apply(good, seed);
    std::vector<MutationCell> row(validators.size(), MutationCell::not_applicable);
    std::vector<std::string> details(validators.size());
    for (std::size_t v = 0; v < validators.size(); ++v) {
      if (validators[v].input != m.input) continue;
      const auto bk = std::pair{key, v};
      if (!baseline.count(bk)) {
        const auto b = validators[v].run(good);
        baseline[bk] = !b || b->passed;
        if (b && !b->passed) mx.baseline_failures.push_back(validators[v].name + " on " + key + ": " + b->detail);
      }
      if (!baseline[bk]) continue;  // not trusted on this input
      if (validators[v].reads && validators[v].reads(bad) == validators[v].reads(good)) {
        row[v] = MutationCell::missed;  // reads what the correct subject has, which it passes
        continue;
      }
      const auto r = validators[v].run(bad);
      if (!r) continue;
      row[v] = r->passed ? MutationCell::missed : MutationCell::caught;
      if (!r->passed) details[v] = r->detail;
    }
    mx.cells.push_back(std::move(row));
    mx.details.push_back(std::move(details));
  }
  mx.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return mx;
}

namespace {
const char* mark(MutationCell c) {
  return c == MutationCell::caught ? "X" : c == MutationCell::missed ? "." : " ";
}
}  // namespace

std::string mutation_matrix_text(const MutationMatrix& m) {
  std::ostringstream os;
  std::size_t width = 8;
  for (const auto& n : m.mutations) width = std::max(width, n.size());
  os << "inputs:\n";
  for (const auto& i : m.inputs) os << "  " << i << "\n";
  os << "validators (columns):\n";
  for (std::size_t v = 0; v < m.validators.size(); ++v)
    os << "  " << (v < 10 ? " " : "") << v << "  " << m.validators[v] << " (catches " << m.catches(v) << ")\n";
  os << "X caught, . missed, blank not applicable\n\n";
  os << std::string(width, ' ') << " ";
  for (std::size_t v = 0; v < m.validators.size(); ++v) os << (v < 10 ? " " : "") << v;
  os << "  caught by\n";
  for (std::size_t r = 0; r < m.mutations.size(); ++r) {
    os << m.mutations[r] << std::string(width - m.mutations[r].size(), ' ') << " ";
    for (MutationCell c : m.cells[r]) os << " " << mark(c);
    os << "  " << m.caught_by(r) << "\n";
  }
  for (const auto& b : m.baseline_failures) os << "FAILS THE CORRECT INPUT: " << b << "\n";
  for (const auto& u : m.uncaught_mutations()) os << "CAUGHT BY NO VALIDATOR: " << u << "\n";
  for (const auto& b : m.blind_validators()) os << "CATCHES NO MUTATION: " << b << "\n";
  return os.str();
}

std::string mutation_matrix_markdown(const MutationMatrix& m) {
  std::ostringstream os;
  os << "| mutation |";
  for (const auto& v : m.validators) os << " " << v << " |";
  os << " caught by |\n|---|";
  for (std::size_t v = 0; v < m.validators.size(); ++v) os << ":-:|";
  os << "--:|\n";
  for (std::size_t r = 0; r < m.mutations.size(); ++r) {
    os << "| " << m.mutations[r] << " |";
    for (MutationCell c : m.cells[r])
      os << " " << (c == MutationCell::caught ? "**X**" : c == MutationCell::missed ? "." : "") << " |";
    os << " " << m.caught_by(r) << " |\n";
  }
  os << "| *catches* |";
  for (std::size_t v = 0; v < m.validators.size(); ++v) os << " " << m.catches(v) << " |";
  os << " |\n";
  return os.str();
}

std::string mutation_matrix_json(const MutationMatrix& m) {
  nlohmann::json j;
  j["validators"] = nlohmann::json::array();
  const auto& all = mutation_validators();
  for (std::size_t v = 0; v < m.validators.size(); ++v)
    j["validators"].push_back({{"name", m.validators[v]},
                               {"input", to_string(all[v].input)},
                               {"description", all[v].description},
                               {"silent_reason", all[v].silent_reason},
                               {"catches", m.catches(v)}});
  j["mutations"] = nlohmann::json::array();
  for (std::size_t r = 0; r < m.mutations.size(); ++r) {
    const Mutation* mu = find_mutation(m.mutations[r]);
    nlohmann::json cells = nlohmann::json::object();
    for (std::size_t v = 0; v < m.validators.size(); ++v) {
      if (m.cells[r][v] == MutationCell::not_applicable) continue;
      nlohmann::json c = {{"result", to_string(m.cells[r][v])}};
      if (!m.details[r][v].empty()) c["detail"] = m.details[r][v];
      cells[m.validators[v]] = c;
    }
    j["mutations"].push_back({{"name", m.mutations[r]},
                              {"stage", mu ? to_string(mu->stage) : "?"},
                              {"description", mu ? mu->description : ""},
                              {"caught_by", m.caught_by(r)},
                              {"cells", cells}});
  }
  j["inputs"] = m.inputs;
  j["baseline_failures"] = m.baseline_failures;
  j["uncaught_mutations"] = m.uncaught_mutations();
  j["blind_validators"] = m.blind_validators();
  j["passed"] = m.passed();
  j["seconds"] = m.seconds;
  return j.dump(2);
}

}  // namespace tviv
