// OSMesa, loaded when a picture is rendered rather than when lsys starts: linked, its LLVM
// would cost every command (check, derive, fmt...) some 30 ms of start-up. Gl holds the
// functions render.cpp calls, looked up by name. The library stays loaded once opened, so
// making a Gl for each render call is cheap.
#pragma once

#include <GL/gl.h>
#include <GL/osmesa.h>

namespace lsys::render::detail {

// clang-format off
#define LSYS_GL_FUNCTIONS(X) \
  X(OSMesaCreateContextExt) X(OSMesaMakeCurrent) X(OSMesaDestroyContext) \
  X(OSMesaGetIntegerv) X(glGetIntegerv) X(glViewport) X(glClearColor) X(glClear) \
  X(glEnable) X(glDisable) X(glDepthFunc) X(glShadeModel) X(glMatrixMode) \
  X(glLoadMatrixd) X(glFinish) X(glGetError) X(glDrawElements) X(glDrawArrays) \
  X(glEnableClientState) X(glDisableClientState) X(glVertexPointer) X(glColorPointer) \
  X(glFrontFace) X(glCullFace) X(glGetFloatv) X(glPointSize) X(glAlphaFunc)
// clang-format on

class Gl {
 public:
  // Throws RenderError naming the library or the function it lacks.
  Gl();
  ~Gl();
  Gl(const Gl&) = delete;
  Gl& operator=(const Gl&) = delete;

#define LSYS_GL_DECLARE(f) decltype(&::f) f = nullptr;
  LSYS_GL_FUNCTIONS(LSYS_GL_DECLARE)
#undef LSYS_GL_DECLARE

 private:
  void* library_ = nullptr;
};

}  // namespace lsys::render::detail
