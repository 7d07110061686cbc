#include "loftsman/io_occt/cad_export.h"

// Export through OpenCASCADE: each NURBS patch a B-spline face, all sewn into shells, written by
// OpenCASCADE's IGES or STEP writer with the unit and the reals set explicitly
// (io_occt/occt_session.h: every call holds the lock and restores the settings it changed).

#include <APIHeaderSection_MakeHeader.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom_BSplineSurface.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <IGESData_IGESWriter.hxx>
#include <IGESSelect_WorkLibrary.hxx>
#include <Precision.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <StepData_Protocol.hxx>
#include <StepData_StepModel.hxx>
#include <StepData_StepWriter.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Shell.hxx>
#include <XSControl_WorkSession.hxx>
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

#include "loftsman/core/errors.h"
#include "loftsman/io/atomic_file.h"
#include "loftsman/io_occt/occt_session.h"

namespace loftsman {
namespace {

namespace fs = std::filesystem;

const occt_detail::UnitInfo& unit_or_throw(const std::string& units) {
  if (const occt_detail::UnitInfo* u = occt_detail::find_unit(units)) return *u;
  std::string msg = "unknown length unit \"" + units + "\": use one of";
  for (std::size_t i = 0; i < occt_detail::kUnits.size(); ++i)
    msg += std::string(i ? ", " : " ") + occt_detail::kUnits[i].name;
  throw InvalidInput(msg);
}

// OpenCASCADE wants distinct knots with multiplicities, 1-based.
void distinct_knots(const std::vector<double>& flat, TColStd_Array1OfReal& knots,
                    TColStd_Array1OfInteger& mults) {
  std::vector<double> k;
  std::vector<int> m;
  for (double x : flat) {
    if (!k.empty() && x == k.back()) {
      ++m.back();
    } else {
      k.push_back(x);
      m.push_back(1);
    }
  }
  knots.Resize(1, static_cast<int>(k.size()), false);
  mults.Resize(1, static_cast<int>(k.size()), false);
  for (std::size_t i = 0; i < k.size(); ++i) {
    knots.SetValue(static_cast<int>(i) + 1, k[i]);
    mults.SetValue(static_cast<int>(i) + 1, m[i]);
  }
}

bool is_finite_point(const Point3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// The patch as a B-spline surface with its poles multiplied by `scale`.
opencascade::handle<Geom_BSplineSurface> make_surface(const NurbsPatch& p, double scale,
                                                      const std::string& what) {
  const auto n = static_cast<std::size_t>(p.nu) * static_cast<std::size_t>(std::max(p.nv, 0));
  if (p.nu < 4 || p.nv < 4 || p.points.size() != n ||
      p.u_knots.size() != static_cast<std::size_t>(p.nu) + 4 ||
      p.v_knots.size() != static_cast<std::size_t>(p.nv) + 4 ||
      (!p.weights.empty() && p.weights.size() != n))
    throw InvalidModel(
        what + ": malformed NURBS patch (" + std::to_string(p.nu) + " x " + std::to_string(p.nv) +
        " control points, " + std::to_string(p.points.size()) + " points, " +
        std::to_string(p.u_knots.size()) + " + " + std::to_string(p.v_knots.size()) +
        " knots); a cubic patch needs at least 4 x 4 points and n + 4 knots each way");
  for (const Point3& q : p.points)
    if (!is_finite_point(q)) throw InvalidModel(what + ": a control point is not a finite number");
  const bool rational = p.is_rational();
  for (std::size_t k = 0; rational && k < n; ++k)
    if (!(p.weights[k] > 0) || !std::isfinite(p.weights[k]))
      throw InvalidModel(
          what + ": weight " + std::to_string(p.weights[k]) +
          " is not positive; CAD systems need positive weights (make every weight > 0)");
  TColgp_Array2OfPnt poles(1, p.nu, 1, p.nv);
  TColStd_Array2OfReal weights(1, p.nu, 1, p.nv);
  for (int j = 0; j < p.nv; ++j)
    for (int i = 0; i < p.nu; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) +
                            static_cast<std::size_t>(p.nu) * static_cast<std::size_t>(j);
      const Point3& q = p.points[k];
      poles.SetValue(i + 1, j + 1, gp_Pnt(q.x * scale, q.y * scale, q.z * scale));
      weights.SetValue(i + 1, j + 1, rational ? p.weights[k] : 1.0);
    }
  TColStd_Array1OfReal uk(1, 1), vk(1, 1);
  TColStd_Array1OfInteger um(1, 1), vm(1, 1);
  distinct_knots(p.u_knots, uk, um);
  distinct_knots(p.v_knots, vk, vm);
  try {
    if (rational) return new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, 3, 3);
    return new Geom_BSplineSurface(poles, uk, vk, um, vm, 3, 3);
  } catch (const Standard_Failure& e) {
    throw InvalidModel(what + ": OpenCASCADE rejects the NURBS patch (" +
                       occt_detail::failure_text(e) +
                       "); knot multiplicities must be at most 4 at the ends and 3 inside");
  }
}

// The bounding-box diagonal of the patches' control points, times scale; 0 if not finite.
double diagonal(const std::vector<NurbsPatch>& patches, double scale) {
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (const NurbsPatch& p : patches)
    for (const Point3& q : p.points)
      for (std::size_t c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], q[c] * scale);
        hi[c] = std::max(hi[c], q[c] * scale);
      }
  const double d = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  return std::isfinite(d) ? d : 0.0;
}

