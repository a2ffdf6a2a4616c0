# What the grotto command shares with benchmarks: the job runner, wedges, batch reports.
add_library(grotto_cli_core STATIC
  batch_command.cpp
  check_command.cpp
  eval_core.cpp
  progress.cpp
  render_command.cpp
  thread_placement.cpp
  wedge.cpp
)
target_include_directories(grotto_cli_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_cli_core PUBLIC grotto_nodes CLI11::CLI11 PRIVATE grotto_warnings)
target_compile_definitions(grotto_cli_core PRIVATE GROTTO_VERSION="${PROJECT_VERSION}")

# The CLI proper, libexec/grotto; `grotto` (below) starts it.
add_executable(grotto-cli main.cpp)
set_target_properties(grotto-cli PROPERTIES OUTPUT_NAME grotto
                                            RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/libexec)
target_link_libraries(grotto-cli PRIVATE grotto_cli_core grotto_nodes CLI11::CLI11 TBB::tbb grotto_warnings)
target_compile_definitions(grotto-cli PRIVATE GROTTO_VERSION="${PROJECT_VERSION}")

# The `grotto` command: starts libexec/grotto with huge pages on, without the CLI's heavy shared
# libraries (cli/launcher.cpp). Linked statically, so that it loads nothing itself before its
# exec (`grotto --version`: medians 8.4 -> 7.4-8.0 ms against libc and ld.so loaded).
add_executable(grotto launcher.cpp ${PROJECT_SOURCE_DIR}/graph/memory.cpp)
target_include_directories(grotto PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto PRIVATE grotto_warnings)
target_link_options(grotto PRIVATE -static)
add_dependencies(grotto grotto-cli)
