// OSMesa off-screen renderer: one framebuffer object with an RGBA8 colour attachment, an R16UI instance-id
// attachment and a 32-bit float depth buffer, all written in one geometry pass.
#include "graspbench/render/renderer.hpp"

#include <GL/osmesa.h>  // includes GL/gl.h and GL/glext.h (types, enums and PFNGL...PROC typedefs)

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

namespace graspbench::sim {
namespace {

// GL 1.0/1.1 entry points have no PFN typedefs in glext.h; their prototypes in gl.h give the types.
using PfnViewport = decltype(&::glViewport);
using PfnEnable = decltype(&::glEnable);
using PfnDisable = decltype(&::glDisable);
using PfnDepthFunc = decltype(&::glDepthFunc);
using PfnFrontFace = decltype(&::glFrontFace);
using PfnCullFace = decltype(&::glCullFace);
using PfnReadPixels = decltype(&::glReadPixels);
using PfnPixelStorei = decltype(&::glPixelStorei);
using PfnReadBuffer = decltype(&::glReadBuffer);
using PfnGetString = decltype(&::glGetString);
using PfnGetError = decltype(&::glGetError);
using PfnDrawElements = decltype(&::glDrawElements);
using PfnGenTextures = decltype(&::glGenTextures);
using PfnBindTexture = decltype(&::glBindTexture);
using PfnTexImage2D = decltype(&::glTexImage2D);
using PfnTexParameteri = decltype(&::glTexParameteri);
using PfnDeleteTextures = decltype(&::glDeleteTextures);
using PfnFinish = decltype(&::glFinish);

// Every GL function the renderer calls, loaded through OSMesaGetProcAddress so that calls reach OSMesa's
// dispatch even if another libGL (GLVND/GLX) is loaded into the process.
#define GRASPBENCH_GL_FUNCTIONS(X)                             \
  X(PfnViewport, Viewport)                                     \
  X(PfnEnable, Enable)                                         \
  X(PfnDisable, Disable)                                       \
  X(PfnDepthFunc, DepthFunc)                                   \
  X(PfnFrontFace, FrontFace)                                   \
  X(PfnCullFace, CullFace)                                     \
  X(PfnReadPixels, ReadPixels)                                 \
  X(PfnPixelStorei, PixelStorei)                               \
  X(PfnReadBuffer, ReadBuffer)                                 \
  X(PfnGetString, GetString)                                   \
  X(PfnGetError, GetError)                                     \
  X(PfnDrawElements, DrawElements)                             \
  X(PfnGenTextures, GenTextures)                               \
  X(PfnBindTexture, BindTexture)                               \
  X(PfnTexImage2D, TexImage2D)                                 \
  X(PfnTexParameteri, TexParameteri)                           \
  X(PfnDeleteTextures, DeleteTextures)                         \
  X(PfnFinish, Finish)                                         \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                     \
  X(PFNGLGENERATEMIPMAPPROC, GenerateMipmap)                   \
  X(PFNGLDRAWBUFFERSPROC, DrawBuffers)                         \
  X(PFNGLCLEARBUFFERFVPROC, ClearBufferfv)                     \
  X(PFNGLCLEARBUFFERUIVPROC, ClearBufferuiv)                   \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                 \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                 \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)           \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer) \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)   \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)               \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)               \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)         \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)         \
  X(PFNGLCREATESHADERPROC, CreateShader)                       \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                       \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                     \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                         \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)               \
  X(PFNGLDELETESHADERPROC, DeleteShader)                       \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                     \
  X(PFNGLATTACHSHADERPROC, AttachShader)                       \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                         \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                       \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)             \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                     \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                           \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)           \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)               \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)               \
  X(PFNGLUNIFORM4FVPROC, Uniform4fv)                           \
  X(PFNGLUNIFORM3FVPROC, Uniform3fv)                           \
  X(PFNGLUNIFORM1UIPROC, Uniform1ui)                           \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                             \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                             \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                 \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                 \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)           \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                           \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                           \
  X(PFNGLBUFFERDATAPROC, BufferData)                           \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                     \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)         \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray) \
  X(PFNGLVERTEXATTRIB3FPROC, VertexAttrib3f)                   \
  X(PFNGLVERTEXATTRIB2FPROC, VertexAttrib2f)