// Lowers every interior knot of a Bezier-form surface to multiplicity 1, else 2, where that moves
// the surface by at most tol (cad_export.h); returns how many knots were lowered.
std::size_t lower_knots(Geom_BSplineSurface& s, double tol) {
  std::size_t n = 0;
  for (int i = 2; i < s.NbUKnots(); ++i) n += s.RemoveUKnot(i, 1, tol) || s.RemoveUKnot(i, 2, tol);
  for (int j = 2; j < s.NbVKnots(); ++j) n += s.RemoveVKnot(j, 1, tol) || s.RemoveVKnot(j, 2, tol);
  return n;
}

std::size_t n_poles(const Geom_BSplineSurface& s) {
  return static_cast<std::size_t>(s.NbUPoles()) * static_cast<std::size_t>(s.NbVPoles());
}

// The surface a patch is written as: make_surface, with a Bezier-form patch's knots lowered
// within knot_tol (the count added to *lowered).
opencascade::handle<Geom_BSplineSurface> written_surface(const NurbsPatch& p, double scale,
                                                         const std::string& what, double knot_tol,
                                                         std::size_t* lowered) {
  const opencascade::handle<Geom_BSplineSurface> surf = make_surface(p, scale, what);
  if (p.bezier_form) {
    const std::size_t n = lower_knots(*surf, knot_tol);
    if (lowered) *lowered += n;
  }
  return surf;
}

// Edges of the shell used by exactly one face; degenerate edges (collapsed sides) do not count.
std::size_t count_free_edges(const TopoDS_Shape& shell) {
  TopTools_IndexedDataMapOfShapeListOfShape map;
  TopExp::MapShapesAndAncestors(shell, TopAbs_EDGE, TopAbs_FACE, map);
  std::size_t n = 0;
  for (int i = 1; i <= map.Extent(); ++i) {
    const TopoDS_Edge& e = TopoDS::Edge(map.FindKey(i));
    if (!BRep_Tool::Degenerated(e) && map(i).Extent() == 1) ++n;
  }
  return n;
}

// An ostringstream's contents, written atomically (io/atomic_file.h).
void write_stream(const fs::path& path, const std::ostringstream& os) {
  if (!os)
    throw IoError(FileLocation{path.string(), 0, ""}, "OpenCASCADE failed to format the file");
  write_file_atomic(path, os.str());
}

// Reals with 17 significant digits: every double comes back bit for bit. (OpenCASCADE's zero
// suppression drops the exponent of such long mantissas, so it stays off.)
void lossless_reals(Interface_FloatWriter& fw) {
  fw.SetFormat("%.16E", true);
  fw.SetZeroSuppress(false);
}

