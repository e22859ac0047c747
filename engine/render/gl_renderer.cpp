#include "engine/render/gl_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <vector>

#include "engine/render/gl_api.hpp"

namespace camber::render {

// ---- entry points --------------------------------------------------------------------------

std::vector<std::string> GlApi::load(GetProcAddress proc) {
  std::vector<std::string> missing;
  auto resolve = [&](auto& fn, const char* name) {
    void* p = proc ? proc(name) : nullptr;
    static_assert(sizeof(fn) == sizeof(p), "function and object pointers differ in size");
    std::memcpy(&fn, &p, sizeof p);  // a function pointer from void* (no cast between the kinds)
    if (!p) missing.emplace_back(name);
  };
#define CAMBER_GL_RESOLVE(type, name) resolve(name, "gl" #name);
  CAMBER_GL_FUNCTIONS(CAMBER_GL_RESOLVE)
#undef CAMBER_GL_RESOLVE
  return missing;
}

std::string glErrorName(GLenum e) {
  const char* n = "unknown";
  switch (e) {
    case GL_INVALID_ENUM: n = "GL_INVALID_ENUM"; break;
    case GL_INVALID_VALUE: n = "GL_INVALID_VALUE"; break;
    case GL_INVALID_OPERATION: n = "GL_INVALID_OPERATION"; break;
    case GL_OUT_OF_MEMORY: n = "GL_OUT_OF_MEMORY"; break;
    case GL_INVALID_FRAMEBUFFER_OPERATION: n = "GL_INVALID_FRAMEBUFFER_OPERATION"; break;
    default: break;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "0x%04x (%s)", static_cast<unsigned>(e), n);
  return buf;
}

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColor;
uniform mat4 uViewProj;
uniform mat4 uModel;
uniform mat3 uNormalMat;
out vec3 vPos;
out vec3 vNormal;
out vec3 vColor;
void main() {
  vec4 w = uModel * vec4(aPos, 1.0);
  vPos = w.xyz / w.w;
  vNormal = uNormalMat * aNormal;
  vColor = aColor;
  gl_Position = uViewProj * w;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 vPos;
in vec3 vNormal;
in vec3 vColor;
uniform vec3 uEye;       // eye position
uniform vec3 uKeyDir;    // unit vector towards the key light (fixed in the world)
uniform vec3 uHeadDir;   // unit vector towards the eye light
uniform vec3 uFogColor;
uniform vec2 uFog;       // fog from .x to .y [m from the eye]
uniform vec2 uFade;      // lines fade out from .x to .y [m] (none when .y <= .x)
uniform int uLit;        // 1: lit surfaces, 0: flat colour (lines, shadows)
uniform vec4 uOverride;  // .w > 0: this colour and alpha instead of the vertex colour
uniform float uAlpha;
uniform float uSpecular;  // strength of the key light's highlight
out vec4 fragColor;
void main() {
  vec3 base = uOverride.w > 0.0 ? uOverride.rgb : vColor;
  float alpha = uOverride.w > 0.0 ? uOverride.w : uAlpha;
  vec3 V = uEye - vPos;
  float dist = length(V);
  V = V / max(dist, 1e-6);
  vec3 c = base;
  if (uLit == 1) {
    vec3 N = normalize(vNormal);
    if (dot(N, V) < 0.0) N = -N;  // two-sided
    float kd = max(dot(N, uKeyDir), 0.0);
    float hd = max(dot(N, uHeadDir), 0.0);
    vec3 H = normalize(uKeyDir + V);
    float ks = kd > 0.0 ? pow(max(dot(N, H), 0.0), 48.0) : 0.0;
    c = base * (0.30 + 0.60 * kd + 0.25 * hd) + vec3(uSpecular * ks);
  }
  if (uFade.y > uFade.x) alpha *= 1.0 - smoothstep(uFade.x, uFade.y, dist);
  float fog = clamp((dist - uFog.x) / max(uFog.y - uFog.x, 1e-3), 0.0, 1.0);
  c = mix(c, uFogColor, fog * fog * (3.0 - 2.0 * fog));
  fragColor = vec4(c, alpha);
}
)";

struct GpuBuffer {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;  // indices (triangles) or vertices (lines)
  bool indexed = false;
};

struct GpuBody {
  int body = -1;
  Role role = Role::Part;
  GpuBuffer mesh, edges;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // of its bounds, reference configuration
};

Eigen::Matrix4f toGl(const Eigen::Matrix4d& m) { return m.cast<float>(); }

Eigen::Matrix4d modelMatrix(const BodyPose& p) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.block<3, 3>(0, 0) = p.R;
  M.block<3, 1>(0, 3) = p.p;
  return M;
}