struct Gl {
#define GRASPBENCH_GL_MEMBER(type, name) type name = nullptr;
  GRASPBENCH_GL_FUNCTIONS(GRASPBENCH_GL_MEMBER)
#undef GRASPBENCH_GL_MEMBER

  void load() {
#define GRASPBENCH_GL_LOAD(type, name)                             \
  name = reinterpret_cast<type>(OSMesaGetProcAddress("gl" #name)); \
  if (name == nullptr) throw std::runtime_error("renderer: OSMesaGetProcAddress(\"gl" #name "\") failed");
    GRASPBENCH_GL_FUNCTIONS(GRASPBENCH_GL_LOAD)
#undef GRASPBENCH_GL_LOAD
  }
};

// Lambert shading is evaluated per vertex (Gouraud) so that the fragment stage only writes colour and id:
// on llvmpipe the fragment shader runs for every covered pixel and dominates the frame time.
// TEXTURED is defined for meshes with a texture.
constexpr const char* kVertexShader = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_clip_from_mesh;
uniform mat4 u_camera_from_mesh;
uniform mat3 u_normal_matrix;
uniform vec4 u_color;
uniform vec3 u_light;
uniform float u_ambient;
uniform float u_diffuse;
#ifdef TEXTURED
out float v_shade;
out vec2 v_uv;
#else
out vec3 v_color;
#endif
void main() {
  vec3 p = (u_camera_from_mesh * vec4(a_position, 1.0)).xyz;
  vec3 n = u_normal_matrix * a_normal;
  float len = length(n);
  n = len > 1e-20 ? n / len : -normalize(p);
  if (dot(n, p) > 0.0) n = -n;  // two-sided: light the side that faces the camera
  float shade = u_ambient + u_diffuse * max(dot(n, u_light), 0.0);
#ifdef TEXTURED
  v_shade = shade;
  v_uv = a_uv;
#else
  v_color = clamp(u_color.rgb * shade, 0.0, 1.0);
#endif
  gl_Position = u_clip_from_mesh * vec4(a_position, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(
#ifdef TEXTURED
in float v_shade;
in vec2 v_uv;
uniform sampler2D u_texture;
#else
in vec3 v_color;
#endif
uniform uint u_instance;
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_instance;
void main() {
#ifdef TEXTURED
  // Texture rows are uploaded top row first, so OBJ-style v (0 at the bottom) is flipped here.
  o_color = vec4(clamp(texture(u_texture, vec2(v_uv.x, 1.0 - v_uv.y)).rgb * v_shade, 0.0, 1.0), 1.0);
#else
  o_color = vec4(v_color, 1.0);
#endif
  o_instance = u_instance;
}
)";

struct Program {
  GLuint id = 0;
  GLint clip_from_mesh = -1, camera_from_mesh = -1, normal_matrix = -1, color = -1, light = -1, ambient = -1,
        diffuse = -1, instance = -1, texture = -1;
};

struct GpuMesh {
  GLuint vao = 0;
  GLuint buffers[4] = {0, 0, 0, 0};  // positions, normals, texcoords, indices
  GLuint texture = 0;
  GLsizei index_count = 0;
  bool textured = false;
  /// 0: draw two-sided; +1: closed with outward counter-clockwise winding; -1: closed with inward winding.
  int closed_orientation = 0;
  Eigen::Vector4f color;
  Eigen::Vector3d bound_centre = Eigen::Vector3d::Zero();  // bounding sphere in the mesh frame, m
  double bound_radius = 0.0;
};

// +1 / -1 when the triangles form a closed, consistently oriented surface with positive / negative signed volume
// (counter-clockwise seen from outside / from inside), 0 otherwise. Vertices closer than about a millionth of the
// mesh size are welded first (on a grid), since meshes split vertices along normal and texture seams; a weld
// missed at a grid-cell border only makes the answer a safe 0.
int closedOrientation(const std::vector<Eigen::Vector3f>& positions, const std::vector<uint32_t>& indices) {
  if (indices.empty() || positions.empty()) return 0;
  Eigen::Vector3f lo = positions[0], hi = positions[0];
  for (const Eigen::Vector3f& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double step = 1e-6 * std::max(static_cast<double>((hi - lo).maxCoeff()), 1e-12);
  std::map<std::array<long long, 3>, uint32_t> ids;
  std::vector<uint32_t> weld(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    const std::array<long long, 3> key{std::llround(positions[i].x() / step), std::llround(positions[i].y() / step),
                                       std::llround(positions[i].z() / step)};
    weld[i] = ids.emplace(key, static_cast<uint32_t>(ids.size())).first->second;
  }
  std::map<std::pair<uint32_t, uint32_t>, int> directed;  // directed edge -> use count
  double volume6 = 0.0;
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const uint32_t v[3] = {weld[indices[t]], weld[indices[t + 1]], weld[indices[t + 2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;  // degenerate: contributes nothing
    for (int k = 0; k < 3; ++k)
      if (++directed[{v[k], v[(k + 1) % 3]}] > 1) return 0;  // edge used twice in one direction
    const Eigen::Vector3d a = positions[indices[t]].cast<double>(), b = positions[indices[t + 1]].cast<double>(),
                          c = positions[indices[t + 2]].cast<double>();
    volume6 += a.dot(b.cross(c));
  }
  for (const auto& [edge, count] : directed)
    if (!directed.count({edge.second, edge.first})) return 0;  // a border edge: the surface is open
  if (directed.empty() || volume6 == 0.0) return 0;
  return volume6 > 0.0 ? 1 : -1;
}

// True when a sphere (camera frame) lies wholly outside the view frustum of `camera`.
bool outsideFrustum(const PinholeCamera& camera, const Eigen::Vector3d& c, double r) {
  if (c.z() + r < camera.near_m || c.z() - r > camera.far_m) return true;
  // Side planes through the optical centre and the outer edges of the border pixels: x = a·z etc.
  const double left = (-0.5 - camera.cx) / camera.fx, right = (camera.width - 0.5 - camera.cx) / camera.fx;
  const double top = (-0.5 - camera.cy) / camera.fy, bottom = (camera.height - 0.5 - camera.cy) / camera.fy;
  auto beyond = [r](double signed_offset, double slope) { return signed_offset < -r * std::sqrt(1.0 + slope * slope); };
  return beyond(c.x() - left * c.z(), left) || beyond(right * c.z() - c.x(), right) ||
         beyond(c.y() - top * c.z(), top) || beyond(bottom * c.z() - c.y(), bottom);
}

// Throws std::invalid_argument naming the first malformed part of `mesh`, the `mesh_index`-th one added.
void validateMesh(const RenderMesh& mesh, size_t mesh_index) {
  const size_t n = mesh.positions.size();
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument("renderer: addMesh (mesh " + std::to_string(mesh_index) + "): " + what);
  };
  if (mesh.indices.size() % 3 != 0)
    bad("indices: expected a multiple of 3, got " + std::to_string(mesh.indices.size()));
  for (size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= n)
      bad("indices[" + std::to_string(i) + "]: expected < " + std::to_string(n) + " (vertex count), got " +
          std::to_string(mesh.indices[i]));
  for (size_t i = 0; i < n; ++i)
    if (!mesh.positions[i].allFinite()) bad("positions[" + std::to_string(i) + "]: not finite");
  if (!mesh.normals.empty() && mesh.normals.size() != n)
    bad("normals: expected 0 or " + std::to_string(n) + " entries, got " + std::to_string(mesh.normals.size()));
  if (!mesh.texcoords.empty() && mesh.texcoords.size() != n)
    bad("texcoords: expected 0 or " + std::to_string(n) + " entries, got " + std::to_string(mesh.texcoords.size()));
  if (!mesh.texture.empty() && mesh.texture.type() != CV_8UC3)
    bad("texture: expected CV_8UC3 (RGB), got OpenCV type " + std::to_string(mesh.texture.type()));
  if (!mesh.texture.empty() && mesh.texcoords.empty()) bad("texture given without texcoords");
  if (!mesh.color.allFinite()) bad("color: not finite");

  for (size_t i = 0; i < mesh.normals.size(); ++i)
    if (!mesh.normals[i].allFinite()) bad("normals[" + std::to_string(i) + "]: not finite");
}

// `mesh` (given without normals) with every triangle on its own three vertices carrying its face normal, for flat
// shading; texcoords are carried along when there are any. Only positions, normals, texcoords and indices are set.
RenderMesh flatShaded(const RenderMesh& mesh) {
  RenderMesh flat;
  const bool uv = !mesh.texcoords.empty();
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Eigen::Vector3f& a = mesh.positions[mesh.indices[t]];
    const Eigen::Vector3f& b = mesh.positions[mesh.indices[t + 1]];
    const Eigen::Vector3f& c = mesh.positions[mesh.indices[t + 2]];
    Eigen::Vector3f normal = (b - a).cross(c - a);
    normal = normal.norm() > 0.f ? normal.normalized() : Eigen::Vector3f::UnitZ();  // degenerate: any
    for (size_t k = 0; k < 3; ++k) {
      flat.indices.push_back(static_cast<uint32_t>(flat.positions.size()));
      flat.positions.push_back(mesh.positions[mesh.indices[t + k]]);
      flat.normals.push_back(normal);
      if (uv) flat.texcoords.push_back(mesh.texcoords[mesh.indices[t + k]]);
    }
  }
  return flat;
}

// Sets g.bound_centre (the centre of the bounding box) and g.bound_radius (with a margin for float rounding) to
// a sphere that holds every one of `positions` (mesh frame, m); leaves them alone for no positions.
void setBoundingSphere(const std::vector<Eigen::Vector3f>& positions, GpuMesh& g) {
  if (positions.empty()) return;
  Eigen::Vector3f lo = positions[0], hi = positions[0];
  for (const Eigen::Vector3f& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  g.bound_centre = (0.5f * (lo + hi)).cast<double>();
  for (const Eigen::Vector3f& p : positions)
    g.bound_radius = std::max(g.bound_radius, (p.cast<double>() - g.bound_centre).norm());
  g.bound_radius = g.bound_radius * (1.0 + 1e-6) + 1e-9;  // margin for float rounding
}

// Throws std::invalid_argument unless `camera` is valid, matches the renderer's `width` x `height` and every item
// names one of the `mesh_count` meshes with a finite pose and a finite scale that is non-zero on every axis.
void validateRenderInput(const PinholeCamera& camera, const std::vector<DrawItem>& items, int width, int height,
                         size_t mesh_count) {
  camera.validate();
  if (camera.width != width || camera.height != height) {
    std::ostringstream s;
    s << "renderer: camera size " << camera.width << " x " << camera.height << " differs from the renderer's " << width
      << " x " << height;
    throw std::invalid_argument(s.str());
  }
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i].mesh < 0 || items[i].mesh >= static_cast<int>(mesh_count)) {
      throw std::invalid_argument("renderer: items[" + std::to_string(i) + "].mesh: expected an id in [0, " +
                                  std::to_string(mesh_count) + "), got " + std::to_string(items[i].mesh));
    }
    if (!items[i].world_from_mesh.matrix().allFinite() || !items[i].scale.allFinite())
      throw std::invalid_argument("renderer: items[" + std::to_string(i) + "]: pose or scale not finite");
    if (items[i].scale.cwiseAbs().minCoeff() == 0.0)
      throw std::invalid_argument("renderer: items[" + std::to_string(i) + "].scale: expected non-zero on every axis");
  }
}

// Turns the window depth read back into `depth` (CV_32FC1, d in [0, 1]) into metres along the optical axis of
// `camera`; cleared pixels (d = 1) become 0. Same formula as PinholeCamera::depthFromWindow, inlined for speed.
void depthFromWindowInPlace(const PinholeCamera& camera, cv::Mat& depth) {
  const double n = camera.near_m, f = camera.far_m, nf = n * f, span = f - n;
  float* d = depth.ptr<float>();
  const size_t count = depth.total();
  for (size_t i = 0; i < count; ++i) d[i] = d[i] < 1.f ? static_cast<float>(nf / (f - d[i] * span)) : 0.f;
}

}  // namespace

struct Renderer::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> default_buffer;  // OSMesa needs a bound buffer; drawing goes to the FBO
  Gl gl;
  GLuint framebuffer = 0;
  GLuint renderbuffers[3] = {0, 0, 0};  // colour, instance id, depth
  Program plain, textured;
  std::vector<GpuMesh> meshes;
  int width = 0, height = 0;
  int last_drawn = 0;

  void makeCurrent() {
    if (!OSMesaMakeCurrent(context, default_buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
  }

  void checkGl(const char* what) {
    const GLenum e = gl.GetError();
    if (e != GL_NO_ERROR) {
      std::ostringstream s;
      s << "renderer: OpenGL error 0x" << std::hex << e << " after " << what;
      throw std::runtime_error(s.str());
    }
  }

  GLuint compile(GLenum type, const char* source) {
    const GLuint shader = gl.CreateShader(type);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint ok = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
      gl.DeleteShader(shader);
      throw std::runtime_error(std::string("renderer: shader compilation failed: ") + log);
    }
    return shader;
  }

  Program buildProgram(bool with_texture) {
    const std::string header = std::string("#version 330 core\n") + (with_texture ? "#define TEXTURED 1\n" : "");
    const GLuint vs = compile(GL_VERTEX_SHADER, (header + kVertexShader).c_str());
    const GLuint fs = compile(GL_FRAGMENT_SHADER, (header + kFragmentShader).c_str());
    Program p;
    p.id = gl.CreateProgram();
    gl.AttachShader(p.id, vs);
    gl.AttachShader(p.id, fs);
    gl.LinkProgram(p.id);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0;
    gl.GetProgramiv(p.id, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.GetProgramInfoLog(p.id, sizeof log, nullptr, log);
      gl.DeleteProgram(p.id);
      throw std::runtime_error(std::string("renderer: shader link failed: ") + log);
    }
    auto loc = [&](const char* name) { return gl.GetUniformLocation(p.id, name); };
    p.clip_from_mesh = loc("u_clip_from_mesh");
    p.camera_from_mesh = loc("u_camera_from_mesh");
    p.normal_matrix = loc("u_normal_matrix");
    p.color = loc("u_color");
    p.light = loc("u_light");
    p.ambient = loc("u_ambient");
    p.diffuse = loc("u_diffuse");
    p.instance = loc("u_instance");
    p.texture = loc("u_texture");
    return p;
  }

  void buildFramebuffer() {
    gl.GenFramebuffers(1, &framebuffer);
    gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    gl.GenRenderbuffers(3, renderbuffers);
    const GLenum formats[3] = {GL_RGBA8, GL_R16UI, GL_DEPTH_COMPONENT32F};
    const GLenum attachments[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_DEPTH_ATTACHMENT};
    for (int i = 0; i < 3; ++i) {
      gl.BindRenderbuffer(GL_RENDERBUFFER, renderbuffers[i]);
      gl.RenderbufferStorage(GL_RENDERBUFFER, formats[i], width, height);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, attachments[i], GL_RENDERBUFFER, renderbuffers[i]);
    }
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      std::ostringstream s;
      s << "renderer: framebuffer incomplete (status 0x" << std::hex << status << ")";
      throw std::runtime_error(s.str());
    }
    const GLenum draw[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    gl.DrawBuffers(2, draw);
    checkGl("framebuffer setup");
  }

  // Uploads `data`'s positions, normals, texcoords (when there are any) and indices into a new vertex array and
  // its buffers, whose names go to g.vao and g.buffers.
  void uploadGeometry(const RenderMesh& data, GpuMesh& g) {
    const size_t vertices = data.positions.size();
    gl.GenVertexArrays(1, &g.vao);
    gl.BindVertexArray(g.vao);
    gl.GenBuffers(4, g.buffers);
    // Eigen::Vector3f / Vector2f are plain packed floats, so the std::vectors upload as they are.
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float) && sizeof(Eigen::Vector2f) == 2 * sizeof(float));
    gl.BindBuffer(GL_ARRAY_BUFFER, g.buffers[0]);
    gl.BufferData(GL_ARRAY_BUFFER, vertices * sizeof(Eigen::Vector3f), data.positions.data(), GL_STATIC_DRAW);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    gl.EnableVertexAttribArray(0);
    gl.BindBuffer(GL_ARRAY_BUFFER, g.buffers[1]);
    gl.BufferData(GL_ARRAY_BUFFER, vertices * sizeof(Eigen::Vector3f), data.normals.data(), GL_STATIC_DRAW);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    gl.EnableVertexAttribArray(1);
    if (!data.texcoords.empty()) {
      gl.BindBuffer(GL_ARRAY_BUFFER, g.buffers[2]);
      gl.BufferData(GL_ARRAY_BUFFER, vertices * sizeof(Eigen::Vector2f), data.texcoords.data(), GL_STATIC_DRAW);
      gl.VertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
      gl.EnableVertexAttribArray(2);
    }
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.buffers[3]);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, data.indices.size() * sizeof(uint32_t), data.indices.data(), GL_STATIC_DRAW);
    gl.BindVertexArray(0);
  }

  // Uploads `texture` (CV_8UC3, RGB, top row first) into a new mipmapped, repeating texture named in g.texture.
  void uploadTexture(const cv::Mat& texture, GpuMesh& g) {
    const cv::Mat tex = texture.isContinuous() ? texture : texture.clone();
    gl.GenTextures(1, &g.texture);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, g.texture);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, tex.cols, tex.rows, 0, GL_RGB, GL_UNSIGNED_BYTE, tex.data);
    gl.GenerateMipmap(GL_TEXTURE_2D);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    gl.BindTexture(GL_TEXTURE_2D, 0);
  }

  // Binds the framebuffer and clears colour to `background` (RGB), instance ids to 0 and depth to the far plane.
  void clearTargets(const Eigen::Vector3f& background) {
    gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    gl.Viewport(0, 0, width, height);
    const float background_rgba[4] = {background.x(), background.y(), background.z(), 1.f};
    const GLuint zero_id[4] = {0, 0, 0, 0};
    const float far_depth = 1.f;
    gl.ClearBufferfv(GL_COLOR, 0, background_rgba);
    gl.ClearBufferuiv(GL_COLOR, 1, zero_id);
    gl.ClearBufferfv(GL_DEPTH, 0, &far_depth);
  }

  // GL state that draw() keeps from one item to the next, so that unchanged state is not set again.
  struct DrawState {
    const Program* program = nullptr;
    int cull = 0;  // 0: culling off, +1: cull back faces, -1: cull front faces
  };

  // Sets both programs' lighting uniforms from `options` and starts a frame's draw state: the textured program in
  // use, texture unit 0 active, culling off.
  DrawState beginDrawing(const RendererOptions& options) {
    const Eigen::Vector3f light = options.light_direction_camera.normalized();
    for (const Program* p : {&plain, &textured}) {
      gl.UseProgram(p->id);
      gl.Uniform3fv(p->light, 1, light.data());
      gl.Uniform1f(p->ambient, options.ambient);
      gl.Uniform1f(p->diffuse, options.diffuse);
    }
    gl.Uniform1i(textured.texture, 0);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.Disable(GL_CULL_FACE);
    return DrawState{&textured, 0};
  }

  // Draws mesh `g` at `camera_from_mesh` (scale included) with instance id `instance_id`, switching program and
  // face culling in `state` only where they change.
  void draw(const GpuMesh& g, const Eigen::Matrix4d& clip_from_camera, const Eigen::Matrix4d& camera_from_mesh,
            uint16_t instance_id, bool cull_back_faces, DrawState& state) {
    const Eigen::Matrix4f mv = camera_from_mesh.cast<float>();
    const Eigen::Matrix4f mvp = (clip_from_camera * camera_from_mesh).cast<float>();
    const Eigen::Matrix3f normal_matrix = camera_from_mesh.topLeftCorner<3, 3>().inverse().transpose().cast<float>();
    const Program* wanted = g.textured ? &textured : &plain;
    if (wanted != state.program) {
      gl.UseProgram(wanted->id);
      state.program = wanted;
    }
    const Program& p = *state.program;
    gl.UniformMatrix4fv(p.clip_from_mesh, 1, GL_FALSE, mvp.data());  // Eigen is column-major, as GL
    gl.UniformMatrix4fv(p.camera_from_mesh, 1, GL_FALSE, mv.data());
    gl.UniformMatrix3fv(p.normal_matrix, 1, GL_FALSE, normal_matrix.data());
    gl.Uniform4fv(p.color, 1, g.color.data());
    gl.Uniform1ui(p.instance, instance_id);
    if (g.textured) gl.BindTexture(GL_TEXTURE_2D, g.texture);
    // A mirroring transform (negative scale) swaps which side of each triangle faces outwards.
    const int mirror = camera_from_mesh.topLeftCorner<3, 3>().determinant() < 0 ? -1 : 1;
    const int orientation = cull_back_faces ? g.closed_orientation * mirror : 0;
    if (orientation != state.cull) {
      if (orientation == 0) {
        gl.Disable(GL_CULL_FACE);
      } else {
        if (state.cull == 0) gl.Enable(GL_CULL_FACE);
        gl.CullFace(orientation > 0 ? GL_BACK : GL_FRONT);
      }
      state.cull = orientation;
    }
    gl.BindVertexArray(g.vao);
    gl.DrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
  }

  // Reads colour, instance ids and window depth back into `frame`'s images, (re)allocated to width x height.
  void readBack(Frame& frame) {
    // create() keeps buffers of the right size and type; glReadPixels needs them continuous (no ROI views).
    for (cv::Mat* image : {&frame.rgb, &frame.mask, &frame.depth})
      if (!image->isContinuous()) image->release();
    frame.rgb.create(height, width, CV_8UC3);
    frame.mask.create(height, width, CV_16UC1);
    frame.depth.create(height, width, CV_32FC1);
    // Window row r is image row r (see PinholeCamera::glProjection), so the read-back needs no flip.
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.ReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, frame.rgb.data);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
    gl.ReadPixels(0, 0, width, height, GL_RED_INTEGER, GL_UNSIGNED_SHORT, frame.mask.data);
    gl.ReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, frame.depth.data);
  }
};

