#include "render/osmesa_context.h"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

namespace turnlab::render {

struct OsmesaContext::Handle {
  OSMesaContext context = nullptr;
};

namespace {

using GetStringFn = const GLubyte* (*)(GLenum);
using FinishFn = void (*)();

std::string GlString(GLenum name) {
  const auto get = reinterpret_cast<GetStringFn>(OSMesaGetProcAddress("glGetString"));
  const GLubyte* s = get != nullptr ? get(name) : nullptr;
  return s != nullptr ? reinterpret_cast<const char*>(s) : "?";
}

}  // namespace

OsmesaContext::OsmesaContext(int width, int height)
    : width_(width), height_(height), handle_(std::make_unique<Handle>()) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("OsmesaContext: size must be positive, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  // core profile 3.3 or newer; Mesa 22 answers 4.5 on llvmpipe
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  handle_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (handle_->context == nullptr) {
    throw std::runtime_error(
        "OSMesaCreateContextAttribs failed to create an OpenGL 3.3 core-profile context "
        "(is libOSMesa from Mesa >= 12 with llvmpipe installed?)");
  }
  buffer_ = std::make_unique<std::uint8_t[]>(static_cast<std::size_t>(width) * height * 4);
  MakeCurrent();
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of buffer_ is the top of the image
  description_ = GlString(GL_VERSION) + " / " + GlString(GL_RENDERER);
}

OsmesaContext::~OsmesaContext() {
  if (handle_ && handle_->context != nullptr) OSMesaDestroyContext(handle_->context);
}

void OsmesaContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(handle_->context, buffer_.get(), GL_UNSIGNED_BYTE, width_, height_)) {
    throw std::runtime_error("OSMesaMakeCurrent failed for a " + std::to_string(width_) + "x" +
                             std::to_string(height_) + " RGBA buffer");
  }
}

void OsmesaContext::Finish() {
  static const auto finish = reinterpret_cast<FinishFn>(OSMesaGetProcAddress("glFinish"));
  finish();
}

OsmesaContext::ProcAddress OsmesaContext::GetProcAddress(const char* name) {
  return reinterpret_cast<ProcAddress>(OSMesaGetProcAddress(name));
}

}  // namespace turnlab::render
