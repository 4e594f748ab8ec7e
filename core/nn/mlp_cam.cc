#include "core/nn/mlp_cam.h"

#include <cstdio>

#include "core/base/rng.h"
#include "core/nn/cam_model.h"

namespace camx {

namespace {

const char* const kKeys[3] = {"net.0", "net.2", "net.4"};

void relu_in_place(MatR& z) {
  float* d = z.data();
  for (Eigen::Index i = 0; i < z.size(); ++i) d[i] = d[i] > 0.0f ? d[i] : 0.0f;
}

}  // namespace

template <class T>
MlpParams<T> cast_params(const MlpParams<float>& p) {
  MlpParams<T> c;
  c.input_dim = p.input_dim;
  c.action_dim = p.action_dim;
  c.hidden = p.hidden;
  c.l0 = cast_linear<T>(p.l0);
  c.l1 = cast_linear<T>(p.l1);
  c.l2 = cast_linear<T>(p.l2);
  return c;
}

template <class T>
MlpTape<T> mlp_record(const MlpParams<T>& p, const MatT<T>& x) {
  MlpTape<T> t;
  t.x = x;
  t.z0 = lin(p.l0, x);
  t.z1 = lin(p.l1, relu(t.z0));
  t.phi = lin(p.l2, relu(t.z1)).col(0);
  return t;
}

template <class T>
void mlp_backward(const MlpParams<T>& p, const MlpTape<T>& t, const VecT<T>& dphi,
                  MlpParams<T>& g) {
  const MatT<T> dout = dphi;  // (n x 1)
  MatT<T> dh1, dh0;
  lin_back(p.l2, relu(t.z1), dout, g.l2, &dh1);
  lin_back(p.l1, relu(t.z0), relu_back(t.z1, dh1), g.l1, &dh0);
  lin_back<T>(p.l0, t.x, relu_back(t.z0, dh0), g.l0, nullptr);
}

void mlp_cam_phi(const MlpParams<float>& p, const float* f, const float* actions, int n, float* out,
                 MlpScratch& s) {
  const int F = p.input_dim, A = p.action_dim, H = p.hidden;
  const Eigen::Map<const VecF> fv(f, F);
  const VecF base = p.l0.w.leftCols(F) * fv + p.l0.b;
  const Eigen::Map<const MatR> a(actions, n, A);
  s.z0.resize(n, H);
  s.z0.noalias() = a * p.l0.w.rightCols(A).transpose();
  s.z0.rowwise() += base.transpose();
  relu_in_place(s.z0);
  s.z1.resize(n, H);
  s.z1.noalias() = s.z0 * p.l1.w.transpose();
  s.z1.rowwise() += p.l1.b.transpose();
  relu_in_place(s.z1);
  Eigen::Map<VecF> phi(out, n);
  phi.noalias() = s.z1 * p.l2.w.row(0).transpose();
  phi.array() += p.l2.b[0];
}

MlpCam make_random_mlp_cam(int input_dim, int action_dim, int hidden, uint64_t seed,
                           const std::string& env, float threshold) {
  MlpCam m;
  m.env = env;
  m.threshold = threshold;
  m.p.input_dim = input_dim;
  m.p.action_dim = action_dim;
  m.p.hidden = hidden;
  Stream rng(seed, 0, 0, 0, StreamPurpose::kTrain);
  init_linear(m.p.l0, input_dim + action_dim, hidden, rng);
  init_linear(m.p.l1, hidden, hidden, rng);
  init_linear(m.p.l2, hidden, 1, rng);
  return m;
}

TensorFile mlp_cam_to_tensors(const MlpCam& m) {
  TensorFile f;
  const LinearT<float>* ls[3] = {&m.p.l0, &m.p.l1, &m.p.l2};
  for (int k = 0; k < 3; ++k) {
    const LinearT<float>& l = *ls[k];
    Tensor w{"F32", {l.w.rows(), l.w.cols()}, {}, {}};
    w.data.assign(l.w.data(), l.w.data() + l.w.size());
    Tensor b{"F32", {l.b.size()}, {}, {}};
    b.data.assign(l.b.data(), l.b.data() + l.b.size());
    f.tensors[std::string(kKeys[k]) + ".weight"] = std::move(w);
    f.tensors[std::string(kKeys[k]) + ".bias"] = std::move(b);
  }
  f.metadata = m.metadata;
  f.metadata["kind"] = "mlp";
  f.metadata["env"] = m.env;
  f.metadata["input_dim"] = std::to_string(m.p.input_dim);
  f.metadata["action_dim"] = std::to_string(m.p.action_dim);
  f.metadata["hidden"] = std::to_string(m.p.hidden);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", m.threshold);
  f.metadata["threshold"] = buf;
  return f;
}

Result<MlpCam> mlp_cam_from_tensors(const TensorFile& f, const std::string& path) {
  auto kind = f.metadata.find("kind");
  if (kind == f.metadata.end() || kind->second != "mlp") {
    return Error{path + ": metadata key 'kind' is '" +
                 (kind == f.metadata.end() ? std::string("(missing)") : kind->second) +
                 "', expected 'mlp' (a single-agent CAM; swarm CAMs are graph networks)"};
  }
  MlpCam m;
  auto F = parse_positive_int(f, path, "input_dim");
  if (!F) return F.error();
  auto A = parse_positive_int(f, path, "action_dim");
  if (!A) return A.error();
  auto H = parse_positive_int(f, path, "hidden");
  if (!H) return H.error();
  if (auto st = parse_threshold_and_env(f, path, m.threshold, m.env); !st) return st.error();
  m.metadata = f.metadata;
  m.p.input_dim = *F;
  m.p.action_dim = *A;
  m.p.hidden = *H;
  const int64_t in = *F + *A, hid = *H;
  const std::vector<TensorSpec> specs = {{"net.0.weight", {hid, in}},  {"net.0.bias", {hid}},
                                         {"net.2.weight", {hid, hid}}, {"net.2.bias", {hid}},
                                         {"net.4.weight", {1, hid}},   {"net.4.bias", {1}}};
  if (auto st = check_tensor_set(f, path, specs, "MLP CAM"); !st) return st.error();
  LinearT<float>* ls[3] = {&m.p.l0, &m.p.l1, &m.p.l2};
  for (int k = 0; k < 3; ++k) {
    const Tensor& w = f.tensors.at(std::string(kKeys[k]) + ".weight");
    const Tensor& b = f.tensors.at(std::string(kKeys[k]) + ".bias");
    ls[k]->w = Eigen::Map<const MatT<float>>(w.data.data(), w.shape[0], w.shape[1]);
    ls[k]->b = Eigen::Map<const VecT<float>>(b.data.data(), b.shape[0]);
  }
  return m;
}

Result<MlpCam> load_mlp_cam(const std::string& path) {
  auto file = read_safetensors(path);
  if (!file) return file.error();
  return mlp_cam_from_tensors(*file, path);
}

template struct MlpParams<float>;
template struct MlpParams<double>;
template MlpParams<double> cast_params<double>(const MlpParams<float>&);
template MlpTape<float> mlp_record(const MlpParams<float>&, const MatT<float>&);
template MlpTape<double> mlp_record(const MlpParams<double>&, const MatT<double>&);
template void mlp_backward(const MlpParams<float>&, const MlpTape<float>&, const VecT<float>&,
                           MlpParams<float>&);
template void mlp_backward(const MlpParams<double>&, const MlpTape<double>&, const VecT<double>&,
                           MlpParams<double>&);

}  // namespace camx
