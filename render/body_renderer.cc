#include "render/body_renderer.h"
#include "core/common/check_option.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "render/gl_functions.h"
#include "render/osmesa_context.h"

namespace hgpt {

using render_internal::GlFunctions;
using render_internal::ThrowIfGlError;

namespace {

constexpr char kBodyVertexShader[] = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 i_model0;
layout(location = 3) in vec4 i_model1;
layout(location = 4) in vec4 i_model2;
layout(location = 5) in vec4 i_model3;
layout(location = 6) in vec3 i_color;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_position_w;
out vec3 v_normal_w;
out vec3 v_color;
out float v_depth;
void main() {
  mat4 model = mat4(i_model0, i_model1, i_model2, i_model3);
  vec4 p_w = model * vec4(a_position, 1.0);
  vec4 p_eye = u_view * p_w;
  v_position_w = p_w.xyz;
  // Meshes are scaled uniformly across their normals, so mat3(model) keeps
  // normal directions.
  v_normal_w = mat3(model) * a_normal;
  v_color = i_color;
  v_depth = -p_eye.z;
  gl_Position = u_projection * p_eye;
}
)";

constexpr char kBodyFragmentShader[] = R"(#version 330 core
in vec3 v_position_w;
in vec3 v_normal_w;
in vec3 v_color;
in float v_depth;
uniform int u_depth_only;
uniform vec3 u_light_w;
uniform vec3 u_camera_w;
uniform float u_ambient;
uniform float u_diffuse;
uniform float u_fill;
uniform float u_specular;
layout(location = 0) out vec4 o_color;
void main() {
  if (u_depth_only != 0) {
    o_color = vec4(v_depth, 0.0, 0.0, 1.0);
    return;
  }
  vec3 n = normalize(v_normal_w);
  vec3 to_eye = normalize(u_camera_w - v_position_w);
  if (dot(n, to_eye) < 0.0) n = -n;
  float lambert = max(dot(n, u_light_w), 0.0);
  float fill = max(dot(n, to_eye), 0.0);
  float highlight = pow(max(dot(n, normalize(u_light_w + to_eye)), 0.0), 32.0);
  vec3 c = v_color * (u_ambient + u_diffuse * lambert + u_fill * fill) + vec3(u_specular * highlight);
  o_color = vec4(clamp(c, 0.0, 1.0), 1.0);
}
)";

constexpr char kGroundVertexShader[] = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_position_w;
void main() {
  v_position_w = a_position;
  gl_Position = u_projection * (u_view * vec4(a_position, 1.0));
}
)";

constexpr char kGroundFragmentShader[] = R"(#version 330 core
in vec3 v_position_w;
uniform vec3 u_ground_color;
uniform vec3 u_grid_color;
uniform float u_spacing;
uniform float u_fade_start;
uniform float u_fade_end;
uniform vec3 u_camera_w;
uniform vec3 u_light_w;
uniform float u_ambient;
uniform float u_diffuse;
layout(location = 0) out vec4 o_color;
void main() {
  vec2 g = v_position_w.xz / u_spacing;
  vec2 w = max(fwidth(g), vec2(1e-6));
  // Distance to the nearest line in pixels, for 1-pixel anti-aliased lines.
  vec2 d = abs(fract(g - 0.5) - 0.5) / w;
  float line = 1.0 - min(min(d.x, d.y), 1.0);
  // Lines thinner than a pixel apart turn to grey mush: fade them out.
  float dist = length(v_position_w - u_camera_w);
  float fade = 1.0 - smoothstep(u_fade_start, u_fade_end, dist);
  fade *= 1.0 - smoothstep(0.25, 0.5, max(w.x, w.y));
  vec3 base = mix(u_ground_color, u_grid_color, line * fade);
  float light = u_ambient + u_diffuse * max(u_light_w.y, 0.0);
  o_color = vec4(clamp(base * light, 0.0, 1.0), 1.0);
}
)";

