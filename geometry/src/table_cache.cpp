// PrecomputedIntervalTable, LazyIntervalTable, the cache file, and make_interval_table.
#include "tviv/geometry/table_cache.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv {

// ---------------------------------------------------------------- precomputed

PrecomputedIntervalTable::PrecomputedIntervalTable(LookupTable table) : table_(std::move(table)) {
  if (table_.type != TableType::interval || !table_.complete() ||
      table_.entries.size() != case_count(table_.polytope, TableType::interval))
    throw InputError("", "", "a precomputed interval table needs every interval entry");
  shared_.reserve(table_.entries.size());
  for (const auto& e : table_.entries) {
    shared_.push_back(std::make_shared<const TableEntry>(e));
    bytes_ += entry_bytes(e);
  }
}

PrecomputedIntervalTable::PrecomputedIntervalTable(const Polytope& cell, TableKernel kernel)
    : PrecomputedIntervalTable(generate_table(cell, TableType::interval, kernel)) {}

std::shared_ptr<const TableEntry> PrecomputedIntervalTable::entry(std::uint64_t code) const {
  if (code >= shared_.size())
    throw InputError("", "", "interval case code " + std::to_string(code) + " out of range");
  lookups_.fetch_add(1, std::memory_order_relaxed);
  return shared_[code];
}

TableStats PrecomputedIntervalTable::stats() const {
  TableStats s;
  s.lookups = s.hits = lookups_.load(std::memory_order_relaxed);
  s.entries = shared_.size();
  s.bytes = bytes_;
  return s;
}

// ---------------------------------------------------------------- lazy

const char* to_string(CachePolicy policy) {
  switch (policy) {
    case CachePolicy::clock: return "clock";
    case CachePolicy::lru: return "lru";
    case CachePolicy::fifo: return "fifo";
    case CachePolicy::random: return "random";
  }
  return "?";
}

CachePolicy parse_cache_policy(const std::string& name) {
  for (CachePolicy p : {CachePolicy::clock, CachePolicy::lru, CachePolicy::fifo, CachePolicy::random})
    if (name == to_string(p)) return p;
  throw InputError("", "", "unknown cache policy '" + name + "' (clock, lru, fifo, random)");
}

namespace {
constexpr int kMaxShards = 64;  // power of two; enough that two to a few dozen threads rarely meet
// A bounded cache gets about this many entries per shard at least (fewer shards for small
// capacities), so that a policy acts on a useful number of candidates and tiny caches behave as
// one exact LRU/FIFO/... list.
constexpr std::uint64_t kMinEntriesPerShard = 16;
constexpr std::uint64_t kRandomSeed = 0x7469766c75746331ull;  // fixed: runs are repeatable

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finalizer: spreads case codes over shards
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

int shard_count_for(std::uint64_t capacity) {
  if (capacity == 0) return kMaxShards;
  int n = 1;
  while (n < kMaxShards && std::uint64_t(2 * n) * kMinEntriesPerShard <= capacity) n *= 2;
  return n;
}
}  // namespace

struct LazyIntervalTable::Impl {
  EntryGenerator generator;
  std::uint64_t capacity;
  CachePolicy policy;
  int shard_count;  // power of two
  struct Slot {
    std::shared_ptr<const TableEntry> entry;
    mutable std::atomic<bool> referenced{false};   // CLOCK
    mutable std::atomic<std::uint64_t> last_use{0};  // LRU: the shard's tick at the last use
    explicit Slot(std::shared_ptr<const TableEntry> e) : entry(std::move(e)) {}
  };
  struct RingItem {
    std::uint64_t code;
    Slot* slot;  // unordered_map nodes do not move on rehash
  };
  struct alignas(64) Shard {
    mutable std::shared_mutex mutex;
    std::unordered_map<std::uint64_t, Slot> map;
    std::uint64_t capacity = 0;   // 0 = unbounded
    std::vector<RingItem> ring;   // held entries in slot order (only with a capacity)
    std::size_t hand = 0;         // CLOCK and FIFO
    std::uint64_t random_state = 0;
    std::uint64_t bytes = 0;
    std::atomic<std::uint64_t> tick{0};  // LRU use counter
    std::atomic<std::uint64_t> lookups{0}, hits{0}, misses{0}, duplicates{0}, evictions{0}, miss_ns{0};
  };
  std::unique_ptr<Shard[]> shards{new Shard[kMaxShards]};