void write_iges(const TopoDS_Shape& shape_mm, const occt_detail::UnitInfo& unit,
                const fs::path& path) {
  const FileLocation where{path.string(), 0, ""};
  IGESControl_Controller::Init();
  occt_detail::StaticGuard guard({"xstep.cascade.unit", "write.iges.unit", "write.iges.brep.mode"});
  // The IGES writer takes the shape as millimetres and converts to the file unit (formats.md).
  occt_detail::set_static("xstep.cascade.unit", "MM", path);
  occt_detail::set_static("write.iges.unit", unit.occt, path);
  occt_detail::set_static("write.iges.brep.mode", "BRep", path);
  IGESControl_Writer writer(unit.occt, 1);
  if (!writer.AddShape(shape_mm))
    throw IoError(where, "OpenCASCADE could not translate the shells to IGES");
  writer.ComputeModel();
  const opencascade::handle<IGESData_IGESModel> model = writer.Model();
  IGESData_GlobalSection gs = model->GlobalSection();
  gs.SetIGESVersion(11);  // IGES 5.3
  gs.SetFileName(new TCollection_HAsciiString(path.filename().string().c_str()));
  model->SetGlobalSection(gs);
  const IGESData_GlobalSection& check = model->GlobalSection();
  const std::string flag_unit = occt_detail::iges_flag_name(check.UnitFlag());
  if (occt_detail::our_unit_from_name(flag_unit, nullptr) != unit.name)
    throw IoError(where, "OpenCASCADE wrote IGES unit flag " + std::to_string(check.UnitFlag()) +
                             " instead of " + unit.long_name);
  IGESData_IGESWriter iw(model);
  lossless_reals(iw.FloatWriter());
  iw.SendModel(IGESSelect_WorkLibrary::DefineProtocol());
  std::ostringstream os;
  if (!iw.Print(os)) throw IoError(where, "OpenCASCADE failed to write the IGES data");
  write_stream(path, os);
}

void write_step(const TopoDS_Shape& shape, const occt_detail::UnitInfo& unit,
                const fs::path& path) {
  const FileLocation where{path.string(), 0, ""};
  STEPControl_Controller::Init();
  occt_detail::StaticGuard guard({"xstep.cascade.unit", "write.step.unit", "write.step.schema"});
  occt_detail::set_static("write.step.schema", "AP214IS", path);
  // The STEP writer honours the session unit: the shape is in `unit` and written as such.
  occt_detail::set_static("xstep.cascade.unit", unit.occt, path);
  occt_detail::set_static("write.step.unit", unit.occt, path);
  STEPControl_Writer writer;
  writer.Model(true);  // a fresh model, with the header of the settings above
  if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone)
    throw IoError(where, "OpenCASCADE could not translate the shells to STEP");
  const opencascade::handle<StepData_StepModel> model = writer.Model();
  APIHeaderSection_MakeHeader header(model);
  header.SetName(new TCollection_HAsciiString(path.filename().string().c_str()));
  header.SetOriginatingSystem(new TCollection_HAsciiString("Loftsman"));
  const opencascade::handle<StepData_Protocol> protocol =
      opencascade::handle<StepData_Protocol>::DownCast(writer.WS()->Protocol());
  if (protocol.IsNull()) throw IoError(where, "OpenCASCADE has no STEP protocol loaded");
  StepData_StepWriter sw(model);
  lossless_reals(sw.FloatWriter());
  sw.SendModel(protocol);
  std::ostringstream os;
  if (!sw.Print(os)) throw IoError(where, "OpenCASCADE failed to write the STEP data");
  write_stream(path, os);
}

}  // namespace

CadExportReport export_cad(const Model& model, const fs::path& path, const CadExportOptions& opt) {
  unit_or_throw(model.units);
  cad_format_from_path(path);
  std::vector<std::vector<NurbsPatch>> shells;
  shells.reserve(model.surfaces.size());
  for (const NamedSurface& s : model.surfaces) {
    try {
      shells.push_back(to_nurbs(s.surface));
    } catch (const InvalidModel& e) {
      throw InvalidModel("surface \"" + s.name + "\" cannot be converted to NURBS: " + e.what());
    }
  }
  CadExportReport r = export_cad_patches(shells, model.units, path, opt);
  r.surfaces = model.surfaces.size();
  return r;
}

std::size_t exported_control_points(const std::vector<NurbsPatch>& patches,
                                    const CadExportOptions& opt) {
  const double knot_tol = opt.knot_tolerance_relative * diagonal(patches, 1.0);
  std::lock_guard<std::mutex> lock(occt_detail::occt_mutex());
  occt_detail::QuietMessenger quiet;
  std::size_t n = 0;
  try {
    for (std::size_t i = 0; i < patches.size(); ++i) {
      const NurbsPatch& p = patches[i];
      // Only a Bezier-form patch changes as it is written.
      n += p.bezier_form ? n_poles(*written_surface(p, 1.0, "NURBS patch " + std::to_string(i + 1),
                                                    knot_tol, nullptr))
                         : p.n_control_points();
    }
  } catch (const Standard_Failure& e) {
    throw InvalidModel("OpenCASCADE failed while lowering knots: " + occt_detail::failure_text(e));
  }
  return n;
}