constexpr char kBackgroundVertexShader[] = R"(#version 330 core
out vec2 v_uv;
void main() {
  // One triangle covering the viewport.
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  v_uv = 0.5 * (p + 1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

constexpr char kBackgroundFragmentShader[] = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D u_texture;
layout(location = 0) out vec4 o_color;
void main() { o_color = vec4(texture(u_texture, v_uv).rgb, 1.0); }
)";

// One instance of a unit mesh: column-major model matrix and colour.
struct Instance {
  std::array<float, 16> model;
  std::array<float, 3> color;
};

struct Mesh {
  GLuint vao = 0;
  GLuint vertex_buffer = 0;
  GLuint index_buffer = 0;
  GLuint instance_buffer = 0;
  GLsizei num_indices = 0;
};

struct Vertex {
  float position[3];
  float normal[3];
};

// Unit sphere at the origin.
void SphereMesh(int stacks, int slices, std::vector<Vertex>* vertices, std::vector<uint32_t>* indices) {
  for (int i = 0; i <= stacks; ++i) {
    const double polar = M_PI * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const double azimuth = 2.0 * M_PI * j / slices;
      const float x = static_cast<float>(std::sin(polar) * std::cos(azimuth));
      const float y = static_cast<float>(std::sin(polar) * std::sin(azimuth));
      const float z = static_cast<float>(std::cos(polar));
      vertices->push_back({{x, y, z}, {x, y, z}});
    }
  }
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = i * (slices + 1) + j;
      const uint32_t b = a + slices + 1;
      indices->insert(indices->end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  }
}

// Open unit cylinder: radius 1 around +z, from z = 0 to z = 1.
void CylinderMesh(int slices, std::vector<Vertex>* vertices, std::vector<uint32_t>* indices) {
  for (int j = 0; j <= slices; ++j) {
    const double azimuth = 2.0 * M_PI * j / slices;
    const float x = static_cast<float>(std::cos(azimuth));
    const float y = static_cast<float>(std::sin(azimuth));
    vertices->push_back({{x, y, 0.0f}, {x, y, 0.0f}});
    vertices->push_back({{x, y, 1.0f}, {x, y, 0.0f}});
  }
  for (int j = 0; j < slices; ++j) {
    const uint32_t a = 2 * j;
    indices->insert(indices->end(), {a, a + 2, a + 1, a + 1, a + 2, a + 3});
  }
}

std::array<float, 16> ToGl(const Eigen::Matrix4d& m) {
  std::array<float, 16> out;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[4 * c + r] = static_cast<float>(m(r, c));
  return out;
}

Instance SphereInstance(const Vec3& centre, double radius, const ColorRgb& color) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() *= radius;
  m.topRightCorner<3, 1>() = centre;
  return {ToGl(m), {color.r, color.g, color.b}};
}

Instance CylinderInstance(const Vec3& a, const Vec3& b, double radius, const ColorRgb& color) {
  const Vec3 axis = b - a;
  const Vec3 z = axis.normalized();
  // Any unit vector perpendicular to the axis.
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = z.cross(helper).normalized();
  const Vec3 y = z.cross(x);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 0) = radius * x;
  m.block<3, 1>(0, 1) = radius * y;
  m.block<3, 1>(0, 2) = axis;
  m.block<3, 1>(0, 3) = a;
  return {ToGl(m), {color.r, color.g, color.b}};
}

// The next 32 bits of a standard engine as a float in [0, 1): portable,
// unlike std::uniform_real_distribution.
float Uniform01(std::mt19937_64* rng) { return static_cast<float>((*rng)() >> 40) / 16777216.0f; }

uint8_t ToByte(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v * 255.0), 0L, 255L)); }

std::string ColorText(const ColorRgb& c) {
  char text[96];  // snprintf: see VecText in camera.cc (GCC 12 -Wrestrict)
  std::snprintf(text, sizeof(text), "(%g, %g, %g)", c.r, c.g, c.b);
  return text;
}

