# What the grotto command shares with benchmarks: the job runner, wedges, batch reports.
add_library(grotto_cli_core STATIC
  batch_command.cpp
  check_command.cpp
  eval_core.cpp
  progress.cpp
  render_command.cpp
  wedge.cpp
)
target_include_directories(grotto_cli_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_cli_core PUBLIC grotto_nodes CLI11::CLI11 PRIVATE grotto_warnings)
target_compile_definitions(grotto_cli_core PRIVATE GROTTO_VERSION="${PROJECT_VERSION}")

add_executable(grotto main.cpp)
target_link_libraries(grotto PRIVATE grotto_cli_core grotto_nodes CLI11::CLI11 TBB::tbb grotto_warnings)
target_compile_definitions(grotto PRIVATE GROTTO_VERSION="${PROJECT_VERSION}")
