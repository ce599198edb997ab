#include "render/internal/gl_api.h"

#include <mutex>
#include <stdexcept>
#include <string>

namespace turnlab::render::internal::gl {

#define TURNLAB_GL_DEFINE(type, name) type name = nullptr;
TURNLAB_GL_FUNCTIONS(TURNLAB_GL_DEFINE)
#undef TURNLAB_GL_DEFINE

void Load(ProcLoader loader) {
  static std::once_flag once;
  static std::string missing;
  std::call_once(once, [&] {
#define TURNLAB_GL_RESOLVE(type, name)               \
  name = reinterpret_cast<type>(loader("gl" #name)); \
  if (name == nullptr && missing.empty()) missing = "gl" #name;
    TURNLAB_GL_FUNCTIONS(TURNLAB_GL_RESOLVE)
#undef TURNLAB_GL_RESOLVE
  });
  if (!missing.empty()) {
    throw std::runtime_error("OpenGL function " + missing +
                             " is not available from the off-screen context");
  }
}

}  // namespace turnlab::render::internal::gl
