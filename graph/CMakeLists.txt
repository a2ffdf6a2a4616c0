# Numbers in messages, written as people write them: no dependencies, shared by the graph core,
# the kernels and the editor.
add_library(grotto_format STATIC format.cpp)
target_include_directories(grotto_format PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_format PRIVATE grotto_warnings)

# The DAG core. Knows no geometry: it moves opaque typed values (STYLE.md section 1).
add_library(grotto_graph STATIC
  cache.cpp
  compose.cpp
  disk_cache.cpp
  error.cpp
  evaluator.cpp
  graph.cpp
  hash.cpp
  interface.cpp
  memory.cpp
  node_decl.cpp
  param.cpp
  provenance.cpp
  registry.cpp
  serialize.cpp
)
target_include_directories(grotto_graph PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_graph
  PUBLIC nlohmann_json::nlohmann_json grotto_format
  PRIVATE grotto_warnings TBB::tbb)
target_compile_definitions(grotto_graph PRIVATE GROTTO_VERSION="${PROJECT_VERSION}")
