add_executable(grotto
  batch_command.cpp
  eval_core.cpp
  main.cpp
  progress.cpp
  render_command.cpp
  wedge.cpp
)
target_link_libraries(grotto PRIVATE grotto_nodes CLI11::CLI11 TBB::tbb grotto_warnings)
target_compile_definitions(grotto PRIVATE GROTTO_VERSION="${PROJECT_VERSION}")
