# Geometry kernels: plain functions on plain data. No graph types, no file I/O.
# CGAL is compiled only in boolean.cpp and its stages (boolean/), as its own object library
# linked privately: CGAL's compile options (-frounding-math among them) then stay off every
# other kernel, and only its link dependencies (GMP, MPFR) travel on.
add_library(grotto_boolean OBJECT boolean.cpp boolean/assemble.cpp boolean/checks.cpp
                                  boolean/localise.cpp)
target_include_directories(grotto_boolean PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_boolean PRIVATE grotto_warnings glm::glm TBB::tbb CGAL::CGAL grotto_format)
# Its self-intersection tests may use TBB.
target_compile_definitions(grotto_boolean PRIVATE CGAL_LINKED_WITH_TBB)

add_library(grotto_kernels STATIC
  assets.cpp
  embree.cpp
  embree_library.cpp
  frames.cpp
  mesh_checks.cpp
  gltf/chunks.cpp
  gltf/container.cpp
  gltf/reader.cpp
  gltf/summary.cpp
  gltf/writer.cpp
  navigation.cpp
  noise.cpp
  overlap.cpp
  png.cpp
  render.cpp
  scatter.cpp
  spline.cpp
  sweep.cpp
  topology.cpp
  weld.cpp
)
target_include_directories(grotto_kernels PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_kernels
  PUBLIC glm::glm grotto_format
  PRIVATE grotto_warnings grotto_boolean TinyGLTF::TinyGLTF TBB::tbb ${CMAKE_DL_LIBS})
# Embree is loaded on first use (embree_library.cpp), not linked: only its headers are seen here,
# and the path of the library they belong to.
target_include_directories(grotto_kernels SYSTEM PRIVATE
                           $<TARGET_PROPERTY:embree,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(grotto_kernels PRIVATE GROTTO_EMBREE_LIBRARY="$<TARGET_FILE:embree>")
# Recast and Detour are seen only by navigation.cpp; their headers are system headers.
target_include_directories(grotto_kernels SYSTEM PRIVATE ${RECAST_INCLUDE_DIR})
target_link_libraries(grotto_kernels PRIVATE ${DETOUR_LIBRARY} ${RECAST_LIBRARY})
