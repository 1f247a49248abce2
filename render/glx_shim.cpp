// GLEW under OSMesa (issue 5, "known facts"): Debian's VTK 9.1 loads OpenGL entry points
// through the system GLEW, which asks glXGetProcAddressARB. With only an OSMesa context
// those pointers lead nowhere, so this file, linked into the headless executables only,
// answers GL names from OSMesa and passes GLX names on to the real libGL. glewInit then
// fails only for want of a GLX display, which an OSMesa program does not need.
// Never link this into the Qt application: there it would break GLX.
#include <dlfcn.h>

#include <cstring>

#include <GL/glew.h>

// From GL/osmesa.h, which cannot be included after glew.h.
extern "C" void (*OSMesaGetProcAddress(const char* name))();

namespace {
using ProcAddress = void (*)();
using GlxGetProcAddress = ProcAddress (*)(const unsigned char*);
using GlewInit = GLenum (*)();
}  // namespace

extern "C" {

ProcAddress glXGetProcAddressARB(const unsigned char* name) {
  const char* n = reinterpret_cast<const char*>(name);
  if (std::strncmp(n, "glX", 3) != 0) return reinterpret_cast<ProcAddress>(OSMesaGetProcAddress(n));
  static auto real = reinterpret_cast<GlxGetProcAddress>(dlsym(RTLD_NEXT, "glXGetProcAddressARB"));
  return real ? real(name) : nullptr;
}

ProcAddress glXGetProcAddress(const unsigned char* name) { return glXGetProcAddressARB(name); }

GLenum glewInit() {
  static auto real = reinterpret_cast<GlewInit>(dlsym(RTLD_NEXT, "glewInit"));
  if (!real) return GLEW_ERROR_NO_GL_VERSION;
  const GLenum status = real();
  return status == GLEW_ERROR_NO_GLX_DISPLAY ? GLEW_OK : status;
}

}  // extern "C"
