# The editor, in layers (STYLE.md sections 1 and 9). Only grotto_editor_platform and the
# viewport touch GLFW/OpenGL; model and canvas need no window and are tested headlessly.

# Editing model: document, undo/redo, commands, clipboard, recovery, live evaluation worker.
add_library(grotto_editor_model STATIC
  model/commands.cpp
  model/document.cpp
  model/live_eval.cpp
  model/recovery.cpp
)
target_include_directories(grotto_editor_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grotto_editor_model PUBLIC grotto_graph Threads::Threads
                                          PRIVATE grotto_warnings)

# Node canvas and inspector: Dear ImGui draw lists and widgets only, no GL or window.
add_library(grotto_editor_canvas STATIC
  canvas/canvas.cpp
  canvas/inspector.cpp
)
target_link_libraries(grotto_editor_canvas PUBLIC grotto_editor_model PkgConfig::IMGUI
                                           PRIVATE grotto_warnings)
