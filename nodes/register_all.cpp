#include "nodes/register_all.hpp"

#include "graph/compose.hpp"
#include "nodes/port_types.hpp"

namespace grotto::nodes {

void register_all(graph::Registry& registry) {
  register_port_types(registry);
  graph::register_composite_types(registry);
  register_boolean(registry);
  register_contact_sheet(registry);
  register_export_gltf(registry);
  register_load_mesh(registry);
  register_merge(registry);
  register_navigation(registry);
  register_noise(registry);
  register_render(registry);
  register_rock(registry);
  register_scatter(registry);
  register_spline(registry);
  register_stalactite(registry);
  register_sweep(registry);
}

const graph::Registry& builtin_registry() {
  static const graph::Registry registry = [] {
    graph::Registry r;
    register_all(r);
    return r;
  }();
  return registry;
}

}  // namespace grotto::nodes
