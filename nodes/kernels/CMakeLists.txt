# Geometry kernels: plain functions on plain data. No graph types, no file I/O.
add_library(grotto_kernels STATIC
  assets.cpp
  boolean.cpp
  frames.cpp
  gltf.cpp
  noise.cpp
  overlap.cpp
  png.cpp
  render.cpp
  scatter.cpp
  spline.cpp
  sweep.cpp
  weld.cpp
)
target_include_directories(grotto_kernels PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_kernels
  PUBLIC glm::glm
  PRIVATE grotto_warnings TinyGLTF::TinyGLTF TBB::tbb embree CGAL::CGAL)
# CGAL is included only by boolean.cpp; its self-intersection tests may use TBB.
set_source_files_properties(boolean.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_LINKED_WITH_TBB)
