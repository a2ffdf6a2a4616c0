// Spline: cubic Hermite curve through control points, sampled into oriented samples (paper §3.1).
#include "graph/registry.hpp"
#include "nodes/kernels/spline.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

constexpr double kMaxCoord = 1e7;  // cm (100 km): far beyond any level, keeps float precision sane

// ---- Declaration -------------------------------------------------------------------------
graph::Table default_points() {
  // A gentle S-bend, 40 m long, so a freshly added Spline already shows a tunnel.
  graph::Table t;
  const double xs[4] = {0, 1200, 2600, 4000};
  const double zs[4] = {0, 600, -600, 0};
  for (int i = 0; i < 4; ++i)
    t.rows.push_back({graph::Vec3{xs[i], 0, zs[i]}, std::monostate{}, 1.0});
  return t;
}

graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "Spline";
  d.category = "Curve";
  d.doc = "Cubic Hermite spline through control points, sampled into oriented samples "
          "(position, rotation-minimising frame, radius scale)";
  d.version = 1;
  d.outputs = {{"curve", kCurveType, true, false, "Oriented samples along the spline"}};

  graph::ColumnDecl position{"position", graph::ParamType::kVec3, false, graph::Vec3{},
                             -kMaxCoord, kMaxCoord, "cm", "Control point position (Y is up)"};
  graph::ColumnDecl tangent{"tangent", graph::ParamType::kVec3, true, std::monostate{},
                            -kMaxCoord, kMaxCoord, "cm",
                            "Explicit Hermite tangent; leave empty to derive it from neighbours"};
  graph::ColumnDecl radius{"radius_scale", graph::ParamType::kFloat, false, 1.0, 0.05, 20.0, "",
                           "Local tunnel width multiplier at this point"};
  radius.soft_min = 0.25;
  radius.soft_max = 4;
  d.params = {
      graph::table_param("points", {position, tangent, radius}, default_points(), 2, 4096,
                         "Control points the cave passes through, in order"),
      graph::enum_param("tangent_mode", "catmull_rom", {"catmull_rom", "finite_difference"},
                        "How missing tangents are derived: uniform Catmull-Rom, or chord-length "
                        "finite differences (smoother with uneven spacing)"),
      graph::int_param("subdivisions", 16, 1, 1024, "",
                       "Samples per segment between control points (paper Table 2: 16)")
          .with_soft_range(1, 64),
  };
  return d;
}

kernels::SplineParams unpack(const graph::ParamSet& ps) {
  kernels::SplineParams p;
  const graph::Table& table = ps.get_table("points");
  p.points.reserve(table.rows.size());
  for (const auto& row : table.rows) {
    kernels::ControlPoint cp;
    cp.position = to_glm(std::get<graph::Vec3>(row[0]));
    if (std::holds_alternative<graph::Vec3>(row[1])) cp.tangent = to_glm(std::get<graph::Vec3>(row[1]));
    cp.radius_scale = std::get<double>(row[2]);
    p.points.push_back(cp);
  }
  p.tangent_mode = ps.get_string("tangent_mode") == "finite_difference"
                       ? kernels::TangentMode::kFiniteDifference
                       : kernels::TangentMode::kCatmullRom;
  p.subdivisions = static_cast<int>(ps.get_int("subdivisions"));
  return p;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  auto curve = kernels::sample_spline(unpack(ctx.params()));
  if (!curve.ok()) return fail_from_kernel(ctx, curve.error());
  output_as(ctx, "curve", std::move(curve).value());
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_spline(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.validate = [](const graph::ParamSet& ps) -> std::optional<graph::ParamIssue> {
    if (auto e = kernels::check_spline_params(unpack(ps)))
      return graph::ParamIssue{e->field.substr(0, e->field.find_first_of(".[")), e->message};
    return std::nullopt;
  };
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
