#include "loftsman/io_occt/cad_format.h"

#include "loftsman/core/errors.h"
#include "loftsman/io_occt/occt_session.h"

namespace loftsman {

CadFormat cad_format_from_path(const std::filesystem::path& path) {
  const std::string ext = occt_detail::lower(path.extension().string());
  if (ext == ".igs" || ext == ".iges") return CadFormat::kIges;
  if (ext == ".stp" || ext == ".step") return CadFormat::kStep;
  throw InvalidInput(path.string() + ": unknown CAD file extension \"" + path.extension().string() +
                     "\": use .igs or .iges for IGES, .stp or .step for STEP");
}

}  // namespace loftsman
