#include "view/renderer.hpp"

#include <epoxy/gl.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "view/vertex_fill.hpp"

namespace gridsph::view {
namespace {

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec4 a_vert;   // xyz: position minus the view origin, w: field value
uniform mat4 u_mvp;
uniform int u_mode;                    // 0: colour map, 1: one colour
uniform float u_lo, u_hi;
uniform float u_size;                  // 2D: diameter in pixels; 3D: pixels x metres at unit depth
uniform int u_persp;
uniform vec3 u_color;
uniform sampler2D u_cmap;
flat out vec3 v_color;
void main() {
  vec4 clip = u_mvp * vec4(a_vert.xyz, 1.0);
  gl_Position = clip;
  gl_PointSize = max(1.0, u_persp == 1 ? u_size / max(clip.w, 1e-6) : u_size);
  if (u_mode == 0) {
    float u = clamp((a_vert.w - u_lo) / (u_hi - u_lo), 0.0, 1.0);
    int i = min(int(floor(256.0 * u)), 255);
    v_color = texelFetch(u_cmap, ivec2(i, 0), 0).rgb;
  } else {
    v_color = u_color;
  }
}
)";

const char* kFragment = R"(#version 330 core
flat in vec3 v_color;
uniform int u_shade;                   // 1: shade as a sphere (3D)
out vec4 o_color;
void main() {
  vec2 d = gl_PointCoord - vec2(0.5);
  float r2 = dot(d, d);
  if (r2 > 0.25) discard;
  vec3 c = v_color;
  if (u_shade == 1) {
    vec3 n = vec3(2.0 * d.x, -2.0 * d.y, sqrt(max(0.0, 1.0 - 4.0 * r2)));
    c *= 0.35 + 0.65 * max(dot(n, normalize(vec3(0.4, 0.6, 0.7))), 0.0);
  }
  o_color = vec4(c, 1.0);
}
)";

unsigned compile(GLenum kind, const char* src) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("view: shader does not compile: ") + log);
  }
  return s;
}

}  // namespace

ParticleRenderer::ParticleRenderer() {
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertex), fs = compile(GL_FRAGMENT_SHADER, kFragment);
  prog_ = glCreateProgram();
  glAttachShader(prog_, vs);
  glAttachShader(prog_, fs);
  glLinkProgram(prog_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(prog_, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("view: shader program does not link");
  u_mvp_ = glGetUniformLocation(prog_, "u_mvp");
  u_mode_ = glGetUniformLocation(prog_, "u_mode");
  u_lo_ = glGetUniformLocation(prog_, "u_lo");
  u_hi_ = glGetUniformLocation(prog_, "u_hi");
  u_size_ = glGetUniformLocation(prog_, "u_size");
  u_persp_ = glGetUniformLocation(prog_, "u_persp");
  u_color_ = glGetUniformLocation(prog_, "u_color");
  u_cmap_ = glGetUniformLocation(prog_, "u_cmap");
  u_shade_ = glGetUniformLocation(prog_, "u_shade");

  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, kFloatsPerVertex * sizeof(float), nullptr);
  glBindVertexArray(0);

  glGenTextures(1, &cmap_);
  glBindTexture(GL_TEXTURE_2D, cmap_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, 256, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, kViridis.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
}

ParticleRenderer::~ParticleRenderer() {
  glDeleteTextures(1, &cmap_);
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(prog_);
}

unsigned ParticleRenderer::reserve(size_t n) {
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  if (n > capacity_) {
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(n * kFloatsPerVertex * sizeof(float)), nullptr, GL_STREAM_DRAW);
    capacity_ = n;
  }
  return vbo_;
}

void ParticleRenderer::set_counts(size_t n_fluid, size_t n_boundary) {
  nf_ = n_fluid;
  nb_ = n_boundary;
}

