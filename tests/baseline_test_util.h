// What the learned baselines' tests share: their networks and models as flat lists of values,
// and the check of a network's analytic gradient against central differences of a loss.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/policy/baseline_model.h"
#include "core/train/train_config.h"

namespace camx::test {

inline std::vector<float> flat_of(const RlNetParams<float>& p) {
  std::vector<float> v;
  p.for_each([&](const auto& a) { v.insert(v.end(), a.data(), a.data() + a.size()); });
  return v;
}

// every value of a model file's tensors, in key order
inline std::vector<float> weights(const BaselineModel& m) {
  std::vector<float> v;
  for (const auto& [k, t] : baseline_model_to_tensors(m).tensors)
    v.insert(v.end(), t.data.begin(), t.data.end());
  return v;
}

// cfg with another seed, starting from model's weights as the config key init would (file names
// the file they came from)
inline TrainConfig starting_from(TrainConfig cfg, const BaselineModel& model,
                                 const std::string& file, uint64_t seed) {
  cfg.seed = seed;
  cfg.baseline_init = std::make_shared<const BaselineModel>(model);
  cfg.init_file = file;
  return cfg;
}

// every `stride`-th parameter of net: grad's value against the central difference (step 1e-3)
// of loss(); at least three of them with a difference above 1e-4
template <class Loss>
void expect_gradients_match(RlNetParams<float>& net, const RlNetParams<float>& grad, Loss&& loss,
                            size_t stride, const std::string& label) {
  std::vector<float*> values;
  net.for_each([&](auto& a) {
    for (Eigen::Index i = 0; i < a.size(); ++i) values.push_back(a.data() + i);
  });
  const std::vector<float> analytic = flat_of(grad);
  int compared = 0, nonzero = 0;
  for (size_t i = 0; i < values.size(); i += stride) {
    const float keep = *values[i], eps = 1e-3f;
    *values[i] = keep + eps;
    const double hi = loss();
    *values[i] = keep - eps;
    const double lo = loss();
    *values[i] = keep;
    const double fd = (hi - lo) / (2.0 * eps);
    EXPECT_NEAR(analytic[i], fd, 2e-3 + 2e-2 * std::abs(fd)) << label << " " << i;
    ++compared;
    nonzero += std::abs(fd) > 1e-4;
  }
  EXPECT_GE(nonzero, 3) << label << " of " << compared;
}

}  // namespace camx::test