  Impl(const Polytope& cell, TableKernel kernel, std::uint64_t cap, CachePolicy pol)
      : generator(cell, TableType::interval, kernel),
        capacity(cap),
        policy(pol),
        shard_count(shard_count_for(cap)) {
    // The capacity is split exactly: the shards together never hold more than `capacity`.
    for (int i = 0; i < shard_count; ++i) {
      Shard& s = shards[i];
      if (cap != 0) {
        s.capacity = cap / std::uint64_t(shard_count) + (std::uint64_t(i) < cap % std::uint64_t(shard_count));
        s.ring.reserve(s.capacity);
      }
      s.random_state = kRandomSeed ^ (0x9e3779b97f4a7c15ull * std::uint64_t(i + 1));
    }
  }

  Shard& shard_of(std::uint64_t code) const {
    return shards[mix(code) & std::uint64_t(shard_count - 1)];
  }

  void touch(Shard& s, const Slot& slot) const {
    if (policy == CachePolicy::clock) slot.referenced.store(true, std::memory_order_relaxed);
    else if (policy == CachePolicy::lru)
      slot.last_use.store(s.tick.fetch_add(1, std::memory_order_relaxed), std::memory_order_relaxed);
  }

  // The ring position to evict from a full shard (exclusive lock held).
  std::size_t victim(Shard& s) const {
    const std::size_t n = s.ring.size();
    switch (policy) {
      case CachePolicy::clock:
        // Skip (and clear) referenced slots; evict the first unreferenced one.
        while (s.ring[s.hand].slot->referenced.exchange(false, std::memory_order_relaxed))
          s.hand = (s.hand + 1) % n;
        return s.hand;
      case CachePolicy::fifo:
        // Slots are refilled in place, so the hand always points at the oldest insertion.
        return s.hand;
      case CachePolicy::lru: {
        std::size_t best = 0;
        std::uint64_t oldest = s.ring[0].slot->last_use.load(std::memory_order_relaxed);
        for (std::size_t i = 1; i < n; ++i) {
          const std::uint64_t u = s.ring[i].slot->last_use.load(std::memory_order_relaxed);
          if (u < oldest) oldest = u, best = i;
        }
        return best;
      }
      case CachePolicy::random:
        s.random_state += 0x9e3779b97f4a7c15ull;  // splitmix64 step
        return std::size_t(mix(s.random_state) % n);
    }
    return 0;
  }

  // Inserts under the shard's exclusive lock; returns the entry now held for `code` (an earlier
  // one if another thread got there first: entries are deterministic, so either is the same).
  std::shared_ptr<const TableEntry> put(Shard& s, std::uint64_t code,
                                        std::shared_ptr<const TableEntry> e,
                                        bool* stored = nullptr) {
    std::unique_lock lock(s.mutex);
    if (stored) *stored = false;
    if (auto it = s.map.find(code); it != s.map.end()) return it->second.entry;
    if (stored) *stored = true;
    std::size_t pos = s.ring.size();
    if (s.capacity != 0 && s.map.size() >= s.capacity) {
      pos = victim(s);
      auto it = s.map.find(s.ring[pos].code);
      s.bytes -= entry_bytes(*it->second.entry);
      s.map.erase(it);
      s.evictions.fetch_add(1, std::memory_order_relaxed);
      s.hand = (pos + 1) % s.ring.size();
    }
    auto [it, inserted] = s.map.try_emplace(code, e);
    // A new entry starts unreferenced for CLOCK (it must be used again to earn a second
    // chance) and as the most recent use for LRU.
    if (policy == CachePolicy::lru)
      it->second.last_use.store(s.tick.fetch_add(1, std::memory_order_relaxed),
                                std::memory_order_relaxed);
    if (s.capacity != 0) {
      if (pos == s.ring.size()) s.ring.push_back({code, &it->second});
      else s.ring[pos] = {code, &it->second};
    }
    s.bytes += entry_bytes(*e);
    return e;
  }

