#include "render/osmesa_window.hpp"

#include <stdexcept>

#include <GL/osmesa.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>

namespace riser::render {

OsmesaWindow::OsmesaWindow(int width, int height) : width_(width), height_(height) {
  // VTK 9.1's OpenGL2 backend needs a 3.2 core profile.
  const int attributes[] = {OSMESA_FORMAT,                OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                            OSMESA_STENCIL_BITS,          0,           OSMESA_PROFILE,    OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3,           OSMESA_CONTEXT_MINOR_VERSION, 2,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context_) throw std::runtime_error("OSMesa could not create an OpenGL 3.2 core context");
  buffer_.resize(static_cast<std::size_t>(width_) * height_ * 4);
  make_current();

  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  window_->SetOwnContext(false);
  window_->SetSize(width_, height_);
  window_->SetMultiSamples(0);  // fixed images for the baselines; llvmpipe is slow at MSAA
  window_->SetFrameBlitModeToBlitToCurrent();

  // VTK asks to make the context current, and whether it is: answer from OSMesa.
  auto on_make_current = vtkSmartPointer<vtkCallbackCommand>::New();
  on_make_current->SetClientData(this);
  on_make_current->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<OsmesaWindow*>(self)->make_current();
  });
  window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, on_make_current);
  auto on_is_current = vtkSmartPointer<vtkCallbackCommand>::New();
  on_is_current->SetClientData(this);
  on_is_current->SetCallback([](vtkObject*, unsigned long, void* self, void* call_data) {
    *static_cast<bool*>(call_data) = OSMesaGetCurrentContext() == static_cast<OsmesaWindow*>(self)->context_;
  });
  window_->AddObserver(vtkCommand::WindowIsCurrentEvent, on_is_current);
  window_->SetReadyForRendering(true);
  window_->InitializeFromCurrentContext();
}

OsmesaWindow::~OsmesaWindow() {
  if (window_) {
    make_current();
    window_->Finalize();
    window_ = nullptr;
  }
  if (context_) OSMesaDestroyContext(context_);
}

void OsmesaWindow::make_current() {
  OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_);
}

void OsmesaWindow::resize(int width, int height) {
  if (width == width_ && height == height_) return;
  width_ = width;
  height_ = height;
  buffer_.assign(static_cast<std::size_t>(width_) * height_ * 4, 0);
  make_current();
  window_->SetSize(width_, height_);
}

}  // namespace riser::render