int parseVersion(const char* v, int* minor) {
  int major = 0;
  *minor = 0;
  if (!v) return 0;
  const char* s = v;
  while (*s && !(*s >= '0' && *s <= '9')) ++s;
  if (std::sscanf(s, "%d.%d", &major, minor) < 1) return 0;
  return major;
}

}  // namespace

struct GlRenderer::Impl {
  GlApi gl;
  bool ready = false;
  GLuint program = 0;
  struct {
    GLint viewProj, model, normalMat, eye, keyDir, headDir, fogColor, fog, fade, lit, override_, alpha, specular;
  } u{};
  std::uint64_t scene_id = 0;
  std::vector<GpuBody> bodies;
  GpuBuffer road, grid, arrows;
  std::string version, renderer;

  GLuint compile(GLenum kind, const char* src) {
    const GLuint s = gl.CreateShader(kind);
    gl.ShaderSource(s, 1, &src, nullptr);
    gl.CompileShader(s);
    GLint ok = 0;
    gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
      gl.DeleteShader(s);
      throw RenderError(std::string("the ") + (kind == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                        " shader (GLSL 330 core) does not compile: " + log);
    }
    return s;
  }

  void free(GpuBuffer& b) {
    if (b.vao) gl.DeleteVertexArrays(1, &b.vao);
    if (b.vbo) gl.DeleteBuffers(1, &b.vbo);
    if (b.ebo) gl.DeleteBuffers(1, &b.ebo);
    b = GpuBuffer{};
  }

  void freeScene() {
    for (GpuBody& b : bodies) {
      free(b.mesh);
      free(b.edges);
    }
    bodies.clear();
    free(road);
    free(grid);
    scene_id = 0;
  }

  // (Re)fills `b` with vertices (and indices for triangles).
  void upload(GpuBuffer& b, const std::vector<Vertex>& v, const std::vector<std::uint32_t>* idx, GLenum usage) {
    if (!b.vao) {
      gl.GenVertexArrays(1, &b.vao);
      gl.GenBuffers(1, &b.vbo);
      gl.BindVertexArray(b.vao);
      gl.BindBuffer(GL_ARRAY_BUFFER, b.vbo);
      const auto stride = static_cast<GLsizei>(sizeof(Vertex));
      gl.EnableVertexAttribArray(0);
      gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offsetof(Vertex, position)));
      gl.EnableVertexAttribArray(1);
      gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offsetof(Vertex, normal)));
      gl.EnableVertexAttribArray(2);
      gl.VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offsetof(Vertex, color)));
      if (idx) gl.GenBuffers(1, &b.ebo);
    }
    gl.BindVertexArray(b.vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, b.vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.empty() ? nullptr : v.data(), usage);
    if (idx) {
      gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ebo);
      gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx->size() * sizeof(std::uint32_t)),
                    idx->empty() ? nullptr : idx->data(), usage);
      b.count = static_cast<GLsizei>(idx->size());
      b.indexed = true;
    } else {
      b.count = static_cast<GLsizei>(v.size());
      b.indexed = false;
    }
    gl.BindVertexArray(0);
  }

  void uploadScene(const Scene& s) {
    freeScene();
    for (const SceneBody& sb : s.bodies) {
      GpuBody g;
      g.body = sb.body;
      g.role = sb.role;
      if (!sb.mesh.empty()) upload(g.mesh, sb.mesh.vertices, &sb.mesh.indices, GL_STATIC_DRAW);
      if (!sb.edges.empty()) upload(g.edges, sb.edges.vertices, nullptr, GL_STATIC_DRAW);
      if (!sb.bounds.isEmpty()) g.centre = sb.bounds.center();
      bodies.push_back(g);
    }
    if (!s.road.empty()) upload(road, s.road.vertices, &s.road.indices, GL_STATIC_DRAW);
    if (!s.grid.empty()) upload(grid, s.grid.vertices, nullptr, GL_STATIC_DRAW);
    scene_id = s.id;
  }

  void draw(const GpuBuffer& b, GLenum mode) {
    if (!b.vao || b.count == 0) return;
    gl.BindVertexArray(b.vao);
    if (b.indexed) gl.DrawElements(mode, b.count, GL_UNSIGNED_INT, nullptr);
    else gl.DrawArrays(mode, 0, b.count);
  }

  void setModel(const Eigen::Matrix4d& M) {
    const Eigen::Matrix4f Mf = toGl(M);
    gl.UniformMatrix4fv(u.model, 1, GL_FALSE, Mf.data());
    Eigen::Matrix3d N = M.block<3, 3>(0, 0);
    const double det = N.determinant();
    N = std::abs(det) > 1e-12 ? Eigen::Matrix3d(N.inverse().transpose()) : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3f Nf = N.cast<float>();
    gl.UniformMatrix3fv(u.normalMat, 1, GL_FALSE, Nf.data());
  }
  void setOverride(float r, float g, float b, float a) { gl.Uniform4f(u.override_, r, g, b, a); }
};

