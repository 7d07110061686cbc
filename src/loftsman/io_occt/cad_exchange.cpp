#include "loftsman/io_occt/cad_exchange.h"

// OpenCASCADE is confined to this file (formats.md). Its data-exchange settings are process-wide
// (Interface_Static), so every export and import holds one lock and restores what it changed.

#include <APIHeaderSection_MakeHeader.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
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
#include <IGESControl_Writer.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <IGESData_IGESWriter.hxx>
#include <IGESSelect_WorkLibrary.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Precision.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <StepData_Protocol.hxx>
#include <StepData_StepModel.hxx>
#include <StepData_StepWriter.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Wire.hxx>
#include <XSControl_WorkSession.hxx>
#include <fcntl.h>
#include <locale.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <system_error>
#include <utility>

#include "loftsman/core/errors.h"
#include "loftsman/io/atomic_file.h"
#include "loftsman/knots/builders.h"

namespace loftsman {
namespace {

namespace fs = std::filesystem;

// -- units -------------------------------------------------------------------------------------

struct UnitInfo {
  const char* name;  // Model::units
  double mm;         // length of one unit in millimetres
  const char* occt;  // Interface_Static enum value (write.*.unit, xstep.cascade.unit)
  const char* long_name;
};

constexpr std::array<UnitInfo, 5> kUnits{{{"m", 1000.0, "M", "metres"},
                                          {"mm", 1.0, "MM", "millimetres"},
                                          {"cm", 10.0, "CM", "centimetres"},
                                          {"ft", 304.8, "FT", "feet"},
                                          {"in", 25.4, "INCH", "inches"}}};

const UnitInfo* find_unit(std::string_view name) {
  for (const UnitInfo& u : kUnits)
    if (name == u.name) return &u;
  return nullptr;
}

const UnitInfo& unit_or_throw(const std::string& units) {
  if (const UnitInfo* u = find_unit(units)) return *u;
  std::string msg = "unknown length unit \"" + units + "\": use one of";
  for (std::size_t i = 0; i < kUnits.size(); ++i) msg += std::string(i ? ", " : " ") + kUnits[i].name;
  throw InvalidInput(msg);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A file's length unit as our name, from an IGES unit flag / name or a STEP unit name; empty if
// it is none of ours. `mm_out` receives its size in millimetres when known (0 otherwise).
std::string our_unit_from_name(std::string name, double* mm_out) {
  name = lower(std::move(name));
  struct Alias {
    const char* alias;
    const char* unit;
    double mm;
  };
  static constexpr Alias kAliases[] = {
      {"m", "m", 1000.0},           {"metre", "m", 1000.0},        {"meter", "m", 1000.0},
      {"mm", "mm", 1.0},            {"millimetre", "mm", 1.0},     {"millimeter", "mm", 1.0},
      {"cm", "cm", 10.0},           {"centimetre", "cm", 10.0},    {"centimeter", "cm", 10.0},
      {"ft", "ft", 304.8},          {"foot", "ft", 304.8},         {"feet", "ft", 304.8},
      {"in", "in", 25.4},           {"inch", "in", 25.4},          {"inches", "in", 25.4},
      {"km", "", 1e6},              {"kilometre", "", 1e6},        {"kilometer", "", 1e6},
      {"mi", "", 1609344.0},        {"mile", "", 1609344.0},       {"mil", "", 0.0254},
      {"um", "", 0.001},            {"micron", "", 0.001},         {"micrometre", "", 0.001},
      {"micrometer", "", 0.001},    {"uin", "", 0.0000254},        {"microinch", "", 0.0000254}};
  for (const Alias& a : kAliases)
    if (name == a.alias) {
      if (mm_out) *mm_out = a.mm;
      return a.unit;
    }
  if (mm_out) *mm_out = 0;
  return {};
}

// IGES global section field 14 (unit flag), 1..11.
std::string iges_flag_name(int flag) {
  switch (flag) {
    case 1: return "inch";
    case 2: return "mm";
    case 4: return "ft";
    case 5: return "mi";
    case 6: return "m";
    case 7: return "km";
    case 8: return "mil";
    case 9: return "um";
    case 10: return "cm";
    case 11: return "uin";
    default: return {};
  }
}

// -- OpenCASCADE process state -----------------------------------------------------------------

std::mutex& occt_mutex() {
  static std::mutex m;
  return m;
}

// Restores the Interface_Static values it saved: the settings are process-wide.
class StaticGuard {
 public:
  explicit StaticGuard(std::initializer_list<const char*> names) {
    for (const char* n : names)
      if (Interface_Static::IsPresent(n)) saved_.emplace_back(n, Interface_Static::CVal(n));
  }
  StaticGuard(const StaticGuard&) = delete;
  StaticGuard& operator=(const StaticGuard&) = delete;
  ~StaticGuard() {
    for (const auto& [name, value] : saved_) Interface_Static::SetCVal(name.c_str(), value.c_str());
  }

 private:
  std::vector<std::pair<std::string, std::string>> saved_;
};

// OpenCASCADE's translators print progress to stdout through the default messenger; a library
// must not write there (a CLI may be printing JSON). Silenced for the scope, then restored.
class QuietMessenger {
 public:
  QuietMessenger() : messenger_(Message::DefaultMessenger()) {
    if (messenger_.IsNull()) return;
    saved_ = messenger_->Printers();
    messenger_->ChangePrinters().Clear();
  }
  QuietMessenger(const QuietMessenger&) = delete;
  QuietMessenger& operator=(const QuietMessenger&) = delete;
  ~QuietMessenger() {
    if (!messenger_.IsNull()) messenger_->ChangePrinters() = saved_;
  }

 private:
  opencascade::handle<Message_Messenger> messenger_;
  Message_SequenceOfPrinters saved_;
};

// IGES and STEP reals use a decimal point whatever the host program's locale (a GUI may have set
// one with a decimal comma): C numerics for this thread, for the scope.
class CNumericLocale {
 public:
  CNumericLocale() : c_(::newlocale(LC_NUMERIC_MASK, "C", static_cast<locale_t>(nullptr))) {
    if (c_) old_ = ::uselocale(c_);
  }
  CNumericLocale(const CNumericLocale&) = delete;
  CNumericLocale& operator=(const CNumericLocale&) = delete;
  ~CNumericLocale() {
    if (!c_) return;
    ::uselocale(old_);
    ::freelocale(c_);
  }

 private:
  locale_t c_;
  locale_t old_ = LC_GLOBAL_LOCALE;
};

void set_static(const char* name, const char* value, const fs::path& path) {
  if (!Interface_Static::SetCVal(name, value))
    throw IoError(FileLocation{path.string(), 0, ""},
                  std::string("OpenCASCADE refused the setting ") + name + " = " + value);
}

std::string failure_text(const Standard_Failure& e) {
  const char* m = e.GetMessageString();
  std::string s = e.DynamicType()->Name();
  if (m && *m) s += std::string(": ") + m;
  return s;
}

// -- export ------------------------------------------------------------------------------------

// OpenCASCADE wants distinct knots with multiplicities, 1-based.
void distinct_knots(const std::vector<double>& flat, TColStd_Array1OfReal& knots, TColStd_Array1OfInteger& mults) {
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

bool is_finite_point(const Point3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// The patch as a B-spline surface with its poles multiplied by `scale`.
opencascade::handle<Geom_BSplineSurface> make_surface(const NurbsPatch& p, double scale, const std::string& what) {
  const auto n = static_cast<std::size_t>(p.nu) * static_cast<std::size_t>(std::max(p.nv, 0));
  if (p.nu < 4 || p.nv < 4 || p.points.size() != n || p.u_knots.size() != static_cast<std::size_t>(p.nu) + 4 ||
      p.v_knots.size() != static_cast<std::size_t>(p.nv) + 4 || (!p.weights.empty() && p.weights.size() != n))
    throw InvalidModel(what + ": malformed NURBS patch (" + std::to_string(p.nu) + " x " + std::to_string(p.nv) +
                       " control points, " + std::to_string(p.points.size()) + " points, " +
                       std::to_string(p.u_knots.size()) + " + " + std::to_string(p.v_knots.size()) +
                       " knots); a cubic patch needs at least 4 x 4 points and n + 4 knots each way");
  for (const Point3& q : p.points)
    if (!is_finite_point(q)) throw InvalidModel(what + ": a control point is not a finite number");
  const bool rational = p.is_rational();
  for (std::size_t k = 0; rational && k < n; ++k)
    if (!(p.weights[k] > 0) || !std::isfinite(p.weights[k]))
      throw InvalidModel(what + ": weight " + std::to_string(p.weights[k]) +
                         " is not positive; CAD systems need positive weights (make every weight > 0)");
  TColgp_Array2OfPnt poles(1, p.nu, 1, p.nv);
  TColStd_Array2OfReal weights(1, p.nu, 1, p.nv);
  for (int j = 0; j < p.nv; ++j)
    for (int i = 0; i < p.nu; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) + static_cast<std::size_t>(p.nu) * static_cast<std::size_t>(j);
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
    throw InvalidModel(what + ": OpenCASCADE rejects the NURBS patch (" + failure_text(e) +
                       "); knot multiplicities must be at most 4 at the ends and 3 inside");
  }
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
  if (!os) throw IoError(FileLocation{path.string(), 0, ""}, "OpenCASCADE failed to format the file");
  write_file_atomic(path, os.str());
}

// Reals with 17 significant digits: every double comes back bit for bit. (OpenCASCADE's zero
// suppression drops the exponent of such long mantissas, so it stays off.)
void lossless_reals(Interface_FloatWriter& fw) {
  fw.SetFormat("%.16E", true);
  fw.SetZeroSuppress(false);
}

void write_iges(const TopoDS_Shape& shape_mm, const UnitInfo& unit, const fs::path& path) {
  const FileLocation where{path.string(), 0, ""};
  IGESControl_Controller::Init();
  StaticGuard guard({"xstep.cascade.unit", "write.iges.unit", "write.iges.brep.mode"});
  // The IGES writer takes the shape as millimetres and converts to the file unit (formats.md).
  set_static("xstep.cascade.unit", "MM", path);
  set_static("write.iges.unit", unit.occt, path);
  set_static("write.iges.brep.mode", "BRep", path);
  IGESControl_Writer writer(unit.occt, 1);
  if (!writer.AddShape(shape_mm)) throw IoError(where, "OpenCASCADE could not translate the shells to IGES");
  writer.ComputeModel();
  const opencascade::handle<IGESData_IGESModel> model = writer.Model();
  IGESData_GlobalSection gs = model->GlobalSection();
  gs.SetIGESVersion(11);  // IGES 5.3
  gs.SetFileName(new TCollection_HAsciiString(path.filename().string().c_str()));
  model->SetGlobalSection(gs);
  const IGESData_GlobalSection& check = model->GlobalSection();
  const std::string flag_unit = iges_flag_name(check.UnitFlag());
  if (our_unit_from_name(flag_unit, nullptr) != unit.name)
    throw IoError(where, "OpenCASCADE wrote IGES unit flag " + std::to_string(check.UnitFlag()) + " instead of " +
                             unit.long_name);
  IGESData_IGESWriter iw(model);
  lossless_reals(iw.FloatWriter());
  iw.SendModel(IGESSelect_WorkLibrary::DefineProtocol());
  std::ostringstream os;
  if (!iw.Print(os)) throw IoError(where, "OpenCASCADE failed to write the IGES data");
  write_stream(path, os);
}

void write_step(const TopoDS_Shape& shape, const UnitInfo& unit, const fs::path& path) {
  const FileLocation where{path.string(), 0, ""};
  STEPControl_Controller::Init();
  StaticGuard guard({"xstep.cascade.unit", "write.step.unit", "write.step.schema"});
  set_static("write.step.schema", "AP214IS", path);
  // The STEP writer honours the session unit: the shape is in `unit` and written as such.
  set_static("xstep.cascade.unit", unit.occt, path);
  set_static("write.step.unit", unit.occt, path);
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

// -- import ------------------------------------------------------------------------------------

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
  const double tu = 1e-7 * std::max(box.u1 - box.u0, 1e-300), tv = 1e-7 * std::max(box.v1 - box.v0, 1e-300);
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
  if (auto t = opencascade::handle<Geom_RectangularTrimmedSurface>::DownCast(s); !t.IsNull()) basis = t->BasisSurface();
  if (!opencascade::handle<Geom_OffsetSurface>::DownCast(basis).IsNull())
    throw IoError(where, name + " is an offset surface, which has no exact B-spline form; convert it to NURBS "
                                "in the CAD system that wrote the file, then export again");

  // B-spline and Bezier surfaces come in whole, with their control nets. Any other surface
  // (plane, cylinder, revolution, ...) has no net to keep: it comes in over the face's parameter
  // rectangle, converted by OpenCASCADE.
  const bool has_net = !opencascade::handle<Geom_BSplineSurface>::DownCast(basis).IsNull() ||
                       !opencascade::handle<Geom_BezierSurface>::DownCast(basis).IsNull();
  UvBox box{};
  opencascade::handle<Geom_BSplineSurface> bs = opencascade::handle<Geom_BSplineSurface>::DownCast(s);
  try {
    if (!bs.IsNull()) {
      bs = opencascade::handle<Geom_BSplineSurface>::DownCast(bs->Copy());
      s->Bounds(box.u0, box.u1, box.v0, box.v1);
    } else if (has_net) {
      s->Bounds(box.u0, box.u1, box.v0, box.v1);
      bs = GeomConvert::SurfaceToBSplineSurface(s);
    } else {
      BRepTools::UVBounds(face, box.u0, box.u1, box.v0, box.v1);
      if (!(box.u1 > box.u0) || !(box.v1 > box.v0) || Precision::IsInfinite(box.u0) || Precision::IsInfinite(box.u1) ||
          Precision::IsInfinite(box.v0) || Precision::IsInfinite(box.v1))
        throw IoError(where, name + " (" + out.info.surface_type + ") has no finite parameter range");
      out.cut_to_face = true;
      bs = GeomConvert::SurfaceToBSplineSurface(new Geom_RectangularTrimmedSurface(s, box.u0, box.u1, box.v0, box.v1));
    }
  } catch (const Standard_Failure& e) {
    throw IoError(where, name + ": OpenCASCADE cannot convert its " + out.info.surface_type +
                             " surface to a B-spline (" + failure_text(e) + ")");
  }
  if (bs.IsNull())
    throw IoError(where, name + ": OpenCASCADE cannot convert its " + out.info.surface_type + " surface to a B-spline");
  out.info.u_degree = bs->UDegree();
  out.info.v_degree = bs->VDegree();
  if (bs->UDegree() > 3 || bs->VDegree() > 3)
    throw IoError(where, name + " is a degree " + std::to_string(bs->UDegree()) + " x " +
                             std::to_string(bs->VDegree()) + " " + out.info.surface_type +
                             "; Loftsman T-splines are bicubic and hold degree 3 or less exactly: reduce the "
                             "surface to degree 3 in the CAD system that wrote the file, then export again");
  out.info.trimmed = is_trimmed(face, box);
  try {
    if (bs->IsUPeriodic()) bs->SetUNotPeriodic();
    if (bs->IsVPeriodic()) bs->SetVNotPeriodic();
    if (bs->UDegree() < 3 || bs->VDegree() < 3) bs->IncreaseDegree(3, 3);  // exact
  } catch (const Standard_Failure& e) {
    throw IoError(where, name + ": OpenCASCADE could not make its surface a cubic non-periodic B-spline (" +
                             failure_text(e) + ")");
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
std::string choose_unit(const std::string& file_unit_name, const fs::path& path, std::vector<std::string>& warnings,
                        double* mm) {
  double file_mm = 0;
  const std::string ours = our_unit_from_name(file_unit_name, &file_mm);
  if (!ours.empty()) {
    *mm = file_mm;
    return ours;
  }
  *mm = 1.0;
  if (file_unit_name.empty())
    warnings.push_back(path.filename().string() + " declares no length unit; read as millimetres");
  else
    warnings.push_back("the file's length unit \"" + file_unit_name +
                       "\" is not one Loftsman models use (m, mm, cm, ft, in); coordinates converted to millimetres");
  return "mm";
}

ReadResult read_iges(const fs::path& path) {
  const FileLocation where{path.string(), 0, ""};
  ReadResult r;
  IGESControl_Controller::Init();
  StaticGuard guard({"xstep.cascade.unit", "read.iges.bspline.continuity"});
  // Keep B-spline surfaces as written (no knot removal or splitting to raise continuity).
  set_static("read.iges.bspline.continuity", "0", path);
  IGESControl_Reader reader;
  if (reader.ReadFile(path.c_str()) != IFSelect_RetDone)
    throw IoError(where, "not a readable IGES file (OpenCASCADE could not parse it)");
  const opencascade::handle<IGESData_IGESModel> model = reader.IGESModel();
  // The reader is lenient: any text "parses", as a model without entities.
  if (model.IsNull() || model->NbEntities() == 0)
    throw IoError(where, "not an IGES file (no IGES entities found in it)");
  IGESData_GlobalSection gs = model->GlobalSection();
  // Flag 3 (and an unknown flag) leaves the unit to its name.
  std::string file_unit = iges_flag_name(gs.UnitFlag());
  if (file_unit.empty() && !gs.UnitName().IsNull()) file_unit = gs.UnitName()->ToCString();
  double mm = 1.0;
  r.units = choose_unit(file_unit, path, r.warnings, &mm);
  // The reader scales from the file unit to this session unit (in mm): equal means unscaled.
  gs.SetCascadeUnit(mm);
  model->SetGlobalSection(gs);
  if (reader.TransferRoots() <= 0) throw IoError(where, "contains no shapes OpenCASCADE can translate");
  r.shape = reader.OneShape();
  return r;
}

ReadResult read_step(const fs::path& path) {
  const FileLocation where{path.string(), 0, ""};
  ReadResult r;
  STEPControl_Controller::Init();
  StaticGuard guard({"xstep.cascade.unit"});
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
    } else if (lower(u) != lower(file_unit)) {
      r.warnings.push_back("the file uses more than one length unit (" + file_unit + ", " + u + "); " +
                           "everything is read in " + file_unit);
    }
  }
  double mm = 1.0;
  r.units = choose_unit(file_unit, path, r.warnings, &mm);
  // The session unit for the transfer: the file's own, so that nothing is rescaled.
  set_static("xstep.cascade.unit", find_unit(r.units)->occt, path);
  if (reader.TransferRoots() <= 0) throw IoError(where, "contains no shapes OpenCASCADE can translate");
  r.shape = reader.OneShape();
  return r;
}

}  // namespace

CadFormat cad_format_from_path(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".igs" || ext == ".iges") return CadFormat::kIges;
  if (ext == ".stp" || ext == ".step") return CadFormat::kStep;
  throw InvalidInput(path.string() + ": unknown CAD file extension \"" + path.extension().string() +
                     "\": use .igs or .iges for IGES, .stp or .step for STEP");
}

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

CadExportReport export_cad_patches(const std::vector<std::vector<NurbsPatch>>& shells, const std::string& units,
                                   const fs::path& path, const CadExportOptions& opt) {
  const UnitInfo& unit = unit_or_throw(units);
  const CadFormat format = cad_format_from_path(path);
  if (!(opt.sew_tolerance_relative >= 0) || !std::isfinite(opt.sew_tolerance_relative))
    throw InvalidInput("sew tolerance must be a non-negative fraction of the model size");
  std::size_t n_patches = 0;
  for (const auto& sh : shells) n_patches += sh.size();
  if (n_patches == 0) throw InvalidInput(path.string() + ": nothing to export: the model has no surfaces");

  // IGES: the writer takes millimetres (formats.md), so the geometry is built in mm.
  const double scale = format == CadFormat::kIges ? unit.mm : 1.0;
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (const auto& sh : shells)
    for (const NurbsPatch& p : sh)
      for (const Point3& q : p.points)
        for (std::size_t c = 0; c < 3; ++c) {
          lo[c] = std::min(lo[c], q[c] * scale);
          hi[c] = std::max(hi[c], q[c] * scale);
        }
  const double diag = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  // Never below OpenCASCADE's own point confusion, which its edges carry anyway.
  const double tol = std::max(opt.sew_tolerance_relative * (std::isfinite(diag) ? diag : 0.0), Precision::Confusion());

  std::lock_guard<std::mutex> lock(occt_mutex());
  QuietMessenger quiet;
  CNumericLocale c_numeric;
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
      for (std::size_t pi = 0; pi < shells[si].size(); ++pi) {
        const NurbsPatch& p = shells[si][pi];
        const std::string what = what_surface + ", NURBS patch " + std::to_string(pi + 1);
        const opencascade::handle<Geom_BSplineSurface> surf = make_surface(p, scale, what);
        const double u0 = p.u_knots[3], u1 = p.u_knots[static_cast<std::size_t>(p.nu)];
        const double v0 = p.v_knots[3], v1 = p.v_knots[static_cast<std::size_t>(p.nv)];
        if (!(u1 > u0) || !(v1 > v0)) throw InvalidModel(what + ": empty knot domain");
        BRepBuilderAPI_MakeFace mf(surf, u0, u1, v0, v1, tol);
        if (!mf.IsDone())
          throw InvalidModel(what + ": OpenCASCADE cannot make a face of it (error " + std::to_string(mf.Error()) + ")");
        sewing.Add(mf.Face());
        report.control_points += p.n_control_points();
      }
    }
    sewing.Perform();
    if (sewing.NbDeletedFaces() > 0)
      throw InvalidModel(std::to_string(sewing.NbDeletedFaces()) +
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
    throw IoError(FileLocation{path.string(), 0, ""}, "OpenCASCADE failed while exporting: " + failure_text(e));
  }
  return report;
}

Model import_cad(const fs::path& path, CadImportReport* report) {
  const CadFormat format = cad_format_from_path(path);
  check_readable(path);
  const FileLocation where{path.string(), 0, ""};
  Model m;
  CadImportReport rep;
  {
    std::lock_guard<std::mutex> lock(occt_mutex());
    QuietMessenger quiet;
    CNumericLocale c_numeric;
    try {
      ReadResult r = format == CadFormat::kIges ? read_iges(path) : read_step(path);
      rep.units = r.units;
      rep.warnings = std::move(r.warnings);
      int index = 0;
      for (TopExp_Explorer ex(r.shape, TopAbs_FACE); ex.More(); ex.Next()) {
        ++index;
        ImportedFace f = import_face(TopoDS::Face(ex.Current()), index, path);
        if (f.info.trimmed)
          rep.warnings.push_back("face " + std::to_string(index) + " is trimmed; imported untrimmed (" +
                                 (f.cut_to_face ? "the underlying " + f.info.surface_type + " over the face's parameter range"
                                                : std::string("the whole underlying surface")) +
                                 ")");
        TSpline ts;
        try {
          ts = tspline_from_tensor_grid(f.grid);
        } catch (const InvalidInput& e) {
          throw IoError(where, "face " + std::to_string(index) + ": its B-spline surface is not usable: " + e.what());
        }
        rep.control_points += ts.n_control_points();
        rep.face_info.push_back(f.info);
        m.surfaces.push_back({"face_" + std::to_string(index), std::move(ts)});
      }
    } catch (const Standard_Failure& e) {
      throw IoError(where, "OpenCASCADE failed while reading: " + failure_text(e));
    }
  }
  if (m.surfaces.empty()) throw IoError(where, "contains no faces: nothing to import");
  rep.faces = m.surfaces.size();
  m.name = path.stem().string();
  m.units = rep.units;
  m.metadata["source"] = path.filename().string();
  m.metadata["source_format"] = format == CadFormat::kIges ? "IGES" : "STEP";
  if (report) *report = std::move(rep);
  return m;
}

}  // namespace loftsman

