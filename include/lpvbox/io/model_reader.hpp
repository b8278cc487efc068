#pragma once
/// @file
/// Reading model files (spec/model-format.md, format "lpvbox/1").

#include <lpvbox/model/lpv_system.hpp>

#include <filesystem>
#include <string_view>

namespace lpvbox::io {

/// Parses a model from JSON text. `source` names the origin in messages (usually the file path).
/// @throws InputError whose message is "SOURCE: PATH: expected ..., got ..." for every malformed
///   model (not JSON, wrong shapes, missing or unknown fields, lower > upper, NaN or infinity,
///   empty vertex list, dt <= 0, unknown format, ...).
LpvSystem parse_model(std::string_view json_text, std::string_view source);

/// Reads and parses a model file.
/// @throws InputError when the file cannot be read or is malformed.
LpvSystem read_model_file(const std::filesystem::path& path);

}  // namespace lpvbox::io
