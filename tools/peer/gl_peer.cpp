#include "tools/peer/gl_peer.h"

#include <cstdlib>
#include <cstring>
#include <vector>

#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <glm/gtc/type_ptr.hpp>

namespace sl::peer {

namespace {

// ---- Shaders: the same arithmetic as shadowlab_side.cpp, in GLSL -------------------

// Depth-only: the light pass (nudge 0) and the stencil workload's prepass.
constexpr const char* kDepthVertex = R"(#version 450 core
layout(location = 0) in vec3 pWorld;
uniform mat4 clipFromWorld;
uniform float nudgeNdc;
void main() {
  gl_Position = clipFromWorld * vec4(pWorld, 1.0);
  gl_Position.z -= nudgeNdc * gl_Position.w;
}
)";
constexpr const char* kEmptyFragment = R"(#version 450 core
void main() {}
)";

// The camera pass: Lambert * one LINEAR depth comparison (sampler2DShadow).
constexpr const char* kCameraVertex = R"(#version 450 core
layout(location = 0) in vec3 pWorld;
layout(location = 1) in vec3 normal;
uniform mat4 clipFromWorld;
uniform mat4 lightClipFromWorld;
out vec3 vWorld;
out vec3 vNormal;
out vec4 vLightClip;
void main() {
  gl_Position = clipFromWorld * vec4(pWorld, 1.0);
  vLightClip = lightClipFromWorld * vec4(pWorld, 1.0);
  vWorld = pWorld;
  vNormal = normal;
}
)";
constexpr const char* kCameraFragment = R"(#version 450 core
uniform sampler2DShadow shadowMap;
uniform vec4 lightVector;
uniform float receiverBias;
in vec3 vWorld;
in vec3 vNormal;
in vec4 vLightClip;
layout(location = 0) out vec4 shade;
void main() {
  vec3 ndc = vLightClip.xyz / vLightClip.w;
  float lit = texture(shadowMap, vec3(ndc.xy * 0.5 + 0.5, ndc.z * 0.5 + 0.5 - receiverBias));
  vec3 toLight = lightVector.w == 0.0 ? lightVector.xyz : normalize(lightVector.xyz - vWorld);
  float lambert = max(0.0, dot(normalize(vNormal), toLight));
  shade = vec4(lambert * lit, lambert, lit, 1.0);
}
)";

// The volumes: homogeneous vertices (w = 0 at infinity), user clip plane 0.
constexpr const char* kVolumeVertex = R"(#version 450 core
layout(location = 0) in vec4 pWorld;
uniform mat4 clipFromWorld;
uniform float eyePlaneW;
out gl_PerVertex {
  vec4 gl_Position;
  float gl_ClipDistance[1];
};
void main() {
  gl_Position = clipFromWorld * pWorld;
  gl_ClipDistance[0] = gl_Position.w - eyePlaneW;
}
)";

GLuint compileShader(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw PeerError(std::string("GLSL compile failed: ") + std::strtok(log, "\n"));
  }
  return shader;
}

GLuint linkProgram(const char* vertex, const char* fragment) {
  const GLuint program = glCreateProgram();
  const GLuint vs = compileShader(GL_VERTEX_SHADER, vertex), fs = compileShader(GL_FRAGMENT_SHADER, fragment);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) throw PeerError("GLSL link failed");
  return program;
}

GLuint uploadBuffer(GLenum target, const void* data, size_t bytes) {
  GLuint buffer = 0;
  glGenBuffers(1, &buffer);
  glBindBuffer(target, buffer);
  glBufferData(target, GLsizeiptr(bytes), data, GL_STATIC_DRAW);
  return buffer;
}

// glReadPixels rows run from the bottom; shadowlab's from the top.
template <typename T>
std::vector<T> readRows(int width, int height, GLenum format, GLenum type, int channels = 1) {
  std::vector<T> bottomUp(size_t(width) * size_t(height) * size_t(channels));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, format, type, bottomUp.data());
  std::vector<T> topDown(bottomUp.size());
  const size_t row = size_t(width) * size_t(channels);
  for (int y = 0; y < height; ++y)
    std::copy_n(bottomUp.begin() + std::ptrdiff_t(size_t(height - 1 - y) * row), row,
                topDown.begin() + std::ptrdiff_t(size_t(y) * row));
  return topDown;
}

}  // namespace

