include(GoogleTest)

add_library(grotto_test_common STATIC
  common/mesh_checks.cpp
)
target_include_directories(grotto_test_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_test_common PUBLIC grotto_kernels GTest::gtest PRIVATE grotto_warnings)

function(grotto_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE grotto_test_common GTest::gtest_main grotto_warnings
                                        nlohmann_json::nlohmann_json)
  # GCC 12 at -O3 reports false -Wrestrict positives inside std::string (GCC bug 105329).
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
  # Test discovery runs the binary without the ENVIRONMENT below, so the path is compiled in too.
  target_compile_definitions(${name} PRIVATE GROTTO_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "GROTTO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

grotto_test(grotto_kernel_tests
  kernels/assets_test.cpp
  kernels/boolean_test.cpp
  kernels/boolean_assemble_test.cpp
  kernels/boolean_checks_test.cpp
  kernels/boolean_localise_test.cpp
  kernels/boolean_robustness_test.cpp
  kernels/frames_test.cpp
  kernels/gltf_chunks_test.cpp
  kernels/gltf_summary_test.cpp
  kernels/gltf_test.cpp
  kernels/navigation_test.cpp
  kernels/mesh_checks_test.cpp
  kernels/noise_test.cpp
  kernels/overlap_test.cpp
  kernels/render_test.cpp
  kernels/scatter_test.cpp
  kernels/spline_test.cpp
  kernels/sweep_test.cpp
  kernels/topology_test.cpp
  kernels/union_find_test.cpp
)

grotto_test(grotto_graph_tests
  graph/cache_test.cpp
  graph/compose_test.cpp
  graph/disk_cache_test.cpp
  graph/graph_test.cpp
  graph/memory_test.cpp
  graph/param_test.cpp
  graph/serialize_test.cpp
)
target_link_libraries(grotto_graph_tests PRIVATE grotto_graph)

grotto_test(grotto_node_tests
  nodes/boolean_test.cpp
  nodes/export_gltf_test.cpp
  nodes/load_mesh_test.cpp
  nodes/merge_test.cpp
  nodes/navigation_test.cpp
  nodes/noise_test.cpp
  nodes/registry_test.cpp
  nodes/render_test.cpp
  nodes/rock_test.cpp
  nodes/scatter_test.cpp
  nodes/spline_test.cpp
  nodes/stalactite_test.cpp
  nodes/sweep_test.cpp
)
target_link_libraries(grotto_node_tests PRIVATE grotto_nodes)

grotto_test(grotto_io_tests
  io/cli_test.cpp
  io/check_cli_test.cpp
  io/compose_cli_test.cpp
  io/loader_corpus_test.cpp
  io/render_cli_test.cpp
  io/scale_test.cpp
  io/thread_placement_test.cpp
)
target_link_libraries(grotto_io_tests PRIVATE grotto_cli_core grotto_nodes TinyGLTF::TinyGLTF)
target_compile_definitions(grotto_io_tests PRIVATE GROTTO_CLI_PATH="$<TARGET_FILE:grotto>")
add_dependencies(grotto_io_tests grotto)

# The geometric fuzz harness (docs/fuzz.md): edits of the shipped graphs, each run by grotto eval
# in a child process and checked with the kernels' mesh diagnosis.
add_executable(grotto-fuzz
  fuzz/child_process.cpp
  fuzz/geometry_fuzz.cpp
  fuzz/mutate.cpp
)
target_include_directories(grotto-fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto-fuzz PRIVATE grotto_kernels nlohmann_json::nlohmann_json CLI11::CLI11
                                          Threads::Threads grotto_warnings)
target_compile_options(grotto-fuzz PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
target_compile_definitions(grotto-fuzz PRIVATE GROTTO_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}"
                                               GROTTO_CLI_PATH="$<TARGET_FILE:grotto>")
add_dependencies(grotto-fuzz grotto)

# A fixed-seed slice (CI): every crash, hang or invalid cave fails it (timing: docs/fuzz.md).
set(GROTTO_FUZZ_SLICE_CASES 200 CACHE STRING "Cases in the GeometryFuzz.FixedSeedSlice test")
add_test(NAME GeometryFuzz.FixedSeedSlice
         COMMAND grotto-fuzz --cases ${GROTTO_FUZZ_SLICE_CASES} --seed 20261215 --jobs 2 --no-minimise
                 --failures ${CMAKE_CURRENT_BINARY_DIR}/fuzz-failures/slice
                 --report ${CMAKE_CURRENT_BINARY_DIR}/fuzz-slice-report.json)
set_tests_properties(GeometryFuzz.FixedSeedSlice PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
# Every case that ever failed, replayed as stored. These are the hardest cases found, and a few
# take 8-9.6 s of CPU on the 2-core VM, near the fuzz bar's 10 s, and up to 15 s when the
# machine is shared: replayed with a 20 s bound so that CI does not flip on a slower or busier
# machine (the bar itself is measured by the 10,000-case run, docs/fuzz.md). A crash, an
# invalid cave or a real hang still fails it.
add_test(NAME GeometryFuzz.Regressions
         COMMAND grotto-fuzz --regressions ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions --jobs 2
                 --time-bound 20
                 --failures ${CMAKE_CURRENT_BINARY_DIR}/fuzz-failures/regressions
                 --report ${CMAKE_CURRENT_BINARY_DIR}/fuzz-regressions-report.json)
set_tests_properties(GeometryFuzz.Regressions PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE)

add_test(NAME GnuParallel.ShardedWedgeAsDocumented
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/io/gnu_parallel_test.sh $<TARGET_FILE:grotto> ${PROJECT_SOURCE_DIR})

if(GROTTO_BUILD_EDITOR)
  grotto_test(grotto_editor_tests
    editor/app_test.cpp
    editor/canvas_test.cpp
    editor/coarse_mesh_test.cpp
    editor/export_test.cpp
    editor/file_browser_test.cpp
    editor/frame_damage_test.cpp
    editor/grouping_test.cpp
    editor/inspector_test.cpp
    editor/layout_test.cpp
    editor/model_test.cpp
    editor/nav_overlay_test.cpp
    editor/scene_test.cpp
  )
  target_link_libraries(grotto_editor_tests PRIVATE grotto_editor_app grotto_editor_measure
                                                    grotto_editor_canvas grotto_editor_viewport
                                                    grotto_nodes)
  target_compile_definitions(grotto_editor_tests PRIVATE GROTTO_CLI_PATH="$<TARGET_FILE:grotto>")
  add_dependencies(grotto_editor_tests grotto)

  grotto_test(grotto_editor_screenshot_tests editor/screenshot_test.cpp)
  target_link_libraries(grotto_editor_screenshot_tests PRIVATE PkgConfig::IMGUI)
  target_compile_definitions(grotto_editor_screenshot_tests
    PRIVATE GROTTO_EDITOR_PATH="$<TARGET_FILE:grotto-editor>" STB_IMAGE_IMPLEMENTATION)
  add_dependencies(grotto_editor_screenshot_tests grotto-editor)

  # Real X input (xdotool) into the built editor under xvfb-run.
  grotto_test(grotto_editor_ui_tests editor/ui_test.cpp)
  target_link_libraries(grotto_editor_ui_tests PRIVATE PkgConfig::IMGUI nlohmann_json::nlohmann_json)
  target_compile_definitions(grotto_editor_ui_tests
    PRIVATE GROTTO_EDITOR_PATH="$<TARGET_FILE:grotto-editor>" STB_IMAGE_IMPLEMENTATION)
  add_dependencies(grotto_editor_ui_tests grotto-editor)
endif()
