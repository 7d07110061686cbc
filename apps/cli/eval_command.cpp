#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "loftsman/core/errors.h"
#include "loftsman/eval/evaluator.h"
#include "loftsman/eval/surface_evaluator.h"
#include "loftsman/extract/bezier_mesh.h"
#include "loftsman/star/star_region.h"

namespace loftsman::cli {
namespace {

/// One parameter read from a file, with its line number for error messages.
struct Sample {
  Param p;
  int line = 0;
};

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

/// Parses one number at the front of `s` and drops it; false if there is none.
bool take_number(std::string_view& s, double& out) {
  s = trim(s);
  const char* end = s.data() + s.size();
  // from_chars rejects a leading '+', which people write; accept it.
  const char* b = s.data();
  if (b != end && *b == '+') ++b;
  auto r = std::from_chars(b, end, out);
  if (r.ec != std::errc() || b == end) return false;
  if (r.ptr != end && *r.ptr != ' ' && *r.ptr != '\t' && *r.ptr != ',') return false;
  s = std::string_view(r.ptr, static_cast<std::size_t>(end - r.ptr));
  s = trim(s);
  if (!s.empty() && s.front() == ',') s.remove_prefix(1);  // "s, t" is read too
  return true;
}

/// A point named by face: a face id and (u, v) in [0, 1]^2 across the face's frame.
struct FaceSample {
  FaceId face;
  double u = 0, v = 0;
  int line = 0;
};

/// The lines of a parameter file, each `n` numbers (`form` names them in messages), with their
/// line numbers.
std::vector<std::pair<std::vector<double>, int>> read_numbers(std::istream& in,
                                                              const std::string& label, int n,
                                                              const char* form) {
  std::vector<std::pair<std::vector<double>, int>> out;
  std::string line;
  for (int k = 1; std::getline(in, line); ++k) {
    std::string_view rest = trim(line);
    if (rest.empty() || rest.front() == '#') continue;
    const std::string where = label + ":" + std::to_string(k);
    std::vector<double> x(static_cast<std::size_t>(n));
    bool ok = true;
    for (double& v : x) ok = ok && take_number(rest, v);
    if (!ok || !trim(rest).empty())
      throw CliError(where, "expected " + std::to_string(n) + " numbers \"" + form + "\", got \"" +
                                std::string(trim(line)) + "\"");
    for (double v : x)
      if (!std::isfinite(v))
        throw CliError(
            where, "parameters must be finite numbers, got \"" + std::string(trim(line)) + "\"");
    out.emplace_back(std::move(x), k);
  }
  if (in.bad()) throw CliError(label, "read error");
  return out;
}

std::vector<std::pair<std::vector<double>, int>> read_numbers(const std::string& path, int n,
                                                              const char* form) {
  if (path == "-") return read_numbers(std::cin, "<stdin>", n, form);
  std::ifstream in(path);
  if (!in) throw CliError(path, std::string("cannot open parameter file: ") + std::strerror(errno));
  return read_numbers(in, path, n, form);
}

std::vector<Sample> read_params(const std::string& path) {
  std::vector<Sample> out;
  for (const auto& [x, line] : read_numbers(path, 2, "s t")) out.push_back({{x[0], x[1]}, line});
  return out;
}

std::vector<FaceSample> read_face_params(const std::string& path, std::size_t n_faces) {
  const std::string label = path == "-" ? "<stdin>" : path;
  std::vector<FaceSample> out;
  for (const auto& [x, line] : read_numbers(path, 3, "face u v")) {
    const std::string where = label + ":" + std::to_string(line);
    if (x[0] < 0 || x[0] != std::floor(x[0]) || x[0] >= static_cast<double>(n_faces))
      throw CliError(where, "face " + std::to_string(x[0]) +
                                " is not a face id: the model's faces are 0 to " +
                                std::to_string(n_faces - 1) + " (its \"faces\" array)");
    if (x[1] < 0 || x[1] > 1 || x[2] < 0 || x[2] > 1)
      throw CliError(where, "u and v must lie in [0, 1] (fractions across the face)");
    out.push_back({FaceId(static_cast<std::size_t>(x[0])), x[1], x[2], line});
  }
  return out;
}

/// Coordinate i of n samples over [lo, hi], both ends exact.
double grid_value(double lo, double hi, int i, int n) {
  return i == n - 1 ? hi : lo + (hi - lo) * (static_cast<double>(i) / (n - 1));
}

std::string domain_text(const ParamBox& b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "s in [%.17g, %.17g], t in [%.17g, %.17g]", b.s0, b.s1, b.t0,
                b.t1);
  return buf;
}

}  // namespace

namespace {

void print_point(const SurfacePoint& sp) {
  char line[256];
  const int n = std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g %.17g\n", sp.p.x,
                              sp.p.y, sp.p.z, sp.normal.x, sp.normal.y, sp.normal.z);
  std::fwrite(line, 1, static_cast<std::size_t>(n), stdout);
}