GlRenderer::GlRenderer() : impl_(std::make_unique<Impl>()) {}
GlRenderer::~GlRenderer() = default;

bool GlRenderer::initialized() const { return impl_->ready; }
std::string GlRenderer::version() const { return impl_->version; }
std::string GlRenderer::rendererName() const { return impl_->renderer; }
const GlApi& GlRenderer::api() const { return impl_->gl; }

void GlRenderer::initialize(GetProcAddress proc) {
  Impl& I = *impl_;
  if (I.ready) release();
  I.ready = false;
  const std::vector<std::string> missing = I.gl.load(proc);
  if (!missing.empty()) {
    std::string names;
    for (size_t k = 0; k < missing.size() && k < 6; ++k) names += (k ? ", " : "") + missing[k];
    if (missing.size() > 6) names += ", ...";
    throw RenderError("the OpenGL context lacks " + std::to_string(missing.size()) + " entry points the renderer needs (" +
                      names + "): it needs OpenGL 3.3");
  }
  const auto* v = reinterpret_cast<const char*>(I.gl.GetString(GL_VERSION));
  const auto* r = reinterpret_cast<const char*>(I.gl.GetString(GL_RENDERER));
  I.version = v ? v : "";
  I.renderer = r ? r : "";
  if (!v) throw RenderError("no current OpenGL context (glGetString(GL_VERSION) returned nothing)");
  int minor = 0;
  const int major = parseVersion(v, &minor);
  if (std::strstr(v, "OpenGL ES")) throw RenderError("the context is OpenGL ES (" + I.version + "): the renderer needs desktop OpenGL 3.3");
  if (major < 3 || (major == 3 && minor < 3))
    throw RenderError("the context is OpenGL " + I.version + " (" + I.renderer + "): the renderer needs OpenGL 3.3");
  const GLuint vs = I.compile(GL_VERTEX_SHADER, kVertexShader);
  GLuint fs = 0;
  try {
    fs = I.compile(GL_FRAGMENT_SHADER, kFragmentShader);
  } catch (...) {
    I.gl.DeleteShader(vs);
    throw;
  }
  I.program = I.gl.CreateProgram();
  I.gl.AttachShader(I.program, vs);
  I.gl.AttachShader(I.program, fs);
  I.gl.LinkProgram(I.program);
  I.gl.DeleteShader(vs);
  I.gl.DeleteShader(fs);
  GLint ok = 0;
  I.gl.GetProgramiv(I.program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    I.gl.GetProgramInfoLog(I.program, sizeof log, nullptr, log);
    I.gl.DeleteProgram(I.program);
    I.program = 0;
    throw RenderError(std::string("the shader program does not link: ") + log);
  }
  auto loc = [&](const char* n) { return I.gl.GetUniformLocation(I.program, n); };
  I.u = {loc("uViewProj"), loc("uModel"), loc("uNormalMat"), loc("uEye"), loc("uKeyDir"), loc("uHeadDir"),
         loc("uFogColor"), loc("uFog"), loc("uFade"), loc("uLit"), loc("uOverride"), loc("uAlpha"), loc("uSpecular")};
  const GLenum e = I.gl.GetError();
  if (e != GL_NO_ERROR) throw RenderError("OpenGL error " + glErrorName(e) + " while initialising the renderer");
  I.ready = true;
}

void GlRenderer::release() {
  Impl& I = *impl_;
  if (!I.ready) return;
  I.freeScene();
  I.free(I.arrows);
  if (I.program) I.gl.DeleteProgram(I.program);
  I.program = 0;
  I.ready = false;
}

