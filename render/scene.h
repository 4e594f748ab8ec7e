// The scene layer: what a frame is made of, before any GL call. Views (swarm frames, plots,
// landscapes) fill a Scene; a Renderer draws it.
//
// 2-D shapes and text are in pixel coordinates of the image (origin top left, y down), with an
// optional depth for lines projected from 3-D; lit 3-D triangles are in world coordinates and
// are drawn with the scene's camera and Blinn-Phong lighting. Batches are drawn in the order they
// were added; text is drawn last, over everything.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace camx::render {

struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
};

// hue in [0, 1) => a saturated colour
Rgba hue_color(float hue, float saturation = 0.85f, float value = 0.9f);
// a + t (b - a), alpha included
Rgba mix(Rgba a, Rgba b, float t);
// the perceptual colour map viridis at t in [0, 1]
Rgba viridis(float t);

enum class HAlign : uint8_t { kLeft, kCenter, kRight };
enum class VAlign : uint8_t { kTop, kMiddle, kBaseline, kBottom };

struct TextItem {
  float x = 0, y = 0;  // the anchor point (pixels)
  std::string text;    // UTF-8
  float px = 16;       // font size (pixels per em)
  Rgba color;
  HAlign h = HAlign::kLeft;
  VAlign v = VAlign::kBaseline;
  bool vertical = false;  // rotated 90 degrees counter-clockwise about the anchor
};

// A mesh the renderer keeps on the GPU across frames, known by its key (for instance the address
// of the mesh's data): the arrays behind a key must stay alive and unchanged while a renderer
// that drew them lives. Drawing one again costs a transform and a colour, not its vertices.
struct MeshRef {
  const void* key = nullptr;
  const float* vertices = nullptr;  // (n x 3)
  const float* normals = nullptr;   // (n x 3)
  int n = 0;
  const uint32_t* triangles = nullptr;  // (t x 3)
  int t = 0;
};

struct MeshInstance {
  MeshRef mesh;
  Eigen::Matrix4f transform;  // mesh => world, rigid
  Rgba color;
};

struct Batch {
  enum Kind : uint8_t { kFlat, kLit, kInstances };
  Kind kind = kFlat;
  bool depth_test = false;   // test (and, unless translucent, write) the depth buffer
  bool translucent = false;  // blend without writing depth
  // kFlat: (n x 11) x y z, r g b a, then the shape's coverage: the vertex's offset lx ly from
  // the shape's centre (line) and the outer / inner radius in pixels; a fragment is covered
  // where r_in <= |(lx, ly)| <= r_out, with a one-pixel smooth edge (analytic anti-aliasing).
  // kLit: (n x 10) x y z, nx ny nz, r g b a
  std::vector<float> v;
  std::vector<MeshInstance> instances;  // kInstances
  static constexpr int kFlatFloats = 11, kLitFloats = 10;
};

class Scene {
 public:
  Scene(int width, int height);

  int width, height;
  Rgba background{1, 1, 1, 1};
  // the 3-D camera: world => clip coordinates, the eye (for specular light), the direction
  // towards the light (world)
  Eigen::Matrix4f world_to_clip = Eigen::Matrix4f::Identity();
  Eigen::Vector3f eye{0, 0, 1}, light{0.3f, 0.5f, 1.0f};

  std::vector<Batch> batches;
  std::vector<TextItem> texts;

  // sets world_to_clip to a perspective look-at camera (vertical field of view in degrees)
  void look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& up,
               float fov_deg, float near, float far);
  // world point => pixel x, y and depth in [-1, 1]; false when behind the eye
  bool project(const Eigen::Vector3f& p, float& x, float& y, float& depth) const;

  // 2-D shapes (pixels); z is the depth of the vertices (used only with depth tests)
  void triangle(float x0, float y0, float x1, float y1, float x2, float y2, Rgba c);
  void rect(float x, float y, float w, float h, Rgba c);
  void rect_outline(float x, float y, float w, float h, float width, Rgba c);
  void disc(float cx, float cy, float r, Rgba c);
  void ring(float cx, float cy, float r_in, float r_out, Rgba c);
  void line(float x0, float y0, float x1, float y1, float width, Rgba c);
  // xy: (n x 2); segments joined with round joins when wider than 2 pixels
  void polyline(const float* xy, int n, float width, Rgba c);
  void arrow(float x0, float y0, float x1, float y1, float width, float head, Rgba c);
  void text(float x, float y, std::string s, float px, Rgba c, HAlign h = HAlign::kLeft,
            VAlign v = VAlign::kBaseline, bool vertical = false);

  // a 3-D line drawn as a screen-space band of the given pixel width, depth tested
  void line3(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float width, Rgba c);

  // lit 3-D shapes (world)
  void lit_triangle(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1, const Eigen::Vector3f& p2,
                    const Eigen::Vector3f& n0, const Eigen::Vector3f& n1, const Eigen::Vector3f& n2,
                    Rgba c0, Rgba c1, Rgba c2);
  // vertices (n x 3), normals (n x 3) and triangles (t x 3) under a rigid transform
  void mesh(const float* vertices, const float* normals, int n, const uint32_t* triangles, int t,
            const Eigen::Matrix4f& transform, Rgba c);
  // a persistent mesh (see MeshRef) under a rigid transform, lit
  void mesh_instance(const MeshRef& mesh, const Eigen::Matrix4f& transform, Rgba c);
  void cylinder(const Eigen::Vector3f& base, const Eigen::Vector3f& axis, float radius, Rgba c,
                int segments = 32);
  void sphere(const Eigen::Vector3f& center, float radius, Rgba c, int segments = 24);
  void box(const Eigen::Vector3f& center, const Eigen::Vector3f& half, const Eigen::Matrix3f& rot,
           Rgba c);

 private:
  Batch& batch(Batch::Kind kind, bool depth_test, bool translucent);
  // a solid vertex (no coverage edge)
  void flat(float x, float y, float z, Rgba c, Batch& b);
  void shaped(float x, float y, float z, Rgba c, float lx, float ly, float r_out, float r_in,
              Batch& b);
  void disc_quad(float cx, float cy, float r_in, float r_out, Rgba c);
  void flat_line(float x0, float y0, float z0, float x1, float y1, float z1, float width, Rgba c,
                 Batch& b);
  void lit(const Eigen::Vector3f& p, const Eigen::Vector3f& n, Rgba c, Batch& b);
};

}  // namespace camx::render