// ---- Context and uploads -----------------------------------------------------------

struct MeshBuffers {
  GLuint vao = 0;
  GLsizei indexCount = 0;
  // The depth pass's vertices: the mesh's position stream, as shadowlab's
  // depth pass draws it (MeshInstance::positionStream).
  GLuint positionsVao = 0;
  GLsizei positionsIndexCount = 0;
  bool cull = true;  // single-sided material: back faces culled (glTF 2.0 §3.9.5)
};

struct GlPeer::Impl {
  const Inputs& in;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::vector<MeshBuffers> meshes;
  GLuint volumeVao = 0, sidesIbo = 0, capsIbo = 0;
  GLuint depthProgram = 0, cameraProgram = 0, volumeProgram = 0;
  GLuint mapTexture = 0, mapFbo = 0, cameraFbo = 0, stencilFbo = 0;

  explicit Impl(const Inputs& inputs) : in(inputs) {}
  void makeContext(int threads);
  void upload();
  void makeTargets();
  void drawMeshes(bool positionsOnly);
};

void GlPeer::Impl::makeContext(int threads) {
  // llvmpipe reads LP_NUM_THREADS when its screen is made, in eglInitialize.
  setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!clientExtensions || !std::strstr(clientExtensions, "EGL_MESA_platform_surfaceless"))
    throw PeerError("EGL has no surfaceless platform (EGL_MESA_platform_surfaceless): is libegl-mesa0 installed?");
  auto getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!getPlatformDisplay) throw PeerError("EGL has no eglGetPlatformDisplayEXT");
  display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor))
    throw PeerError("eglInitialize failed on the surfaceless platform");
  if (!eglBindAPI(EGL_OPENGL_API)) throw PeerError("eglBindAPI(EGL_OPENGL_API) failed");
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (context == EGL_NO_CONTEXT) throw PeerError("no OpenGL 4.5 core context on the surfaceless platform");
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
    throw PeerError("eglMakeCurrent without a surface failed");
}

void GlPeer::Impl::upload() {
  for (const DrawItem& item : in.items) {
    const MeshInstance& mesh = *item.mesh;
    MeshBuffers buffers;
    glGenVertexArrays(1, &buffers.vao);
    glBindVertexArray(buffers.vao);
    uploadBuffer(GL_ARRAY_BUFFER, mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    uploadBuffer(GL_ARRAY_BUFFER, mesh.normals.data(), mesh.normals.size() * sizeof(glm::vec3));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(1);
    uploadBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
    buffers.indexCount = GLsizei(mesh.indices.size());
    const MeshInstance::PositionStream stream = mesh.positionStream();
    glGenVertexArrays(1, &buffers.positionsVao);
    glBindVertexArray(buffers.positionsVao);
    uploadBuffer(GL_ARRAY_BUFFER, stream.positions.data(), stream.positions.size() * sizeof(glm::vec3));
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    uploadBuffer(GL_ELEMENT_ARRAY_BUFFER, stream.indices.data(), stream.indices.size() * sizeof(uint32_t));
    buffers.positionsIndexCount = GLsizei(stream.indices.size());
    buffers.cull = !item.material->doubleSided;
    meshes.push_back(buffers);
  }
  const volumes::VolumeGeometry& volumes = in.volumes;
  glGenVertexArrays(1, &volumeVao);
  glBindVertexArray(volumeVao);
  uploadBuffer(GL_ARRAY_BUFFER, volumes.vertices.data(), volumes.vertices.size() * sizeof(glm::vec4));
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(0);
  sidesIbo = uploadBuffer(GL_ELEMENT_ARRAY_BUFFER, volumes.sides.data(), volumes.sides.size() * sizeof(uint32_t));
  capsIbo = uploadBuffer(GL_ELEMENT_ARRAY_BUFFER, volumes.caps.data(), volumes.caps.size() * sizeof(uint32_t));
  glBindVertexArray(0);

  depthProgram = linkProgram(kDepthVertex, kEmptyFragment);
  cameraProgram = linkProgram(kCameraVertex, kCameraFragment);
  volumeProgram = linkProgram(kVolumeVertex, kEmptyFragment);
}

void GlPeer::Impl::makeTargets() {
  // The light's map: a depth texture sampled with hardware PCF (GL 4.5
  // §8.23: LINEAR with COMPARE_REF_TO_TEXTURE, LEQUAL, CLAMP_TO_EDGE).
  glGenTextures(1, &mapTexture);
  glBindTexture(GL_TEXTURE_2D, mapTexture);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT32F, kMapSize, kMapSize);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &mapFbo);
  glBindFramebuffer(GL_FRAMEBUFFER, mapFbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, mapTexture, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);

  // The camera targets: RGBA32F + DEPTH32F, and DEPTH32F_STENCIL8 for the volumes.
  const int width = in.request.width, height = in.request.height;
  auto renderbuffer = [&](GLenum format, GLenum attachment) {
    GLuint buffer = 0;
    glGenRenderbuffers(1, &buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, buffer);
  };
  glGenFramebuffers(1, &cameraFbo);
  glBindFramebuffer(GL_FRAMEBUFFER, cameraFbo);
  renderbuffer(GL_RGBA32F, GL_COLOR_ATTACHMENT0);
  renderbuffer(GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
  glGenFramebuffers(1, &stencilFbo);
  glBindFramebuffer(GL_FRAMEBUFFER, stencilFbo);
  renderbuffer(GL_DEPTH32F_STENCIL8, GL_DEPTH_STENCIL_ATTACHMENT);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  for (GLuint fbo : {mapFbo, cameraFbo, stencilFbo}) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw PeerError("incomplete framebuffer");
  }
  glFrontFace(GL_CCW);
  glCullFace(GL_BACK);
  glDepthFunc(GL_LESS);
  glEnable(GL_DEPTH_TEST);
}

