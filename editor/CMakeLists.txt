# The editor, in layers (STYLE.md sections 1 and 9). Only grotto_editor_platform and the
# viewport touch GLFW/OpenGL; model and canvas need no window and are tested headlessly.

# Editing model: document, undo/redo, commands, clipboard, recovery, live evaluation worker.
add_library(grotto_editor_model STATIC
  model/commands.cpp
  model/document.cpp
  model/grouping.cpp
  model/layout.cpp
  model/live_eval.cpp
  model/recovery.cpp
  model/wiring.cpp
)
target_include_directories(grotto_editor_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_editor_model PUBLIC grotto_graph Threads::Threads
                                          PRIVATE grotto_warnings nlohmann_json::nlohmann_json)

# Node canvas and inspector: Dear ImGui draw lists and widgets only, no GL or window.
add_library(grotto_editor_canvas STATIC
  canvas/add_menu.cpp
  canvas/canvas.cpp
  canvas/file_browser.cpp
  canvas/frames.cpp
  canvas/grouping.cpp
  canvas/inspector.cpp
  canvas/minimap.cpp
  canvas/node_menu.cpp
  canvas/number_field.cpp
  canvas/reroutes.cpp
  canvas/shortcut_overlay.cpp
)
target_link_libraries(grotto_editor_canvas PUBLIC grotto_editor_model PkgConfig::IMGUI
                                           PRIVATE grotto_warnings)

# Platform: the GL function loader (through GLFW) and the window's input events (GLFW callbacks
# forwarded to the ImGui backend). With the viewport, the only GL and GLFW code.
add_library(grotto_editor_platform STATIC
  platform/gl.cpp
  platform/draw_callbacks.cpp
  platform/editor_window.cpp
  platform/frame_damage.cpp
  platform/screenshot.cpp
  platform/sub_buffer.cpp
  platform/window_events.cpp
)
target_include_directories(grotto_editor_platform PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_editor_platform PUBLIC OpenGL::GL PRIVATE glfw PkgConfig::IMGUI
                                             grotto_warnings)

# Viewport: renders evaluated meshes, curves, instances and lines. It reads port values through
# viewport/scene.cpp and viewport/output_stats.cpp (the spreadsheet's numbers), which include the
# plain data headers nodes/kernels/types.hpp and nodes/port_types.hpp only; it links no node or
# kernel library.
add_library(grotto_editor_viewport STATIC
  viewport/camera.cpp
  viewport/coarse_mesh.cpp
  viewport/nav_overlay.cpp
  viewport/output_stats.cpp
  viewport/renderer.cpp
  viewport/scene.cpp
  viewport/viewport.cpp
  viewport/viewport_camera.cpp
  viewport/viewport_drag.cpp
  viewport/viewport_handles.cpp
  viewport/viewport_toolbar.cpp
)
target_link_libraries(grotto_editor_viewport PUBLIC grotto_editor_model grotto_editor_platform
                                             PkgConfig::IMGUI glm::glm
                                             PRIVATE grotto_warnings nlohmann_json::nlohmann_json
                                                     meshoptimizer::meshoptimizer)

# The app controller: panels and their layout, menus, modal popups, files and recovery, the
# spreadsheet tab and the --test-dir hook.
add_library(grotto_editor_app STATIC
  app/app.cpp
  app/files.cpp
  app/layout.cpp
  app/menus.cpp
  app/popups.cpp
  app/spreadsheet.cpp
  test_hook.cpp
)
target_link_libraries(grotto_editor_app PUBLIC grotto_editor_canvas grotto_editor_viewport
                                        grotto_nodes
                                        PRIVATE glfw grotto_warnings)

# The --measure harness (frame times and edit-to-screen latency), kept with the benchmarks.
add_library(grotto_editor_measure STATIC ${PROJECT_SOURCE_DIR}/bench/editor_measure.cpp)
target_link_libraries(grotto_editor_measure PUBLIC grotto_editor_viewport PRIVATE grotto_warnings)

add_executable(grotto-editor main.cpp)
target_link_libraries(grotto-editor PRIVATE grotto_editor_app grotto_editor_measure
                                            grotto_editor_platform glfw OpenGL::GL grotto_warnings)
target_compile_definitions(grotto-editor PRIVATE GROTTO_VERSION="${PROJECT_VERSION}")
