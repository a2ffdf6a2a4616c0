#include "nodes/value_codec.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

#include <nlohmann/json.hpp>

#include "nodes/kernels/navigation.hpp"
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

nlohmann::json vec_json(const glm::vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }
glm::vec3 json_vec(const nlohmann::json& j) {
  return {j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>()};
}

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

std::string encode_nav_report(const void* p) {
  const auto& r = *static_cast<const kernels::NavigationReport*>(p);
  nlohmann::json j;
  j["passable"] = r.is_passable;
  j["path_length_cm"] = r.path_length_cm;
  j["spline_length_cm"] = r.spline_length_cm;
  j["length_ratio"] = r.length_ratio;
  j["clearance_min_cm"] = r.clearance_min_cm;
  j["clearance_at"] = {{"curve", r.clearance_curve}, {"arc_length_cm", r.clearance_arc_cm},
                       {"position", vec_json(r.clearance_position)}};
  j["blocked_at"] = r.is_blocked ? nlohmann::json{{"curve", r.blocked_curve},
                                                  {"arc_length_cm", r.blocked_arc_cm},
                                                  {"position", vec_json(r.blocked_position)}}
                                 : nlohmann::json();
  j["walkable_area_m2"] = r.walkable_area_m2;
  j["islands"] = r.island_count;
  j["polygons"] = r.polygon_count;
  j["ends"] = nlohmann::json::array();
  for (const auto& e : r.ends)
    j["ends"].push_back({{"curve", e.curve}, {"is_curve_start", e.is_curve_start}, {"sample", e.sample},
                         {"position", vec_json(e.position)}, {"on_navmesh", e.is_on_navmesh}});
  j["routes"] = nlohmann::json::array();
  for (const auto& rt : r.routes)
    j["routes"].push_back({{"from", rt.from}, {"to", rt.to}, {"reachable", rt.is_reachable},
                           {"length_cm", rt.length_cm}});
  return j.dump();
}

std::shared_ptr<const void> decode_nav_report(std::string_view bytes) {
  const auto j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (!j.is_object()) return nullptr;
  try {
    kernels::NavigationReport r;
    r.is_passable = j.at("passable").get<bool>();
    r.path_length_cm = j.at("path_length_cm").get<double>();
    r.spline_length_cm = j.at("spline_length_cm").get<double>();
    r.length_ratio = j.at("length_ratio").get<double>();
    r.clearance_min_cm = j.at("clearance_min_cm").get<double>();
    const auto& c = j.at("clearance_at");
    r.clearance_curve = c.at("curve").get<std::size_t>();
    r.clearance_arc_cm = c.at("arc_length_cm").get<double>();
    r.clearance_position = json_vec(c.at("position"));
    const auto& b = j.at("blocked_at");
    r.is_blocked = !b.is_null();
    if (r.is_blocked) {
      r.blocked_curve = b.at("curve").get<std::size_t>();
      r.blocked_arc_cm = b.at("arc_length_cm").get<double>();
      r.blocked_position = json_vec(b.at("position"));
    }
    r.walkable_area_m2 = j.at("walkable_area_m2").get<double>();
    r.island_count = j.at("islands").get<std::size_t>();
    r.polygon_count = j.at("polygons").get<std::size_t>();
    for (const auto& e : j.at("ends"))
      r.ends.push_back({e.at("curve").get<std::size_t>(), e.at("is_curve_start").get<bool>(),
                        e.at("sample").get<std::size_t>(), json_vec(e.at("position")),
                        e.at("on_navmesh").get<bool>()});
    for (const auto& rt : j.at("routes"))
      r.routes.push_back({rt.at("from").get<std::size_t>(), rt.at("to").get<std::size_t>(),
                          rt.at("reachable").get<bool>(), rt.at("length_cm").get<double>()});
    return std::make_shared<const kernels::NavigationReport>(std::move(r));
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

}  // namespace grotto::nodes