// Every mesh, culled as its material says (the bound program's attributes).
void GlPeer::Impl::drawMeshes(bool positionsOnly) {
  for (const MeshBuffers& mesh : meshes) {
    if (mesh.cull) glEnable(GL_CULL_FACE);
    else glDisable(GL_CULL_FACE);
    glBindVertexArray(positionsOnly ? mesh.positionsVao : mesh.vao);
    glDrawElements(GL_TRIANGLES, positionsOnly ? mesh.positionsIndexCount : mesh.indexCount, GL_UNSIGNED_INT,
                   nullptr);
  }
}

GlPeer::GlPeer(const Inputs& inputs, int threads) : impl_(std::make_unique<Impl>(inputs)) {
  impl_->makeContext(threads);
  renderer_ = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  version_ = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (renderer_.find("llvmpipe") == std::string::npos)
    throw PeerError("GL_RENDERER is '" + renderer_ + "', not llvmpipe");
  impl_->upload();
  impl_->makeTargets();
}

GlPeer::~GlPeer() {
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
  if (impl_->display != EGL_NO_DISPLAY) eglTerminate(impl_->display);
}

// ---- The workloads -----------------------------------------------------------------

void GlPeer::runDepth() {
  Impl& g = *impl_;
  glBindFramebuffer(GL_FRAMEBUFFER, g.mapFbo);
  glViewport(0, 0, kMapSize, kMapSize);
  glUseProgram(g.depthProgram);
  glUniformMatrix4fv(glGetUniformLocation(g.depthProgram, "clipFromWorld"), 1, GL_FALSE,
                     glm::value_ptr(g.in.lightView.clipFromWorld));
  glUniform1f(glGetUniformLocation(g.depthProgram, "nudgeNdc"), 0.0f);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  g.drawMeshes(true);
  glFinish();
}

