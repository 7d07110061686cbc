#pragma once
/// \file cad_format.h
/// The CAD exchange formats of the OpenCASCADE adapter (io_occt/cad_export.h, cad_import.h), as
/// a file's extension names them.

#include <filesystem>

namespace loftsman {

enum class CadFormat { kIges, kStep };
/// From the extension: .igs/.iges or .stp/.step (case-insensitive). \throw InvalidInput otherwise.
CadFormat cad_format_from_path(const std::filesystem::path& path);

}  // namespace loftsman