bool ColorOk(const ColorRgb& c) {
  return c.r >= 0.0f && c.r <= 1.0f && c.g >= 0.0f && c.g <= 1.0f && c.b >= 0.0f && c.b <= 1.0f;
}

}  // namespace

BackgroundKind ParseBackgroundKind(const std::string& text) {
  if (text == "plain") return BackgroundKind::kPlain;
  if (text == "textured" || text == "checker") return BackgroundKind::kChecker;
  if (text == "noisy" || text == "noise") return BackgroundKind::kNoise;
  throw OptionsError("background must be 'plain', 'textured' or 'noisy' (got '" + text + "')");
}

bool BodyRendererOptions::Check(std::string* error) const {
  const OptionFailure fail(error, "BodyRendererOptions: ");
  const std::pair<const char*, const ColorRgb*> colors[] = {{"background_color", &background_color},
                                                            {"checker_color", &checker_color},
                                                            {"ground_color", &ground_color},
                                                            {"grid_color", &grid_color}};
  for (const auto& [name, color] : colors)
    if (!ColorOk(*color)) return fail(std::string(name) + " must be in [0, 1] (got " + ColorText(*color) + ")");
  if (checker_size_px <= 0)
    return fail("checker_size_px must be > 0 (got " + std::to_string(checker_size_px) + ")");
  if (!(noise_amplitude >= 0.0 && noise_amplitude <= 1.0))
    return fail("noise_amplitude must be in [0, 1] (got " + std::to_string(noise_amplitude) + ")");
  if (!std::isfinite(ground_height_m))
    return fail("ground_height_m must be finite (got " + std::to_string(ground_height_m) + ")");
  if (!(grid_spacing_m > 0.0))
    return fail("grid_spacing_m must be > 0 (got " + std::to_string(grid_spacing_m) + ")");
  if (!(ground_extent_m > 0.0))
    return fail("ground_extent_m must be > 0 (got " + std::to_string(ground_extent_m) + ")");
  if (!light_direction.allFinite() || !(light_direction.norm() > 0.0))
    return fail("light_direction must be a non-zero finite vector");
  if (!(ambient >= 0.0 && ambient <= 1.0)) return fail("ambient must be in [0, 1] (got " + std::to_string(ambient) + ")");
  if (!(diffuse >= 0.0)) return fail("diffuse must be >= 0 (got " + std::to_string(diffuse) + ")");
  if (!(camera_fill >= 0.0)) return fail("camera_fill must be >= 0 (got " + std::to_string(camera_fill) + ")");
  if (!(specular >= 0.0)) return fail("specular must be >= 0 (got " + std::to_string(specular) + ")");
  if (msaa_samples != 0 && msaa_samples != 2 && msaa_samples != 4 && msaa_samples != 8)
    return fail("msaa_samples must be 0, 2, 4 or 8 (got " + std::to_string(msaa_samples) + ")");
  return true;
}

struct BodyRenderer::Impl {
  OsMesaContext context{OsMesaContextOptions{1, 1, 3, 3, 0}};
  GlFunctions gl = render_internal::LoadGlFunctions(&OsMesaContext::GetProcAddress);

  GLuint body_program = 0;
  GLuint ground_program = 0;
  GLuint background_program = 0;
  Mesh sphere;
  Mesh cylinder;
  GLuint ground_vao = 0;
  GLuint ground_buffer = 0;
  GLuint empty_vao = 0;
  GLuint background_texture = 0;
  int background_width = 0;   // size of the current background texture
  int background_height = 0;

  // Colour target (multisampled when samples > 0), its resolve target, and
  // the body depth target.
  int fb_width = 0;
  int fb_height = 0;
  int samples = 0;
  GLuint color_fbo = 0;
  GLuint color_rb = 0;
  GLuint depth_rb = 0;
  GLuint resolve_fbo = 0;
  GLuint resolve_rb = 0;
  GLuint body_depth_fbo = 0;
  GLuint body_depth_color_rb = 0;
  GLuint body_depth_depth_rb = 0;

