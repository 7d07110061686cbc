#pragma once
/// \file json_io.h
/// The native file format, `*.tspline.json`: human-readable, versioned JSON (docs/file_format.md,
/// schema docs/tspline.schema.json). Doubles are written in shortest round-trip form, so a model
/// read back is bit-identical. Read errors name the file, the JSON pointer and the reason.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "loftsman/io/model.h"

namespace loftsman {

/// The format identifier and the version this build writes (and the newest it reads).
inline constexpr const char* kFormatName = "loftsman.tspline";
inline constexpr int kFormatVersion = 1;

/// \throw IoError (file label, line or JSON pointer, reason) on malformed input, and on
/// topology that is not a T-mesh. Semantic problems (Rule 1 and so on) are left to validate().
Model parse_model(std::string_view text, const std::string& file_label = "<input>");

/// Any JSON document, strictly: a key twice in one object is an error (nlohmann's own parser keeps
/// the last), as is a number out of the range of a double. \throw IoError naming the file, the
/// line and column or the JSON pointer.
nlohmann::json parse_json_strict(std::string_view text, const std::string& file_label);
Model read_model(const std::filesystem::path& path);

/// Pretty JSON text of the model.
std::string to_json_string(const Model& m);
/// Atomic write of to_json_string(m). \throw IoError
void write_model(const Model& m, const std::filesystem::path& path);

}  // namespace loftsman
