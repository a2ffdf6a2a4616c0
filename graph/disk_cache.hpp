// A persistent, content-addressed cache of node outputs in a folder, shared by the CLI and the
// editor (`--cache DIR`). Keys are the evaluator's cache keys (node type + version + params +
// input keys). Entries carry a checksum: a corrupted or truncated entry is detected, deleted and
// recomputed, never trusted. The folder is bounded in bytes with least-recently-used eviction
// (file modification time is the use time). Several processes may share a folder: entries are
// written to a temporary file and renamed, so readers see whole entries or none.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "graph/cache.hpp"
#include "graph/error.hpp"
#include "graph/registry.hpp"

namespace grotto::graph {

struct DiskCacheStats {
  std::uint64_t hits = 0, misses = 0, stores = 0;
  std::uint64_t corrupt = 0;  // entries found damaged (deleted and recomputed)
  std::uint64_t evicted = 0;  // entries removed to stay within the size bound
};

class DiskCache {
 public:
  // Creates `dir` if needed. max_bytes bounds the folder (default 8 GB).
  static Expected<std::shared_ptr<DiskCache>> open(const std::string& dir, const Registry& registry,
                                                    std::uint64_t max_bytes = std::uint64_t{8} << 30);

  // The entry for `key`, or nullptr when absent or damaged (then it is deleted).
  std::shared_ptr<const CachedOutputs> load(const Hash128& key);
  // Stores the outputs if every one of them can be serialised; returns whether it did.
  bool store(const Hash128& key, const CachedOutputs& outputs);
  DiskCacheStats stats() const;
  const std::string& dir() const { return dir_; }

 private:
  DiskCache(std::string dir, const Registry& registry, std::uint64_t max_bytes)
      : dir_(std::move(dir)), registry_(&registry), max_bytes_(max_bytes) {}
  std::string path_of(const Hash128& key) const;
  void evict_locked();

  std::string dir_;
  const Registry* registry_;
  std::uint64_t max_bytes_;
  mutable std::mutex mutex_;
  DiskCacheStats stats_;
};

}  // namespace grotto::graph
