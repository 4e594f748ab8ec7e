// The off-screen GL renderer: an OSMesa context (llvmpipe, no display, no GPU) drawing a Scene
// into a 4x multisampled framebuffer and reading it back as an Image.
// One Renderer per thread: a GL context is current on the thread that uses it.
#pragma once

#include <memory>
#include <string>

#include "core/base/result.h"
#include "render/font.h"
#include "render/image.h"
#include "render/scene.h"

namespace camx::render {

// glibc's malloc returns llvmpipe's large per-frame buffers to the system and faults them back
// in on every frame; raising the mmap and trim thresholds keeps them. Call once per process
// before rendering.
void tune_malloc_for_rendering();

class Renderer {
 public:
  // width and height in [16, 8192]; samples per pixel of multisampling (0: none; discs, rings
  // and lines are anti-aliased analytically either way); the errors name what failed
  static Result<std::unique_ptr<Renderer>> create(int width, int height, int samples = 4,
                                                  const std::string& font = kDefaultFont);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const;
  int height() const;
  Font& font();
  // width in pixels of a string at a font size (for layouts)
  float text_width(const std::string& s, float px);

  // draws the scene (its size must be the renderer's) into out (row 0 at the top)
  void render(const Scene& scene, Image& out);

 private:
  Renderer() = default;
  struct Gl;
  std::unique_ptr<Gl> gl_;
};

}  // namespace camx::render
