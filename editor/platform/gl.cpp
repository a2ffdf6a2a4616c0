#include "editor/platform/gl.hpp"

#include <string>

namespace grotto::editor::gl {

#define GROTTO_GL_DEFINE(name, type) type name = nullptr;
GROTTO_GL_FUNCTIONS(GROTTO_GL_DEFINE)
#undef GROTTO_GL_DEFINE

const char* load(GetProcFn get_proc) {
#define GROTTO_GL_LOAD(name, type)                     \
  name = reinterpret_cast<type>(get_proc("gl" #name)); \
  if (!name) return "gl" #name;
  GROTTO_GL_FUNCTIONS(GROTTO_GL_LOAD)
#undef GROTTO_GL_LOAD
  return nullptr;
}

}  // namespace grotto::editor::gl
