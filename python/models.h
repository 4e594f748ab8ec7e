// The `camx` Python module's models: a CAM or MLP CAM loaded from a model file.
#pragma once

#include "python/common.h"

namespace camx::python {

struct Model {
  std::string path;
  std::optional<CamModel> cam;
  std::optional<MlpCam> mlp;

  const std::map<std::string, std::string>& metadata() const {
    return cam ? cam->metadata : mlp->metadata;
  }
};

}  // namespace camx::python
