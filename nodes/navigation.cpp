// Navigation: is the cave playable? A Recast navmesh of the walkable floor, Detour paths between
// the passage ends, and a report (issue 15).
#include "nodes/kernels/navigation.hpp"
#include "graph/registry.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "Navigation";
  d.category = "Analysis";
  d.doc =
      "Builds a navmesh of the walkable cave floor (Recast) and checks that an agent can walk "
      "between every pair of curve ends (Detour); placed instances are obstacles";
  d.version = 2;  // 2: tiled build, obstacles sampled at cell centres (issue 15)
  d.inputs = {
      {"cave", kMeshType, true, false, "The final cave mesh (e.g. Boolean's or Noise's mesh)"},
      {"instances", kInstancesType, false, true,
       "Placed assets (e.g. Scatter's instances), rasterised as solid obstacles"},
      {"curves", kCurveType, true, true,
       "The Spline curves of the passages: their ends are the places to connect"},
  };
  d.outputs = {
      {"navmesh", kMeshType, true, false,
       "The walkable floor as triangles (normals up), for the viewport and ExportGltf's navmesh"},
      {"path", kLinesType, true, false,
       "The paths between the ends (green: complete, red: stops short), a red mark where the walk "
       "is blocked and a yellow one at the narrowest clearance"},
      {"report", kNavReportType, true, false,
       "Passable, path length and its ratio to the spline, narrowest clearance and where, "
       "blocked spot, walkable area, islands"},
  };
  d.params = {
      graph::float_param("agent_radius", 40, 1, 1000, "cm",
                         "Half the agent's width: the floor is narrowed by this much along walls")
          .with_soft_range(10, 100),
      graph::float_param("agent_height", 180, 1, 5000, "cm",
                         "Floor under a lower roof is not walkable")
          .with_soft_range(50, 300),
      graph::float_param("max_climb", 40, 0, 1000, "cm",
                         "Highest step (a ledge, a low rock) the agent walks over")
          .with_soft_range(0, 100),
      graph::float_param("max_slope_deg", 45, 1, 89, "deg",
                         "Steeper surfaces are walls, not floor"),
      graph::float_param(
          "cell_size", 20, 1, 1000, "cm",
          "Voxel width; smaller is finer and slower; at most agent_radius, a half to a "
          "third of it")
          .with_soft_range(5, 50),
      graph::float_param("cell_height", 10, 1, 1000, "cm", "Voxel height; at most max_climb")
          .with_soft_range(5, 50),
  };
  return d;
}

kernels::NavigationParams unpack(const graph::ParamSet& ps) {
  kernels::NavigationParams p;
  p.agent_radius = ps.get_float("agent_radius");
  p.agent_height = ps.get_float("agent_height");
  p.max_climb = ps.get_float("max_climb");
  p.max_slope_deg = ps.get_float("max_slope_deg");
  p.cell_size = ps.get_float("cell_size");
  p.cell_height = ps.get_float("cell_height");
  return p;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  std::vector<const kernels::Instances*> obstacles;
  for (const graph::Value& v : ctx.inputs("instances"))
    obstacles.push_back(input_as<kernels::Instances>(v));
  std::vector<const kernels::Curve*> curves;
  for (const graph::Value& v : ctx.inputs("curves")) curves.push_back(input_as<kernels::Curve>(v));
  auto nav = kernels::navigate(*input_as<kernels::Mesh>(ctx, "cave"), obstacles, curves,
                               unpack(ctx.params()));
  if (!nav.ok()) return fail_from_kernel(ctx, nav.error());
  kernels::NavigationResult result = std::move(nav).value();
  output_as(ctx, "navmesh", std::move(result.navmesh));
  output_as(ctx, "path", std::move(result.path));
  output_as(ctx, "report", std::move(result.report));
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_navigation(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.validate = [](const graph::ParamSet& ps) -> std::optional<graph::ParamIssue> {
    if (auto e = kernels::check_navigation_params(unpack(ps)))
      return graph::ParamIssue{e->field, e->message};
    return std::nullopt;
  };
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
