#include "graph/cache.hpp"

#include "graph/disk_cache.hpp"

namespace grotto::graph {

std::shared_ptr<const CachedOutputs> Cache::find(const Hash128& key) {
  {
    std::lock_guard lock(mutex_);
    auto it = entries_.find(key);
    if (it != entries_.end()) {
      ++hits_;
      lru_.splice(lru_.begin(), lru_, it->second.lru);
      return it->second.outputs;
    }
  }
  if (disk_) {
    if (auto loaded = disk_->load(key)) {
      insert_memory(key, loaded);
      std::lock_guard lock(mutex_);
      ++hits_;
      return loaded;
    }
  }
  std::lock_guard lock(mutex_);
  ++misses_;
  return nullptr;
}

void Cache::insert(const Hash128& key, std::shared_ptr<const CachedOutputs> outputs) {
  if (disk_) disk_->store(key, *outputs);
  insert_memory(key, std::move(outputs));
}

void Cache::insert_memory(const Hash128& key, std::shared_ptr<const CachedOutputs> outputs) {
  std::lock_guard lock(mutex_);
  erase_locked(key);
  bytes_ += outputs->byte_size;
  lru_.push_front(key);
  entries_.emplace(key, Entry{std::move(outputs), lru_.begin()});
  evict_locked();
}

void Cache::evict_locked() {
  // The newest entry always stays, even if it alone exceeds the budget.
  while (bytes_ > max_bytes_ && entries_.size() > 1) erase_locked(lru_.back());
}

void Cache::erase_locked(Hash128 key) {
  auto it = entries_.find(key);
  if (it == entries_.end()) return;
  bytes_ -= it->second.outputs->byte_size;
  lru_.erase(it->second.lru);
  entries_.erase(it);
}

void Cache::forget(const Hash128& key) {
  std::lock_guard lock(mutex_);
  erase_locked(key);
}

void Cache::clear() {
  std::lock_guard lock(mutex_);
  entries_.clear();
  lru_.clear();
  bytes_ = 0;
}

CacheStats Cache::stats() const {
  std::lock_guard lock(mutex_);
  return CacheStats{hits_, misses_, entries_.size(), bytes_};
}

}  // namespace grotto::graph
