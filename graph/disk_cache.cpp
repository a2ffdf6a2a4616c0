#include "graph/disk_cache.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "graph/serialize.hpp"

namespace grotto::graph {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'G', 'R', 'O', 'T', 'T', 'O', 'C', '1'};
constexpr std::uint32_t kEntryVersion = 1;
constexpr const char* kSuffix = ".grc";
// Header: magic, version, output count, key (2 x u64), payload size, checksum (2 x u64).
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 16 + 8 + 16;
constexpr std::uint64_t kMaxEntryBytes = std::uint64_t{4} << 30;

void put(std::string& out, const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }
template <class T>
void put(std::string& out, T v) {
  put(out, &v, sizeof v);
}

// Reads fixed-size numbers from a byte range, failing (not crashing) past its end.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  bool get(T& v) {
    if (bytes_.size() - pos_ < sizeof v) return false;
    std::memcpy(&v, bytes_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return true;
  }
  bool get(std::string_view& v, std::uint64_t n) {
    if (bytes_.size() - pos_ < n) return false;
    v = bytes_.substr(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return true;
  }
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

Hash128 checksum(std::string_view payload) { return Hasher().add(payload).digest(); }

}  // namespace

Expected<std::shared_ptr<DiskCache>> DiskCache::open(const std::string& dir, const Registry& registry,
                                                      std::uint64_t max_bytes) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    return Error{"", "", "", "cannot use cache folder \"" + dir + "\": " + ec.message()};
  return std::shared_ptr<DiskCache>(new DiskCache(dir, registry, max_bytes));
}

std::string DiskCache::path_of(const Hash128& key) const { return dir_ + "/" + key.hex() + kSuffix; }

std::shared_ptr<const CachedOutputs> DiskCache::load(const Hash128& key) {
  std::lock_guard lock(mutex_);
  const std::string path = path_of(key);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ++stats_.misses;
    return nullptr;
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  auto damaged = [&] {
    ++stats_.corrupt;
    ++stats_.misses;
    std::error_code ec;
    fs::remove(path, ec);
    return nullptr;
  };

  Reader header(bytes);
  char magic[8];
  std::uint32_t version = 0, count = 0;
  Hash128 stored_key, sum;
  std::uint64_t payload_size = 0;
  if (!header.get(magic) || std::memcmp(magic, kMagic, sizeof magic) != 0 || !header.get(version) ||
      version != kEntryVersion || !header.get(count) || !header.get(stored_key.hi) ||
      !header.get(stored_key.lo) || stored_key != key || !header.get(payload_size) ||
      !header.get(sum.hi) || !header.get(sum.lo) || payload_size != bytes.size() - kHeaderBytes)
    return damaged();
  const std::string_view payload = std::string_view(bytes).substr(kHeaderBytes);
  if (checksum(payload) != sum) return damaged();

  auto outputs = std::make_shared<CachedOutputs>();
  Reader r(payload);
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint32_t name_size = 0;
    std::uint8_t has_value = 0;
    std::uint64_t data_size = 0;
    std::string_view name, data;
    if (!r.get(name_size) || !r.get(name, name_size) || !r.get(has_value)) return damaged();
    if (!has_value) {
      outputs->outputs.emplace_back();
      continue;
    }
    if (!r.get(data_size) || !r.get(data, data_size)) return damaged();
    const PortTypeInfo* type = registry_->find_port_type(name);
    if (!type || !type->deserialize) return damaged();
    auto value = type->deserialize(data);
    if (!value) return damaged();
    if (type->byte_size) outputs->byte_size += type->byte_size(value.get());
    outputs->outputs.push_back(Value{type, std::move(value)});
  }
  // Entries written before warnings existed end here.
  if (!r.at_end()) {
    std::uint32_t warning_count = 0;
    if (!r.get(warning_count) || warning_count > 1024) return damaged();
    for (std::uint32_t i = 0; i < warning_count; ++i) {
      std::uint32_t size = 0;
      std::string_view text;
      if (!r.get(size) || !r.get(text, size)) return damaged();
      outputs->warnings.emplace_back(text);
    }
  }
  if (!r.at_end()) return damaged();
  ++stats_.hits;
  std::error_code ec;
  fs::last_write_time(path, fs::file_time_type::clock::now(), ec);  // least recently used order
  return outputs;
}

bool DiskCache::store(const Hash128& key, const CachedOutputs& outputs) {
  std::string payload;
  for (const Value& v : outputs.outputs) {
    const std::string name = v ? v.type->name : "";
    put(payload, static_cast<std::uint32_t>(name.size()));
    put(payload, name.data(), name.size());
    put(payload, static_cast<std::uint8_t>(v ? 1 : 0));
    if (!v) continue;
    if (!v.type->serialize) return false;
    const std::string data = v.type->serialize(v.data.get());
    put(payload, static_cast<std::uint64_t>(data.size()));
    payload += data;
    if (payload.size() > kMaxEntryBytes) return false;
  }
  if (!outputs.warnings.empty()) {
    put(payload, static_cast<std::uint32_t>(outputs.warnings.size()));
    for (const std::string& w : outputs.warnings) {
      put(payload, static_cast<std::uint32_t>(w.size()));
      put(payload, w.data(), w.size());
    }
  }
  std::string entry;
  entry.reserve(kHeaderBytes + payload.size());
  put(entry, kMagic, sizeof kMagic);
  put(entry, kEntryVersion);
  put(entry, static_cast<std::uint32_t>(outputs.outputs.size()));
  put(entry, key.hi);
  put(entry, key.lo);
  put(entry, static_cast<std::uint64_t>(payload.size()));
  const Hash128 sum = checksum(payload);
  put(entry, sum.hi);
  put(entry, sum.lo);
  entry += payload;

  std::lock_guard lock(mutex_);
  if (!write_file_atomic(path_of(key), entry)) return false;
  ++stats_.stores;
  evict_locked();
  return true;
}

void DiskCache::evict_locked() {
  struct Entry {
    fs::file_time_type time;
    std::uint64_t size;
    fs::path path;
  };
  std::vector<Entry> entries;
  std::uint64_t total = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    if (e.path().extension() != kSuffix) continue;
    std::error_code e1, e2;
    const auto size = e.file_size(e1);
    const auto time = e.last_write_time(e2);
    if (e1 || e2) continue;
    entries.push_back({time, size, e.path()});
    total += size;
  }
  if (total <= max_bytes_) return;
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.time != b.time ? a.time < b.time : a.path < b.path;
  });
  // The newest entry stays even if it alone exceeds the bound.
  for (std::size_t i = 0; i + 1 < entries.size() && total > max_bytes_; ++i) {
    fs::remove(entries[i].path, ec);
    total -= entries[i].size;
    ++stats_.evicted;
  }
}

DiskCacheStats DiskCache::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace grotto::graph
