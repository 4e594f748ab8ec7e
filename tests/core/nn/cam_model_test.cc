#include "core/nn/cam_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "test_util.h"

namespace camx {

namespace {

// writes a modified copy of a small random model's tensor file and loads it back
Result<CamModel> load_modified(void (*edit)(TensorFile&)) {
  TensorFile f = cam_model_to_tensors(make_random_cam_model(8, 2, 9, 1, 3));
  edit(f);
  const std::string path = test::temp_dir("cam") + "/m.safetensors";
  EXPECT_TRUE(write_safetensors(path, f).ok());
  return load_cam_model(path);
}

void expect_error(const Result<CamModel>& r, const std::string& needle) {
  ASSERT_FALSE(r.ok()) << "expected a refusal mentioning " << needle;
  EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("m.safetensors"), std::string::npos) << r.error().message;
}

}  // namespace

TEST(CamModel, RandomModelRoundTripsThroughTheReferenceLayout) {
  auto r = load_modified([](TensorFile&) {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  const CamModel orig = make_random_cam_model(8, 2, 9, 1, 3);
  EXPECT_EQ(r->hidden, 8);
  EXPECT_EQ(r->layers, 2);
  EXPECT_EQ(r->parameter_count(), orig.parameter_count());
  EXPECT_EQ(r->field.l0.w, orig.field.l0.w);
  EXPECT_EQ(r->m0, orig.m0);
}

TEST(CamModel, RefusesMissingKeysShapesAndBadValues) {
  expect_error(load_modified([](TensorFile& f) { f.tensors.erase("field.2.bias"); }),
               "'field.2.bias' is missing");
  expect_error(
      load_modified([](TensorFile& f) {
        f.tensors["edge_embed.0.weight"] = Tensor{"F32", {8, 7}, std::vector<float>(56), {}};
      }),
      "'edge_embed.0.weight' has shape [8, 7], expected [8, 9]");
  expect_error(load_modified([](TensorFile& f) { f.tensors["embed.0.bias"].data[3] = NAN; }),
               "'embed.0.bias' holds NaN or Inf");
  expect_error(
      load_modified([](TensorFile& f) { f.tensors["edge_mlps.1.2.weight"].data[0] = INFINITY; }),
      "'edge_mlps.1.2.weight' holds NaN or Inf");
  expect_error(load_modified([](TensorFile& f) { f.metadata.erase("hidden"); }),
               "'hidden' is missing");
  expect_error(
      load_modified([](TensorFile& f) { f.metadata.insert_or_assign("layers", std::string("3")); }),
      "'convs.2.convs.agent__a_near_a__agent.fx.0.weight' is missing");
  expect_error(load_modified(
                   [](TensorFile& f) { f.metadata.insert_or_assign("hidden", std::string("16")); }),
               "expected [16, 3]");
  expect_error(load_modified([](TensorFile& f) {
                 f.metadata.insert_or_assign("threshold", std::string("abc"));
               }),
               "'threshold' is 'abc'");
  expect_error(load_modified([](TensorFile& f) {
                 f.tensors["extra.weight"] = Tensor{"F32", {1}, {0}, {}};
               }),
               "'extra.weight' is not part of the CAM network");
  expect_error(load_modified([](TensorFile& f) {
                 f.tensors["convs.1.convs.obstacle__o_near_a__agent.fx.2.bias"].data[0] += 1;
               }),
               "differs from");
}

TEST(CamModel, LoadsTheReferenceCarModel) {
  CAMX_REQUIRE_REFERENCE(path, "models/car_v125.safetensors");
  auto r = load_cam_model(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->env, "car");
  EXPECT_EQ(r->hidden, 128);
  EXPECT_EQ(r->layers, 3);
  EXPECT_EQ(r->edge_dim, 9);
  EXPECT_EQ(r->action_dim, 1);
  EXPECT_FLOAT_EQ(r->threshold, 0.02f);
  EXPECT_EQ(r->parameter_count(), 298881);
}

TEST(CamModel, RefusesATruncatedReferenceFile) {
  CAMX_REQUIRE_REFERENCE(path, "models/car_v125.safetensors");
  const std::string bytes = test::read_text(path);
  const std::string cut = test::temp_dir("cam") + "/m.safetensors";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  auto r = load_cam_model(cut);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("truncated"), std::string::npos) << r.error().message;
}

}  // namespace camx