#if defined(LOFTSMAN_SANITIZE)
// LeakSanitizer settings of every program that links this adapter (sanitizer builds only).
// OpenCASCADE's data-exchange controllers allocate their settings and editors once per process
// and never free them (a constant ~3 KB, whatever the number of calls). Those allocations are
// suppressed by the OpenCASCADE functions that make them; anything reached from our code through
// other paths is still reported. OpenCASCADE is built without frame pointers, so the slow
// unwinder is needed for the stacks to reach those functions.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:Interface_Static::Init\n"
         "leak:STEPControl_Controller::STEPControl_Controller\n"
         "leak:IGESControl_Controller::IGESControl_Controller\n"
         "leak:XSAlgo::Init\n"
         "leak:STEPConstruct_ContextTool::GetDefaultAxis\n"
         "leak:IFSelect_Editor::IFSelect_Editor\n"
         "leak:GeomToStep_MakeDirection::GeomToStep_MakeDirection\n";
}
extern "C" const char* __asan_default_options() { return "fast_unwind_on_malloc=0"; }
// print_suppressions=0: the statistics would otherwise land on stderr of every run, where the
// command line promises one line per error.
extern "C" const char* __lsan_default_options() { return "fast_unwind_on_malloc=0:print_suppressions=0"; }
#endif
