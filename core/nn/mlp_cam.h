// The CAM of the single-agent worlds (SPEC section 5, point world): no graph, an MLP on the
// state's features and the action,
//   phi(x, a) = Lin(H,1)(ReLU(Lin(H,H)(ReLU(Lin(F+A,H)([f(x), a]))))),
// its batched forward and reverse passes (templated on the scalar, so that tests can compare
// the float code with finite differences in double), and its safetensors file (keys
// `net.{0,2,4}.{weight,bias}`, the layout of a PyTorch nn.Sequential).
#pragma once

#include <map>
#include <string>

#include "core/base/result.h"
#include "core/io/safetensors.h"
#include "core/nn/cam_backprop.h"

namespace camx {

template <class T>
struct MlpParams : ParamSet<MlpParams<T>> {
  int input_dim = 0, action_dim = 0, hidden = 0;  // F, A, H
  LinearT<T> l0, l1, l2;                          // (H x (F+A)), (H x H), (1 x H)

  template <class P, class F>
  static void visit(P& p, F& f) {
    for (auto* l : {&p.l0, &p.l1, &p.l2}) {
      f(l->w);
      f(l->b);
    }
  }
};

template <class T>
MlpParams<T> cast_params(const MlpParams<float>& p);

struct MlpCam {
  std::string env;
  float threshold = 0.0f;  // admissible: phi > threshold
  std::map<std::string, std::string> metadata;
  MlpParams<float> p;
};

// The forward pass of a batch of rows [f, a] with what the reverse pass needs.
template <class T>
struct MlpTape {
  MatT<T> x;       // (n x (F+A))
  MatT<T> z0, z1;  // (n x H) pre-activations
  VecT<T> phi;     // (n)
};

template <class T>
MlpTape<T> mlp_record(const MlpParams<T>& p, const MatT<T>& x);

// the gradient of sum_i dphi[i] * phi[i] added into grad
template <class T>
void mlp_backward(const MlpParams<T>& p, const MlpTape<T>& tape, const VecT<T>& dphi,
                  MlpParams<T>& grad);

// per-thread buffers of mlp_cam_phi
struct MlpScratch {
  MatR z0, z1;
};

// phi of n candidate actions (n x A) at one state with features f (F) into out (n): the
// state part of the first layer is computed once
void mlp_cam_phi(const MlpParams<float>& p, const float* f, const float* actions, int n, float* out,
                 MlpScratch& scratch);

// PyTorch's default Linear initialisation from a seeded stream
MlpCam make_random_mlp_cam(int input_dim, int action_dim, int hidden, uint64_t seed,
                           const std::string& env, float threshold = 0.0f);

TensorFile mlp_cam_to_tensors(const MlpCam& m);
// every key, dtype, shape and the metadata (kind mlp, env, input_dim, action_dim, hidden,
// threshold) checked; errors name the file and key
Result<MlpCam> mlp_cam_from_tensors(const TensorFile& file, const std::string& path);
Result<MlpCam> load_mlp_cam(const std::string& path);

}  // namespace camx
