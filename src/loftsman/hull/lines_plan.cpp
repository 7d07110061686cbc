#include "loftsman/hull/lines_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "loftsman/core/errors.h"
#include "loftsman/eval/surface_evaluator.h"

namespace loftsman {
namespace {

using Polyline = std::vector<Point3>;

std::string num(double v, int digits = 3) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  std::string s = buf;
  if (s == "-0.000" || s == "-0.00" || s == "-0.0" || s == "-0") s.erase(0, 1);
  return s;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// The port half of a curve: |y| for a symmetric half model (its own side, whichever it is),
// otherwise the pieces with y >= 0, cut where the curve crosses the centre plane.
void to_port(const Polyline& in, bool symmetric, std::vector<Polyline>& out) {
  if (in.size() < 2) return;
  if (symmetric) {
    Polyline p = in;
    for (Point3& q : p) q.y = std::abs(q.y);
    out.push_back(std::move(p));
    return;
  }
  Polyline cur;
  for (std::size_t k = 0; k < in.size(); ++k) {
    const Point3& q = in[k];
    if (k > 0) {
      const Point3& p = in[k - 1];
      if ((p.y < 0) != (q.y < 0)) {
        const double t = p.y / (p.y - q.y);
        Point3 c = p + (q - p) * t;
        c.y = 0;
        cur.push_back(c);
        if (q.y < 0) {
          if (cur.size() >= 2) out.push_back(cur);
          cur.clear();
        }
      }
    }
    if (q.y >= 0) cur.push_back(q);
  }
  if (cur.size() >= 2) out.push_back(cur);
}

Polyline branch_points(const SectionBranch& b) {
  Polyline p;
  for (const SectionPoint& sp : b.points) p.push_back(sp.p);
  if (b.closed && !p.empty()) p.push_back(p.front());
  return p;
}

// Curves of a section by a plane symmetric in y (station, waterline): the surfaces' own branches.
std::vector<Polyline> symmetric_plane_curves(const HullModel& hull, const Plane& plane,
                                             const SectionOptions& so) {
  std::vector<Polyline> out;
  for (const HullBranch& hb : hull_section(hull, plane, so)) {
    if (hb.mirrored) continue;
    to_port(branch_points(hb.branch), hull.symmetric(), out);
  }
  return out;
}

// Curves of the buttock y = b > 0: a symmetric half meets it either itself or through its mirror.
std::vector<Polyline> buttock_curves(const HullModel& hull, double b, const SectionOptions& so) {
  std::vector<Polyline> out;
  for (const HullBranch& hb : hull_section(hull, plane_y(b), so)) {
    Polyline p = branch_points(hb.branch);
    if (p.size() >= 2) out.push_back(std::move(p));
  }
  return out;
}

// The edges of every surface's domain, whatever its shape (keel, stem, stern, sheer, transom): the
// element sides on the domain's boundary, each sampled on the exact surface at points at most
// about `step` apart, joined end to end into polylines.
std::vector<Polyline> outline_curves(const HullModel& hull, double step) {
  std::vector<Polyline> out;
  const double tiny = 1e-9 * hull.size();
  for (std::size_t i = 0; i < hull.n_surfaces(); ++i) {
    const BezierMesh& m = hull.mesh(i);
    const SurfaceEvaluator ev(m);
    std::vector<Polyline> pieces;
    for (std::size_t e = 0; e < m.n_elements(); ++e)
      for (int k = 0; k < 4; ++k) {
        if (!m.is_boundary_side(e, k)) continue;
        auto at = [&](double x) {
          const auto uv = side_point(k, x);
          return ev.point(SurfaceLocation(static_cast<std::uint32_t>(e), uv[0], uv[1]));
        };
        double length = 0;
        for (int j = 0; j < 16; ++j) length += distance(at(j / 16.0), at((j + 1) / 16.0));
        const int n = std::clamp(static_cast<int>(std::ceil(length / step)), 4, 1024);
        Polyline p;
        for (int j = 0; j <= n; ++j) p.push_back(at(double(j) / n));
        pieces.push_back(std::move(p));
      }
    // Join pieces whose ends meet (sides run counter-clockwise, so one's end is the next's start).
    std::vector<char> used(pieces.size(), 0);
    for (std::size_t a = 0; a < pieces.size(); ++a) {
      if (used[a]) continue;
      used[a] = 1;
      Polyline line = pieces[a];
      for (bool grew = true; grew;) {
        grew = false;
        for (std::size_t b = 0; b < pieces.size(); ++b) {
          if (used[b] || distance(line.back(), pieces[b].front()) > tiny) continue;
          line.insert(line.end(), pieces[b].begin() + 1, pieces[b].end());
          used[b] = 1;
          grew = true;
        }
      }
      double ext = 0;
      for (const Point3& q : line) ext = std::max(ext, distance(q, line.front()));
      if (ext > tiny) to_port(line, hull.symmetric(), out);
    }
  }
  return out;
}

struct Frame {
  double x = 0, y = 0, w = 0, h = 0;
};

class Svg {
 public:
  std::ostringstream o;
  void line(double x0, double y0, double x1, double y1, const std::string& cls) {
    o << "<line class=\"" << cls << "\" x1=\"" << num(x0) << "\" y1=\"" << num(y0) << "\" x2=\""
      << num(x1) << "\" y2=\"" << num(y1) << "\"/>\n";
  }
  void text(double x, double y, const std::string& s, const std::string& anchor = "middle",
            const std::string& cls = "") {
    o << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" text-anchor=\"" << anchor << "\"";
    if (!cls.empty()) o << " class=\"" << cls << "\"";
    o << ">" << escape(s) << "</text>\n";
  }
  void rect(const Frame& f, const std::string& cls) {
    o << "<rect class=\"" << cls << "\" x=\"" << num(f.x) << "\" y=\"" << num(f.y) << "\" width=\""
      << num(f.w) << "\" height=\"" << num(f.h) << "\"/>\n";
  }
  template <class F>
  void polyline(const Polyline& p, const std::string& cls, const std::string& data, F map) {
    o << "<polyline class=\"" << cls << "\"" << data << " points=\"";
    for (std::size_t k = 0; k < p.size(); ++k) {
      const auto [x, y] = map(p[k]);
      o << (k ? " " : "") << num(x) << "," << num(y);
    }
    o << "\"/>\n";
  }
};

// 1:N with N = base x 10^k: the ISO 5455 series (1, 2, 5) with the ship-drawing steps between.
const double kStandardScales[] = {1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 7.5};

}  // namespace

std::string lines_plan_svg(const HullModel& hull, const LinesPlanOptions& opt) {
  if (!(opt.design_draft > 0)) throw InvalidInput("lines plan: the design draft must be > 0");
  if (!(opt.metres_per_unit > 0)) throw InvalidInput("lines plan: metres_per_unit must be > 0");
  const double T = opt.design_draft, mpu = opt.metres_per_unit;
  // Main particulars at the design waterline (exact extremes; no closure needed for them).
  HydrostaticsOptions ho;
  ho.closure_tolerance = -1;
  ho.sections = opt.sections;
  ho.metres_per_unit = mpu;
  const Hydrostatics hs = hydrostatics(hull, {T, 0, 0}, ho);
  const double fwd_sign = opt.bow_at_plus_x ? 1.0 : -1.0;
  Perpendiculars pp;
  if (opt.perpendiculars) {
    pp = *opt.perpendiculars;
  } else {
    pp.x_ap = hs.x_ref - fwd_sign * hs.lpp / 2;
    pp.x_fp = hs.x_ref + fwd_sign * hs.lpp / 2;
  }
  const double lpp = std::abs(pp.x_fp - pp.x_ap), x_mid = 0.5 * (pp.x_ap + pp.x_fp);
  const double beam = hs.bwl;
  if (!(lpp > 0)) throw InvalidInput("lines plan: the perpendiculars coincide");

  // Stations, waterlines, buttocks.
  struct Station {
    double x;
    std::string label;
  };
  std::vector<Station> stations;
  if (!opt.station_x.empty()) {
    for (double x : opt.station_x) {
      const double st = 10 * (x - pp.x_ap) / (pp.x_fp - pp.x_ap);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3g", st);
      stations.push_back({x, buf});
    }
  } else {
    if (opt.stations < 1) throw InvalidInput("lines plan: need at least one station interval");
    for (int k = 0; k <= opt.stations; ++k)
      stations.push_back({pp.x_ap + (pp.x_fp - pp.x_ap) * k / opt.stations, std::to_string(k)});
  }
  const Point3 lo = hull.box_min(), hi = hull.box_max();
  const double zmin = std::min(0.0, lo.z), zmax = hi.z;
  const double yb = std::max(std::abs(lo.y), std::abs(hi.y));
  std::vector<double> wls = opt.waterlines;
  if (wls.empty())
    for (int k = 1; k * T / 4 < zmax - 1e-9 * hull.size(); ++k) wls.push_back(k * T / 4);
  std::vector<double> bls = opt.buttocks;
  if (bls.empty()) {
    // Evenly across the design waterplane's half breadth, from its innermost |y| (0 for a
    // monohull, the demihulls' inboard sides for a catamaran, whose tunnel no buttock should
    // spend itself in) to B / 2.
    double inner = beam / 2;
    for (const Polyline& c : symmetric_plane_curves(hull, plane_z(T), opt.sections))
      for (const Point3& q : c) inner = std::min(inner, std::abs(q.y));
    if (inner < 0.1 * beam / 2) inner = 0;
    for (int k = 1; k <= 3; ++k) bls.push_back(inner + k * (beam / 2 - inner) / 4);
  }

  // Scale and layout (mm on paper): profile top left, half-breadth plan under it, body plan right
  // of the profile, title block in the bottom right corner of the sheet (below the body plan, or
  // below everything when the half-breadth plan reaches under it).
  const double margin = 12, gap = 20, top_label = 14, title_w = 90, title_h = 36;
  struct Layout {
    double w, h;
    bool title_below;
  };
  auto need = [&](double s, double sheet_w) {
    const double lp = (hi.x - lo.x) * s, hp = (zmax - zmin) * s, hb = yb * s, wb = 2 * yb * s;
    const double w = std::max(2 * margin + lp + gap + wb, 2 * margin + title_w);
    const double views_h = margin + top_label + hp + gap + hb + 8;
    const double sw = std::max(sheet_w, w);
    const bool below = sw - margin - title_w < margin + lp + 10;
    const double h =
        below ? views_h + 6 + title_h + margin
              : std::max(views_h + margin, margin + top_label + hp + 12 + title_h + margin);
    return Layout{w, h, below};
  };
  double N = opt.scale;
  if (!(N > 0)) {
    N = 0;
    for (double decade = 1e-3; decade < 1e9 && N == 0; decade *= 10)
      for (double base : kStandardScales) {
        const double n = base * decade;
        const Layout l = need(1000 * mpu / n, opt.sheet_width_mm);
        if (l.w <= opt.sheet_width_mm && l.h <= opt.sheet_height_mm) {
          N = n;
          break;
        }
      }
    if (N == 0) throw InvalidInput("lines plan: the hull does not fit any scale");
  }
  const double s = 1000 * mpu / N;  // mm per model unit
  const Layout lay = need(s, opt.sheet_width_mm);
  const double W = std::max(opt.sheet_width_mm, lay.w), H = std::max(opt.sheet_height_mm, lay.h);
  const double lp = (hi.x - lo.x) * s, hp = (zmax - zmin) * s, hb = yb * s, wb = 2 * yb * s;
  const Frame prof{margin, margin + top_label, lp, hp};
  const Frame half{margin, prof.y + hp + gap, lp, hb};
  const Frame body{margin + lp + gap, prof.y, wb, hp};
  const Frame title{W - margin - title_w, H - margin - title_h, title_w, title_h};
  // Sections for drawing: chords of at most 0.5 mm on paper unless asked otherwise.
  SectionOptions so = opt.sections;
  if (so.max_step == 0) {
    so.max_step = 0.5 / s;
    so.max_cells_per_patch = std::max(so.max_cells_per_patch, 256);
  }

  // Screen coordinates: X along the length (bow right unless asked otherwise).
  const double draw_sign = fwd_sign * (opt.bow_right ? 1.0 : -1.0);
  const double umin = std::min(draw_sign * lo.x, draw_sign * hi.x);
  auto X = [&](double x) { return prof.x + s * (draw_sign * x - umin); };
  auto PY = [&](double z) { return prof.y + s * (zmax - z); };
  auto HY = [&](double y) { return half.y + s * (yb - std::abs(y)); };
  const double bxc = body.x + wb / 2;

  Svg svg;
  svg.o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(W)
        << "mm\" height=\"" << num(H) << "mm\" viewBox=\"0 0 " << num(W) << " " << num(H)
        << "\">\n<title>" << escape(opt.name) << " lines plan</title>\n<style>\n"
        << "line,polyline{fill:none;stroke-linecap:round;stroke-linejoin:round}\n"
        << ".frame{fill:none;stroke:#b0b0b0;stroke-width:0.1}\n"
        << ".grid{stroke:#8c8c8c;stroke-width:" << num(opt.grid_mm) << "}\n"
        << ".leader{stroke:#8c8c8c;stroke-width:0.08}\n"
        << ".base{stroke:#000;stroke-width:" << num(opt.line_mm) << "}\n"
        << ".dwl-line{stroke:#0050c8;stroke-width:" << num(opt.dwl_mm) << "}\n"
        << ".station,.waterline,.buttock{stroke:#000;stroke-width:" << num(opt.line_mm) << "}\n"
        << ".outline{stroke:#000;stroke-width:" << num(1.8 * opt.line_mm) << "}\n"
        << ".dwl{stroke:#0050c8;stroke-width:" << num(opt.dwl_mm) << "}\n"
        << "text{font-family:Helvetica,Arial,sans-serif;font-size:2.6px;fill:#000}\n"
        << ".small{font-size:2px}\n.dwl-text{fill:#0050c8}\n.title{font-size:3.6px;font-weight:"
           "bold}\n</style>\n"
        << "<rect x=\"0\" y=\"0\" width=\"" << num(W) << "\" height=\"" << num(H)
        << "\" fill=\"#fff\"/>\n";
  const std::string unit = opt.length_unit;
  auto len = [&](double v) { return num(v * mpu, 2); };
  auto is_dwl = [&](double z) { return std::abs(z - T) <= 1e-9 * hull.size(); };
  bool dwl_in_list = false;
  for (double z : wls) dwl_in_list |= is_dwl(z);
  if (!dwl_in_list) wls.push_back(T);
  std::sort(wls.begin(), wls.end());

  const std::vector<Polyline> outline =
      outline_curves(hull, so.max_step > 0 ? so.max_step : 0.5 / s);

  // Profile.
  svg.o << "<g id=\"profile\">\n";
  svg.rect(prof, "frame");
  svg.line(prof.x, PY(0), prof.x + lp, PY(0), "base");
  for (double z : wls) {
    svg.line(prof.x, PY(z), prof.x + lp, PY(z), is_dwl(z) ? "dwl-line" : "grid");
    if (opt.labels)
      svg.text(prof.x + lp + 1.5, PY(z) + 0.9, (is_dwl(z) ? "DWL " : "WL ") + len(z), "start",
               is_dwl(z) ? "dwl-text" : "");
  }
  for (const Station& st : stations) {
    svg.line(X(st.x), prof.y, X(st.x), prof.y + hp, "grid");
    if (opt.labels) svg.text(X(st.x), prof.y - 2, st.label);
  }
  if (opt.labels) svg.text(prof.x + lp + 1.5, PY(0) + 0.9, "BL", "start");
  auto pmap = [&](const Point3& p) { return std::array<double, 2>{X(p.x), PY(p.z)}; };
  for (double b : bls)
    for (const Polyline& c : buttock_curves(hull, b, so))
      svg.polyline(c, "buttock", " data-y=\"" + num(b, 6) + "\"", pmap);
  for (const Polyline& c : outline) svg.polyline(c, "outline", "", pmap);
  if (opt.labels) {
    svg.text(X(pp.x_ap), prof.y + hp + 4, "AP");
    svg.text(X(pp.x_fp), prof.y + hp + 4, "FP");
    svg.text(prof.x, prof.y - 8, "PROFILE", "start", "title");
  }
  svg.o << "</g>\n";

  // Half-breadth plan.
  svg.o << "<g id=\"half-breadth\">\n";
  svg.rect(half, "frame");
  svg.line(half.x, HY(0), half.x + lp, HY(0), "base");
  for (double b : bls) {
    svg.line(half.x, HY(b), half.x + lp, HY(b), "grid");
    if (opt.labels) svg.text(half.x + lp + 1.5, HY(b) + 0.9, "BL " + len(b), "start");
  }
  if (opt.labels) svg.text(half.x + lp + 1.5, HY(0) + 0.9, "CL", "start");
  for (const Station& st : stations) {
    svg.line(X(st.x), half.y, X(st.x), half.y + hb, "grid");
    if (opt.labels) svg.text(X(st.x), half.y + hb + 4, st.label);
  }
  auto hmap = [&](const Point3& p) { return std::array<double, 2>{X(p.x), HY(p.y)}; };
  for (double z : wls)
    for (const Polyline& c : symmetric_plane_curves(hull, plane_z(z), so))
      svg.polyline(c, is_dwl(z) ? "dwl" : "waterline", " data-z=\"" + num(z, 6) + "\"", hmap);
  for (const Polyline& c : outline) svg.polyline(c, "outline", "", hmap);
  if (opt.labels) svg.text(half.x, half.y - 3, "HALF-BREADTH PLAN", "start", "title");
  svg.o << "</g>\n";

  // Body plan: forward stations right of the centre line, aft left, midship on both sides.
  svg.o << "<g id=\"body-plan\">\n";
  svg.rect(body, "frame");
  svg.line(bxc, body.y, bxc, body.y + hp, "base");
  svg.line(body.x, PY(0), body.x + wb, PY(0), "base");
  for (double z : wls) {
    svg.line(body.x, PY(z), body.x + wb, PY(z), is_dwl(z) ? "dwl-line" : "grid");
  }
  for (double b : bls) {
    svg.line(bxc + s * b, body.y, bxc + s * b, body.y + hp, "grid");
    svg.line(bxc - s * b, body.y, bxc - s * b, body.y + hp, "grid");
  }
  const double mid_tol = 1e-9 * hull.size();
  struct BodyLabel {
    std::array<double, 2> at;  // the station's top end on paper
    std::string text;
  };
  std::vector<BodyLabel> fwd_labels, aft_labels;
  for (const Station& st : stations) {
    const double d = fwd_sign * (st.x - x_mid);
    const std::vector<Polyline> curves = symmetric_plane_curves(hull, plane_x(st.x), so);
    for (int side : {1, -1}) {
      if ((side == 1 && d < -mid_tol) || (side == -1 && d > mid_tol)) continue;
      auto bmap = [&](const Point3& p) {
        return std::array<double, 2>{bxc + side * s * std::abs(p.y), PY(p.z)};
      };
      const std::string data = " data-station=\"" + escape(st.label) + "\" data-side=\"" +
                               (side == 1 ? "forward" : "aft") + "\"";
      for (const Polyline& c : curves) svg.polyline(c, "station", data, bmap);
      // The station's number goes in a row above the frame, over its top end at the side (the
      // sheer): the highest end of a section curve off the centre line (a deck's section ends
      // there too), or the highest point of a section closed or lying on the centre line.
      if (!opt.labels) continue;
      const double ytol = 1e-9 * hull.size();
      const Point3* top = nullptr;
      for (const Polyline& c : curves)
        for (const Point3* p : c.empty() ? std::vector<const Point3*>{}
                                         : std::vector<const Point3*>{&c.front(), &c.back()})
          if (std::abs(p->y) > ytol && (!top || p->z > top->z)) top = p;
      for (const Polyline& c : curves)
        for (const Point3& p : c)
          if (!top || (std::abs(top->y) <= ytol && p.z > top->z)) top = &p;
      if (top) (side == 1 ? fwd_labels : aft_labels).push_back({bmap(*top), st.label});
    }
  }
  // Labels of one side spread apart along the row where the sheer ends crowd (aft, where the
  // sections run nearly together), alternating between two rows when one is too short for them
  // 3 mm (or their width) apart; a thin leader joins each to its station's top end.
  for (auto* row : {&aft_labels, &fwd_labels}) {
    if (!opt.labels || row->empty()) continue;
    std::sort(row->begin(), row->end(),
              [](const BodyLabel& a, const BodyLabel& b) { return a.at[0] < b.at[0]; });
    std::size_t longest = 0;
    for (const BodyLabel& l : *row) longest = std::max(longest, l.text.size());
    const double pitch = std::max(3.0, 1.0 + 1.2 * static_cast<double>(longest));  // 2 px digits
    const bool fwd = row == &fwd_labels;
    // Each side on its own half, inside the frame (midship's two labels keep apart).
    const double lo_x = fwd ? bxc + pitch / 2 : body.x + 1,
                 hi_x = fwd ? body.x + wb - 1 : bxc - pitch / 2;
    const std::size_t n = row->size();
    const double room = std::max(hi_x - lo_x, 0.0);
    const std::size_t rows = static_cast<double>(n - 1) * pitch <= room ? 1 : 2;
    // Neighbours in x order are in different rows when there are two: half the pitch between
    // them keeps each row's own labels a pitch apart (squeezed only if even that does not fit).
    const double d =
        n > 1 ? std::min(pitch / static_cast<double>(rows), room / static_cast<double>(n - 1)) : 0;
    std::vector<double> x;
    for (const BodyLabel& l : *row) x.push_back(std::clamp(l.at[0], lo_x, hi_x));
    for (int pass = 0; pass < 500; ++pass) {
      bool moved = false;
      for (std::size_t i = 1; i < n; ++i) {
        const double short_by = d - (x[i] - x[i - 1]);
        if (short_by <= 1e-9) continue;
        x[i - 1] -= short_by / 2;
        x[i] += short_by / 2;
        moved = true;
      }
      // Against the ends: pushed back in, and the neighbours after them.
      x[0] = std::max(x[0], lo_x);
      for (std::size_t i = 1; i < n; ++i) x[i] = std::max(x[i], x[i - 1] + d - 1e-12);
      x[n - 1] = std::min(x[n - 1], hi_x);
      for (std::size_t i = n - 1; i-- > 0;) x[i] = std::min(x[i], x[i + 1] - d + 1e-12);
      if (!moved) break;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const BodyLabel& l = (*row)[i];
      if (std::hypot(x[i] - l.at[0], body.y - l.at[1]) > 0.8)
        svg.line(x[i], body.y, l.at[0], l.at[1], "leader");
      svg.text(x[i], body.y - 1.2 - 2.6 * static_cast<double>(i % rows), l.text, "middle", "small");
    }
  }
  if (opt.labels) {
    svg.text(body.x + wb, body.y + hp + 4, "FWD", "end");
    svg.text(body.x, body.y + hp + 4, "AFT", "start");
    svg.text(bxc, body.y + hp + 4, "CL");
    svg.text(body.x, body.y - 8, "BODY PLAN", "start", "title");
  }
  svg.o << "</g>\n";

  // Title block.
  svg.o << "<g id=\"title-block\">\n";
  svg.rect(title, "frame");
  const std::string scale_text = "1:" + num(N, N == std::floor(N) ? 0 : 1);
  const std::vector<std::string> rows{
      "Lpp " + len(lpp) + " " + unit + "    B " + len(beam) + " " + unit + "    T " + len(T) + " " +
          unit,
      "Scale " + scale_text + " (" + unit + " on paper in mm: 1 " + unit + " = " + num(s / mpu, 3) +
          " mm)",
      "Stations " + std::to_string(stations.size()) + ", waterlines " + std::to_string(wls.size()) +
          ", buttocks " + std::to_string(bls.size()),
      "Loftsman lines plan, exact sections of the T-spline surface"};
  svg.o << "<text class=\"title\" x=\"" << num(title.x + 3) << "\" y=\"" << num(title.y + 7)
        << "\">" << escape(opt.name) << "</text>\n";
  for (std::size_t k = 0; k < rows.size(); ++k)
    svg.text(title.x + 3, title.y + 14 + 6.5 * static_cast<double>(k), rows[k], "start");
  svg.o << "</g>\n</svg>\n";
  return svg.o.str();
}

void write_lines_plan_pdf(const HullModel& hull, const std::string& path,
                          const LinesPlanOptions& options) {
  const std::string svg = lines_plan_svg(hull, options);
  // Both files beside the target under temporary names; the PDF is renamed into place whole, so
  // a failure never leaves a half-written file where the old one was.
  const std::string tmp_svg = path + ".tmp.svg", tmp_pdf = path + ".tmp.pdf";
  {
    std::ofstream f(tmp_svg, std::ios::binary);
    f << svg;
    if (!f) {
      std::remove(tmp_svg.c_str());
      throw Error("lines plan: cannot write " + tmp_svg);
    }
  }
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  const std::string cmd =
      "rsvg-convert -f pdf -o " + quote(tmp_pdf) + " " + quote(tmp_svg) + " 2>/dev/null";
  const int rc = std::system(cmd.c_str());
  std::remove(tmp_svg.c_str());
  if (rc != 0) {
    std::remove(tmp_pdf.c_str());
    throw Error(
        "lines plan: rsvg-convert (Debian package librsvg2-bin) failed or is missing; "
        "cannot write " +
        path);
  }
  if (std::rename(tmp_pdf.c_str(), path.c_str()) != 0) {
    std::remove(tmp_pdf.c_str());
    throw Error("lines plan: cannot write " + path);
  }
}

}  // namespace loftsman
