// The editor's one PNG writer: reads back the default framebuffer and writes it as a PNG file
// (8-bit RGB, top row first). Used by --screenshot and by the test hook's F12. Needs a current
// GL context with editor/platform/gl.hpp loaded.
#pragma once

#include <string>

namespace grotto::editor {

// Writes the (width x height) pixels of the framebuffer to `path`, atomically (a temporary file,
// then a rename): a reader polling for `path` never sees half a PNG. False when the encoder or
// the rename fails (nothing is left at `path` then).
bool write_framebuffer_png(const std::string& path, int width, int height);

}  // namespace grotto::editor
