// Figures of the single-agent worlds: the max-phi, min-phi and admissible-fraction maps over
// the positions (the other state variables fixed) side by side, the rectangles, the level set
// max phi = threshold (where the admissible set becomes empty), and a trajectory on top.
#pragma once

#include <string>

#include "core/train/single_cam.h"
#include "render/scene.h"

namespace camx::render {

struct SingleMapsLabels {
  std::string title, subtitle;
  float threshold = 0.0f;
};

// world x => pixel column of panel p, and back, as the figure lays them out
struct MapPanelBox {
  float x = 0, y = 0, size = 0;  // top-left corner and side in pixels
};

// fills s (width x height) and returns the three panels' boxes (max, min, admissible)
std::vector<MapPanelBox> single_maps_scene(const SingleMaps& maps, const SingleWorld& world,
                                           const SingleEpisode* trajectory,
                                           const SingleMapsLabels& labels, Scene& s);

}  // namespace camx::render
