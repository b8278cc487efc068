#include <lpvbox/errors.hpp>
#include <lpvbox/io/atomic_file.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace lpvbox::io {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, WritesAndReplacesLeavingNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "lpvbox-atomic-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "out.txt";
  write_file_atomically(file, "first");
  write_file_atomically(file, "second");
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, UnwritableDirectoryIsAnInputErrorNamingThePath) {
  EXPECT_THAT([] { write_file_atomically("/nonexistent-dir/out.json", "x"); },
              testing::ThrowsMessage<InputError>(
                  testing::ContainsRegex("/nonexistent-dir/out.json: cannot write output")));
}

}  // namespace
}  // namespace lpvbox::io
