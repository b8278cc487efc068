#pragma once
/// @file
/// Writing outputs so that nothing half-written is ever left behind.

#include <filesystem>
#include <string_view>

namespace lpvbox::io {

/// Writes `content` to a temporary file beside `path`, then renames it over `path`.
/// @throws InputError naming the path when it cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace lpvbox::io
