// Reverse-mode gradients of the CAM network (SPEC section 2) over batches of graphs, for
// training. Templated on the scalar so that tests can check the float code against finite
// differences in double precision.
#pragma once

#include "core/nn/cam_model.h"
#include "core/nn/gnn_backprop.h"

namespace camx {

// The trainable parameters: the body and the head (field), or their gradients.
template <class T>
struct CamParams : GnnParams<T>, ParamSet<CamParams<T>> {
  int action_dim = 0;
  Mlp2T<T> field;

  // the arrays in the flat parameter layout: the body's, then the head's
  template <class P, class F>
  static void visit(P& p, F& f) {
    GnnParams<T>::visit_body(p, f);
    GnnParams<T>::visit_mlp(p.field, f);
  }
};

CamParams<float> params_of(const CamModel& model);
template <class T>
CamParams<T> cast_params(const CamParams<float>& p);
// writes parameters back into a model (weights, derived members), metadata kept
void set_params(CamModel& model, const CamParams<float>& p);

// The forward pass of one batch with everything its backward pass needs.
template <class T>
struct CamTape {
  GnnTape<T> body;
  MatT<T> xa, y;  // (G x (H+A)), (G x H) head input and pre-activation
  VecT<T> phi;    // (G) the output
};

// the forward pass: tape.phi holds phi of every graph of the batch (n_graphs)
template <class T>
CamTape<T> cam_record(const CamParams<T>& p, const GraphBatch& batch);

// phi of every graph of the batch (n_graphs).
template <class T>
VecT<T> cam_forward(const CamParams<T>& p, const GraphBatch& batch);

// the gradient of sum_g dphi[g] * phi[g] added into grad, from a recorded forward pass
template <class T>
void cam_backward(const CamParams<T>& p, const CamTape<T>& tape, const VecT<T>& dphi,
                  CamParams<T>& grad);

}  // namespace camx