  // Read-back buffers (GL's bottom-up rows), kept to avoid a large
  // allocation per frame.
  cv::Mat bottom_up;
  cv::Mat top_down;
  cv::Mat depth_bottom_up;
  std::vector<Instance> sphere_instances;
  std::vector<Instance> cylinder_instances;

  GLuint Compile(GLenum type, const char* source, const char* name) {
    GLuint shader = gl.CreateShader(type);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint ok = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
      gl.DeleteShader(shader);
      throw std::runtime_error(std::string("BodyRenderer: shader ") + name + " does not compile: " + log);
    }
    return shader;
  }

  GLuint Link(const char* vertex, const char* fragment, const char* name) {
    const GLuint vs = Compile(GL_VERTEX_SHADER, vertex, name);
    const GLuint fs = Compile(GL_FRAGMENT_SHADER, fragment, name);
    const GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.LinkProgram(program);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.GetProgramInfoLog(program, sizeof(log), nullptr, log);
      gl.DeleteProgram(program);
      throw std::runtime_error(std::string("BodyRenderer: program ") + name + " does not link: " + log);
    }
    return program;
  }

  GLint Uniform(GLuint program, const char* name) { return gl.GetUniformLocation(program, name); }

  Mesh MakeMesh(const std::vector<Vertex>& vertices, const std::vector<uint32_t>& indices) {
    Mesh mesh;
    mesh.num_indices = static_cast<GLsizei>(indices.size());
    gl.GenVertexArrays(1, &mesh.vao);
    gl.BindVertexArray(mesh.vao);
    gl.GenBuffers(1, &mesh.vertex_buffer);
    gl.BindBuffer(GL_ARRAY_BUFFER, mesh.vertex_buffer);
    gl.BufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(Vertex), vertices.data(), GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, position)));
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, normal)));
    gl.GenBuffers(1, &mesh.index_buffer);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.index_buffer);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(uint32_t), indices.data(), GL_STATIC_DRAW);
    gl.GenBuffers(1, &mesh.instance_buffer);
    gl.BindBuffer(GL_ARRAY_BUFFER, mesh.instance_buffer);
    for (int c = 0; c < 4; ++c) {
      gl.EnableVertexAttribArray(2 + c);
      gl.VertexAttribPointer(2 + c, 4, GL_FLOAT, GL_FALSE, sizeof(Instance),
                             reinterpret_cast<void*>(offsetof(Instance, model) + c * 4 * sizeof(float)));
      gl.VertexAttribDivisor(2 + c, 1);
    }
    gl.EnableVertexAttribArray(6);
    gl.VertexAttribPointer(6, 3, GL_FLOAT, GL_FALSE, sizeof(Instance), reinterpret_cast<void*>(offsetof(Instance, color)));
    gl.VertexAttribDivisor(6, 1);
    gl.BindVertexArray(0);
    return mesh;
  }

  void DeleteMesh(Mesh* mesh) {
    gl.DeleteVertexArrays(1, &mesh->vao);
    const GLuint buffers[] = {mesh->vertex_buffer, mesh->index_buffer, mesh->instance_buffer};
    gl.DeleteBuffers(3, buffers);
    *mesh = Mesh{};
  }

  void Init() {
    body_program = Link(kBodyVertexShader, kBodyFragmentShader, "body");
    ground_program = Link(kGroundVertexShader, kGroundFragmentShader, "ground");
    background_program = Link(kBackgroundVertexShader, kBackgroundFragmentShader, "background");
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    SphereMesh(16, 24, &vertices, &indices);
    sphere = MakeMesh(vertices, indices);
    vertices.clear();
    indices.clear();
    CylinderMesh(24, &vertices, &indices);
    cylinder = MakeMesh(vertices, indices);

    gl.GenVertexArrays(1, &ground_vao);
    gl.BindVertexArray(ground_vao);
    gl.GenBuffers(1, &ground_buffer);
    gl.BindBuffer(GL_ARRAY_BUFFER, ground_buffer);
    gl.BufferData(GL_ARRAY_BUFFER, 6 * 3 * sizeof(float), nullptr, GL_DYNAMIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    gl.BindVertexArray(0);
    gl.GenVertexArrays(1, &empty_vao);
    ThrowIfGlError(gl, "BodyRenderer: creating meshes and shaders");
  }

  void DeleteFramebuffers() {
    const GLuint fbos[] = {color_fbo, resolve_fbo, body_depth_fbo};
    gl.DeleteFramebuffers(3, fbos);
    const GLuint rbs[] = {color_rb, depth_rb, resolve_rb, body_depth_color_rb, body_depth_depth_rb};
    gl.DeleteRenderbuffers(5, rbs);
    color_fbo = resolve_fbo = body_depth_fbo = 0;
    color_rb = depth_rb = resolve_rb = body_depth_color_rb = body_depth_depth_rb = 0;
    fb_width = fb_height = 0;
  }

  GLuint Renderbuffer(GLenum format, int width, int height, int num_samples) {
    GLuint rb = 0;
    gl.GenRenderbuffers(1, &rb);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb);
    if (num_samples > 0)
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, num_samples, format, width, height);
    else
      gl.RenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    return rb;
  }

  GLuint Framebuffer(GLuint color, GLuint depth, const char* what) {
    GLuint fbo = 0;
    gl.GenFramebuffers(1, &fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    if (depth) gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error(std::string("BodyRenderer: the ") + what + " framebuffer is incomplete (status " +
                               std::to_string(status) + ")");
    return fbo;
  }

  void EnsureFramebuffers(int width, int height) {
    if (width == fb_width && height == fb_height && color_fbo) return;
    DeleteFramebuffers();
    GLint max_size = 0;
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (width > max_size || height > max_size)
      throw OptionsError("BodyRenderer: image size " + std::to_string(width) + "x" + std::to_string(height) +
                         " exceeds the GL maximum " + std::to_string(max_size));
    color_rb = Renderbuffer(GL_RGBA8, width, height, samples);
    depth_rb = Renderbuffer(GL_DEPTH_COMPONENT24, width, height, samples);
    color_fbo = Framebuffer(color_rb, depth_rb, "colour");
    if (samples > 0) {
      resolve_rb = Renderbuffer(GL_RGBA8, width, height, 0);
      resolve_fbo = Framebuffer(resolve_rb, 0, "resolve");
    }
    body_depth_color_rb = Renderbuffer(GL_R32F, width, height, 0);
    body_depth_depth_rb = Renderbuffer(GL_DEPTH_COMPONENT24, width, height, 0);
    body_depth_fbo = Framebuffer(body_depth_color_rb, body_depth_depth_rb, "body depth");
    fb_width = width;
    fb_height = height;
    ThrowIfGlError(gl, "BodyRenderer: creating framebuffers");
  }

  // Builds the background image (top row first) and uploads it.
  void EnsureBackground(const BodyRendererOptions& options, int width, int height) {
    if (options.background == BackgroundKind::kPlain) return;
    if (background_texture && background_width == width && background_height == height) return;
    std::vector<uint8_t> rgb(static_cast<size_t>(width) * height * 3);
    const ColorRgb& c0 = options.background_color;
    const ColorRgb& c1 = options.checker_color;
    std::mt19937_64 rng(options.noise_seed);
    for (int v = 0; v < height; ++v) {
      // Texture row 0 is the bottom of the viewport.
      uint8_t* row = rgb.data() + static_cast<size_t>(height - 1 - v) * width * 3;
      for (int u = 0; u < width; ++u) {
        double r = c0.r, g = c0.g, b = c0.b;
        if (options.background == BackgroundKind::kChecker) {
          if (((u / options.checker_size_px) + (v / options.checker_size_px)) % 2) {
            r = c1.r;
            g = c1.g;
            b = c1.b;
          }
        } else {
          const double a = options.noise_amplitude;
          r += a * (2.0 * Uniform01(&rng) - 1.0);
          g += a * (2.0 * Uniform01(&rng) - 1.0);
          b += a * (2.0 * Uniform01(&rng) - 1.0);
        }
        row[3 * u + 0] = ToByte(r);
        row[3 * u + 1] = ToByte(g);
        row[3 * u + 2] = ToByte(b);
      }
    }
    if (!background_texture) gl.GenTextures(1, &background_texture);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, background_texture);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, width, height, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    background_width = width;
    background_height = height;
    ThrowIfGlError(gl, "BodyRenderer: uploading the background");
  }

  void BuildInstances(const BodyDrawList& body) {
    sphere_instances.clear();
    cylinder_instances.clear();
    for (const Sphere& s : body.spheres) sphere_instances.push_back(SphereInstance(s.centre_m, s.radius_m, s.color));
    for (const Capsule& c : body.capsules) {
      sphere_instances.push_back(SphereInstance(c.a_m, c.radius_m, c.color));
      if ((c.b_m - c.a_m).norm() > 1e-9) {
        sphere_instances.push_back(SphereInstance(c.b_m, c.radius_m, c.color));
        cylinder_instances.push_back(CylinderInstance(c.a_m, c.b_m, c.radius_m, c.color));
      }
    }
  }

  void DrawInstances(const Mesh& mesh, const std::vector<Instance>& instances) {
    if (instances.empty()) return;
    gl.BindVertexArray(mesh.vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, mesh.instance_buffer);
    gl.BufferData(GL_ARRAY_BUFFER, instances.size() * sizeof(Instance), instances.data(), GL_STREAM_DRAW);
    gl.DrawElementsInstanced(GL_TRIANGLES, mesh.num_indices, GL_UNSIGNED_INT, nullptr,
                             static_cast<GLsizei>(instances.size()));
  }

  void SetBodyUniforms(const BodyRendererOptions& options, const Camera& camera, const std::array<float, 16>& view,
                       const std::array<float, 16>& projection, bool depth_only) {
    gl.UseProgram(body_program);
    gl.UniformMatrix4fv(Uniform(body_program, "u_view"), 1, GL_FALSE, view.data());
    gl.UniformMatrix4fv(Uniform(body_program, "u_projection"), 1, GL_FALSE, projection.data());
    gl.Uniform1i(Uniform(body_program, "u_depth_only"), depth_only ? 1 : 0);
    const Vec3 light = options.light_direction.normalized();
    gl.Uniform3f(Uniform(body_program, "u_light_w"), float(light.x()), float(light.y()), float(light.z()));
    gl.Uniform3f(Uniform(body_program, "u_camera_w"), float(camera.position_m.x()), float(camera.position_m.y()),
                 float(camera.position_m.z()));
    gl.Uniform1f(Uniform(body_program, "u_ambient"), float(options.ambient));
    gl.Uniform1f(Uniform(body_program, "u_diffuse"), float(options.diffuse));
    gl.Uniform1f(Uniform(body_program, "u_fill"), float(options.camera_fill));
    gl.Uniform1f(Uniform(body_program, "u_specular"), float(options.specular));
  }

  void DrawGround(const BodyRendererOptions& options, const Camera& camera, const std::array<float, 16>& view,
                  const std::array<float, 16>& projection) {
    const float y = static_cast<float>(options.ground_height_m);
    const float e = static_cast<float>(options.ground_extent_m);
    // Centred under the camera target, snapped to the grid so lines do not
    // crawl when the target moves.
    const double s = options.grid_spacing_m;
    const float cx = static_cast<float>(std::round(camera.target_m.x() / s) * s);
    const float cz = static_cast<float>(std::round(camera.target_m.z() / s) * s);
    const float quad[18] = {cx - e, y, cz - e, cx + e, y, cz - e, cx + e, y, cz + e,
                            cx - e, y, cz - e, cx + e, y, cz + e, cx - e, y, cz + e};
    gl.UseProgram(ground_program);
    gl.UniformMatrix4fv(Uniform(ground_program, "u_view"), 1, GL_FALSE, view.data());
    gl.UniformMatrix4fv(Uniform(ground_program, "u_projection"), 1, GL_FALSE, projection.data());
    const ColorRgb& g = options.ground_color;
    const ColorRgb& l = options.grid_color;
    gl.Uniform3f(Uniform(ground_program, "u_ground_color"), g.r, g.g, g.b);
    gl.Uniform3f(Uniform(ground_program, "u_grid_color"), l.r, l.g, l.b);
    gl.Uniform1f(Uniform(ground_program, "u_spacing"), static_cast<float>(s));
    gl.Uniform1f(Uniform(ground_program, "u_fade_start"), 0.5f * e);
    gl.Uniform1f(Uniform(ground_program, "u_fade_end"), e);
    gl.Uniform3f(Uniform(ground_program, "u_camera_w"), float(camera.position_m.x()), float(camera.position_m.y()),
                 float(camera.position_m.z()));
    const Vec3 light = options.light_direction.normalized();
    gl.Uniform3f(Uniform(ground_program, "u_light_w"), float(light.x()), float(light.y()), float(light.z()));
    gl.Uniform1f(Uniform(ground_program, "u_ambient"), float(options.ambient));
    gl.Uniform1f(Uniform(ground_program, "u_diffuse"), float(options.diffuse));
    gl.BindVertexArray(ground_vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, ground_buffer);
    gl.BufferData(GL_ARRAY_BUFFER, sizeof(quad), quad, GL_DYNAMIC_DRAW);
    gl.DrawArrays(GL_TRIANGLES, 0, 6);
  }

  ~Impl() {
    // The context frees everything when destroyed; delete explicitly anyway
    // so a shared context would not leak.
    if (!body_program) return;
    try {
      context.MakeCurrent();
    } catch (...) {
      return;
    }
    DeleteFramebuffers();
    DeleteMesh(&sphere);
    DeleteMesh(&cylinder);
    gl.DeleteVertexArrays(1, &ground_vao);
    gl.DeleteVertexArrays(1, &empty_vao);
    gl.DeleteBuffers(1, &ground_buffer);
    if (background_texture) gl.DeleteTextures(1, &background_texture);
    gl.DeleteProgram(body_program);
    gl.DeleteProgram(ground_program);
    gl.DeleteProgram(background_program);
  }
};