Renderer::Renderer(const RendererOptions& options) : options_(options), impl_(std::make_unique<Impl>()) {
  if (options.width <= 0 || options.height <= 0) {
    std::ostringstream s;
    s << "renderer: width and height: expected > 0, got " << options.width << " x " << options.height;
    throw std::invalid_argument(s.str());
  }
  if (!options.light_direction_camera.allFinite() || options.light_direction_camera.norm() < 1e-9f)
    throw std::invalid_argument("renderer: light_direction_camera: expected a finite non-zero vector");
  Impl& m = *impl_;
  m.width = options.width;
  m.height = options.height;
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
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
  m.context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (m.context == nullptr)
    throw std::runtime_error("renderer: OSMesaCreateContextAttribs failed to create an OpenGL 3.3 core context");
  m.default_buffer.assign(static_cast<size_t>(m.width) * m.height * 4, 0);
  try {
    m.makeCurrent();
    m.gl.load();
    m.gl.GetError();  // clear any error left by context creation
    m.buildFramebuffer();
    m.plain = m.buildProgram(false);
    m.textured = m.buildProgram(true);
    m.gl.Enable(GL_DEPTH_TEST);
    m.gl.DepthFunc(GL_LESS);
    // glProjection() keeps image rows top-down in window space, which mirrors the winding: fronts are clockwise.
    m.gl.FrontFace(GL_CW);
    m.gl.CullFace(GL_BACK);
    m.gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    m.gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    m.gl.Viewport(0, 0, m.width, m.height);
    m.checkGl("context setup");
  } catch (...) {
    OSMesaDestroyContext(m.context);
    throw;
  }
}

