// Save/load of named parameter sets: round trip, truncation and mismatch errors, all-or-nothing;
// atomic writes leave the old file and no temporary behind when the writer throws.
#include "agents/nn/serialize.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "agents/nn/layers.h"

namespace ocean::nn {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("ocean_serialize_" + name)).string();
}

std::string error_of(const std::string& path, const ParamList<float>& params) {
  try {
    load_params(path, params);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Serialize, RoundTripIsExact) {
  Rng rng(1);
  Mlp<float> a({4, 8, 2}, Activation::kRelu, rng, "net"),
      b({4, 8, 2}, Activation::kRelu, rng, "net");
  const std::string path = temp_path("roundtrip");
  save_params(path, a.params());
  load_params(path, b.params());
  for (size_t i = 0; i < a.params().size(); ++i)
    EXPECT_EQ(a.params()[i]->value, b.params()[i]->value);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::remove(path.c_str());
}

TEST(Serialize, TruncatedFileNamesTheParameterAndChangesNothing) {
  Rng rng(2);
  Mlp<float> a({4, 8, 2}, Activation::kRelu, rng, "net"),
      b({4, 8, 2}, Activation::kRelu, rng, "net");
  const std::string path = temp_path("truncated");
  save_params(path, a.params());
  const auto full = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, full - 4);  // cut into the last parameter, net.1.bias
  const Matrix<float> before = b.params()[0]->value;
  const std::string err = error_of(path, b.params());
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  EXPECT_NE(err.find("net.1.bias"), std::string::npos) << err;
  EXPECT_EQ(b.params()[0]->value, before);  // nothing partially loaded
  std::filesystem::resize_file(path, 20);   // cut into the header
  EXPECT_NE(error_of(path, b.params()).find("truncated header"), std::string::npos);
  std::remove(path.c_str());
}

TEST(Serialize, MismatchedShapeOrNameIsAnError) {
  Rng rng(3);
  Mlp<float> a({4, 8, 2}, Activation::kRelu, rng, "net");
  Mlp<float> wide({4, 9, 2}, Activation::kRelu, rng, "net");
  Mlp<float> other({4, 8, 2}, Activation::kRelu, rng, "pi");
  const std::string path = temp_path("mismatch");
  save_params(path, a.params());
  const std::string shape_err = error_of(path, wide.params());
  EXPECT_NE(shape_err.find("'net.0.weight' has shape (4, 8), expected (4, 9)"), std::string::npos)
      << shape_err;
  const std::string name_err = error_of(path, other.params());
  EXPECT_NE(name_err.find("'net.0.weight' found where 'pi.0.weight'"), std::string::npos)
      << name_err;
  std::ofstream(path) << "garbage";
  EXPECT_NE(error_of(path, a.params()).find("bad magic"), std::string::npos);
  EXPECT_NE(error_of(temp_path("missing"), a.params()).find("cannot open"), std::string::npos);
  std::remove(path.c_str());
}

TEST(Serialize, AtomicWriteKeepsTheOldFileWhenTheWriterThrows) {
  const std::string path = temp_path("atomic");
  write_file_atomic(path, [](std::ostream& out) { out << "old"; });
  EXPECT_THROW(write_file_atomic(path,
                                 [](std::ostream& out) {
                                   out << "half";
                                   throw std::runtime_error("writer failed");
                                 }),
               std::runtime_error);
  std::ifstream in(path);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "old");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::remove(path.c_str());
}

}  // namespace
}  // namespace ocean::nn
