#include "editor/app/spreadsheet.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "graph/format.hpp"

namespace grotto::editor {
namespace {

constexpr ImGuiTableFlags kTableFlags =
    ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp;

void cell_text(const std::string& text) {
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(text.c_str());
}

// "lo .. hi", numbers as people write them (no exponent).
std::string range_text(double lo, double hi) {
  return graph::format_number(lo) + " .. " + graph::format_number(hi);
}

// `v` rounded to `decimals` places, without a sign on zero.
std::string rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  double r = std::round(v * scale) / scale;
  if (r == 0) r = 0;  // -0 -> 0
  return graph::format_number(r);
}

std::string vec_text(const glm::vec3& v, int decimals) {
  return rounded(v.x, decimals) + ", " + rounded(v.y, decimals) + ", " + rounded(v.z, decimals);
}

void attribute_table(const OutputStats& s) {
  if (!ImGui::BeginTable("##attributes", 5, kTableFlags)) return;
  ImGui::TableSetupColumn("attribute");
  ImGui::TableSetupColumn("count");
  ImGui::TableSetupColumn("x / u");
  ImGui::TableSetupColumn("y / v");
  ImGui::TableSetupColumn("z");
  ImGui::TableHeadersRow();
  for (const auto& a : s.attributes) {
    ImGui::TableNextRow();
    cell_text(a.name);
    cell_text(std::to_string(a.count));
    for (int c = 0; c < 3; ++c)
      cell_text(c < a.component_count ? range_text(a.min[c], a.max[c]) : "");
  }
  ImGui::EndTable();
}

void instance_table(const OutputStats& s) {
  const ImVec2 size{0, std::max(ImGui::GetContentRegionAvail().y, 6 * ImGui::GetFrameHeight())};
  if (!ImGui::BeginTable("##instances", 6,
                         kTableFlags | ImGuiTableFlags_ScrollY | ImGuiTableFlags_Resizable, size))
    return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("#");
  ImGui::TableSetupColumn("asset");
  ImGui::TableSetupColumn("on");
  ImGui::TableSetupColumn("position (cm)");
  ImGui::TableSetupColumn("scale");
  ImGui::TableSetupColumn("rotation XYZ (deg)");
  ImGui::TableHeadersRow();
  ImGuiListClipper clipper;
  clipper.Begin(static_cast<int>(s.instances.size()));
  while (clipper.Step())
    for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
      const InstanceRow& r = s.instances[static_cast<std::size_t>(i)];
      ImGui::TableNextRow();
      cell_text(std::to_string(i));
      cell_text(r.asset);
      cell_text(r.category == 0 ? "floor" : r.category == 1 ? "ceiling" : "");
      cell_text(vec_text(r.position, 1));
      cell_text(vec_text(r.scale, 3));
      cell_text(vec_text(r.rotation_deg, 1));
    }
  ImGui::EndTable();
}

}  // namespace

void draw_spreadsheet(const OutputStats& s) {
  if (s.sources.empty()) {
    ImGui::TextDisabled("Nothing shown in the viewport yet.");
    return;
  }
  std::string sources;
  for (const auto& src : s.sources) sources += (sources.empty() ? "" : ", ") + src;
  ImGui::TextDisabled("output of %s", sources.c_str());
  ImGui::Text("%zu vertices, %zu triangles in %zu mesh%s", s.vertex_count, s.triangle_count,
              s.mesh_count, s.mesh_count == 1 ? "" : "es");
  if (s.instance_count > 0)
    ImGui::Text("%zu instances of %zu assets (%zu triangles together)", s.instance_count,
                s.asset_count, s.asset_triangle_count);
  if (s.curve_sample_count > 0) ImGui::Text("%zu curve samples", s.curve_sample_count);
  if (s.has_bounds)
    ImGui::Text("bounds (cm): x %s, y %s, z %s", range_text(s.bounds_min.x, s.bounds_max.x).c_str(),
                range_text(s.bounds_min.y, s.bounds_max.y).c_str(),
                range_text(s.bounds_min.z, s.bounds_max.z).c_str());
  if (!s.attributes.empty()) attribute_table(s);
  if (!s.instances.empty()) instance_table(s);
}

}  // namespace grotto::editor