  std::shared_ptr<const TableEntry> entry(std::uint64_t code) {
    if (code >= generator.case_count())
      throw InputError("", "", "interval case code " + std::to_string(code) + " out of range");
    Shard& s = shard_of(code);
    s.lookups.fetch_add(1, std::memory_order_relaxed);
    {
      std::shared_lock lock(s.mutex);
      if (auto it = s.map.find(code); it != s.map.end()) {
        touch(s, it->second);
        s.hits.fetch_add(1, std::memory_order_relaxed);
        return it->second.entry;
      }
    }
    // Generate outside any lock: two threads missing the same code both generate it (the same
    // entry); that costs a duplicate, never a wrong or blocked answer.
    const auto t0 = std::chrono::steady_clock::now();
    auto e = std::make_shared<const TableEntry>(generator.generate(code));
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::steady_clock::now() - t0)
                        .count();
    s.miss_ns.fetch_add(static_cast<std::uint64_t>(ns), std::memory_order_relaxed);
    bool stored = false;
    auto held = put(s, code, std::move(e), &stored);
    // Counted once per entry taken in (interval_table.hpp): a racing thread's copy is a hit.
    (stored ? s.misses : s.hits).fetch_add(1, std::memory_order_relaxed);
    if (!stored) s.duplicates.fetch_add(1, std::memory_order_relaxed);
    return held;
  }
};

LazyIntervalTable::LazyIntervalTable(const Polytope& cell, TableKernel kernel,
                                     std::uint64_t capacity, CachePolicy policy)
    : impl_(std::make_unique<Impl>(cell, kernel, capacity, policy)) {}
LazyIntervalTable::~LazyIntervalTable() = default;
const Polytope& LazyIntervalTable::polytope() const { return impl_->generator.polytope(); }
TableKernel LazyIntervalTable::kernel() const { return impl_->generator.kernel(); }
std::uint64_t LazyIntervalTable::capacity() const { return impl_->capacity; }
CachePolicy LazyIntervalTable::policy() const { return impl_->policy; }

std::shared_ptr<const TableEntry> LazyIntervalTable::entry(std::uint64_t code) const {
  return impl_->entry(code);
}

TableStats LazyIntervalTable::stats() const {
  TableStats t;
  std::uint64_t ns = 0;
  for (int i = 0; i < impl_->shard_count; ++i) {
    auto& s = impl_->shards[i];
    t.lookups += s.lookups.load(std::memory_order_relaxed);
    t.hits += s.hits.load(std::memory_order_relaxed);
    t.misses += s.misses.load(std::memory_order_relaxed);
    t.duplicates += s.duplicates.load(std::memory_order_relaxed);
    t.evictions += s.evictions.load(std::memory_order_relaxed);
    ns += s.miss_ns.load(std::memory_order_relaxed);
    std::shared_lock lock(s.mutex);
    t.entries += s.map.size();
    t.bytes += s.bytes;
  }
  t.miss_seconds = static_cast<double>(ns) * 1e-9;
  return t;
}