void ParticleRenderer::upload(const std::vector<float>& verts, size_t n_fluid, size_t n_boundary) {
  const size_t n = n_fluid + n_boundary;
  if (verts.size() < n * kFloatsPerVertex) throw std::invalid_argument("view: vertex array too short");
  reserve(n);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  // orphan the old storage so the driver never waits for a draw still reading it
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(capacity_ * kFloatsPerVertex * sizeof(float)), nullptr, GL_STREAM_DRAW);
  glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(n * kFloatsPerVertex * sizeof(float)), verts.data());
  set_counts(n_fluid, n_boundary);
}

void ParticleRenderer::draw(const Camera& cam, const Viewport& vp, const DrawParams& p) {
  glViewport(vp.x, vp.y, vp.w, vp.h);
  glEnable(GL_SCISSOR_TEST);
  glScissor(vp.x, vp.y, vp.w, vp.h);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glDisable(GL_BLEND);
  if (p.dim == 3) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
  } else {
    glDisable(GL_DEPTH_TEST);
  }
  glUseProgram(prog_);
  const auto m = cam.matrix(vp);
  glUniformMatrix4fv(u_mvp_, 1, GL_FALSE, m.data());
  const double scale = cam.pixel_scale(vp);
  glUniform1f(u_size_, float(p.dim == 3 ? p.spacing * scale : 1.5 * p.spacing * scale));
  glUniform1i(u_persp_, p.dim == 3 ? 1 : 0);
  glUniform1i(u_shade_, p.dim == 3 ? 1 : 0);
  glUniform1f(u_lo_, float(p.range.lo));
  glUniform1f(u_hi_, float(p.range.hi));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, cmap_);
  glUniform1i(u_cmap_, 0);
  glBindVertexArray(vao_);
  // boundary first, fluid over it
  if (p.show_boundary && nb_ > 0) {
    // in 3D the walls would hide the fluid: their particles are drawn as small beads
    if (p.dim == 3) glUniform1f(u_size_, float(kBoundaryBead3d * p.spacing * scale));
    glUniform1i(u_mode_, 1);
    glUniform3f(u_color_, kBoundaryRgb[0] / 255.f, kBoundaryRgb[1] / 255.f, kBoundaryRgb[2] / 255.f);
    glDrawArrays(GL_POINTS, GLint(nf_), GLsizei(nb_));
  }
  if (nf_ > 0) {
    glUniform1f(u_size_, float(p.dim == 3 ? p.spacing * scale : 1.5 * p.spacing * scale));
    glUniform1i(u_mode_, 0);
    glDrawArrays(GL_POINTS, 0, GLsizei(nf_));
  }
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
}

// ---- RenderTarget ---------------------------------------------------------------------------

RenderTarget::~RenderTarget() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_) glDeleteRenderbuffers(1, &color_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
}

void RenderTarget::resize(int w, int h) {
  if (w == w_ && h == h_ && fbo_) return;
  if (!fbo_) {
    glGenFramebuffers(1, &fbo_);
    glGenRenderbuffers(1, &color_);
    glGenRenderbuffers(1, &depth_);
  }
  w_ = std::max(w, 1);
  h_ = std::max(h, 1);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w_, h_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w_, h_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error(fmt::format("view: the {}x{} framebuffer is not complete", w_, h_));
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void RenderTarget::bind() const { glBindFramebuffer(GL_FRAMEBUFFER, fbo_); }

void RenderTarget::blit_to_window() const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, w_, h_, 0, 0, w_, h_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

std::vector<uint8_t> RenderTarget::read_rgb() const {
  std::vector<uint8_t> px(size_t(w_) * h_ * 3), out(px.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w_, h_, GL_RGB, GL_UNSIGNED_BYTE, px.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  const size_t row = size_t(w_) * 3;
  for (int y = 0; y < h_; ++y)
    std::copy_n(&px[size_t(h_ - 1 - y) * row], row, &out[size_t(y) * row]);
  return out;
}

}  // namespace gridsph::view
