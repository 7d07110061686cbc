#pragma once
/// \file atomic_file.h
/// Atomic file writes: the contents go to a temporary file beside the target, are flushed to disk,
/// then renamed over it, so a crash or a full disk never leaves a half-written file. A temporary
/// left by a writer that was killed outright (its process gone) is removed by the next write of
/// the same file.

#include <filesystem>
#include <string>
#include <string_view>

namespace loftsman {

/// \throw IoError naming the file and the system's reason.
void write_file_atomic(const std::filesystem::path& path, std::string_view contents);

/// \throw IoError if the file cannot be read.
std::string read_file(const std::filesystem::path& path);

}  // namespace loftsman