void GlPeer::runCamera() {
  Impl& g = *impl_;
  glBindFramebuffer(GL_FRAMEBUFFER, g.cameraFbo);
  glViewport(0, 0, g.in.request.width, g.in.request.height);
  glUseProgram(g.cameraProgram);
  glUniformMatrix4fv(glGetUniformLocation(g.cameraProgram, "clipFromWorld"), 1, GL_FALSE,
                     glm::value_ptr(g.in.cameraClipFromWorld));
  glUniformMatrix4fv(glGetUniformLocation(g.cameraProgram, "lightClipFromWorld"), 1, GL_FALSE,
                     glm::value_ptr(g.in.lightView.clipFromWorld));
  glUniform4fv(glGetUniformLocation(g.cameraProgram, "lightVector"), 1, glm::value_ptr(g.in.lightVector));
  glUniform1f(glGetUniformLocation(g.cameraProgram, "receiverBias"), kReceiverBias);
  glUniform1i(glGetUniformLocation(g.cameraProgram, "shadowMap"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, g.mapTexture);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  g.drawMeshes(false);
  glFinish();
}

void GlPeer::prepareStencil() {
  Impl& g = *impl_;
  glBindFramebuffer(GL_FRAMEBUFFER, g.stencilFbo);
  glViewport(0, 0, g.in.request.width, g.in.request.height);
  glUseProgram(g.depthProgram);
  glUniformMatrix4fv(glGetUniformLocation(g.depthProgram, "clipFromWorld"), 1, GL_FALSE,
                     glm::value_ptr(g.in.cameraClipFromWorld));
  glUniform1f(glGetUniformLocation(g.depthProgram, "nudgeNdc"), kPrepassNudgeNdc);
  glClearDepth(1.0);
  glClearStencil(0);
  glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  g.drawMeshes(false);
  glFinish();
}

void GlPeer::runStencil() {
  Impl& g = *impl_;
  glBindFramebuffer(GL_FRAMEBUFFER, g.stencilFbo);
  glViewport(0, 0, g.in.request.width, g.in.request.height);
  glStencilMask(0xFF);
  glClearStencil(0);
  glClear(GL_STENCIL_BUFFER_BIT);
  // stencilPassState() in GL calls: LESS without depth writes, depth clamp,
  // clip distance 0, no culling, no color, z-fail ops on depth fail.
  glDepthMask(GL_FALSE);
  glEnable(GL_DEPTH_CLAMP);
  glEnable(GL_CLIP_DISTANCE0);
  glDisable(GL_CULL_FACE);
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_ALWAYS, 0, 0xFF);
  glStencilOpSeparate(GL_FRONT, GL_KEEP, GL_DECR_WRAP, GL_KEEP);
  glStencilOpSeparate(GL_BACK, GL_KEEP, GL_INCR_WRAP, GL_KEEP);
  glUseProgram(g.volumeProgram);
  glUniformMatrix4fv(glGetUniformLocation(g.volumeProgram, "clipFromWorld"), 1, GL_FALSE,
                     glm::value_ptr(g.in.cameraClipFromWorld));
  glUniform1f(glGetUniformLocation(g.volumeProgram, "eyePlaneW"), g.in.eyePlaneW);
  glBindVertexArray(g.volumeVao);
  const volumes::VolumeGeometry& volumes = g.in.volumes;
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.sidesIbo);
  glDrawElements(GL_TRIANGLES, GLsizei(volumes.sides.size()), GL_UNSIGNED_INT, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.capsIbo);
  glDrawElements(GL_TRIANGLES, GLsizei(volumes.caps.size()), GL_UNSIGNED_INT, nullptr);
  glFinish();
  // Back to the other passes' state.
  glDepthMask(GL_TRUE);
  glDisable(GL_DEPTH_CLAMP);
  glDisable(GL_CLIP_DISTANCE0);
  glDisable(GL_STENCIL_TEST);
}

// ---- Read-back ---------------------------------------------------------------------

Planes GlPeer::depthPlanes() {
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->mapFbo);
  return {kMapSize, kMapSize, readRows<float>(kMapSize, kMapSize, GL_DEPTH_COMPONENT, GL_FLOAT), {}, {}};
}

Planes GlPeer::cameraPlanes() {
  const int width = impl_->in.request.width, height = impl_->in.request.height;
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->cameraFbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  Planes planes{width, height, readRows<float>(width, height, GL_DEPTH_COMPONENT, GL_FLOAT), {}, {}};
  const std::vector<float> rgba = readRows<float>(width, height, GL_RGBA, GL_FLOAT, 4);
  planes.shade.resize(rgba.size() / 4);
  for (size_t p = 0; p < planes.shade.size(); ++p) planes.shade[p] = rgba[4 * p];
  return planes;
}

Planes GlPeer::stencilPlanes() {
  const int width = impl_->in.request.width, height = impl_->in.request.height;
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->stencilFbo);
  return {width, height, readRows<float>(width, height, GL_DEPTH_COMPONENT, GL_FLOAT), {},
          readRows<uint8_t>(width, height, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE)};
}

}  // namespace sl::peer