CadExportReport export_cad_patches(const std::vector<std::vector<NurbsPatch>>& shells,
                                   const std::string& units, const fs::path& path,
                                   const CadExportOptions& opt) {
  const occt_detail::UnitInfo& unit = unit_or_throw(units);
  const CadFormat format = cad_format_from_path(path);
  if (!(opt.sew_tolerance_relative >= 0) || !std::isfinite(opt.sew_tolerance_relative))
    throw InvalidInput("sew tolerance must be a non-negative fraction of the model size");
  if (!(opt.knot_tolerance_relative >= 0) || !std::isfinite(opt.knot_tolerance_relative))
    throw InvalidInput("knot tolerance must be a non-negative fraction of the model size");
  std::size_t n_patches = 0;
  for (const auto& sh : shells) n_patches += sh.size();
  if (n_patches == 0)
    throw InvalidInput(path.string() + ": nothing to export: the model has no surfaces");

  // IGES: the writer takes millimetres (formats.md), so the geometry is built in mm.
  const double scale = format == CadFormat::kIges ? unit.mm : 1.0;
  std::vector<NurbsPatch> all;
  for (const auto& sh : shells) all.insert(all.end(), sh.begin(), sh.end());
  // Never below OpenCASCADE's own point confusion, which its edges carry anyway.
  const double tol =
      std::max(opt.sew_tolerance_relative * diagonal(all, scale), Precision::Confusion());

  std::lock_guard<std::mutex> lock(occt_detail::occt_mutex());
  occt_detail::QuietMessenger quiet;
  occt_detail::CNumericLocale c_numeric;
  CadExportReport report;
  BRep_Builder builder;
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  try {
    // All surfaces are sewn together: a hull and its deck that meet along the sheer become one
    // shell, as a CAD user expects of a watertight hull; surfaces that do not touch stay apart.
    BRepBuilderAPI_Sewing sewing(tol);
    for (std::size_t si = 0; si < shells.size(); ++si) {
      const std::string what_surface = "surface " + std::to_string(si + 1);
      const double knot_tol = opt.knot_tolerance_relative * diagonal(shells[si], scale);
      for (std::size_t pi = 0; pi < shells[si].size(); ++pi) {
        const NurbsPatch& p = shells[si][pi];
        const std::string what = what_surface + ", NURBS patch " + std::to_string(pi + 1);
        const opencascade::handle<Geom_BSplineSurface> surf =
            written_surface(p, scale, what, knot_tol, &report.knots_lowered);
        const double u0 = p.u_knots[3], u1 = p.u_knots[static_cast<std::size_t>(p.nu)];
        const double v0 = p.v_knots[3], v1 = p.v_knots[static_cast<std::size_t>(p.nv)];
        if (!(u1 > u0) || !(v1 > v0)) throw InvalidModel(what + ": empty knot domain");
        BRepBuilderAPI_MakeFace mf(surf, u0, u1, v0, v1, tol);
        if (!mf.IsDone())
          throw InvalidModel(what + ": OpenCASCADE cannot make a face of it (error " +
                             std::to_string(mf.Error()) + ")");
        sewing.Add(mf.Face());
        report.control_points += n_poles(*surf);
      }
    }
    sewing.Perform();
    if (sewing.NbDeletedFaces() > 0)
      throw InvalidModel("cannot write " + path.string() + ": " +
                         std::to_string(sewing.NbDeletedFaces()) +
                         " NURBS patches are smaller than the sewing tolerance " +
                         std::to_string(tol) + "; remove the degenerate faces of the T-spline");
    const TopoDS_Shape sewn = sewing.SewedShape();
    // One shell per connected piece; a lone face becomes a shell of its own.
    for (TopExp_Explorer ex(sewn, TopAbs_SHELL); ex.More(); ex.Next()) {
      builder.Add(compound, ex.Current());
      report.free_edges += count_free_edges(ex.Current());
      ++report.shells;
    }
    for (TopExp_Explorer ex(sewn, TopAbs_FACE, TopAbs_SHELL); ex.More(); ex.Next()) {
      TopoDS_Shell shell;
      builder.MakeShell(shell);
      builder.Add(shell, ex.Current());
      builder.Add(compound, shell);
      report.free_edges += count_free_edges(shell);
      ++report.shells;
    }
    for (TopExp_Explorer ex(compound, TopAbs_FACE); ex.More(); ex.Next()) ++report.faces;
    report.surfaces = shells.size();
    if (format == CadFormat::kIges)
      write_iges(compound, unit, path);
    else
      write_step(compound, unit, path);
  } catch (const Standard_Failure& e) {
    throw IoError(FileLocation{path.string(), 0, ""},
                  "OpenCASCADE failed while exporting: " + occt_detail::failure_text(e));
  }
  return report;
}

}  // namespace loftsman
