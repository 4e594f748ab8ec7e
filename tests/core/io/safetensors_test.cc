#include "core/io/safetensors.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "test_util.h"

namespace camx {

namespace {

std::string write_raw(const std::string& dir, const std::string& name, const std::string& header,
                      size_t data_bytes) {
  const std::string path = dir + "/" + name;
  std::ofstream out(path, std::ios::binary);
  const uint64_t n = header.size();
  out.write(reinterpret_cast<const char*>(&n), 8);
  out << header;
  out << std::string(data_bytes, '\0');
  return path;
}

TensorFile sample() {
  TensorFile f;
  f.tensors["a"] = Tensor{"F32", {2, 3}, {1, 2, 3, 4, 5, 6}, {}};
  f.tensors["b"] = Tensor{"F32", {1}, {-0.5f}, {}};
  f.metadata["env"] = "car";
  return f;
}

}  // namespace

TEST(Safetensors, RoundTrip) {
  const std::string dir = test::temp_dir("st");
  ASSERT_TRUE(write_safetensors(dir + "/m.safetensors", sample()).ok());
  auto r = read_safetensors(dir + "/m.safetensors");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->tensors.at("a").shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(r->tensors.at("a").data, (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(r->tensors.at("b").data, (std::vector<float>{-0.5f}));
  EXPECT_EQ(r->metadata.at("env"), "car");
}

TEST(Safetensors, TruncatedFileIsRefusedNamingTheKey) {
  const std::string dir = test::temp_dir("st");
  const std::string path = dir + "/m.safetensors";
  ASSERT_TRUE(write_safetensors(path, sample()).ok());
  std::string bytes = test::read_text(path);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 4);
  auto r = read_safetensors(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(path), std::string::npos);
  EXPECT_NE(r.error().message.find("truncated"), std::string::npos);
  EXPECT_NE(r.error().message.find("'b'"), std::string::npos) << r.error().message;
}

TEST(Safetensors, ShortAndLyingHeadersAreRefused) {
  const std::string dir = test::temp_dir("st");
  {
    std::ofstream(dir + "/short.safetensors", std::ios::binary) << "abc";
    auto r = read_safetensors(dir + "/short.safetensors");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("truncated"), std::string::npos);
  }
  {
    // header length far beyond the file
    const std::string path = dir + "/long.safetensors";
    std::ofstream out(path, std::ios::binary);
    const uint64_t n = 1ull << 40;
    out.write(reinterpret_cast<const char*>(&n), 8);
    out << "{}";
    out.close();
    auto r = read_safetensors(path);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("exceeds the file size"), std::string::npos);
  }
  {
    // a PyTorch .pt file (torch.save's zip archive): named, with the way to convert it
    const std::string path = dir + "/model.pt";
    std::ofstream(path, std::ios::binary) << std::string("PK\x03\x04", 4) << std::string(60, '\0');
    auto r = read_safetensors(path);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("model.pt: a zip archive, as torch.save writes"),
              std::string::npos)
        << r.error().message;
    EXPECT_NE(r.error().message.find("camx.save_model("), std::string::npos);
  }
  {
    auto r = read_safetensors(write_raw(dir, "json.safetensors", "{not json", 0));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("not valid JSON"), std::string::npos);
  }
  {
    // the byte range disagrees with dtype and shape
    auto r = read_safetensors(write_raw(
        dir, "size.safetensors", R"({"w":{"dtype":"F32","shape":[4],"data_offsets":[0,12]}})", 12));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("'w'"), std::string::npos);
    EXPECT_NE(r.error().message.find("need 16"), std::string::npos) << r.error().message;
  }
  {
    auto r = read_safetensors(write_raw(
        dir, "dtype.safetensors", R"({"w":{"dtype":"Q4","shape":[4],"data_offsets":[0,16]}})", 16));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("unknown dtype 'Q4'"), std::string::npos);
  }
  {
    auto r = read_safetensors(write_raw(dir, "overlap.safetensors",
                                        R"({"u":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                                        R"("v":{"dtype":"F32","shape":[2],"data_offsets":[4,12]}})",
                                        12));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("overlap"), std::string::npos);
  }
  {
    // bytes no tensor claims: after the last tensor, or between two
    const std::string path = dir + "/trailing.safetensors";
    ASSERT_TRUE(write_safetensors(path, sample()).ok());
    std::ofstream(path, std::ios::binary | std::ios::app) << "junk";
    auto r = read_safetensors(path);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("4 bytes after the last tensor's data"), std::string::npos)
        << r.error().message;
    r = read_safetensors(write_raw(dir, "hole.safetensors",
                                   R"({"u":{"dtype":"F32","shape":[1],"data_offsets":[0,4]},)"
                                   R"("v":{"dtype":"F32","shape":[1],"data_offsets":[8,12]}})",
                                   12));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("'v': its data begins at byte 8"), std::string::npos)
        << r.error().message;
  }
  {
    auto r = read_safetensors(dir + "/missing.safetensors");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("cannot read the model file"), std::string::npos);
  }
}

}  // namespace camx
