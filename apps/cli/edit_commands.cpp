// The editing commands: move, refine, extrude, delete (crease and merge in their own files). Each
// reads a native model, edits one surface through the Editor gateway (check first, then do), writes
// the model atomically (in place unless -o) and prints the control-point economy: the T-spline's
// control points before and after, against those of the exact NURBS conversion of the result.

#include <iostream>
#include <map>
#include <sstream>

#include "cli_common.h"
#include "commands.h"
#include "loftsman/core/errors.h"
#include "loftsman/extract/nurbs.h"
#include "loftsman/io/json_io.h"
#include "loftsman/io_occt/cad_export.h"
#include "loftsman/knots/analysis_suitable.h"
#include "loftsman/ops/crease.h"
#include "loftsman/ops/editor.h"
#include "loftsman/ops/extrude.h"
#include "loftsman/ops/merge.h"

namespace loftsman::cli {

EditTarget::EditTarget(const std::string& file, const std::string& surface,
                       const std::string& output)
    : file_(file), output_(output.empty() ? file : output), model_(load_model(file)) {
  if (model_.surfaces.empty()) throw CliError(file, "the model has no surfaces");
  if (surface.empty() && model_.surfaces.size() > 1) {
    std::string names;
    for (const NamedSurface& ns : model_.surfaces) names += " '" + ns.name + "'";
    throw CliError(file, "the model has " + std::to_string(model_.surfaces.size()) +
                             " surfaces; choose one with --surface:" + names);
  }
  index_ = surface.empty()
               ? 0
               : static_cast<std::size_t>(select_surfaces(model_, surface, file).front() -
                                          model_.surfaces.data());
  try {
    editor_ = std::make_unique<Editor>(model_.surfaces[index_].surface);
  } catch (const Error& e) {
    throw CliError(file,
                   "surface '" + model_.surfaces[index_].name + "' cannot be edited: " + e.what());
  }
  before_ = editor_->surface().n_control_points();
}

EditTarget::~EditTarget() = default;

const std::string& EditTarget::surface_name() const {
  return model_.surfaces[index_].name;
}

std::string EditTarget::economy() const {
  const TSpline& ts = editor_->surface();
  // As IGES/STEP export writes them (with knots lowered where exact), like 'info'.
  const std::size_t nurbs = exported_control_points(to_nurbs(ts, editor_->bezier()));
  std::ostringstream os;
  os << "control points " << before_ << " -> " << ts.n_control_points() << " (as NURBS: " << nurbs
     << ", T-spline/NURBS " << std::fixed;
  os.precision(2);
  os << static_cast<double>(ts.n_control_points()) / static_cast<double>(nurbs)
     << "), analysis-suitable ";
  // Analysis-suitability is a property of T-junction extensions in a chart; star points have none.
  if (ts.mesh().has_star_points())
    os << "n/a (star points)";
  else
    os << (check_analysis_suitable(ts).suitable ? "yes" : "no");
  return os.str();
}

void EditTarget::write() {
  model_.surfaces[index_].surface = editor_->surface();
  write_model(model_, output_);
  std::cout << "wrote " << output_ << "\n";
}

void EditTarget::refuse_if(const std::string& why) const {
  if (!why.empty()) throw CliError(file_, "surface '" + surface_name() + "': " + why);
}

int run_move(const MoveOptions& o) {
  EditTarget t(o.model, o.surface, o.output);
  const VertexId v(o.vertex);
  if (o.vertex >= t.editor().surface().n_control_points())
    t.refuse_if("there is no control point " + std::to_string(o.vertex) + " (the surface has " +
                std::to_string(t.editor().surface().n_control_points()) + ")");
  const Point3 from = t.editor().surface().point(v);
  const Point3 to = o.to ? Point3{(*o.to)[0], (*o.to)[1], (*o.to)[2]}
                         : from + Vec3{(*o.by)[0], (*o.by)[1], (*o.by)[2]};
  t.refuse_if(t.editor().check_move(v, to));
  t.editor().move(v, to);
  std::cout.precision(17);
  std::cout << "moved control point " << o.vertex << " of '" << t.surface_name() << "' from ("
            << from.x << ", " << from.y << ", " << from.z << ") to (" << to.x << ", " << to.y
            << ", " << to.z << "); " << t.editor().last_rebuilt() << " Bezier patches updated\n";
  t.write();
  return 0;
}

int run_refine(const RefineCliOptions& o) {
  EditTarget t(o.model, o.surface, o.output);
  const TSpline& ts = t.editor().surface();
  std::vector<KnotLine> lines;
  try {
    if (o.edge) {
      EdgePoint p{VertexId((*o.edge)[0]), VertexId((*o.edge)[1]), o.at};
      p.into = o.into == "left"    ? EdgePoint::Into::kLeft
               : o.into == "right" ? EdgePoint::Into::kRight
                                   : EdgePoint::Into::kBoth;
      lines = lines_for(ts, p);
    } else if (o.face) {
      lines = lines_for(ts, FacePoint{{(*o.face)[0], (*o.face)[1]}});
    } else {
      const std::string& l = *o.line;
      if (l.size() < 3 || (l[0] != 's' && l[0] != 't') || l[1] != '=')
        throw CliError(o.model, "--line takes s=VALUE or t=VALUE, got '" + l + "'");
      double value = 0;
      try {
        value = std::stod(l.substr(2));
      } catch (const std::exception&) {
        throw CliError(o.model, "--line takes s=VALUE or t=VALUE, got '" + l + "'");
      }
      if (!o.range) throw CliError(o.model, "--line needs --range FROM TO (the other coordinate)");
      lines.push_back({l[0] == 's', value, (*o.range)[0], (*o.range)[1]});
    }
  } catch (const InvalidInput& e) {
    t.refuse_if(e.what());
  }
  t.refuse_if(t.editor().check_refine(lines));
  RefineReport r;
  try {
    r = t.editor().refine(lines, {.analysis_suitable = o.analysis_suitable});
  } catch (const Error& e) {
    t.refuse_if(e.what());
  }
  std::cout << "refined '" << t.surface_name() << "' exactly: " << r.requested.size()
            << " requested, " << r.forced.size() << " forced by the rules";
  if (o.analysis_suitable)
    std::cout << ", " << r.for_suitability.size() << " for analysis-suitability";
  std::cout << " (" << r.rounds << " rounds); " << t.editor().last_rebuilt()
            << " Bezier elements rebuilt\n";
  for (const KnotLine& l : r.lengthened)
    std::cout << "lengthened the row " << (l.constant_s ? "s=" : "t=") << l.value << " to ["
              << l.from << ", " << l.to
              << "]: as asked it would give a new point a blending function that is zero "
                 "everywhere (rows at zero knot distance meet there)\n";
  if (!r.requested.empty() || !r.forced.empty()) {
    std::cout << "new control points:";
    for (VertexId v : r.requested) std::cout << " " << v.idx();
    for (VertexId v : r.forced) std::cout << " " << v.idx();
    for (VertexId v : r.for_suitability) std::cout << " " << v.idx();
    std::cout << "\n";
  }
  std::cout << t.economy() << "\n";
  t.write();
  return 0;
}

int run_extrude(const ExtrudeCliOptions& o) {
  EditTarget t(o.model, o.surface, o.output);
  ExtrudeOptions x;
  const std::size_t n_faces = t.editor().surface().mesh().n_faces();
  for (std::size_t f : o.faces) {
    if (f >= n_faces)
      t.refuse_if("there is no face " + std::to_string(f) + " (the surface has " +
                  std::to_string(n_faces) + " faces)");
    x.faces.push_back(FaceId(static_cast<std::uint32_t>(f)));
  }
  if (o.by) x.by = Vec3{(*o.by)[0], (*o.by)[1], (*o.by)[2]};
  if (o.distance) x.distance = *o.distance;
  // The check builds the whole result (check_extrude), so refuse on the edit's own reason
  // instead of paying for it twice.
  ExtrudeReport r;
  try {
    r = t.editor().extrude(x);
  } catch (const InvalidInput& e) {
    t.refuse_if(e.what());
  }
  std::map<int, int> valences;
  for (VertexId v : r.star_points) ++valences[t.editor().surface().mesh().valence(v)];
  std::cout << "extruded " << o.faces.size() << (o.faces.size() == 1 ? " face" : " faces")
            << " of '" << t.surface_name() << "': a ring of " << r.ring_faces << " faces in "
            << r.rows.size() << " rows; star points:";
  const char* sep = " ";
  for (const auto& [n, count] : valences) {
    std::cout << sep << count << " of valence " << n;
    sep = ", ";
  }
  std::cout << "; " << r.refined << " control points added first by exact refinement (spacing "
            << r.spacing << " round each corner)\n"
            << "lifted faces (extrude them again with --faces):";
  for (FaceId f : r.lifted_faces) std::cout << " " << f.idx();
  std::cout << "\n" << t.economy() << "\n";
  t.write();
  return 0;
}

int run_delete(const DeleteCliOptions& o) {
  EditTarget t(o.model, o.surface, o.output);
  DeleteOptions d;
  d.mode = o.exact ? DeleteOptions::Mode::kExact : DeleteOptions::Mode::kDesigner;
  d.line = o.line == "s"   ? DeleteOptions::Line::kConstantS
           : o.line == "t" ? DeleteOptions::Line::kConstantT
                           : DeleteOptions::Line::kAuto;
  t.refuse_if(t.editor().check_delete(VertexId(o.vertex), d));
  const DeleteReport r = t.editor().delete_point(VertexId(o.vertex), d);
  std::cout.precision(3);
  std::cout << "deleted control point " << o.vertex << " of '" << t.surface_name() << "'";
  if (r.removed.size() > 1) {
    std::cout << " and " << r.removed.size() - 1 << " the rules forced out (";
    const char* sep = "";
    for (VertexId v : r.removed)
      if (v != VertexId(o.vertex)) {
        std::cout << sep << v.idx();
        sep = " ";
      }
    std::cout << ")";
  }
  std::cout << "; " << r.refitted.size() << " neighbours refitted; ";
  if (r.exact) {
    std::cout << "surface unchanged (exact delete)";
  } else {
    std::cout << "surface changed by up to " << r.max_deviation << " model units, only within s ["
              << r.changed.s0 << ", " << r.changed.s1 << "] t [" << r.changed.t0 << ", "
              << r.changed.t1 << "]";
  }
  std::cout << "; control point ids after " << o.vertex << " close up\n";
  std::cout << t.economy() << "\n";
  t.write();
  return 0;
}

int run_crease(const CreaseCliOptions& o) {
  EditTarget t(o.model, o.surface, o.output);
  std::vector<VertexId> vs;
  for (std::size_t v : o.vertices) vs.push_back(VertexId(v));
  EdgeChain chain;
  try {
    chain = chain_of(t.editor().surface(), vs);
  } catch (const Error& e) {
    t.refuse_if(e.what());
  }
  std::ostringstream where;
  where << (chain.constant_s ? "s = " : "t = ") << chain.value << ", "
        << (chain.constant_s ? "t" : "s") << " in [" << chain.from << ", " << chain.to << "]";
  if (o.remove) {
    t.refuse_if(t.editor().check_uncrease(chain));
    const UncreaseReport r = t.editor().uncrease(chain);
    std::cout.precision(3);
    std::cout << "removed the crease along " << where.str() << " of '" << t.surface_name()
              << "': " << r.removed.size() << " control points of its rows; surface "
              << (r.exact ? "unchanged" : "changed by up to ")
              << (r.exact ? std::string()
                          : std::to_string(r.max_deviation) + " model units (refitted)")
              << "; ids after removed points close up\n";
  } else {
    const CreaseKind kind = o.soft ? CreaseKind::kSoft : CreaseKind::kHard;
    t.refuse_if(t.editor().check_crease(chain, kind));
    const CreaseReport r = t.editor().crease(chain, kind);
    std::cout << (o.soft ? "soft-creased (C1) '" : "creased (C0) '") << t.surface_name()
              << "' along " << where.str() << " exactly: knot multiplicity "
              << r.multiplicity_before << " -> " << r.multiplicity_after << ", " << r.added.size()
              << " control points at zero distance, " << r.forced.size()
              << " forced by the rules; move them (loftsman move) to shape the crease\n";
  }
  std::cout << t.economy() << "\n";
  t.write();
  return 0;
}

namespace {

DomainSide side_of(const std::string& s, const std::string& file) {
  for (DomainSide d : {DomainSide::kSMin, DomainSide::kSMax, DomainSide::kTMin, DomainSide::kTMax})
    if (s == to_string(d)) return d;
  throw CliError(file, "unknown side '" + s + "'; use s_min, s_max, t_min or t_max");
}

const NamedSurface& pick(const Model& m, const std::string& name, const std::string& file) {
  if (name.empty() && m.surfaces.size() != 1)
    throw CliError(file, "the model has " + std::to_string(m.surfaces.size()) +
                             " surfaces; choose one with --surface-a/-b");
  return *select_surfaces(m, name, file).front();
}

}  // namespace

namespace {

// Two models, merge.h's merge (the inputs were counted when the options were parsed).
int run_merge_pair(const MergeCliOptions& o) {
  const std::string &file_a = o.inputs[0], &file_b = o.inputs[1];
  const Model ma = load_model(file_a), mb = load_model(file_b);
  if (ma.units != mb.units)
    throw CliError(file_b, "its units (" + mb.units + ") differ from " + file_a + "'s (" +
                               ma.units + "); convert one first so the seams can match");
  const NamedSurface& a = pick(ma, o.surface_a, file_a);
  const NamedSurface& b = pick(mb, o.surface_b, file_b);
  MergeOptions opt;
  opt.continuity = o.c2 ? Continuity::kC2 : Continuity::kC0;
  opt.reverse_seam = o.reverse;
  opt.gap_tolerance = o.gap_tolerance;
  const DomainSide sa = side_of(o.side_a, file_a), sb = side_of(o.side_b, file_b);
  Editor ed(a.surface);
  if (const std::string why = ed.check_merge(sa, b.surface, sb, opt); !why.empty())
    throw CliError(file_a, "cannot merge '" + a.name + "' (" + o.side_a + ") with '" + b.name +
                               "' of " + file_b + " (" + o.side_b + "): " + why);
  const MergeReport r = ed.merge(sa, b.surface, sb, opt);
  std::cout.precision(3);
  std::cout << "merged '" << a.name << "' (" << r.points_a << " control points) and '" << b.name
            << "' (" << r.points_b << ") " << (o.c2 ? "C2" : "C0")
            << " along the seam: " << r.seam_points << " shared seam points, "
            << r.added_a.size() + r.added_b.size() << " added to match the seam knots, seam gap "
            << r.max_seam_gap << "\n";
  std::cout << "control points " << r.points_a + r.points_b << " -> " << r.points_after
            << " (as NURBS: " << r.nurbs_points << ")\n";
  Model out = ma;
  out.surfaces.clear();
  out.surfaces.push_back({o.name, ed.surface()});
  write_model(out, o.output);
  std::cout << "wrote " << o.output << "\n";
  return 0;
}

SideJoin parse_join(const std::string& spec, std::size_t parts, const std::string& file) {
  // The form was checked by the option's validator: I:SIDE:J:SIDE.
  std::vector<std::string> f;
  std::stringstream ss(spec);
  for (std::string x; std::getline(ss, x, ':');) f.push_back(x);
  SideJoin j;
  const unsigned long a = std::stoul(f[0]), b = std::stoul(f[2]);
  for (unsigned long i : {a, b})
    if (i > parts)
      throw CliError(file, "--join " + spec + ": there is no part " + std::to_string(i) +
                               " (the models have " + std::to_string(parts) + " surfaces)");
  j.a = a - 1;
  j.b = b - 1;
  j.side_a = side_of(f[1], file);
  j.side_b = side_of(f[3], file);
  return j;
}

}  // namespace

int run_merge(const MergeCliOptions& o) {
  if (o.joins.empty()) return run_merge_pair(o);
  // Every surface of every model is a part, in order.
  std::vector<Model> models;
  std::vector<std::pair<std::string, std::string>> names;  // model file, surface name
  std::vector<TSpline> parts;
  for (const std::string& file : o.inputs) {
    models.push_back(load_model(file));
    if (models.back().units != models.front().units)
      throw CliError(file, "its units (" + models.back().units + ") differ from " +
                               o.inputs.front() + "'s (" + models.front().units +
                               "); convert one first so the seams can match");
    for (const NamedSurface& s : models.back().surfaces) {
      names.push_back({file, s.name});
      parts.push_back(s.surface);
    }
  }
  std::vector<SideJoin> joins;
  for (const std::string& spec : o.joins)
    joins.push_back(parse_join(spec, parts.size(), o.inputs.front()));
  JoinOptions opt;
  opt.gap_tolerance = o.gap_tolerance;
  Editor ed(parts.front());
  const std::vector<TSpline> others(parts.begin() + 1, parts.end());
  // The check builds the whole result, so refuse on the edit's own reason.
  JoinReport r;
  try {
    r = ed.join(others, joins, opt);
  } catch (const InvalidInput& e) {
    throw CliError(o.inputs.front(), e.what());
  }
  std::map<int, int> valences;
  for (VertexId v : r.star_points) ++valences[ed.surface().mesh().valence(v)];
  std::cout.precision(3);
  std::cout << "joined " << parts.size() << " surfaces (";
  for (std::size_t i = 0; i < names.size(); ++i)
    std::cout << (i ? ", " : "") << i + 1 << " '" << names[i].second << "'";
  std::cout << ") along " << joins.size() << " seams, C2; star points:";
  if (valences.empty()) std::cout << " none";
  const char* sep = " ";
  for (const auto& [n, count] : valences) {
    std::cout << sep << count << " of valence " << n;
    sep = ", ";
  }
  std::cout << "\n"
            << r.refined << " control points added by exact refinement (spacing " << r.spacing
            << " round each star point, seam strips opened to " << r.opened << "), seam gap "
            << r.max_seam_gap << "\n";
  const std::size_t nurbs = exported_control_points(to_nurbs(ed.surface(), ed.bezier()));
  std::cout << "control points " << r.points_in << " -> " << r.points_after
            << " (as NURBS: " << nurbs << ")\n";
  Model out = models.front();
  out.surfaces.clear();
  out.surfaces.push_back({o.name, ed.surface()});
  write_model(out, o.output);
  std::cout << "wrote " << o.output << "\n";
  return 0;
}

}  // namespace loftsman::cli
