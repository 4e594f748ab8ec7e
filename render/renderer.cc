#include "render/renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <malloc.h>

#include <cmath>
#include <cstring>
#include <map>

namespace camx::render {

void tune_malloc_for_rendering() {
  // the largest mmap threshold glibc accepts on 64-bit systems, and a high trim threshold
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  mallopt(M_TOP_PAD, 64 * 1024 * 1024);
}

namespace {

constexpr const char* kFlatVs = R"(#version 330 core
layout(location = 0) in vec3 p;
layout(location = 1) in vec4 c;
layout(location = 2) in vec4 shape;
uniform mat4 m;
out vec4 col;
out vec2 local;
flat out vec2 radii;
void main() { gl_Position = m * vec4(p, 1.0); col = c; local = shape.xy; radii = shape.zw; })";

// coverage of discs, rings and lines: one pixel of smooth edge at the outer and inner radius
constexpr const char* kFlatFs = R"(#version 330 core
in vec4 col;
in vec2 local;
flat in vec2 radii;
out vec4 frag;
void main() {
  float d = length(local);
  float a = clamp(radii.x - d + 0.5, 0.0, 1.0) * clamp(d - radii.y + 0.5, 0.0, 1.0);
  if (a <= 0.0) discard;
  frag = vec4(col.rgb, col.a * a);
})";

constexpr const char* kLitVs = R"(#version 330 core
layout(location = 0) in vec3 p;
layout(location = 1) in vec3 n;
layout(location = 2) in vec4 c;
uniform mat4 m;
out vec3 wp;
out vec3 wn;
out vec4 col;
void main() { gl_Position = m * vec4(p, 1.0); wp = p; wn = n; col = c; })";

// Blinn-Phong, two-sided (a normal facing away from the eye is flipped)
// a persistent mesh: its vertices in mesh coordinates, one transform and colour per draw
constexpr const char* kInstanceVs = R"(#version 330 core
layout(location = 0) in vec3 p;
layout(location = 1) in vec3 n;
uniform mat4 m;
uniform mat4 model;
uniform vec4 color;
out vec3 wp;
out vec3 wn;
out vec4 col;
void main() {
  vec4 w = model * vec4(p, 1.0);
  gl_Position = m * w;
  wp = w.xyz;
  wn = mat3(model) * n;
  col = color;
})";

constexpr const char* kLitFs = R"(#version 330 core
in vec3 wp;
in vec3 wn;
in vec4 col;
uniform vec3 eye;
uniform vec3 light;
out vec4 frag;
void main() {
  vec3 N = normalize(wn);
  vec3 V = normalize(eye - wp);
  if (dot(N, V) < 0.0) N = -N;
  vec3 L = normalize(light);
  float diff = max(dot(N, L), 0.0);
  float spec = pow(max(dot(N, normalize(L + V)), 0.0), 40.0);
  frag = vec4(col.rgb * (0.35 + 0.65 * diff) + vec3(0.22 * spec), col.a);
})";

constexpr const char* kTextVs = R"(#version 330 core
layout(location = 0) in vec2 p;
layout(location = 1) in vec2 uv;
layout(location = 2) in vec4 c;
uniform mat4 m;
out vec2 tuv;
out vec4 col;
void main() { gl_Position = m * vec4(p, 0.0, 1.0); tuv = uv; col = c; })";

constexpr const char* kTextFs = R"(#version 330 core
in vec2 tuv;
in vec4 col;
uniform sampler2D atlas;
out vec4 frag;
void main() { frag = vec4(col.rgb, col.a * texture(atlas, tuv).r); })";

Result<GLuint> compile(const char* vs, const char* fs, const char* name) {
  auto stage = [&](GLenum kind, const char* src) -> Result<GLuint> {
    const GLuint s = glCreateShader(kind);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      glGetShaderInfoLog(s, sizeof log, nullptr, log);
      return Error{std::string("renderer: the ") + name + " shader does not compile: " + log};
    }
    return s;
  };
  auto v = stage(GL_VERTEX_SHADER, vs);
  if (!v) return v.error();
  auto f = stage(GL_FRAGMENT_SHADER, fs);
  if (!f) return f.error();
  const GLuint p = glCreateProgram();
  glAttachShader(p, *v);
  glAttachShader(p, *f);
  glLinkProgram(p);
  glDeleteShader(*v);
  glDeleteShader(*f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) return Error{std::string("renderer: the ") + name + " program does not link"};
  return p;
}

}  // namespace

