// In-memory cache of node outputs, keyed by content: node type + version + params + input keys.
// Thread-safe; bounded in bytes with least-recently-used eviction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "graph/hash.hpp"
#include "graph/node_decl.hpp"

namespace grotto::graph {

struct CachedOutputs {
  std::vector<Value> outputs;  // one per declared output port, in declaration order
  std::vector<std::string> warnings;  // ExecContext::warn, in order
  std::size_t byte_size = 0;   // approximate memory held
};

struct CacheStats {
  std::uint64_t hits = 0, misses = 0;
  std::size_t entries = 0, bytes = 0;
};

class DiskCache;

class Cache {
 public:
  explicit Cache(std::size_t max_bytes = std::size_t{2} << 30) : max_bytes_(max_bytes) {}

  // Memory first, then the disk cache if one is attached (a disk hit is kept in memory too).
  std::shared_ptr<const CachedOutputs> find(const Hash128& key);  // counts a hit or a miss
  // Keeps the outputs in memory and, if attached and serialisable, on disk.
  void insert(const Hash128& key, std::shared_ptr<const CachedOutputs> outputs);
  // Drops the outputs kept in memory under `key` (the disk cache keeps its copy).
  void forget(const Hash128& key);
  void attach_disk(std::shared_ptr<DiskCache> disk) { disk_ = std::move(disk); }
  DiskCache* disk() const { return disk_.get(); }
  void clear();
  CacheStats stats() const;

 private:
  struct Entry {
    std::shared_ptr<const CachedOutputs> outputs;
    std::list<Hash128>::iterator lru;
  };
  void evict_locked();
  void erase_locked(Hash128 key);  // the memory entry, if any (by value: it may be lru_.back())
  void insert_memory(const Hash128& key, std::shared_ptr<const CachedOutputs> outputs);

  std::shared_ptr<DiskCache> disk_;
  mutable std::mutex mutex_;
  std::size_t max_bytes_;
  std::size_t bytes_ = 0;
  std::uint64_t hits_ = 0, misses_ = 0;
  std::map<Hash128, Entry> entries_;
  std::list<Hash128> lru_;  // front = most recently used
};

}  // namespace grotto::graph
