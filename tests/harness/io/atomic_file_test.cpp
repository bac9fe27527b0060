#include "geoloc/harness/io/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace geoloc::harness {
namespace {

TEST(AtomicFile, WritesWholeAndLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "geoloc_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "out.json").string();
  WriteFileAtomically(path, "{\"a\": 1}\n");
  std::ifstream in(path);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "{\"a\": 1}\n");
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, MissingDirectoryIsAClearError) {
  try {
    WriteFileAtomically("/nonexistent-geoloc-dir/x.json", "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-geoloc-dir"), std::string::npos);
  }
}

}  // namespace
}  // namespace geoloc::harness
