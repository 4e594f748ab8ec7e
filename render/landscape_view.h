// CAM landscape figures: phi over a 2-D slice as a lit 3-D surface in viridis, the level set
// phi = level (the admissibility boundary) on the surface and on the floor, axes with tick
// labels and a colour bar.
#pragma once

#include <string>

#include "core/policy/landscape.h"
#include "render/renderer.h"

namespace camx::render {

struct LandscapeLabels {
  std::string title, subtitle, xlabel, ylabel;
  float level = 0.0f;  // the contour drawn
};

// marching squares on a (ny x nx) grid: segments (x0 y0 x1 y1, grid index units) where the
// bilinear field crosses `level`
std::vector<float> level_set(const std::vector<float>& v, int nx, int ny, float level);

// where phi sits in the figure's world: grid x, y span [-1, 1]; phi maps to heights
struct LandscapeGeometry {
  float z0 = 0, z1 = 1, height = 1;  // phi z0 at the floor, z1 at the top of the box
  float z(float phi) const { return (phi - z0) / (z1 - z0) * height; }
};

// a vertical viridis colour bar at x = bx (width bw) from y = by1 (value lo) up to by0 (hi), tick
// labels on its right, `label` above, a red mark at *mark when given
void colour_bar(Scene& s, float bx, float by0, float by1, float bw, float lo, float hi, float fs,
                const std::string& label, const float* mark);

LandscapeGeometry landscape_scene(const Landscape& landscape, const LandscapeLabels& labels,
                                  Renderer& renderer, Scene& out);

}  // namespace camx::render