Renderer::~Renderer() {
  Impl& m = *impl_;
  if (m.context == nullptr) return;
  if (OSMesaMakeCurrent(m.context, m.default_buffer.data(), GL_UNSIGNED_BYTE, m.width, m.height)) {
    for (GpuMesh& g : m.meshes) {
      m.gl.DeleteVertexArrays(1, &g.vao);
      m.gl.DeleteBuffers(4, g.buffers);
      if (g.texture) m.gl.DeleteTextures(1, &g.texture);
    }
    m.gl.DeleteProgram(m.plain.id);
    m.gl.DeleteProgram(m.textured.id);
    m.gl.DeleteRenderbuffers(3, m.renderbuffers);
    m.gl.DeleteFramebuffers(1, &m.framebuffer);
  }
  OSMesaDestroyContext(m.context);
}

int Renderer::meshCount() const { return static_cast<int>(impl_->meshes.size()); }

bool Renderer::meshIsClosed(MeshId id) const {
  if (id < 0 || id >= meshCount())
    throw std::invalid_argument("renderer: meshIsClosed: unknown mesh id " + std::to_string(id));
  return impl_->meshes[id].closed_orientation != 0;
}

int Renderer::lastDrawnItemCount() const { return impl_->last_drawn; }

std::string Renderer::glInfo() const {
  impl_->makeCurrent();
  auto str = [&](GLenum name) {
    const GLubyte* s = impl_->gl.GetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_RENDERER) + " / " + str(GL_VERSION);
}

