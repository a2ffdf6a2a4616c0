#include "nodes/value_codec.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

#include "nodes/kernels/types.hpp"

namespace grotto::nodes {
namespace {

constexpr std::uint32_t kCodecVersion = 2;  // 2: Mesh carries sections

template <class T>
void put_array(std::string& out, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  bool version() {
    std::uint32_t v = 0;
    if (bytes_.size() < sizeof v) return false;
    std::memcpy(&v, bytes_.data(), sizeof v);
    pos_ = sizeof v;
    return v == kCodecVersion;
  }
  template <class T>
  bool array(std::vector<T>& v) {
    std::uint64_t n = 0;
    if (bytes_.size() - pos_ < sizeof n) return false;
    std::memcpy(&n, bytes_.data() + pos_, sizeof n);
    pos_ += sizeof n;
    if (n > (bytes_.size() - pos_) / sizeof(T)) return false;
    v.resize(static_cast<std::size_t>(n));
    std::memcpy(v.data(), bytes_.data() + pos_, v.size() * sizeof(T));
    pos_ += v.size() * sizeof(T);
    return true;
  }
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

std::string header() { return std::string(reinterpret_cast<const char*>(&kCodecVersion), sizeof kCodecVersion); }

}  // namespace

std::string encode_curve(const void* p) {
  const auto& c = *static_cast<const kernels::Curve*>(p);
  std::string out = header();
  put_array(out, c.positions);
  put_array(out, c.rotations);
  put_array(out, c.scales);
  put_array(out, c.arc_lengths);
  return out;
}

std::shared_ptr<const void> decode_curve(std::string_view bytes) {
  kernels::Curve c;
  Reader r(bytes);
  if (!r.version() || !r.array(c.positions) || !r.array(c.rotations) || !r.array(c.scales) ||
      !r.array(c.arc_lengths) || !r.at_end())
    return nullptr;
  const std::size_t n = c.positions.size();
  if (c.rotations.size() != n || c.scales.size() != n || c.arc_lengths.size() != n) return nullptr;
  return std::make_shared<const kernels::Curve>(std::move(c));
}

std::string encode_mesh(const void* p) {
  const auto& m = *static_cast<const kernels::Mesh*>(p);
  std::string out = header();
  put_array(out, m.positions);
  put_array(out, m.normals);
  put_array(out, m.uvs);
  put_array(out, m.indices);
  put_array(out, m.sections);
  return out;
}

std::shared_ptr<const void> decode_mesh(std::string_view bytes) {
  kernels::Mesh m;
  Reader r(bytes);
  if (!r.version() || !r.array(m.positions) || !r.array(m.normals) || !r.array(m.uvs) ||
      !r.array(m.indices) || !r.array(m.sections) || !r.at_end())
    return nullptr;
  const std::size_t n = m.positions.size();
  if ((!m.normals.empty() && m.normals.size() != n) || (!m.uvs.empty() && m.uvs.size() != n) ||
      (!m.sections.empty() && m.sections.size() != n) || m.indices.size() % 3 != 0)
    return nullptr;
  for (std::uint32_t i : m.indices)
    if (i >= n) return nullptr;
  return std::make_shared<const kernels::Mesh>(std::move(m));
}

std::string encode_glb(const void* p) {
  const auto& g = *static_cast<const kernels::GlbDocument*>(p);
  std::string out = header();
  put_array(out, g.bytes);
  return out;
}

std::shared_ptr<const void> decode_glb(std::string_view bytes) {
  kernels::GlbDocument g;
  Reader r(bytes);
  if (!r.version() || !r.array(g.bytes) || !r.at_end()) return nullptr;
  return std::make_shared<const kernels::GlbDocument>(std::move(g));
}

}  // namespace grotto::nodes
