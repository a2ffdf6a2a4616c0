# Node types: thin adapters between the graph and the kernels, one file per node type.
add_library(grotto_nodes STATIC
  boolean.cpp
  contact_sheet.cpp
  export_gltf.cpp
  load_mesh.cpp
  merge.cpp
  navigation.cpp
  noise.cpp
  port_types.cpp
  register_all.cpp
  render.cpp
  rock.cpp
  scatter.cpp
  spline.cpp
  stalactite.cpp
  sweep.cpp
  value_codec.cpp
)
target_include_directories(grotto_nodes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_nodes PUBLIC grotto_graph grotto_kernels PRIVATE grotto_warnings)