MeshId Renderer::addMesh(const RenderMesh& mesh) {
  validateMesh(mesh, impl_->meshes.size());
  // Without normals every triangle gets its own three vertices carrying its face normal (flat shading).
  const RenderMesh flat = mesh.normals.empty() ? flatShaded(mesh) : RenderMesh{};
  const RenderMesh& data = mesh.normals.empty() ? flat : mesh;

  Impl& m = *impl_;
  m.makeCurrent();
  GpuMesh g;
  g.textured = !mesh.texture.empty();
  g.color = mesh.color;
  g.index_count = static_cast<GLsizei>(data.indices.size());
  g.closed_orientation = closedOrientation(data.positions, data.indices);
  setBoundingSphere(data.positions, g);
  m.uploadGeometry(data, g);
  if (g.textured) m.uploadTexture(mesh.texture, g);
  m.checkGl("mesh upload");
  m.meshes.push_back(g);
  return static_cast<MeshId>(m.meshes.size() - 1);
}

Frame Renderer::render(const PinholeCamera& camera, const std::vector<DrawItem>& items) {
  Frame frame;
  render(camera, items, frame);
  return frame;
}

void Renderer::render(const PinholeCamera& camera, const std::vector<DrawItem>& items, Frame& frame) {
  Impl& m = *impl_;
  validateRenderInput(camera, items, m.width, m.height, m.meshes.size());

  m.makeCurrent();
  m.clearTargets(options_.background);
  Impl::DrawState state = m.beginDrawing(options_);

  const Eigen::Matrix4d clip_from_camera = camera.glProjection().cast<double>();
  const Eigen::Isometry3d camera_from_world = camera.world_from_camera.inverse(Eigen::Isometry);
  m.last_drawn = 0;
  for (const DrawItem& item : items) {
    const GpuMesh& g = m.meshes[item.mesh];
    if (g.index_count == 0) continue;
    if (options_.frustum_culling) {
      const Eigen::Vector3d centre =
          camera_from_world * (item.world_from_mesh * item.scale.cwiseProduct(g.bound_centre));
      if (outsideFrustum(camera, centre, g.bound_radius * item.scale.cwiseAbs().maxCoeff())) continue;
    }
    // Composed in double, handed to GL in float.
    const Eigen::Matrix4d camera_from_mesh =
        (camera_from_world * item.world_from_mesh).matrix() * Eigen::Affine3d(item.scale.asDiagonal()).matrix();
    m.draw(g, clip_from_camera, camera_from_mesh, item.instance_id, options_.cull_back_faces, state);
    ++m.last_drawn;
  }
  m.gl.BindVertexArray(0);

  frame.camera = camera;
  m.readBack(frame);
  m.checkGl("render");
  depthFromWindowInPlace(camera, frame.depth);
}

}  // namespace graspbench::sim