LookupTable LazyIntervalTable::snapshot() const {
  std::vector<std::pair<std::uint64_t, std::shared_ptr<const TableEntry>>> all;
  for (int i = 0; i < impl_->shard_count; ++i) {
    auto& s = impl_->shards[i];
    std::shared_lock lock(s.mutex);
    for (const auto& [code, slot] : s.map) all.emplace_back(code, slot.entry);
  }
  std::sort(all.begin(), all.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  LookupTable t;
  t.type = TableType::interval;
  t.polytope = polytope();
  t.generator = std::string("tviv convex hull, CGAL ") + to_string(kernel()) + " (lazy cache)";
  for (auto& [code, e] : all) {
    t.case_codes.push_back(code);
    t.entries.push_back(*e);
  }
  if (t.case_codes.size() == case_count(t.polytope, TableType::interval)) t.case_codes.clear();
  return t;
}

std::uint64_t LazyIntervalTable::save(const std::filesystem::path& file) const {
  LookupTable t = snapshot();
  write_table_cache(file, t, kernel());
  return t.entries.size();
}

void LazyIntervalTable::insert(std::uint64_t code, TableEntry entry) {
  if (code >= impl_->generator.case_count())
    throw InputError("", "", "interval case code " + std::to_string(code) + " out of range");
  impl_->put(impl_->shard_of(code), code, std::make_shared<const TableEntry>(std::move(entry)));
}

std::uint64_t LazyIntervalTable::load(const std::filesystem::path& file) {
  TableKernel k;
  std::uint64_t fingerprint = 0;
  LookupTable t = read_table_cache(file, &k, &fingerprint);
  const std::string f = file.string();
  if (t.type != TableType::interval) throw InputError(f, "", "cache holds an isosurface table");
  if (k != kernel())
    throw InputError(f, "", std::string("cache was made with kernel ") + to_string(k) +
                                ", this table uses " + to_string(kernel()));
  const Polytope& p = polytope();
  if (t.polytope.name != p.name || t.polytope.dim != p.dim || t.polytope.vertices != p.vertices ||
      t.polytope.edges != p.edges)
    throw InputError(f, "", "cache was made for another polytope (" + t.polytope.name + " " +
                                std::to_string(t.polytope.dim) + "D)");
  // Staleness: a cache made by another generator under the same convention number (an older
  // build, another insertion or orientation rule) is refused, by two checks that cost a few
  // entry generations (about 1 ms each for the 4-cube) instead of trusting the file.
  if (fingerprint == 0)
    throw InputError(f, "", "cache file version 1 has no generator fingerprint, so it may be "
                            "stale; delete it and it is regenerated");
  const std::uint64_t mine = generator_fingerprint(impl_->generator);
  if (fingerprint != mine)
    throw InputError(f, "", "stale cache: made by another table generator (fingerprint " +
                                std::to_string(fingerprint) + ", this build's " +
                                std::to_string(mine) + "); delete it and it is regenerated");
  // And the file's own entries, a few spread over them, must be what this build generates.
  const std::size_t n = t.entries.size(), probes = std::min<std::size_t>(n, 8);
  for (std::size_t k = 0; k < probes; ++k) {
    const std::size_t i = k * n / probes;
    if (t.entries[i] != impl_->generator.generate(t.code_of(i)))
      throw InputError(f, "case " + std::to_string(t.code_of(i)),
                       "stale cache: the stored entry differs from what this build generates; "
                       "delete it and it is regenerated");
  }
  for (std::size_t i = 0; i < t.entries.size(); ++i) insert(t.code_of(i), std::move(t.entries[i]));
  return t.entries.size();
}

// ---------------------------------------------------------------- cache file

namespace {
constexpr char kMagic[8] = {'T', 'V', 'I', 'V', 'L', 'U', 'T', 'C'};
constexpr std::uint32_t kVersion = 2;  // 2 adds the generator fingerprint; 1 is still read
constexpr std::uint32_t kConvention = 1;

struct Writer {
  std::string buf;
  template <class T>
  void put(T x) {
    for (std::size_t i = 0; i < sizeof(T); ++i)
      buf.push_back(static_cast<char>((static_cast<std::uint64_t>(x) >> (8 * i)) & 0xff));
  }
};

std::uint64_t fnv(const char* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<std::uint8_t>(p[i]);
    h *= 1099511628211ull;
  }
  return h;
}

struct Reader {
  const std::string& buf;
  std::string file;
  std::size_t pos = 0;
  std::size_t end;
  template <class T>
  T get(const char* what) {
    if (pos + sizeof(T) > end)
      throw InputError(file, at_byte(pos), std::string("file truncated (reading ") + what + ")");
    std::uint64_t x = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      x |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(buf[pos + i])) << (8 * i);
    pos += sizeof(T);
    return static_cast<T>(x);
  }
};
}  // namespace

std::uint64_t generator_fingerprint(const EntryGenerator& gen) {
  // Entries of 12 fixed nonempty cases (codes from a fixed splitmix sequence), in canonical
  // bytes, with the convention number: any change of the rules that shapes entries (insertion
  // order, orientation, canonical order, the kernel's decisions) changes nearly every entry, so
  // 12 of them suffice; a change confined to rare cases is left to load()'s spot check.
  Writer w;
  w.put<std::uint32_t>(kConvention);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(gen.type()));
  w.put<std::uint8_t>(static_cast<std::uint8_t>(gen.kernel()));
  int taken = 0;
  for (std::uint64_t i = 0; i < 256 && taken < 12; ++i) {
    const std::uint64_t code = mix(i + 1) % gen.case_count();
    const TableEntry e = gen.generate(code);
    if (e.vertices.empty()) continue;
    ++taken;
    w.put<std::uint64_t>(code);
    w.put<std::uint8_t>(static_cast<std::uint8_t>(e.simplex_dim));
    w.put<std::uint32_t>(static_cast<std::uint32_t>(e.simplex_count()));
    w.buf.append(reinterpret_cast<const char*>(e.vertices.data()), e.vertices.size());
  }
  const std::uint64_t h = fnv(w.buf.data(), w.buf.size());
  return h ? h : 1;  // 0 means "no fingerprint" in the file
}