// Points named by face ((u, v) across the face's frame), on any surface: the elements of the
// Bezier cache (extract/bezier_mesh.h), with no chart needed.
int eval_by_face(const EvalOptions& o, const NamedSurface& ns) {
  std::unique_ptr<BezierMesh> bm;
  try {
    bm = std::make_unique<BezierMesh>(ns.surface);
  } catch (const Error& e) {
    throw CliError(o.model, "surface '" + ns.name + "' cannot be evaluated: " + one_line(e.what()));
  }
  const SurfaceEvaluator ev(*bm);
  const TSpline& ts = ns.surface;
  const FaceFrames& frames = ts.face_frames();
  auto location = [&](const FaceSample& q) {
    const auto& size = frames.size[q.face.idx()];
    return bm->locate_in_face(q.face, FaceUV{q.u * size[0], q.v * size[1]});
  };
  // Every input is checked before anything is printed, so bad input leaves no partial output.
  std::vector<FaceSample> samples;
  if (o.face_params) {
    samples = read_face_params(*o.face_params, ts.mesh().n_faces());
  } else {
    // --grid on a surface without a chart: N x N points across each face of the domain.
    const int n = *o.grid;
    for (std::size_t f = 0; f < ts.mesh().n_faces(); ++f) {
      if (!bm->locate_in_face(FaceId(f), FaceUV{})) continue;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          samples.push_back({FaceId(f), grid_value(0, 1, i, n), grid_value(0, 1, j, n), 0});
    }
  }
  const std::string label =
      o.face_params ? (*o.face_params == "-" ? "<stdin>" : *o.face_params) : o.model;
  std::vector<SurfaceLocation> at;
  for (const FaceSample& q : samples) {
    const auto l = location(q);
    if (!l)
      throw CliError(label + ":" + std::to_string(q.line),
                     "face " + std::to_string(q.face.idx()) + " of surface '" + ns.name +
                         "' is not part of its domain: it has zero width (a row of zero knot "
                         "intervals) or lies beyond a floating boundary; name a face of the "
                         "surface itself");
    at.push_back(*l);
  }
  for (const SurfaceLocation& l : at) print_point(ev.evaluate(l));
  std::fflush(stdout);
  return 0;
}

}  // namespace

int run_eval(const EvalOptions& o) {
  const Model model = load_model(o.model);
  if (model.surfaces.empty()) throw CliError(o.model, "the model has no surface to evaluate");
  const NamedSurface* ns = &model.surfaces.front();
  if (!o.surface.empty()) {
    try {
      ns = &model.surface(o.surface);
    } catch (const Error& e) {
      throw CliError(o.model, e.what());
    }
  }
  // Star points leave the surface without a global chart: its points are named by face.
  const bool stars = !interior_star_points(ns->surface.mesh()).empty();
  if (o.face_params || (o.grid && stars)) return eval_by_face(o, *ns);
  if (stars)
    throw CliError(o.model, "surface '" + ns->name +
                                "' has star points, so no global (s, t) parameters; name points by "
                                "face instead: --face-params FILE of \"face u v\" lines");

  std::unique_ptr<DirectEvaluator> ev;
  try {
    ev = std::make_unique<DirectEvaluator>(ns->surface);
  } catch (const Error& e) {
    throw CliError(o.model,
                   "surface '" + ns->name + "' cannot be evaluated: " + one_line(e.what()));
  }
  const ParamBox b = ev->bounds();
  auto point_text = [](const Param& p) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.17g, %.17g)", p.s, p.t);
    return std::string(buf);
  };
  const std::string outside =
      " is outside the domain of surface '" + ns->name + "' (" + domain_text(b) + ")";
  // `where` is called only on failure: (file, problem prefix) naming the input.
  auto print = [&](const Param& p, auto&& where) {
    SurfacePoint sp;
    try {
      sp = ev->evaluate(p);
    } catch (const Error& e) {
      const auto [file, what] = where();
      throw CliError(file, what + point_text(p) + ": " + one_line(e.what()));
    }
    print_point(sp);
  };

  // Every input is checked before anything is printed, so bad input leaves no partial output.
  if (o.grid) {
    const int n = *o.grid;
    auto at = [&](int i, int j) {
      return Param{grid_value(b.s0, b.s1, i, n), grid_value(b.t0, b.t1, j, n)};
    };
    auto where = [&](int i, int j) {
      return std::pair<std::string, std::string>(
          o.model, "grid point (" + std::to_string(i) + ", " + std::to_string(j) + ") at ");
    };
    // Faces that tile the bounding rectangle hold every grid point: then the points stream out
    // at once instead of after n^2 checks (a --grid of 10^5 checked 10^10 first).
    const Parameterization& pz = ns->surface.parameterization();
    double area = 0;
    for (std::size_t f = 0; f < pz.face_box.size(); ++f)
      if (pz.face_in_domain[f]) area += pz.face_box[f].width() * pz.face_box[f].height();
    const bool rectangle =
        std::abs(area - b.width() * b.height()) <= 1e-12 * b.width() * b.height();
    for (int j = 0; j < n && !rectangle; ++j)
      for (int i = 0; i < n; ++i)
        if (!ev->in_domain(at(i, j))) {
          const auto [file, what] = where(i, j);
          throw CliError(file, what + point_text(at(i, j)) + outside);
        }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) print(at(i, j), [&] { return where(i, j); });
  } else {
    const std::string label = *o.params == "-" ? "<stdin>" : *o.params;
    const std::vector<Sample> samples = read_params(*o.params);
    auto where = [&](const Sample& s) {
      return std::pair<std::string, std::string>(label + ":" + std::to_string(s.line),
                                                 "parameter ");
    };
    for (const Sample& s : samples)
      if (!ev->in_domain(s.p))
        throw CliError(where(s).first, "parameter " + point_text(s.p) + outside);
    for (const Sample& s : samples) print(s.p, [&] { return where(s); });
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace loftsman::cli