struct Renderer::Gl {
  int width = 0, height = 0, samples = 0;
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t>
      buffer;  // (height x width x 4) the default framebuffer until a frame is drawn
  GLuint fbo = 0, color = 0, depth = 0, vao = 0, vbo = 0;
  GLuint flat = 0, lit = 0, text = 0, instance = 0;
  struct GpuMesh {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei indices = 0;
  };
  std::map<const void*, GpuMesh> meshes;  // persistent meshes by key
  std::unique_ptr<Font> font;
  std::map<int, GLuint> textures;  // pixel size => atlas texture
  std::vector<float> quads;        // text vertices of one atlas (n x 8)

  // the scene's batches (flat in pixels, lit in the world, mesh instances) in order
  void draw_batches(const Scene& scene, const Eigen::Matrix4f& pixels);
  // its texts over them, one draw per font size
  void draw_texts(const Scene& scene, const Eigen::Matrix4f& pixels);
  // one text item's glyph quads => quads
  void text_quads(const TextItem& t, const GlyphAtlas& a);

  ~Gl() {
    if (!ctx) return;
    make_current();
    for (auto& [px, t] : textures) glDeleteTextures(1, &t);
    for (auto& [key, m] : meshes) {
      glDeleteBuffers(1, &m.vbo);
      glDeleteBuffers(1, &m.ebo);
      glDeleteVertexArrays(1, &m.vao);
    }
    glDeleteProgram(instance);
    glDeleteBuffers(1, &vbo);
    glDeleteVertexArrays(1, &vao);
    glDeleteRenderbuffers(1, &color);
    glDeleteRenderbuffers(1, &depth);
    glDeleteFramebuffers(1, &fbo);
    glDeleteProgram(flat);
    glDeleteProgram(lit);
    glDeleteProgram(text);
    OSMesaDestroyContext(ctx);
  }
  bool make_current(uint8_t* pixels = nullptr) {
    return OSMesaMakeCurrent(ctx, pixels ? pixels : buffer.data(), GL_UNSIGNED_BYTE, width,
                             height) != 0;
  }
  GLuint texture(int px) {
    auto it = textures.find(px);
    if (it != textures.end()) return it->second;
    const GlyphAtlas& a = font->atlas(px);
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, a.width, a.height, 0, GL_RED, GL_UNSIGNED_BYTE,
                 a.coverage.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    textures[px] = t;
    return t;
  }
  // the GPU copy of a persistent mesh, uploaded on first use (positions and normals
  // interleaved, 32-bit indices)
  const GpuMesh& mesh(const MeshRef& r) {
    auto it = meshes.find(r.key);
    if (it != meshes.end()) return it->second;
    GpuMesh m;
    std::vector<float> pn(static_cast<size_t>(r.n) * 6);
    for (int i = 0; i < r.n; ++i)
      for (int c = 0; c < 3; ++c) {
        pn[static_cast<size_t>(i) * 6 + c] = r.vertices[3 * i + c];
        pn[static_cast<size_t>(i) * 6 + 3 + c] = r.normals[3 * i + c];
      }
    glGenVertexArrays(1, &m.vao);
    glBindVertexArray(m.vao);
    glGenBuffers(1, &m.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(pn.size() * sizeof(float)), pn.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 24, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 24, reinterpret_cast<const void*>(12));
    glGenBuffers(1, &m.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(r.t) * 3 * sizeof(uint32_t),
                 r.triangles, GL_STATIC_DRAW);
    m.indices = static_cast<GLsizei>(r.t) * 3;
    glBindVertexArray(vao);
    return meshes.emplace(r.key, m).first->second;
  }
  void draw(const std::vector<float>& v, int floats, const int* sizes, int attribs, GLenum mode) {
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(),
                 GL_STREAM_DRAW);
    int off = 0;
    for (int a = 0; a < 3; ++a) {
      if (a < attribs) {
        glEnableVertexAttribArray(a);
        glVertexAttribPointer(a, sizes[a], GL_FLOAT, GL_FALSE, floats * 4,
                              reinterpret_cast<const void*>(static_cast<uintptr_t>(off * 4)));
        off += sizes[a];
      } else {
        glDisableVertexAttribArray(a);
      }
    }
    glDrawArrays(mode, 0, static_cast<GLsizei>(v.size() / floats));
  }
};