void write_table_cache(const std::filesystem::path& file, const LookupTable& t,
                       TableKernel kernel) {
  // Tables of a polytope without facets (an unknown family) cannot be regenerated: fingerprint 0.
  const std::uint64_t fingerprint =
      t.polytope.facets.empty() ? 0 : generator_fingerprint(EntryGenerator(t.polytope, t.type, kernel));
  Writer w;
  w.buf.append(kMagic, 8);
  w.put<std::uint32_t>(kVersion);
  w.put<std::uint32_t>(kConvention);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(t.type));
  w.put<std::uint8_t>(static_cast<std::uint8_t>(kernel));
  w.put<std::uint16_t>(0);
  w.put<std::uint64_t>(fingerprint);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(t.polytope.name.size()));
  w.buf += t.polytope.name;
  w.put<std::uint32_t>(static_cast<std::uint32_t>(t.polytope.dim));
  w.put<std::uint32_t>(static_cast<std::uint32_t>(t.polytope.vertex_count()));
  w.put<std::uint32_t>(static_cast<std::uint32_t>(t.polytope.edge_count()));
  for (const auto& v : t.polytope.vertices)
    for (int x : v) w.put<std::uint32_t>(static_cast<std::uint32_t>(x));
  for (const auto& e : t.polytope.edges) {
    w.put<std::uint32_t>(static_cast<std::uint32_t>(e[0]));
    w.put<std::uint32_t>(static_cast<std::uint32_t>(e[1]));
  }
  w.put<std::uint64_t>(t.entries.size());
  for (std::size_t i = 0; i < t.entries.size(); ++i) {
    const TableEntry& e = t.entries[i];
    w.put<std::uint64_t>(t.code_of(i));
    w.put<std::uint8_t>(static_cast<std::uint8_t>(e.simplex_dim));
    w.put<std::uint32_t>(static_cast<std::uint32_t>(e.simplex_count()));
    w.buf.append(reinterpret_cast<const char*>(e.vertices.data()), e.vertices.size());
  }
  w.put<std::uint64_t>(fnv(w.buf.data(), w.buf.size()));
  write_file_atomically(file, [&](std::ostream& os) { os.write(w.buf.data(), w.buf.size()); });
}

