// Registration of every node type and port type this build ships.
#pragma once

#include "graph/registry.hpp"

namespace grotto::nodes {

// One per node file, in nodes/<snake_name>.cpp.
void register_boolean(graph::Registry& registry);
void register_contact_sheet(graph::Registry& registry);
void register_export_gltf(graph::Registry& registry);
void register_load_mesh(graph::Registry& registry);
void register_merge(graph::Registry& registry);
void register_navigation(graph::Registry& registry);
void register_noise(graph::Registry& registry);
void register_render(graph::Registry& registry);
void register_rock(graph::Registry& registry);
void register_scatter(graph::Registry& registry);
void register_spline(graph::Registry& registry);
void register_stalactite(graph::Registry& registry);
void register_sweep(graph::Registry& registry);

// Port types first, then every node type (alphabetical).
void register_all(graph::Registry& registry);

// A registry with everything registered, built once.
const graph::Registry& builtin_registry();

}  // namespace grotto::nodes
