#include "render/osmesa_context.h"
#include "core/common/check_option.h"

#include <GL/osmesa.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <stdexcept>
#include <string>
#include <utility>

#include "core/common/error.h"

namespace hgpt {
namespace {

std::string SizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

void CheckSize(int width, int height) {
  if (width <= 0 || height <= 0)
    throw OptionsError("OSMesa framebuffer size must be > 0 (got " + SizeText(width, height) + ")");
  GLint max_w = 0;
  GLint max_h = 0;
  // Valid once a context is current; 0 means "unknown", so skip the test.
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_w);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_h);
  if ((max_w > 0 && width > max_w) || (max_h > 0 && height > max_h))
    throw OptionsError("OSMesa framebuffer size " + SizeText(width, height) +
                       " exceeds the maximum " + SizeText(max_w, max_h));
}

std::string GlString(GLenum name) {
  using GetStringFn = const GLubyte* (*)(GLenum);
  auto get_string = reinterpret_cast<GetStringFn>(OSMesaGetProcAddress("glGetString"));
  if (!get_string) return {};
  const GLubyte* s = get_string(name);
  return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
}

}  // namespace

bool OsMesaContextOptions::Check(std::string* error) const {
  const OptionFailure fail(error);
  if (width <= 0) return fail("width must be > 0 (got " + std::to_string(width) + ")");
  if (height <= 0) return fail("height must be > 0 (got " + std::to_string(height) + ")");
  if (gl_major < 3 || gl_minor < 0)
    return fail("a core profile needs gl_major >= 3 and gl_minor >= 0 (got " +
                std::to_string(gl_major) + "." + std::to_string(gl_minor) + ")");
  if (depth_bits != 0 && depth_bits != 16 && depth_bits != 24 && depth_bits != 32)
    return fail("depth_bits must be 0, 16, 24 or 32 (got " + std::to_string(depth_bits) + ")");
  return true;
}

OsMesaContext::OsMesaContext(const OsMesaContextOptions& options) {
  ThrowIfInvalid(options);
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         options.depth_bits,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         options.gl_major,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         options.gl_minor,
                         0};
  context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!context_)
    throw std::runtime_error("OSMesa could not create an OpenGL " + std::to_string(options.gl_major) +
                             "." + std::to_string(options.gl_minor) +
                             " core-profile context (is Mesa's libOSMesa with llvmpipe installed?)");
  width_ = options.width;
  height_ = options.height;
  buffer_.assign(static_cast<size_t>(width_) * height_ * 4, 0);
  try {
    MakeCurrent();
    CheckSize(width_, height_);
  } catch (...) {
    Destroy();
    throw;
  }
  gl_version_ = GlString(GL_VERSION);
  gl_renderer_ = GlString(GL_RENDERER);
}

OsMesaContext::~OsMesaContext() { Destroy(); }

OsMesaContext::OsMesaContext(OsMesaContext&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)),
      width_(other.width_),
      height_(other.height_),
      buffer_(std::move(other.buffer_)),
      gl_version_(std::move(other.gl_version_)),
      gl_renderer_(std::move(other.gl_renderer_)) {
  // OSMesa keeps a pointer to the buffer; a moved std::vector keeps its
  // storage, so a current binding stays valid.
}

OsMesaContext& OsMesaContext::operator=(OsMesaContext&& other) noexcept {
  if (this != &other) {
    Destroy();
    context_ = std::exchange(other.context_, nullptr);
    width_ = other.width_;
    height_ = other.height_;
    buffer_ = std::move(other.buffer_);
    gl_version_ = std::move(other.gl_version_);
    gl_renderer_ = std::move(other.gl_renderer_);
  }
  return *this;
}

void OsMesaContext::Destroy() noexcept {
  if (!context_) return;
  auto* ctx = static_cast<OSMesaContext>(context_);
  if (OSMesaGetCurrentContext() == ctx) OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  OSMesaDestroyContext(ctx);
  context_ = nullptr;
}

void OsMesaContext::MakeCurrent() {
  if (!context_) throw std::runtime_error("OsMesaContext::MakeCurrent on a moved-from context");
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                         width_, height_))
    throw std::runtime_error("OSMesaMakeCurrent failed for a " + SizeText(width_, height_) +
                             " buffer");
}

bool OsMesaContext::IsCurrent() const {
  return context_ && OSMesaGetCurrentContext() == static_cast<OSMesaContext>(context_);
}

void OsMesaContext::Resize(int width, int height) {
  if (width <= 0 || height <= 0)
    throw OptionsError("OSMesa framebuffer size must be > 0 (got " + SizeText(width, height) + ")");
  MakeCurrent();
  CheckSize(width, height);
  width_ = width;
  height_ = height;
  buffer_.assign(static_cast<size_t>(width_) * height_ * 4, 0);
  MakeCurrent();
}

void* OsMesaContext::GetProcAddress(const char* name) {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

bool ConfigureMallocForSoftwareRendering() {
#if defined(__GLIBC__)
  const bool trim = mallopt(M_TRIM_THRESHOLD, 256 << 20) == 1;
  // 32 MB is glibc's largest dynamic threshold on 64-bit systems.
  const bool mmap = mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
  return trim && mmap;
#else
  return false;
#endif
}

}  // namespace hgpt
