// The CAM network's weights (SPEC section 2), loaded from and saved to the reference
// state-dict layout. A CamModel is immutable once built and shared by every thread.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/io/safetensors.h"
#include "core/nn/layers.h"

namespace camx {

struct CamModel {
  // sizes first
  int hidden = 0;          // H
  int layers = 0;          // K message-passing layers
  int edge_dim = 0;        // E
  int action_dim = 0;      // A
  float threshold = 0.0f;  // admissible: phi > threshold
  // the settings with a threshold of their own (metadata `threshold.<setting>`, written by
  // `camx calibrate --per-task`); every other setting uses `threshold`
  std::map<std::string, float> setting_threshold;
  std::string env;
  std::map<std::string, std::string> metadata;

  // the threshold of a run in `setting`
  float threshold_in(const std::string& setting) const {
    auto it = setting_threshold.find(setting);
    return it == setting_threshold.end() ? threshold : it->second;
  }
  // how a run in `setting` came by its threshold, for its report: "" when the model has one
  // threshold, else "the model's for <setting>" or "the model's default"
  std::string threshold_source(const std::string& setting) const {
    if (setting_threshold.empty()) return "";
    return setting_threshold.count(setting) ? "the model's for " + setting : "the model's default";
  }

  Mlp2 embed;                  // node embedding, input one-hot (3)
  Mlp2 edge_embed;             // edge embedding, input (E)
  std::vector<Mlp2> fx;        // (K) message networks, one per layer, shared by both edge types
  std::vector<Mlp2> edge_mlp;  // (K) edge updates on [n_e, m_receiver]
  Mlp2 field;                  // head on [h, a]

  // derived once by finalize()
  VecF m0;                      // (H) embedding of an agent node, input [1, 0, 0]
  std::vector<MatR> edge_wn_t;  // (K) (H x H): transposed n-part of edge_mlp[k].l0
  std::vector<MatR> edge_wm_t;  // (K) (H x H): transposed m-part of edge_mlp[k].l0
  MatR field_wh_t;              // (H x H): transposed h-part of field.l0
  MatR field_wa;                // (H x A): the a-part of field.l0
  VecF field_w2;                // (H) field.l2 weights
  float field_b2 = 0.0f;

  // number of distinct parameters (the shared fx counted once)
  int64_t parameter_count() const;
  // computes the derived members from the weights
  void finalize();
};

// Shared by the model files: one expected tensor, the metadata checks, the tensor set check
// (every key present, F32, the shape, finite; no key outside the network), errors naming the
// file and key.
struct TensorSpec {
  std::string key;
  std::vector<int64_t> shape;
};
// the four tensors of a two-layer MLP in -> hid -> out under prefix (.0/.2 .weight/.bias)
void push_mlp(std::vector<TensorSpec>& specs, const std::string& prefix, int in, int hid, int out);
Result<int> parse_positive_int(const TensorFile& f, const std::string& path,
                               const std::string& key);
// the network sizes every model file's metadata gives: hidden, layers, edge_dim, action_dim
struct NetSizes {
  int hidden = 0, layers = 0, edge_dim = 0, action_dim = 0;
};
Result<NetSizes> parse_net_sizes(const TensorFile& f, const std::string& path);
// the metadata's `threshold.<setting>` keys => (setting, threshold), each a finite number
Result<std::map<std::string, float>> parse_setting_thresholds(const TensorFile& f,
                                                              const std::string& path);

Status parse_threshold_and_env(const TensorFile& f, const std::string& path, float& threshold,
                               std::string& env);
Status check_tensor_set(const TensorFile& f, const std::string& path,
                        const std::vector<TensorSpec>& specs, const std::string& network);

// Loads and validates a CAM file: every key, dtype and shape against the metadata (hidden,
// layers, edge_dim, action_dim, threshold), finite weights, identical fx copies.
Result<CamModel> load_cam_model(const std::string& path);
Result<CamModel> cam_model_from_tensors(const TensorFile& file, const std::string& path);

// The reference state-dict layout of a model (the fx networks stored under both type names).
TensorFile cam_model_to_tensors(const CamModel& model);

// A model with PyTorch's default Linear initialisation (uniform +-1/sqrt(fan_in)) drawn from
// a seeded stream.
CamModel make_random_cam_model(int hidden, int layers, int edge_dim, int action_dim, uint64_t seed,
                               const std::string& env = "car", float threshold = 0.0f);

}  // namespace camx
