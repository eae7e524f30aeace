#include "sim/renderer.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <cmath>
#include <cstring>
#include <dlfcn.h>
#include <map>
#include <stdexcept>
#include <tuple>

#include "gl_api.hpp"

namespace gambench::sim {

Transform Camera::look_at(const Vec3d& eye, const Vec3d& target, const Vec3d& up) {
  const Vec3d forward = (target - eye).normalized();         // camera +z
  const Vec3d right = forward.cross(up).normalized();         // camera +x
  const Vec3d down = forward.cross(right);                    // camera +y
  Mat3d rotation;
  rotation.col(0) = right;
  rotation.col(1) = down;
  rotation.col(2) = forward;
  return make_transform(eye, rotation);
}

Camera Camera::resized(int new_width, int new_height) const {
  Camera out = *this;
  const double sx = static_cast<double>(new_width) / width, sy = static_cast<double>(new_height) / height;
  out.width = new_width;
  out.height = new_height;
  out.fx *= sx;
  out.cx *= sx;
  out.fy *= sy;
  out.cy *= sy;
  return out;
}

std::vector<DrawItem> draw_items(const World& world) {
  std::vector<DrawItem> items;
  for (const auto& body : world.articulated_bodies()) {
    for (const auto& link : body->model().links) {
      const Transform pose = body->link_pose(link.name);
      for (const auto& visual : link.visuals) items.push_back({&visual.geometry, pose * visual.origin, visual.rgba});
    }
  }
  for (const auto& object : world.objects()) {
    const Transform pose = object->pose();
    for (const auto& visual : object->model().links[0].visuals) {
      items.push_back({&visual.geometry, pose * visual.origin, visual.rgba});
    }
  }
  return items;
}

namespace {

// Triangles with per-vertex normals, interleaved (px py pz nx ny nz).
using VertexData = std::vector<float>;

void add_triangle(VertexData& out, const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& na, const Vec3d& nb,
                  const Vec3d& nc) {
  for (const auto& [p, n] : {std::pair{a, na}, std::pair{b, nb}, std::pair{c, nc}}) {
    for (int i = 0; i < 3; ++i) out.push_back(static_cast<float>(p[i]));
    for (int i = 0; i < 3; ++i) out.push_back(static_cast<float>(n[i]));
  }
}

void add_flat_triangle(VertexData& out, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  Vec3d n = (b - a).cross(c - a);
  n = n.norm() > 0 ? n.normalized() : Vec3d::UnitZ();
  add_triangle(out, a, b, c, n, n, n);
}

VertexData tessellate(const Geometry& g) {
  VertexData out;
  constexpr int kSegments = 24;
  switch (g.type) {
    case GeometryType::box: {
      const Vec3d h = 0.5 * g.size;
      for (int axis = 0; axis < 3; ++axis) {
        for (double sign : {-1.0, 1.0}) {
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          auto corner = [&](double su, double sv) {
            Vec3d p;
            p[axis] = sign * h[axis];
            p[u] = su * h[u];
            p[v] = sv * h[v];
            return p;
          };
          Vec3d a = corner(-1, -1), b = corner(1, -1), c = corner(1, 1), d = corner(-1, 1);
          if (sign < 0) std::swap(b, d);  // keep outward winding
          add_flat_triangle(out, a, b, c);
          add_flat_triangle(out, a, c, d);
        }
      }
      break;
    }
    case GeometryType::cylinder: {
      const double r = g.size.x(), h = 0.5 * g.size.z();
      for (int i = 0; i < kSegments; ++i) {
        const double a0 = 2 * M_PI * i / kSegments, a1 = 2 * M_PI * (i + 1) / kSegments;
        const Vec3d n0(std::cos(a0), std::sin(a0), 0), n1(std::cos(a1), std::sin(a1), 0);
        const Vec3d b0 = r * n0 - Vec3d(0, 0, h), b1 = r * n1 - Vec3d(0, 0, h);
        const Vec3d t0 = r * n0 + Vec3d(0, 0, h), t1 = r * n1 + Vec3d(0, 0, h);
        add_triangle(out, b0, b1, t1, n0, n1, n1);
        add_triangle(out, b0, t1, t0, n0, n1, n0);
        add_flat_triangle(out, Vec3d(0, 0, h), t0, t1);
        add_flat_triangle(out, Vec3d(0, 0, -h), b1, b0);
      }
      break;
    }
    case GeometryType::sphere: {
      const double r = g.size.x();
      constexpr int kRings = 12;
      auto point = [&](int ring, int segment) {
        const double theta = M_PI * ring / kRings, phi = 2 * M_PI * segment / kSegments;
        return Vec3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      };
      for (int ring = 0; ring < kRings; ++ring) {
        for (int s = 0; s < kSegments; ++s) {
          const Vec3d a = point(ring, s), b = point(ring + 1, s), c = point(ring + 1, s + 1), d = point(ring, s + 1);
          add_triangle(out, r * a, r * b, r * c, a, b, c);
          add_triangle(out, r * a, r * c, r * d, a, c, d);
        }
      }
      break;
    }
    case GeometryType::mesh:
      for (const auto& t : g.mesh->triangles) {
        add_flat_triangle(out, g.mesh->vertices[static_cast<std::size_t>(t[0])],
                          g.mesh->vertices[static_cast<std::size_t>(t[1])], g.mesh->vertices[static_cast<std::size_t>(t[2])]);
      }
      break;
  }
  return out;
}

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 model_view_projection;
uniform mat4 model;
uniform mat3 normal_to_world;
out vec3 world_normal;
out vec3 world_position;
void main() {
  gl_Position = model_view_projection * vec4(position, 1.0);
  world_normal = normal_to_world * normal;
  world_position = (model * vec4(position, 1.0)).xyz;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 world_normal;
in vec3 world_position;
uniform vec4 color;
uniform vec4 checker_color;
uniform float checker_size;
uniform vec3 light_direction;
uniform float light_intensity;
uniform float ambient;
out vec4 fragment;
void main() {
  float diffuse = max(dot(normalize(world_normal), light_direction), 0.0);
  vec3 base = color.rgb;
  if (checker_size > 0.0) {
    ivec2 cell = ivec2(floor(world_position.xy / checker_size));
    if (((cell.x + cell.y) & 1) == 1) base = checker_color.rgb;
  }
  fragment = vec4(clamp(base * (ambient + light_intensity * diffuse), 0.0, 1.0), 1.0);
}
)";

class EglRenderer final : public Renderer {
 public:
  ~EglRenderer() override {
    if (display_ != EGL_NO_DISPLAY && context_ != EGL_NO_CONTEXT) {
      make_current();
      for (auto& [key, mesh] : meshes_) {
        gl_.glDeleteBuffers(1, &mesh.buffer);
        gl_.glDeleteVertexArrays(1, &mesh.array);
      }
      release_framebuffer();
      if (program_ != 0) gl_.glDeleteProgram(program_);
      egl_make_current_(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      egl_destroy_context_(display_, context_);
    }
    // libEGL stays loaded: drivers do not all survive being unloaded and reloaded.
  }

  bool open(std::string& error) {
    library_ = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
    if (library_ == nullptr) {
      error = std::string("rendering unavailable: cannot load libEGL.so.1 (install libegl1 and a Mesa driver: "
                          "libegl-mesa0 libgl1-mesa-dri): ") + dlerror();
      return false;
    }
    auto get_proc = reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(dlsym(library_, "eglGetProcAddress"));
    if (get_proc == nullptr) {
      error = "rendering unavailable: libEGL.so.1 has no eglGetProcAddress";
      return false;
    }
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(get_proc("eglGetPlatformDisplayEXT"));
    auto initialize = reinterpret_cast<PFNEGLINITIALIZEPROC>(get_proc("eglInitialize"));
    auto choose_config = reinterpret_cast<PFNEGLCHOOSECONFIGPROC>(get_proc("eglChooseConfig"));
    auto bind_api = reinterpret_cast<PFNEGLBINDAPIPROC>(get_proc("eglBindAPI"));
    auto create_context = reinterpret_cast<PFNEGLCREATECONTEXTPROC>(get_proc("eglCreateContext"));
    egl_make_current_ = reinterpret_cast<PFNEGLMAKECURRENTPROC>(get_proc("eglMakeCurrent"));
    egl_destroy_context_ = reinterpret_cast<PFNEGLDESTROYCONTEXTPROC>(get_proc("eglDestroyContext"));
    if (!get_platform_display || !initialize || !choose_config || !bind_api || !create_context || !egl_make_current_ ||
        !egl_destroy_context_) {
      error = "rendering unavailable: libEGL.so.1 lacks EGL_MESA_platform_surfaceless or core EGL 1.4 entry points";
      return false;
    }
    display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !initialize(display_, &major, &minor)) {
      error = "rendering unavailable: no EGL surfaceless display (is a Mesa EGL driver, libegl-mesa0, installed?)";
      display_ = EGL_NO_DISPLAY;
      return false;
    }
    // eglChooseConfig defaults to window surfaces, which a surfaceless display has none of.
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                        EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!choose_config(display_, config_attributes, &config, 1, &count) || count == 0 || !bind_api(EGL_OPENGL_API)) {
      error = "rendering unavailable: the EGL display offers no desktop OpenGL configuration";
      return false;
    }
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    context_ = create_context(display_, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT || !make_current()) {
      error = "rendering unavailable: cannot create an OpenGL 3.3 core context";
      context_ = EGL_NO_CONTEXT;
      return false;
    }
#define GAMBENCH_GL_LOAD(type, name)                                   \
  gl_.name = reinterpret_cast<type>(get_proc(#name));                  \
  if (gl_.name == nullptr) {                                           \
    error = "rendering unavailable: OpenGL function " #name " missing"; \
    return false;                                                      \
  }
    GAMBENCH_GL_FUNCTIONS(GAMBENCH_GL_LOAD)
#undef GAMBENCH_GL_LOAD
    description_ = std::string(reinterpret_cast<const char*>(gl_.glGetString(GL_RENDERER))) + ", OpenGL " +
                   reinterpret_cast<const char*>(gl_.glGetString(GL_VERSION));
    return build_program(error);
  }

  std::string description() const override { return description_; }

  RgbImage render(const std::vector<DrawItem>& items, const Camera& camera, const Lighting& lighting) override {
    if (!make_current()) throw std::runtime_error("renderer: cannot make the EGL context current");
    ensure_framebuffer(camera.width, camera.height);
    gl_.glViewport(0, 0, camera.width, camera.height);
    gl_.glClearColor(static_cast<float>(lighting.background.x()), static_cast<float>(lighting.background.y()),
                     static_cast<float>(lighting.background.z()), 1.0f);
    gl_.glEnable(GL_DEPTH_TEST);
    gl_.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl_.glUseProgram(program_);

    const Eigen::Matrix4d view_projection = projection(camera) * gl_view(camera);
    const Eigen::Vector3f light = lighting.direction.normalized().cast<float>();
    gl_.glUniform3fv(uniform("light_direction"), 1, light.data());
    gl_.glUniform1f(uniform("light_intensity"), static_cast<float>(lighting.intensity));
    gl_.glUniform1f(uniform("ambient"), static_cast<float>(lighting.ambient));
    for (const auto& item : items) {
      const Mesh& mesh = mesh_for(*item.geometry);
      const Eigen::Matrix4f mvp = (view_projection * item.pose.matrix()).cast<float>();
      const Eigen::Matrix3f rotation = item.pose.linear().cast<float>();
      const Eigen::Vector4f color = item.rgba.cast<float>();
      const Eigen::Vector4f checker = item.checker_rgba.cast<float>();
      const Eigen::Matrix4f model = item.pose.matrix().cast<float>();
      gl_.glUniformMatrix4fv(uniform("model_view_projection"), 1, GL_FALSE, mvp.data());
      gl_.glUniformMatrix4fv(uniform("model"), 1, GL_FALSE, model.data());
      gl_.glUniform4fv(uniform("checker_color"), 1, checker.data());
      gl_.glUniform1f(uniform("checker_size"), static_cast<float>(item.checker_size));
      gl_.glUniformMatrix3fv(uniform("normal_to_world"), 1, GL_FALSE, rotation.data());
      gl_.glUniform4fv(uniform("color"), 1, color.data());
      gl_.glBindVertexArray(mesh.array);
      gl_.glDrawArrays(GL_TRIANGLES, 0, mesh.vertices);
    }
    gl_.glFinish();

    RgbImage image;
    image.width = camera.width;
    image.height = camera.height;
    std::vector<std::uint8_t> bottom_up(static_cast<std::size_t>(camera.width * camera.height * 3));
    gl_.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_.glReadPixels(0, 0, camera.width, camera.height, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data());
    image.rgb.resize(bottom_up.size());
    const std::size_t row = static_cast<std::size_t>(camera.width) * 3;
    for (int y = 0; y < camera.height; ++y) {  // OpenGL's first row is the bottom one
      std::memcpy(&image.rgb[static_cast<std::size_t>(y) * row],
                  &bottom_up[static_cast<std::size_t>(camera.height - 1 - y) * row], row);
    }
    if (const GLenum code = gl_.glGetError(); code != GL_NO_ERROR) {
      throw std::runtime_error("renderer: OpenGL error " + std::to_string(code));
    }
    return image;
  }

 private:
  struct Mesh {
    GLuint array = 0, buffer = 0;
    GLsizei vertices = 0;
  };
  using MeshKey = std::tuple<int, double, double, double, const void*>;

  bool make_current() { return egl_make_current_(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_TRUE; }

  GLint uniform(const char* name) const { return gl_.glGetUniformLocation(program_, name); }

  bool build_program(std::string& error) {
    auto compile = [&](GLenum kind, const char* source) -> GLuint {
      const GLuint shader = gl_.glCreateShader(kind);
      gl_.glShaderSource(shader, 1, &source, nullptr);
      gl_.glCompileShader(shader);
      GLint ok = 0;
      gl_.glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
      if (!ok) {
        char log[1024] = {};
        gl_.glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
        error = std::string("renderer: shader does not compile: ") + log;
        return 0;
      }
      return shader;
    };
    const GLuint vertex = compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fragment = vertex ? compile(GL_FRAGMENT_SHADER, kFragmentShader) : 0;
    if (!vertex || !fragment) return false;
    program_ = gl_.glCreateProgram();
    gl_.glAttachShader(program_, vertex);
    gl_.glAttachShader(program_, fragment);
    gl_.glLinkProgram(program_);
    gl_.glDeleteShader(vertex);
    gl_.glDeleteShader(fragment);
    GLint ok = 0;
    gl_.glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      gl_.glGetProgramInfoLog(program_, sizeof(log), nullptr, log);
      error = std::string("renderer: shaders do not link: ") + log;
      return false;
    }
    return true;
  }

  void release_framebuffer() {
    if (framebuffer_ != 0) gl_.glDeleteFramebuffers(1, &framebuffer_);
    if (color_ != 0) gl_.glDeleteRenderbuffers(1, &color_);
    if (depth_ != 0) gl_.glDeleteRenderbuffers(1, &depth_);
    framebuffer_ = color_ = depth_ = 0;
  }

  void ensure_framebuffer(int width, int height) {
    if (framebuffer_ != 0 && width == fb_width_ && height == fb_height_) return;
    if (width <= 0 || height <= 0 || width > 8192 || height > 8192) {
      throw std::invalid_argument("renderer: image size " + std::to_string(width) + "x" + std::to_string(height) +
                                  " is out of range");
    }
    release_framebuffer();
    gl_.glGenFramebuffers(1, &framebuffer_);
    gl_.glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    gl_.glGenRenderbuffers(1, &color_);
    gl_.glBindRenderbuffer(GL_RENDERBUFFER, color_);
    gl_.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
    gl_.glGenRenderbuffers(1, &depth_);
    gl_.glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    gl_.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    gl_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    if (gl_.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("renderer: incomplete off-screen framebuffer");
    }
    fb_width_ = width;
    fb_height_ = height;
  }

  const Mesh& mesh_for(const Geometry& geometry) {
    // Primitives are shared by shape and size; meshes by their (shared) triangle data.
    const MeshKey key{static_cast<int>(geometry.type), geometry.size.x(), geometry.size.y(), geometry.size.z(),
                      geometry.type == GeometryType::mesh ? geometry.mesh.get() : nullptr};
    auto found = meshes_.find(key);
    if (found != meshes_.end()) return found->second;
    const VertexData data = tessellate(geometry);
    Mesh mesh;
    mesh.vertices = static_cast<GLsizei>(data.size() / 6);
    gl_.glGenVertexArrays(1, &mesh.array);
    gl_.glBindVertexArray(mesh.array);
    gl_.glGenBuffers(1, &mesh.buffer);
    gl_.glBindBuffer(GL_ARRAY_BUFFER, mesh.buffer);
    gl_.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
    gl_.glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    gl_.glEnableVertexAttribArray(0);
    gl_.glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    gl_.glEnableVertexAttribArray(1);
    return meshes_.emplace(key, mesh).first->second;
  }

  // World to OpenGL eye coordinates (camera looks down -z, y up).
  static Eigen::Matrix4d gl_view(const Camera& camera) {
    Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
    flip(1, 1) = -1;
    flip(2, 2) = -1;
    return flip * camera.pose.inverse().matrix();
  }

  // Pinhole intrinsics to an OpenGL projection whose image has row 0 at the top after
  // the read-back flip.
  static Eigen::Matrix4d projection(const Camera& c) {
    const double w = c.width, h = c.height, n = c.near_plane, f = c.far_plane;
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    p(0, 0) = 2 * c.fx / w;
    p(0, 2) = 1 - 2 * c.cx / w;
    p(1, 1) = 2 * c.fy / h;
    p(1, 2) = 2 * c.cy / h - 1;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2 * f * n / (f - n);
    p(3, 2) = -1;
    return p;
  }

  void* library_ = nullptr;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  PFNEGLMAKECURRENTPROC egl_make_current_ = nullptr;
  PFNEGLDESTROYCONTEXTPROC egl_destroy_context_ = nullptr;
  gl::Api gl_;
  std::string description_;
  GLuint program_ = 0;
  GLuint framebuffer_ = 0, color_ = 0, depth_ = 0;
  int fb_width_ = 0, fb_height_ = 0;
  std::map<MeshKey, Mesh> meshes_;
};

}  // namespace

std::unique_ptr<Renderer> Renderer::create(std::string& error) {
  auto renderer = std::make_unique<EglRenderer>();
  if (!renderer->open(error)) return nullptr;
  return renderer;
}

}  // namespace gambench::sim