LookupTable read_table_cache(const std::filesystem::path& path, TableKernel* kernel,
                             std::uint64_t* fingerprint) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(file, "", "cannot open table cache file");
  std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (buf.size() < 8 + 8 || std::memcmp(buf.data(), kMagic, 8) != 0)
    throw InputError(file, at_byte(0), "not a tviv table cache (magic TVIVLUTC expected)");
  Reader r{buf, file, 8, buf.size() - 8};
  {
    Reader tail{buf, file, buf.size() - 8, buf.size()};
    const std::uint64_t sum = tail.get<std::uint64_t>("checksum");
    if (sum != fnv(buf.data(), buf.size() - 8))
      throw InputError(file, at_byte(buf.size() - 8), "checksum mismatch (file corrupt or truncated)");
  }
  const auto version = r.get<std::uint32_t>("version");
  if (version != 1 && version != kVersion)
    throw InputError(file, at_byte(8), "unsupported cache version " + std::to_string(version));
  const auto convention = r.get<std::uint32_t>("convention");
  if (convention != kConvention)
    throw InputError(file, at_byte(12), "cache made with convention " + std::to_string(convention) +
                                            ", expected " + std::to_string(kConvention));
  LookupTable t;
  const auto type = r.get<std::uint8_t>("table type");
  if (type > 1) throw InputError(file, at_byte(r.pos - 1), "bad table type");
  t.type = static_cast<TableType>(type);
  const auto k = r.get<std::uint8_t>("kernel");
  if (k > 2) throw InputError(file, at_byte(r.pos - 1), "bad kernel id");
  if (kernel) *kernel = static_cast<TableKernel>(k);
  r.get<std::uint16_t>("padding");
  const std::uint64_t stored_fingerprint = version >= 2 ? r.get<std::uint64_t>("generator fingerprint") : 0;
  if (fingerprint) *fingerprint = stored_fingerprint;
  const auto name_len = r.get<std::uint32_t>("name length");
  if (name_len > 64 || r.pos + name_len > r.end)
    throw InputError(file, at_byte(r.pos), "bad polytope name length");
  t.polytope.name = buf.substr(r.pos, name_len);
  r.pos += name_len;
  const auto dim = r.get<std::uint32_t>("dimension");
  const auto nv = r.get<std::uint32_t>("vertex count");
  const auto ne = r.get<std::uint32_t>("edge count");
  if (dim < 1 || dim > 8 || nv > 128 || ne > 1024)
    throw InputError(file, at_byte(r.pos), "implausible polytope size");
  t.polytope.dim = static_cast<int>(dim);
  for (std::uint32_t v = 0; v < nv; ++v) {
    std::vector<int> c(dim);
    for (auto& x : c) x = static_cast<int>(r.get<std::uint32_t>("vertex coordinate"));
    t.polytope.vertices.push_back(std::move(c));
  }
  for (std::uint32_t e = 0; e < ne; ++e) {
    const int a = static_cast<int>(r.get<std::uint32_t>("edge"));
    const int b = static_cast<int>(r.get<std::uint32_t>("edge"));
    if (a < 0 || b < 0 || a >= static_cast<int>(nv) || b >= static_cast<int>(nv))
      throw InputError(file, at_byte(r.pos - 8), "edge endpoint out of range");
    t.polytope.edges.push_back({a, b});
  }
  // The facets are not stored: take them from the polytope the name and dimension give.
  const std::uint64_t count = r.get<std::uint64_t>("entry count");
  const std::uint64_t cases = case_count(t.polytope, t.type);
  if (count > cases) throw InputError(file, at_byte(r.pos - 8), "more entries than cases");
  const int codes = iso_vertex_count(t.polytope, t.type);
  std::vector<std::uint64_t> case_codes;
  // Each entry takes at least 13 bytes (code, dim, count): a count the file cannot hold is a
  // lie, rejected before anything is allocated for it.
  if (count > (r.end - r.pos) / 13)
    throw InputError(file, at_byte(r.pos - 8), "entry count larger than the file can hold");
  t.entries.reserve(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::uint64_t code = r.get<std::uint64_t>("case code");
    if (code >= cases || (!case_codes.empty() && code <= case_codes.back()))
      throw InputError(file, at_byte(r.pos - 8), "case code out of range or not increasing");
    TableEntry e;
    e.simplex_dim = r.get<std::uint8_t>("simplex dimension");
    // Extraction reads dim + 1 codes per simplex (five for the 4-cube): any other width would
    // shift every simplex after the first.
    const int want_dim = t.type == TableType::interval ? t.polytope.dim : t.polytope.dim - 1;
    if (e.simplex_dim != want_dim)
      throw InputError(file, at_byte(r.pos - 1),
                       "entry of case " + std::to_string(code) + " has simplex dimension " +
                           std::to_string(e.simplex_dim) + ", expected " + std::to_string(want_dim) +
                           " for a " + std::to_string(t.polytope.dim) + "D " + to_string(t.type) +
                           " table");
    const auto ns = r.get<std::uint32_t>("simplex count");
    const std::uint64_t n = static_cast<std::uint64_t>(ns) * (e.simplex_dim + 1);
    if (r.pos + n > r.end) throw InputError(file, at_byte(r.pos), "file truncated (simplices)");
    e.vertices.assign(buf.begin() + r.pos, buf.begin() + r.pos + n);
    for (auto c : e.vertices)
      if (c >= codes) throw InputError(file, at_byte(r.pos), "iso-vertex code out of range");
    r.pos += n;
    case_codes.push_back(code);
    t.entries.push_back(std::move(e));
  }
  if (r.pos != r.end) throw InputError(file, at_byte(r.pos), "trailing bytes after the entries");
  if (count != cases) t.case_codes = std::move(case_codes);
  // Restore facets from the known polytope families.
  Polytope ref;
  try {
    if (t.polytope.name == "cube") ref = make_cube(t.polytope.dim);
    else if (t.polytope.name == "simplex") ref = make_simplex(t.polytope.dim);
    else if (t.polytope.name == "prism" && t.polytope.vertex_count() == 2 * t.polytope.dim)
      ref = make_prism(make_simplex(t.polytope.dim - 1));
    else if (t.polytope.name == "prism")
      ref = make_prism(make_cube(t.polytope.dim - 1));
  } catch (const InputError&) {
  }
  if (ref.vertices == t.polytope.vertices && ref.edges == t.polytope.edges)
    t.polytope.facets = ref.facets;
  return t;
}

// ---------------------------------------------------------------- factory

std::unique_ptr<IntervalTable> make_interval_table(const Polytope& cell,
                                                   const TableOptions& options) {
  if (case_count(cell, TableType::interval) <= options.max_whole_cases)
    return std::make_unique<PrecomputedIntervalTable>(cell, options.kernel);
  auto lazy = std::make_unique<LazyIntervalTable>(cell, options.kernel, options.capacity,
                                                  options.policy);
  if (!options.cache_file.empty() && std::filesystem::exists(options.cache_file))
    lazy->load(options.cache_file);
  return lazy;
}

}  // namespace tviv