Result<std::unique_ptr<Renderer>> Renderer::create(int width, int height, int samples,
                                                   const std::string& font) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    return Error{"image size " + std::to_string(width) + "x" + std::to_string(height) +
                 " is out of range (16 .. 8192 pixels each way)"};
  auto f = Font::open(font);
  if (!f) return f.error();
  std::unique_ptr<Renderer> r(new Renderer());
  r->gl_ = std::make_unique<Gl>();
  Gl& g = *r->gl_;
  g.width = width;
  g.height = height;
  g.font = std::move(*f);
  g.buffer.assign(static_cast<size_t>(width) * height * 4, 0);
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  g.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!g.ctx) return Error{"renderer: OSMesa could not create an OpenGL 3.3 core context"};
  if (!g.make_current()) return Error{"renderer: OSMesa could not make its context current"};
  OSMesaPixelStore(OSMESA_Y_UP, 0);

  for (auto [prog, vs, fs, name] :
       {std::tuple{&g.flat, kFlatVs, kFlatFs, "flat"}, std::tuple{&g.lit, kLitVs, kLitFs, "lit"},
        std::tuple{&g.text, kTextVs, kTextFs, "text"},
        std::tuple{&g.instance, kInstanceVs, kLitFs, "instance"}}) {
    auto p = compile(vs, fs, name);
    if (!p) return p.error();
    *prog = *p;
  }
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  g.samples = std::clamp(samples, 0, static_cast<int>(max_samples));
  if (g.samples > 0) {
    glGenFramebuffers(1, &g.fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
    glGenRenderbuffers(1, &g.color);
    glBindRenderbuffer(GL_RENDERBUFFER, g.color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, g.samples, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.color);
    glGenRenderbuffers(1, &g.depth);
    glBindRenderbuffer(GL_RENDERBUFFER, g.depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, g.samples, GL_DEPTH_COMPONENT24, width,
                                     height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g.depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return Error{"renderer: the multisampled framebuffer is incomplete"};
  }
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  return r;
}

Renderer::~Renderer() = default;
int Renderer::width() const { return gl_->width; }
int Renderer::height() const { return gl_->height; }
Font& Renderer::font() { return *gl_->font; }
float Renderer::text_width(const std::string& s, float px) {
  return gl_->font->measure(s, static_cast<int>(std::lround(px)));
}

void Renderer::Gl::text_quads(const TextItem& t, const GlyphAtlas& a) {
  const std::vector<uint32_t> cps = decode_utf8(t.text);
  float w = 0;
  for (uint32_t cp : cps)
    if (const Glyph* gl = a.find(cp)) w += gl->advance;
  float pen = t.h == HAlign::kLeft ? 0 : t.h == HAlign::kCenter ? -w / 2 : -w;
  const float base = t.v == VAlign::kTop      ? a.ascent
                     : t.v == VAlign::kMiddle ? (a.ascent - a.descent) / 2
                     : t.v == VAlign::kBottom ? -a.descent
                                              : 0;
  for (uint32_t cp : cps) {
    const Glyph* gl = a.find(cp);
    if (!gl) continue;
    // glyph quad in text coordinates (u along the text, v down from the anchor)
    const float u0 = std::round(pen + static_cast<float>(gl->left)), u1 = u0 + gl->w;
    const float v0 = std::round(base - static_cast<float>(gl->top)), v1 = v0 + gl->h;
    const float s0 = static_cast<float>(gl->x) / a.width,
                s1 = static_cast<float>(gl->x + gl->w) / a.width;
    const float q0 = static_cast<float>(gl->y) / a.height,
                q1 = static_cast<float>(gl->y + gl->h) / a.height;
    auto vertex = [&](float u, float v, float s, float q) {
      const float x = t.vertical ? t.x + v : t.x + u;
      const float y = t.vertical ? t.y - u : t.y + v;
      quads.insert(quads.end(), {std::round(x), std::round(y), s, q, t.color.r, t.color.g,
                                 t.color.b, t.color.a});
    };
    if (gl->w > 0 && gl->h > 0) {
      vertex(u0, v0, s0, q0);
      vertex(u1, v0, s1, q0);
      vertex(u1, v1, s1, q1);
      vertex(u0, v0, s0, q0);
      vertex(u1, v1, s1, q1);
      vertex(u0, v1, s0, q1);
    }
    pen += gl->advance;
  }
}

void Renderer::Gl::draw_batches(const Scene& scene, const Eigen::Matrix4f& pixels) {
  const int flat_sizes[] = {3, 4, 4}, lit_sizes[] = {3, 3, 4};
  for (const Batch& b : scene.batches) {
    if (b.v.empty() && b.instances.empty()) continue;
    if (b.depth_test) {
      glEnable(GL_DEPTH_TEST);
      glDepthMask(b.translucent ? GL_FALSE : GL_TRUE);
    } else {
      glDisable(GL_DEPTH_TEST);
    }
    if (b.kind == Batch::kInstances) {
      glUseProgram(instance);
      glUniformMatrix4fv(glGetUniformLocation(instance, "m"), 1, GL_FALSE,
                         scene.world_to_clip.data());
      glUniform3fv(glGetUniformLocation(instance, "eye"), 1, scene.eye.data());
      glUniform3fv(glGetUniformLocation(instance, "light"), 1, scene.light.data());
      const GLint model = glGetUniformLocation(instance, "model");
      const GLint color = glGetUniformLocation(instance, "color");
      for (const MeshInstance& inst : b.instances) {
        const Gl::GpuMesh& m = mesh(inst.mesh);
        glBindVertexArray(m.vao);
        glUniformMatrix4fv(model, 1, GL_FALSE, inst.transform.data());
        glUniform4f(color, inst.color.r, inst.color.g, inst.color.b, inst.color.a);
        glDrawElements(GL_TRIANGLES, m.indices, GL_UNSIGNED_INT, nullptr);
      }
      glBindVertexArray(vao);
    } else if (b.kind == Batch::kFlat) {
      glUseProgram(flat);
      glUniformMatrix4fv(glGetUniformLocation(flat, "m"), 1, GL_FALSE, pixels.data());
      draw(b.v, Batch::kFlatFloats, flat_sizes, 3, GL_TRIANGLES);
    } else {
      glUseProgram(lit);
      glUniformMatrix4fv(glGetUniformLocation(lit, "m"), 1, GL_FALSE, scene.world_to_clip.data());
      glUniform3fv(glGetUniformLocation(lit, "eye"), 1, scene.eye.data());
      glUniform3fv(glGetUniformLocation(lit, "light"), 1, scene.light.data());
      draw(b.v, Batch::kLitFloats, lit_sizes, 3, GL_TRIANGLES);
    }
  }
}

void Renderer::Gl::draw_texts(const Scene& scene, const Eigen::Matrix4f& pixels) {
  const int text_sizes[] = {2, 2, 4};
  glDisable(GL_DEPTH_TEST);
  glUseProgram(text);
  glUniformMatrix4fv(glGetUniformLocation(text, "m"), 1, GL_FALSE, pixels.data());
  glUniform1i(glGetUniformLocation(text, "atlas"), 0);
  std::map<int, std::vector<const TextItem*>> by_size;
  for (const TextItem& t : scene.texts) by_size[static_cast<int>(std::lround(t.px))].push_back(&t);
  for (auto& [px, items] : by_size) {
    const GlyphAtlas& a = font->atlas(px);
    const GLuint tex = texture(a.px);
    quads.clear();
    for (const TextItem* t : items) {
      text_quads(*t, a);
    }
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, tex);
    if (!quads.empty()) draw(quads, 8, text_sizes, 3, GL_TRIANGLES);
  }
}

