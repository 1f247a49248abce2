#pragma once
// A VTK render window drawn by OSMesa, with no X server (issue 5). Debian 12's VTK 9.1 has
// no OSMesa window class, so this drives a vtkGenericOpenGLRenderWindow from an OSMesa
// context that it owns. Only the headless executables link it, together with
// glx_shim.cpp, which points GLEW's function loading at OSMesa.
#include <vector>

#include <vtkSmartPointer.h>

class vtkGenericOpenGLRenderWindow;
struct osmesa_context;

namespace riser::render {

class OsmesaWindow {
 public:
  // Throws std::runtime_error if OSMesa cannot give an OpenGL 3.2 core context.
  OsmesaWindow(int width, int height);
  ~OsmesaWindow();
  OsmesaWindow(const OsmesaWindow&) = delete;
  OsmesaWindow& operator=(const OsmesaWindow&) = delete;

  vtkGenericOpenGLRenderWindow* window() const { return window_; }
  void resize(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void make_current();
  osmesa_context* context_ = nullptr;
  int width_, height_;
  std::vector<unsigned char> buffer_;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
};

}  // namespace riser::render