void GlRenderer::render(const Scene& scene, const Pose& pose, const OrbitCamera& camera, int width, int height,
                        const RenderOptions& options) {
  Impl& I = *impl_;
  if (!I.ready) throw RenderError("the renderer is not initialised (no OpenGL 3.3 context)");
  if (width <= 0 || height <= 0) return;
  GlApi& gl = I.gl;
  while (gl.GetError() != GL_NO_ERROR) {
  }  // errors of whoever used the context before
  if (I.scene_id != scene.id) I.uploadScene(scene);

  gl.Viewport(0, 0, width, height);
  gl.ClearColor(colors::kSky.r, colors::kSky.g, colors::kSky.b, 1.0f);
  gl.ClearDepth(1.0);
  gl.ClearStencil(0);
  gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl.DepthMask(GL_TRUE);
  gl.StencilMask(0xFF);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  gl.Enable(GL_MULTISAMPLE);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LEQUAL);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_BLEND);
  gl.Disable(GL_STENCIL_TEST);
  gl.FrontFace(GL_CCW);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl.UseProgram(I.program);

  // Frame uniforms
  const double aspect = static_cast<double>(width) / height;
  const Eigen::Matrix4f VP = toGl(camera.projection(aspect) * camera.view());
  gl.UniformMatrix4fv(I.u.viewProj, 1, GL_FALSE, VP.data());
  const Eigen::Vector3d eye = camera.eye();
  gl.Uniform3f(I.u.eye, static_cast<float>(eye(0)), static_cast<float>(eye(1)), static_cast<float>(eye(2)));
  const Eigen::Matrix3d& F = scene.frame;  // forward, left, up
  const Eigen::Vector3d key = (-0.35 * F.col(0) - 0.55 * F.col(1) + 1.0 * F.col(2)).normalized();
  const Eigen::Vector3d head = (-camera.viewDirection() + 0.3 * camera.upVector()).normalized();
  gl.Uniform3f(I.u.keyDir, static_cast<float>(key(0)), static_cast<float>(key(1)), static_cast<float>(key(2)));
  gl.Uniform3f(I.u.headDir, static_cast<float>(head(0)), static_cast<float>(head(1)), static_cast<float>(head(2)));
  gl.Uniform3f(I.u.fogColor, colors::kSky.r, colors::kSky.g, colors::kSky.b);
  const double d = camera.distance;
  // Fog: the far road fades into the sky (the road reaches well beyond fog1)
  const double fog0 = 2.0 * d + (scene.vehicle ? 40.0 : 2.0 * scene.size), fog1 = fog0 + (scene.vehicle ? 220.0 : 10.0 * scene.size);
  gl.Uniform2f(I.u.fog, static_cast<float>(fog0), static_cast<float>(fog1));
  gl.Uniform2f(I.u.fade, 0.0f, 0.0f);
  gl.Uniform1f(I.u.alpha, 1.0f);
  I.setOverride(0, 0, 0, 0);
  gl.Uniform1i(I.u.lit, 1);
  I.setModel(Eigen::Matrix4d::Identity());

  // Road (pushed back a little so that the grid and the shadows lie on it)
  gl.Enable(GL_POLYGON_OFFSET_FILL);
  gl.PolygonOffset(1.0f, 2.0f);
  gl.Uniform1f(I.u.specular, 0.04f);  // matte asphalt
  I.draw(I.road, GL_TRIANGLES);
  gl.Uniform1f(I.u.specular, 0.20f);
  gl.Disable(GL_POLYGON_OFFSET_FILL);

  // Grid: unlit lines fading with distance
  gl.Enable(GL_BLEND);
  gl.DepthMask(GL_FALSE);
  if (options.grid) {
    gl.Uniform1i(I.u.lit, 0);
    const double f0 = d + (scene.vehicle ? 12.0 : scene.size), f1 = f0 + (scene.vehicle ? 40.0 : 4.0 * scene.size);
    gl.Uniform2f(I.u.fade, static_cast<float>(f0), static_cast<float>(f1));
    I.draw(I.grid, GL_LINES);
    gl.Uniform2f(I.u.fade, 0.0f, 0.0f);
    gl.Uniform1i(I.u.lit, 1);
  }

  auto poseOf = [&](int body) {
    return static_cast<size_t>(body) < pose.bodies.size() ? pose.bodies[static_cast<size_t>(body)] : BodyPose{};
  };

  // Shadows: every body flattened onto the road plane along the key light, each pixel darkened
  // once (stencil)
  if (options.shadows && scene.vehicle && I.road.count > 0) {
    const Eigen::Vector3d n = F.col(2);
    const double h = scene.ground + 0.015, nl = n.dot(key);
    Eigen::Matrix4d S = Eigen::Matrix4d::Zero();
    S.block<3, 3>(0, 0) = nl * Eigen::Matrix3d::Identity() - key * n.transpose();
    S.block<3, 1>(0, 3) = key * h;
    S(3, 3) = nl;
    gl.Enable(GL_STENCIL_TEST);
    gl.StencilFunc(GL_EQUAL, 0, 0xFF);
    gl.StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    // Over the road whatever its height (a bump would hide a shadow on the plane); the bodies,
    // drawn next, cover it where they are in front
    gl.Disable(GL_DEPTH_TEST);
    gl.Uniform1i(I.u.lit, 0);
    I.setOverride(0.05f, 0.05f, 0.08f, 0.38f);
    for (const GpuBody& b : I.bodies) {
      I.setModel(S * modelMatrix(poseOf(b.body)));
      I.draw(b.mesh, GL_TRIANGLES);
    }
    I.setOverride(0, 0, 0, 0);
    gl.Uniform1i(I.u.lit, 1);
    gl.Enable(GL_DEPTH_TEST);
    gl.Disable(GL_STENCIL_TEST);
  }
  gl.Disable(GL_BLEND);
  gl.DepthMask(GL_TRUE);

  // Opaque bodies and the bodywork's edges
  const bool translucent = options.bodywork_opacity < 0.999;
  for (const GpuBody& b : I.bodies) {
    I.setModel(modelMatrix(poseOf(b.body)));
    if (b.role != Role::Bodywork || !translucent) I.draw(b.mesh, GL_TRIANGLES);
    gl.Uniform1i(I.u.lit, 0);
    I.draw(b.edges, GL_LINES);
    gl.Uniform1i(I.u.lit, 1);
  }

  // Tire force arrows from the contact points; the parts hidden by the wheels shown faintly
  if (options.forces && !pose.tires.empty()) {
    const double scale = options.force_scale > 0 ? options.force_scale : scene.force_scale;
    Mesh arrows;
    const double radius = 0.025 * std::max(1.0, scene.size / 12.0);
    for (const TireForce& t : pose.tires)
      if (t.in_contact && scale > 0) arrows.append(arrowMesh(t.contact, scale * t.force, radius, colors::kForce));
    if (!arrows.empty()) {
      I.upload(I.arrows, arrows.vertices, &arrows.indices, GL_DYNAMIC_DRAW);
      I.setModel(Eigen::Matrix4d::Identity());
      I.draw(I.arrows, GL_TRIANGLES);
      gl.Enable(GL_BLEND);
      gl.DepthMask(GL_FALSE);
      gl.DepthFunc(GL_GREATER);
      gl.Uniform1f(I.u.alpha, 0.35f);
      I.draw(I.arrows, GL_TRIANGLES);
      gl.Uniform1f(I.u.alpha, 1.0f);
      gl.DepthFunc(GL_LEQUAL);
      gl.DepthMask(GL_TRUE);
      gl.Disable(GL_BLEND);
    }
  }

  // Translucent bodywork, farthest first, back faces before front faces
  if (translucent) {
    std::vector<std::pair<double, const GpuBody*>> order;
    for (const GpuBody& b : I.bodies)
      if (b.role == Role::Bodywork) order.emplace_back(-(poseOf(b.body).apply(b.centre) - eye).norm(), &b);
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    gl.Enable(GL_BLEND);
    gl.DepthMask(GL_FALSE);
    gl.Enable(GL_CULL_FACE);
    gl.Uniform1f(I.u.alpha, static_cast<float>(std::clamp(options.bodywork_opacity, 0.0, 1.0)));
    for (const auto& [dist, b] : order) {
      (void)dist;
      I.setModel(modelMatrix(poseOf(b->body)));
      gl.CullFace(GL_FRONT);
      I.draw(b->mesh, GL_TRIANGLES);
      gl.CullFace(GL_BACK);
      I.draw(b->mesh, GL_TRIANGLES);
    }
    gl.Uniform1f(I.u.alpha, 1.0f);
    gl.Disable(GL_CULL_FACE);
    gl.DepthMask(GL_TRUE);
    gl.Disable(GL_BLEND);
  }

  gl.BindVertexArray(0);
  gl.UseProgram(0);
  gl.Disable(GL_DEPTH_TEST);
  const GLenum e = gl.GetError();
  if (e != GL_NO_ERROR) throw RenderError("OpenGL error " + glErrorName(e) + " while drawing the scene");
}

}  // namespace camber::render