BodyRenderer::BodyRenderer(const BodyRendererOptions& options) : options_(options) {
  ThrowIfInvalid(options_);
  impl_ = std::make_unique<Impl>();
  Impl& r = *impl_;
  GLint max_samples = 0;
  r.gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (options_.msaa_samples > max_samples)
    throw OptionsError("BodyRendererOptions: msaa_samples " + std::to_string(options_.msaa_samples) +
                       " exceeds the GL maximum " + std::to_string(max_samples) + " of " +
                       r.context.gl_renderer());
  r.samples = options_.msaa_samples;
  r.Init();
}

BodyRenderer::~BodyRenderer() = default;

std::string BodyRenderer::GlDescription() const {
  return impl_->context.gl_version() + " / " + impl_->context.gl_renderer();
}

cv::Mat BodyRenderer::Render(const BodyDrawList& body, const Camera& camera, cv::Mat* body_depth_m) {
  cv::Mat image;
  RenderInto(body, camera, &image, body_depth_m);
  return image;
}

void BodyRenderer::RenderInto(const BodyDrawList& body, const Camera& camera, cv::Mat* image,
                              cv::Mat* body_depth_m) {
  if (!image) throw std::invalid_argument("BodyRenderer::RenderInto needs an output image");
  ThrowIfInvalid(camera);
  body.Validate();
  Impl& r = *impl_;
  r.context.MakeCurrent();
  const GlFunctions& gl = r.gl;
  const int width = camera.width;
  const int height = camera.height;
  r.EnsureFramebuffers(width, height);
  r.EnsureBackground(options_, width, height);
  r.BuildInstances(body);
  const std::array<float, 16> view = ToGl(camera.ViewMatrixGl());
  const std::array<float, 16> projection = ToGl(camera.ProjectionMatrixGl());

  gl.BindFramebuffer(GL_FRAMEBUFFER, r.color_fbo);
  gl.Viewport(0, 0, width, height);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_BLEND);
  const ColorRgb& bg = options_.background_color;
  gl.ClearColor(bg.r, bg.g, bg.b, 1.0f);
  gl.ClearDepth(1.0);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (options_.background != BackgroundKind::kPlain) {
    gl.Disable(GL_DEPTH_TEST);
    gl.DepthMask(GL_FALSE);
    gl.UseProgram(r.background_program);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, r.background_texture);
    gl.Uniform1i(r.Uniform(r.background_program, "u_texture"), 0);
    gl.BindVertexArray(r.empty_vao);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
    gl.DepthMask(GL_TRUE);
  }
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  if (options_.draw_ground) r.DrawGround(options_, camera, view, projection);
  r.SetBodyUniforms(options_, camera, view, projection, false);
  r.DrawInstances(r.cylinder, r.cylinder_instances);
  r.DrawInstances(r.sphere, r.sphere_instances);

  GLuint read_fbo = r.color_fbo;
  if (r.samples > 0) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r.color_fbo);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, r.resolve_fbo);
    gl.BlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    read_fbo = r.resolve_fbo;
  }
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, read_fbo);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  // RGBA is the renderbuffer's own layout: Mesa copies it without a
  // temporary conversion buffer (which for BGR cost an allocation per frame).
  r.bottom_up.create(height, width, CV_8UC4);
  gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, r.bottom_up.data);
  ThrowIfGlError(gl, "BodyRenderer: rendering the colour image");
  cv::flip(r.bottom_up, r.top_down, 0);
  cv::cvtColor(r.top_down, *image, cv::COLOR_RGBA2BGR);

  if (body_depth_m) {
    gl.BindFramebuffer(GL_FRAMEBUFFER, r.body_depth_fbo);
    gl.Viewport(0, 0, width, height);
    const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    gl.ClearBufferfv(GL_COLOR, 0, zero);
    gl.Clear(GL_DEPTH_BUFFER_BIT);
    gl.Enable(GL_DEPTH_TEST);
    r.SetBodyUniforms(options_, camera, view, projection, true);
    r.DrawInstances(r.cylinder, r.cylinder_instances);
    r.DrawInstances(r.sphere, r.sphere_instances);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    r.depth_bottom_up.create(height, width, CV_32FC1);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
    gl.ReadPixels(0, 0, width, height, GL_RED, GL_FLOAT, r.depth_bottom_up.data);
    ThrowIfGlError(gl, "BodyRenderer: rendering the body depth");
    cv::flip(r.depth_bottom_up, *body_depth_m, 0);
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  gl.BindVertexArray(0);
}

cv::Mat BodyRenderer::BodyMask(const cv::Mat& body_depth_m) {
  if (body_depth_m.type() != CV_32FC1)
    throw std::invalid_argument("BodyRenderer::BodyMask needs a CV_32FC1 depth image");
  cv::Mat mask;
  cv::compare(body_depth_m, 0.0, mask, cv::CMP_GT);
  return mask;
}

}  // namespace hgpt
