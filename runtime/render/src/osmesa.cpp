// Gl: libOSMesa opened by its run-time name and its functions found in it.
#include "osmesa.hpp"

#include <dlfcn.h>

#include <fmt/format.h>

#include "lsys/render/render.hpp"

namespace lsys::render::detail {

Gl::Gl() {
  // Never unloaded: its LLVM starts once a process, and what it keeps stays reachable.
  for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"})
    if ((library_ = dlopen(name, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE))) break;
  if (!library_)
    throw RenderError(fmt::format(
        "rendering needs OSMesa (Debian's package libosmesa6), which cannot be loaded: {}",
        dlerror()));
  auto find = [&](const char* name) {
    void* f = dlsym(library_, name);
    if (!f) {
      dlclose(library_);
      throw RenderError(fmt::format("the OSMesa library has no function {}", name));
    }
    return f;
  };
#define LSYS_GL_FIND(f) f = reinterpret_cast<decltype(f)>(find(#f));
  LSYS_GL_FUNCTIONS(LSYS_GL_FIND)
#undef LSYS_GL_FIND
}

Gl::~Gl() {
  dlclose(library_);
}

}  // namespace lsys::render::detail
