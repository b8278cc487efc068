#include <lpvbox/errors.hpp>
#include <lpvbox/io/atomic_file.hpp>

#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <system_error>

namespace lpvbox::io {

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path target = path.has_parent_path() ? path : fs::path(".") / path;
  std::random_device entropy;
  const fs::path temporary =
      target.parent_path() /
      ("." + target.filename().string() + ".tmp" + std::to_string(entropy() % 1000000U));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw InputError(path.string() + ": cannot write output (" + std::strerror(errno) + ")");
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw InputError(path.string() + ": writing the output failed");
    }
  }
  std::error_code error;
  fs::rename(temporary, target, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw InputError(path.string() + ": cannot replace the output (" + error.message() + ")");
  }
}

}  // namespace lpvbox::io
