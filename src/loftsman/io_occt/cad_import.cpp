#include "loftsman/io_occt/cad_import.h"

// Import through OpenCASCADE: its IGES or STEP reader with the session unit chosen so that the
// file's coordinates come in unscaled, then each face's surface as a cubic B-spline net
// (io_occt/occt_session.h: every call holds the lock and restores the settings it changed).

#include <fcntl.h>
#include <unistd.h>

#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Geom2d_Curve.hxx>
#include <GeomConvert.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_Surface.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <Precision.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <mutex>
#include <system_error>
#include <utility>

#include "loftsman/core/errors.h"
#include "loftsman/io/isolated.h"
#include "loftsman/io/json_io.h"
#include "loftsman/io_occt/occt_session.h"
#include "loftsman/knots/builders.h"

namespace loftsman {
namespace {

namespace fs = std::filesystem;

// The file exists, is a regular file and can be opened; otherwise an IoError that says which.
void check_readable(const fs::path& path) {
  const FileLocation where{path.string(), 0, ""};
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw IoError(where, "cannot open: no such file");
  if (fs::is_directory(st)) throw IoError(where, "is a directory, not an IGES or STEP file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw IoError(where, "cannot open: " + std::system_category().message(err));
  }
  ::close(fd);
}

// The rectangle of the face surface's own (u, v) that is imported: a B-spline's or Bezier's
// bounds, or the face's parameter bounds on any other surface.
struct UvBox {
  double u0, u1, v0, v1;
};

bool on_box_boundary(const UvBox& b, double u, double v, double tu, double tv) {
  const bool in_u = u >= b.u0 - tu && u <= b.u1 + tu, in_v = v >= b.v0 - tv && v <= b.v1 + tv;
  return in_u && in_v &&
         (std::abs(u - b.u0) <= tu || std::abs(u - b.u1) <= tu || std::abs(v - b.v0) <= tv ||
          std::abs(v - b.v1) <= tv);
}

// True unless the face is bounded by one wire that runs along the box's sides and reaches all
// four of them (a closed loop on the boundary of a rectangle touching every side is the boundary).
bool is_trimmed(const TopoDS_Face& face, const UvBox& box) {
  const double tu = 1e-7 * std::max(box.u1 - box.u0, 1e-300),
               tv = 1e-7 * std::max(box.v1 - box.v0, 1e-300);
  int wires = 0;
  for (TopExp_Explorer w(face, TopAbs_WIRE); w.More(); w.Next()) ++wires;
  if (wires != 1) return true;
  double fu0, fu1, fv0, fv1;
  BRepTools::UVBounds(face, fu0, fu1, fv0, fv1);
  if (std::abs(fu0 - box.u0) > tu || std::abs(fu1 - box.u1) > tu || std::abs(fv0 - box.v0) > tv ||
      std::abs(fv1 - box.v1) > tv)
    return true;
  for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(e.Current());
    double first = 0, last = 0;
    const opencascade::handle<Geom2d_Curve> pc = BRep_Tool::CurveOnSurface(edge, face, first, last);
    if (pc.IsNull() || !std::isfinite(first) || !std::isfinite(last)) return true;
    constexpr int kSamples = 9;
    for (int k = 0; k < kSamples; ++k) {
      const gp_Pnt2d q = pc->Value(first + (last - first) * k / (kSamples - 1));
      if (!on_box_boundary(box, q.X(), q.Y(), tu, tv)) return true;
    }
  }
  return false;
}

std::string type_name(const opencascade::handle<Geom_Surface>& s) {
  std::string n = s->DynamicType()->Name();
  if (n.rfind("Geom_", 0) == 0) n.erase(0, 5);
  return n;
}

struct ImportedFace {
  TensorGrid grid;
  CadFaceInfo info;
  bool cut_to_face = false;  // an unbounded surface imported over the face's extent
};

ImportedFace import_face(const TopoDS_Face& face, int index, const fs::path& path) {
  const FileLocation where{path.string(), 0, ""};
  const std::string name = "face " + std::to_string(index);
  ImportedFace out;
  opencascade::handle<Geom_Surface> s = BRep_Tool::Surface(face);
  if (s.IsNull()) throw IoError(where, name + " has no surface");
  out.info.surface_type = type_name(s);
  out.info.reversed = face.Orientation() == TopAbs_REVERSED;

  opencascade::handle<Geom_Surface> basis = s;
  if (auto t = opencascade::handle<Geom_RectangularTrimmedSurface>::DownCast(s); !t.IsNull())
    basis = t->BasisSurface();
  if (!opencascade::handle<Geom_OffsetSurface>::DownCast(basis).IsNull())
    throw IoError(
        where, name +
                   " is an offset surface, which has no exact B-spline form; convert it to NURBS "
                   "in the CAD system that wrote the file, then export again");

  // B-spline and Bezier surfaces come in whole, with their control nets. Any other surface
  // (plane, cylinder, revolution, ...) has no net to keep: it comes in over the face's parameter
  // rectangle, converted by OpenCASCADE.
  const bool has_net = !opencascade::handle<Geom_BSplineSurface>::DownCast(basis).IsNull() ||
                       !opencascade::handle<Geom_BezierSurface>::DownCast(basis).IsNull();
  UvBox box{};
  opencascade::handle<Geom_BSplineSurface> bs =
      opencascade::handle<Geom_BSplineSurface>::DownCast(s);
  try {
    if (!bs.IsNull()) {
      bs = opencascade::handle<Geom_BSplineSurface>::DownCast(bs->Copy());
      s->Bounds(box.u0, box.u1, box.v0, box.v1);
    } else if (has_net) {
      s->Bounds(box.u0, box.u1, box.v0, box.v1);
      bs = GeomConvert::SurfaceToBSplineSurface(s);
    } else {
      BRepTools::UVBounds(face, box.u0, box.u1, box.v0, box.v1);
      if (!(box.u1 > box.u0) || !(box.v1 > box.v0) || Precision::IsInfinite(box.u0) ||
          Precision::IsInfinite(box.u1) || Precision::IsInfinite(box.v0) ||
          Precision::IsInfinite(box.v1))
        throw IoError(where,
                      name + " (" + out.info.surface_type + ") has no finite parameter range");
      out.cut_to_face = true;
      bs = GeomConvert::SurfaceToBSplineSurface(
          new Geom_RectangularTrimmedSurface(s, box.u0, box.u1, box.v0, box.v1));
    }
  } catch (const Standard_Failure& e) {
    throw IoError(where, name + ": OpenCASCADE cannot convert its " + out.info.surface_type +
                             " surface to a B-spline (" + occt_detail::failure_text(e) + ")");
  }
  if (bs.IsNull())
    throw IoError(where, name + ": OpenCASCADE cannot convert its " + out.info.surface_type +
                             " surface to a B-spline");
  out.info.u_degree = bs->UDegree();
  out.info.v_degree = bs->VDegree();
  if (bs->UDegree() > 3 || bs->VDegree() > 3)
    throw IoError(
        where, name + " is a degree " + std::to_string(bs->UDegree()) + " x " +
                   std::to_string(bs->VDegree()) + " " + out.info.surface_type +
                   "; Loftsman T-splines are bicubic and hold degree 3 or less exactly: reduce the "
                   "surface to degree 3 in the CAD system that wrote the file, then export again");
  out.info.trimmed = is_trimmed(face, box);
  try {
    if (bs->IsUPeriodic()) bs->SetUNotPeriodic();
    if (bs->IsVPeriodic()) bs->SetVNotPeriodic();
    if (bs->UDegree() < 3 || bs->VDegree() < 3) bs->IncreaseDegree(3, 3);  // exact
  } catch (const Standard_Failure& e) {
    throw IoError(
        where, name + ": OpenCASCADE could not make its surface a cubic non-periodic B-spline (" +
                   occt_detail::failure_text(e) + ")");
  }
  TensorGrid& g = out.grid;
  g.nu = bs->NbUPoles();
  g.nv = bs->NbVPoles();
  out.info.nu = g.nu;
  out.info.nv = g.nv;
  out.info.rational = bs->IsURational() || bs->IsVRational();
  g.points.reserve(static_cast<std::size_t>(g.nu) * static_cast<std::size_t>(g.nv));
  for (int j = 1; j <= g.nv; ++j)
    for (int i = 1; i <= g.nu; ++i) {
      const gp_Pnt p = bs->Pole(i, j);
      g.points.push_back({p.X(), p.Y(), p.Z()});
      if (out.info.rational) g.weights.push_back(bs->Weight(i, j));
    }
  TColStd_Array1OfReal uk(1, g.nu + 4), vk(1, g.nv + 4);
  bs->UKnotSequence(uk);
  bs->VKnotSequence(vk);
  for (int i = uk.Lower(); i <= uk.Upper(); ++i) g.u_knots.push_back(uk(i));
  for (int i = vk.Lower(); i <= vk.Upper(); ++i) g.v_knots.push_back(vk(i));
  return out;
}

struct ReadResult {
  TopoDS_Shape shape;
  std::string units;  // ours
  std::vector<std::string> warnings;
};

// Picks the unit the model keeps and the OpenCASCADE session unit that makes the reader keep the
// file's coordinates: the file's own unit if it is one of ours, else millimetres (converted).
std::string choose_unit(const std::string& file_unit_name, const fs::path& path,
                        std::vector<std::string>& warnings, double* mm) {
  double file_mm = 0;
  const std::string ours = occt_detail::our_unit_from_name(file_unit_name, &file_mm);
  if (!ours.empty()) {
    *mm = file_mm;
    return ours;
  }
  *mm = 1.0;
  if (file_unit_name.empty())
    warnings.push_back(path.filename().string() + " declares no length unit; read as millimetres");
  else
    warnings.push_back("the file's length unit \"" + file_unit_name +
                       "\" is not one Loftsman models use (m, mm, cm, ft, in); coordinates "
                       "converted to millimetres");
  return "mm";
}

ReadResult read_iges(const fs::path& path) {
  const FileLocation where{path.string(), 0, ""};
  ReadResult r;
  IGESControl_Controller::Init();
  occt_detail::StaticGuard guard({"xstep.cascade.unit", "read.iges.bspline.continuity"});
  // Keep B-spline surfaces as written (no knot removal or splitting to raise continuity).
  occt_detail::set_static("read.iges.bspline.continuity", "0", path);
  IGESControl_Reader reader;
  if (reader.ReadFile(path.c_str()) != IFSelect_RetDone)
    throw IoError(where, "not a readable IGES file (OpenCASCADE could not parse it)");
  const opencascade::handle<IGESData_IGESModel> model = reader.IGESModel();
  // The reader is lenient: any text "parses", as a model without entities.
  if (model.IsNull() || model->NbEntities() == 0)
    throw IoError(where, "not an IGES file (no IGES entities found in it)");
  IGESData_GlobalSection gs = model->GlobalSection();
  // Flag 3 (and an unknown flag) leaves the unit to its name.
  std::string file_unit = occt_detail::iges_flag_name(gs.UnitFlag());
  if (file_unit.empty() && !gs.UnitName().IsNull()) file_unit = gs.UnitName()->ToCString();
  double mm = 1.0;
  r.units = choose_unit(file_unit, path, r.warnings, &mm);
  // The reader scales from the file unit to this session unit (in mm): equal means unscaled.
  gs.SetCascadeUnit(mm);
  model->SetGlobalSection(gs);
  if (reader.TransferRoots() <= 0)
    throw IoError(where, "contains no shapes OpenCASCADE can translate");
  r.shape = reader.OneShape();
  return r;
}

ReadResult read_step(const fs::path& path) {
  const FileLocation where{path.string(), 0, ""};
  ReadResult r;
  STEPControl_Controller::Init();
  occt_detail::StaticGuard guard({"xstep.cascade.unit"});
  STEPControl_Reader reader;
  if (reader.ReadFile(path.c_str()) != IFSelect_RetDone)
    throw IoError(where, "not a readable STEP file (OpenCASCADE could not parse it)");
  TColStd_SequenceOfAsciiString lengths, angles, solids;
  reader.FileUnits(lengths, angles, solids);
  std::string file_unit;
  for (int i = 1; i <= lengths.Length(); ++i) {
    const std::string u = lengths(i).ToCString();
    if (file_unit.empty()) {
      file_unit = u;
    } else if (occt_detail::lower(u) != occt_detail::lower(file_unit)) {
      r.warnings.push_back("the file uses more than one length unit (" + file_unit + ", " + u +
                           "); " + "everything is read in " + file_unit);
    }
  }
  double mm = 1.0;
  r.units = choose_unit(file_unit, path, r.warnings, &mm);
  // The session unit for the transfer: the file's own, so that nothing is rescaled.
  occt_detail::set_static("xstep.cascade.unit", occt_detail::find_unit(r.units)->occt, path);
  if (reader.TransferRoots() <= 0)
    throw IoError(where, "contains no shapes OpenCASCADE can translate");
  r.shape = reader.OneShape();
  return r;
}

// The import itself, run in the isolated child.
Model import_here(const fs::path& path, CadFormat format, CadImportReport& rep) {
  const FileLocation where{path.string(), 0, ""};
  Model m;
  {
    std::lock_guard<std::mutex> lock(occt_detail::occt_mutex());
    occt_detail::QuietMessenger quiet;
    occt_detail::CNumericLocale c_numeric;
    try {
      ReadResult r = format == CadFormat::kIges ? read_iges(path) : read_step(path);
      rep.units = r.units;
      rep.warnings = std::move(r.warnings);
      int index = 0;
      for (TopExp_Explorer ex(r.shape, TopAbs_FACE); ex.More(); ex.Next()) {
        ++index;
        ImportedFace f = import_face(TopoDS::Face(ex.Current()), index, path);
        if (f.info.trimmed)
          rep.warnings.push_back(
              "face " + std::to_string(index) + " is trimmed; imported untrimmed (" +
              (f.cut_to_face
                   ? "the underlying " + f.info.surface_type + " over the face's parameter range"
                   : std::string("the whole underlying surface")) +
              ")");
        TSpline ts;
        try {
          ts = tspline_from_tensor_grid(f.grid);
        } catch (const InvalidInput& e) {
          throw IoError(where, "face " + std::to_string(index) +
                                   ": its B-spline surface is not usable: " + e.what());
        }
        rep.control_points += ts.n_control_points();
        rep.face_info.push_back(f.info);
        m.surfaces.push_back({"face_" + std::to_string(index), std::move(ts)});
      }
    } catch (const Standard_Failure& e) {
      throw IoError(where, "OpenCASCADE failed while reading: " + occt_detail::failure_text(e));
    }
  }
  if (m.surfaces.empty()) throw IoError(where, "contains no faces: nothing to import");
  rep.faces = m.surfaces.size();
  m.name = path.stem().string();
  m.units = rep.units;
  m.metadata["source"] = path.filename().string();
  m.metadata["source_format"] = format == CadFormat::kIges ? "IGES" : "STEP";
  return m;
}

// The report and the model as the child sends them: the report's JSON, a NUL, the model's.
std::string pack(const Model& m, const CadImportReport& rep) {
  nlohmann::json faces = nlohmann::json::array();
  for (const CadFaceInfo& f : rep.face_info)
    faces.push_back({{"surface_type", f.surface_type},
                     {"u_degree", f.u_degree},
                     {"v_degree", f.v_degree},
                     {"nu", f.nu},
                     {"nv", f.nv},
                     {"rational", f.rational},
                     {"trimmed", f.trimmed},
                     {"reversed", f.reversed}});
  const nlohmann::json r{{"faces", rep.faces},
                         {"control_points", rep.control_points},
                         {"face_info", faces},
                         {"warnings", rep.warnings},
                         {"units", rep.units}};
  std::string out = r.dump();
  out.push_back('\0');
  out += to_json_string(m);
  return out;
}

Model unpack(const std::string& bytes, const fs::path& path, CadImportReport& rep) {
  const std::size_t nul = bytes.find('\0');
  if (nul == std::string::npos) throw IoError({path.string(), 0, ""}, "the reader's answer is cut");
  const nlohmann::json r = parse_json_strict(std::string_view(bytes).substr(0, nul), path.string());
  rep.faces = r.at("faces").get<std::size_t>();
  rep.control_points = r.at("control_points").get<std::size_t>();
  for (const nlohmann::json& f : r.at("face_info"))
    rep.face_info.push_back({f.at("surface_type").get<std::string>(), f.at("u_degree").get<int>(),
                             f.at("v_degree").get<int>(), f.at("nu").get<int>(),
                             f.at("nv").get<int>(), f.at("rational").get<bool>(),
                             f.at("trimmed").get<bool>(), f.at("reversed").get<bool>()});
  rep.warnings = r.at("warnings").get<std::vector<std::string>>();
  rep.units = r.at("units").get<std::string>();
  return parse_model(std::string_view(bytes).substr(nul + 1), path.string());
}

}  // namespace

Model import_cad(const fs::path& path, CadImportReport* report) {
  const CadFormat format = cad_format_from_path(path);
  check_readable(path);
  // OpenCASCADE's readers crash on malformed files: they run in a child process with limits
  // (io/isolated.h), whose crash becomes an IoError naming the file.
  const std::string bytes = run_isolated(
      [&] {
        CadImportReport rep;
        const Model m = import_here(path, format, rep);
        return pack(m, rep);
      },
      path.string());
  CadImportReport rep;
  Model m = unpack(bytes, path, rep);
  if (report) *report = std::move(rep);
  return m;
}

}  // namespace loftsman