void Renderer::render(const Scene& scene, Image& out) {
  Gl& g = *gl_;
  // the image is the OSMesa buffer: drawn into directly, or the resolve target of the samples
  out.width = g.width;
  out.height = g.height;
  out.rgba.resize(static_cast<size_t>(g.width) * g.height * 4);
  g.make_current(out.rgba.data());
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, g.samples > 0 ? g.fbo : 0);
  glViewport(0, 0, g.width, g.height);
  glClearColor(scene.background.r, scene.background.g, scene.background.b, 1.0f);
  glClearDepth(1.0);
  // a translucent batch of the last frame left depth writes off, and glClear obeys the mask
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_BLEND);
  // the destination alpha starts at 1 and stays 1: frames are opaque
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthFunc(GL_LEQUAL);

  // pixels (origin top left, y down) and depth in [-1, 1] => clip coordinates
  Eigen::Matrix4f pixels = Eigen::Matrix4f::Identity();
  pixels(0, 0) = 2.0f / static_cast<float>(g.width);
  pixels(0, 3) = -1.0f;
  pixels(1, 1) = -2.0f / static_cast<float>(g.height);
  pixels(1, 3) = 1.0f;

  g.draw_batches(scene, pixels);
  g.draw_texts(scene, pixels);

  if (g.samples > 0) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g.fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, g.width, g.height, 0, 0, g.width, g.height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  }
  glFinish();
  // hand the context back its own buffer: out may move or be freed after this call
  g.make_current();
}

}  // namespace camx::render
