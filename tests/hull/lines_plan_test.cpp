#include "loftsman/hull/lines_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "loftsman/core/errors.h"
#include "support/hull_shapes.h"

namespace loftsman {
namespace {

// A small strict XML parser (prolog, comments, elements, attributes in quotes, character data,
// the five predefined entities): throws on anything not well-formed, so a drawing that parses is
// valid XML.
struct Element {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::vector<Element> children;
  std::string text;
  std::string attr(const std::string& k) const {
    const auto it = attrs.find(k);
    return it == attrs.end() ? std::string() : it->second;
  }
};

class Xml {
 public:
  explicit Xml(const std::string& s) : s_(s) {}
  Element document() {
    skip_ws();
    if (s_.compare(i_, 5, "<?xml") == 0) {
      const std::size_t e = s_.find("?>", i_);
      if (e == std::string::npos) fail("unterminated prolog");
      i_ = e + 2;
    }
    misc();
    Element root = element();
    misc();
    if (i_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& why) {
    throw std::runtime_error("XML: " + why + " at " + std::to_string(i_));
  }
  void skip_ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void misc() {
    for (;;) {
      skip_ws();
      if (s_.compare(i_, 4, "<!--") == 0) {
        const std::size_t e = s_.find("-->", i_);
        if (e == std::string::npos) fail("unterminated comment");
        i_ = e + 3;
      } else {
        return;
      }
    }
  }
  std::string name() {
    const std::size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '-' ||
                              s_[i_] == '_' || s_[i_] == ':' || s_[i_] == '.'))
      ++i_;
    if (i_ == b) fail("expected a name");
    return s_.substr(b, i_ - b);
  }
  std::string decode(const std::string& t) {
    std::string o;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] == '<') fail("'<' in character data");
      if (t[k] != '&') {
        o += t[k];
        continue;
      }
      const std::size_t e = t.find(';', k);
      if (e == std::string::npos) fail("unterminated entity");
      const std::string ent = t.substr(k + 1, e - k - 1);
      static const std::map<std::string, char> known{
          {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      const auto it = known.find(ent);
      if (it == known.end()) fail("unknown entity &" + ent + ";");
      o += it->second;
      k = e;
    }
    return o;
  }
  Element element() {
    if (i_ >= s_.size() || s_[i_] != '<') fail("expected '<'");
    ++i_;
    Element el;
    el.name = name();
    for (;;) {
      skip_ws();
      if (s_.compare(i_, 2, "/>") == 0) {
        i_ += 2;
        return el;
      }
      if (i_ < s_.size() && s_[i_] == '>') {
        ++i_;
        break;
      }
      const std::string k = name();
      skip_ws();
      if (i_ >= s_.size() || s_[i_] != '=') fail("expected '='");
      ++i_;
      skip_ws();
      const char q = i_ < s_.size() ? s_[i_] : 0;
      if (q != '"' && q != '\'') fail("unquoted attribute");
      const std::size_t e = s_.find(q, i_ + 1);
      if (e == std::string::npos) fail("unterminated attribute");
      if (el.attrs.count(k)) fail("duplicate attribute " + k);
      el.attrs[k] = decode(s_.substr(i_ + 1, e - i_ - 1));
      i_ = e + 1;
    }
    for (;;) {
      const std::size_t lt = s_.find('<', i_);
      if (lt == std::string::npos) fail("unterminated element " + el.name);
      el.text += decode(s_.substr(i_, lt - i_));
      i_ = lt;
      if (s_.compare(i_, 4, "<!--") == 0) {
        misc();
        continue;
      }
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (name() != el.name) fail("mismatched end tag of " + el.name);
        skip_ws();
        if (i_ >= s_.size() || s_[i_] != '>') fail("expected '>'");
        ++i_;
        return el;
      }
      el.children.push_back(element());
    }
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

const Element* child_by_id(const Element& e, const std::string& id) {
  for (const Element& c : e.children)
    if (c.attr("id") == id) return &c;
  return nullptr;
}

std::vector<std::array<double, 2>> points_of(const Element& polyline) {
  std::vector<std::array<double, 2>> out;
  std::istringstream in(polyline.attr("points"));
  std::string tok;
  while (in >> tok) {
    const std::size_t c = tok.find(',');
    out.push_back({std::stod(tok.substr(0, c)), std::stod(tok.substr(c + 1))});
  }
  return out;
}

struct View {
  double x = 0, y = 0, w = 0, h = 0;
  std::vector<const Element*> polylines;
};
View view_of(const Element& g) {
  View v;
  for (const Element& c : g.children) {
    if (c.name == "rect" && c.attr("class") == "frame") {
      v.x = std::stod(c.attr("x"));
      v.y = std::stod(c.attr("y"));
      v.w = std::stod(c.attr("width"));
      v.h = std::stod(c.attr("height"));
    }
    if (c.name == "polyline") v.polylines.push_back(&c);
  }
  return v;
}

const testing::Wigley kWigley{20, 2, 1.25, 1.75};

std::string out_dir() {
  const std::string d = std::string(LOFTSMAN_BINARY_DIR) + "/test_output/lines_plan";
  std::filesystem::create_directories(d);
  return d;
}

// The Wigley lines plan parses as XML and has the three views, each curve inside its view's
// frame; one station curve per interior station, forward stations right of the body plan's centre
// line and aft ones left (midship on both); one waterline curve per waterline, the DWL distinct;
// one buttock curve per buttock.
TEST(LinesPlan, WigleyDrawingHasThreeViewsAtOneScale) {
  const HullModel hull = HullModel::from_tsplines({testing::wigley_surface(kWigley, 3, 3)}, true);
  LinesPlanOptions o;
  o.name = "Wigley hull <parabolic> & test";
  o.design_draft = kWigley.T;
  o.waterlines = {0.3125, 0.625, 0.9375, 1.25, 1.5};
  o.buttocks = {0.25, 0.5, 0.75};
  const std::string svg = lines_plan_svg(hull, o);
  std::ofstream(out_dir() + "/wigley.svg") << svg;
  const Element root = Xml(svg).document();
  ASSERT_EQ(root.name, "svg");
  const Element* prof = child_by_id(root, "profile");
  const Element* half = child_by_id(root, "half-breadth");
  const Element* body = child_by_id(root, "body-plan");
  ASSERT_TRUE(prof && half && body);
  const View vp = view_of(*prof), vh = view_of(*half), vb = view_of(*body);
  // One scale: the profile and half-breadth frames are the length of the hull's (control point)
  // box wide, the body plan its full breadth, the half-breadth plan its half breadth high.
  const Point3 lo = hull.box_min(), hi = hull.box_max();
  const double s = vp.w / (hi.x - lo.x);
  EXPECT_NEAR(vh.w, (hi.x - lo.x) * s, 2e-3);
  EXPECT_NEAR(vb.w, (hi.y - lo.y) * s, 2e-3);
  EXPECT_NEAR(vp.h, hi.z * s, 2e-3);
  EXPECT_NEAR(vb.h, hi.z * s, 2e-3);
  EXPECT_NEAR(vh.h, hi.y * s, 2e-3);
  // Every point within its frame.
  for (const View* v : {&vp, &vh, &vb})
    for (const Element* pl : v->polylines)
      for (const auto& p : points_of(*pl)) {
        EXPECT_GE(p[0], v->x - 1e-3);
        EXPECT_LE(p[0], v->x + v->w + 1e-3);
        EXPECT_GE(p[1], v->y - 1e-3);
        EXPECT_LE(p[1], v->y + v->h + 1e-3);
      }
  // Body plan.
  const double cx = vb.x + vb.w / 2;
  std::map<std::string, int> fwd, aft;
  for (const Element* pl : vb.polylines) {
    ASSERT_EQ(pl->attr("class"), "station");
    const std::string st = pl->attr("data-station"), side = pl->attr("data-side");
    (side == "forward" ? fwd : aft)[st]++;
    for (const auto& p : points_of(*pl)) {
      if (side == "forward") {
        EXPECT_GE(p[0], cx - 1e-3) << st;
      } else {
        EXPECT_LE(p[0], cx + 1e-3) << st;
      }
    }
  }
  for (int k = 1; k <= 9; ++k) {
    const std::string st = std::to_string(k);
    EXPECT_EQ(fwd[st], k >= 5 ? 1 : 0) << st;
    EXPECT_EQ(aft[st], k <= 5 ? 1 : 0) << st;
  }
  // Half-breadth: one curve per waterline, the DWL as class dwl, its max half breadth B/2 at z = T.
  std::map<std::string, int> wl;
  int dwl = 0;
  for (const Element* pl : vh.polylines) {
    const std::string c = pl->attr("class");
    if (c == "waterline" || c == "dwl") wl[pl->attr("data-z")]++;
    if (c == "dwl") {
      ++dwl;
      double top = 1e9;
      for (const auto& p : points_of(*pl)) top = std::min(top, p[1]);
      EXPECT_NEAR(vh.y + vh.h - top, kWigley.B / 2 * s, 0.05);  // exact section, chords
    }
  }
  EXPECT_EQ(dwl, 1);
  EXPECT_EQ(wl.size(), 5u);
  for (const auto& [z, n] : wl) EXPECT_EQ(n, 1) << z;
  // Profile: one curve per buttock.
  std::map<std::string, int> bl;
  for (const Element* pl : vp.polylines)
    if (pl->attr("class") == "buttock") bl[pl->attr("data-y")]++;
  EXPECT_EQ(bl.size(), 3u);
  for (const auto& [y, n] : bl) EXPECT_EQ(n, 1) << y;
  // The title block names the hull (escaped) and the scale.
  EXPECT_NE(svg.find("Wigley hull &lt;parabolic&gt; &amp; test"), std::string::npos);
  EXPECT_NE(svg.find("Scale 1:"), std::string::npos);
}

// The outline is every surface's domain boundary, element side by element side, joined end to
// end: the Wigley hull's keel, stem, sheer and stern are one closed curve in the profile and in
// the half-breadth plan, through the domain's corners.
TEST(LinesPlan, OutlineIsTheDomainBoundaryInOneClosedCurve) {
  const HullModel hull = HullModel::from_tsplines({testing::wigley_surface(kWigley, 3, 3)}, true);
  LinesPlanOptions o;
  o.design_draft = kWigley.T;
  const Element root = Xml(lines_plan_svg(hull, o)).document();
  for (const char* id : {"profile", "half-breadth"}) {
    const Element* g = child_by_id(root, id);
    ASSERT_TRUE(g);
    int n = 0;
    for (const Element* pl : view_of(*g).polylines) {
      if (pl->attr("class") != "outline") continue;
      ++n;
      const auto pts = points_of(*pl);
      ASSERT_GE(pts.size(), 16u);
      EXPECT_NEAR(pts.front()[0], pts.back()[0], 1e-3) << id;
      EXPECT_NEAR(pts.front()[1], pts.back()[1], 1e-3) << id;
    }
    EXPECT_EQ(n, 1) << id;
  }
}

// Counting the polylines of each kind and section of a drawing, with the sides of the body plan.
std::map<std::string, int> census(const std::string& svg) {
  const Element root = Xml(svg).document();
  std::map<std::string, int> n;
  for (const char* id : {"profile", "half-breadth", "body-plan"}) {
    const Element* g = child_by_id(root, id);
    if (!g) continue;
    for (const Element* pl : view_of(*g).polylines)
      n[std::string(id) + "/" + pl->attr("class") + "/" + pl->attr("data-station") + "/" +
        pl->attr("data-side") + "/" + pl->attr("data-z") + "/" + pl->attr("data-y")]++;
  }
  return n;
}

// The ship-like hull with its bow at -x (the model mirrored in x) and bow_at_plus_x = false draws
// the same plan: the same curves per view, station and side.
TEST(LinesPlan, BowDirectionOption) {
  const testing::Ship sh;
  std::vector<TSpline> fwd = testing::ship_surfaces(sh), back = fwd;
  for (TSpline& t : back)
    for (std::size_t v = 0; v < t.n_control_points(); ++v) {
      Point3 p = t.point(VertexId(v));
      p.x = -p.x;
      t.set_point(VertexId(v), p);
    }
  const HullModel a = HullModel::from_tsplines(fwd, true), b = HullModel::from_tsplines(back, true);
  LinesPlanOptions o;
  o.name = "Ship-like test hull";
  o.design_draft = sh.T;
  o.buttocks = {2.5, 5, 7.5};
  const std::string sa = lines_plan_svg(a, o);
  std::ofstream(out_dir() + "/ship.svg") << sa;
  o.bow_at_plus_x = false;
  const std::string sb = lines_plan_svg(b, o);
  auto ca = census(sa), cb = census(sb);
  // Station 0 (AP, at the end of the DWL) lies in the plane of the flat transom: a degenerate
  // section (the transom's edges), whose pieces depend on the parameterization.
  for (auto* c : {&ca, &cb}) c->erase("body-plan/station/0/aft//");
  EXPECT_EQ(ca, cb);
  // Forward stations (6..10) on the right, aft (0..4) on the left, in both.
  for (const auto& [key, n] : ca) {
    if (key.rfind("body-plan/station/", 0) != 0) continue;
    const std::string rest = key.substr(18);
    const int st = std::stoi(rest.substr(0, rest.find('/')));
    const bool forward = rest.find("/forward/") != std::string::npos;
    EXPECT_TRUE(st == 5 || forward == (st > 5)) << key;
  }
  EXPECT_GE(ca.size(), 10u);
  // A PDF as well, when rsvg-convert (librsvg2-bin) is installed.
  if (std::system("command -v rsvg-convert >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "rsvg-convert not installed (Debian librsvg2-bin): PDF not checked";
  const std::string pdf = out_dir() + "/ship.pdf";
  write_lines_plan_pdf(a, pdf, {.name = "Ship-like test hull", .design_draft = sh.T});
  std::ifstream in(pdf, std::ios::binary);
  std::string head(5, '\0');
  in.read(head.data(), 5);
  EXPECT_EQ(head, "%PDF-");
}

TEST(LinesPlan, RefusesMissingDraft) {
  const HullModel hull = HullModel::from_tsplines({testing::wigley_surface(kWigley)}, true);
  EXPECT_THROW(lines_plan_svg(hull, {}), InvalidInput);
}

// The body plan's station numbers: in one or two rows above the frame, one per drawn station and
// side, never closer than 3 mm to a neighbour in the same row on the same side, each joined by a
// leader to its station's top end when moved off it. The ship-like hull has a deck, so every
// section's highest point is on the centre line: the numbers must still go to the ends at the
// sheer.
TEST(LinesPlan, BodyPlanStationNumbersStandApartAboveTheFrame) {
  const testing::Ship sh;
  const HullModel hull = HullModel::from_tsplines(testing::ship_surfaces(sh), true);
  LinesPlanOptions o;
  o.design_draft = sh.T;
  o.stations = 20;  // crowded on purpose
  const Element root = Xml(lines_plan_svg(hull, o)).document();
  const Element* body = child_by_id(root, "body-plan");
  ASSERT_TRUE(body);
  const View vb = view_of(*body);
  const double cx = vb.x + vb.w / 2;
  std::set<std::pair<std::string, bool>> drawn;
  for (const Element* pl : vb.polylines)
    drawn.insert({pl->attr("data-station"), pl->attr("data-side") == "forward"});
  std::map<std::pair<bool, double>, std::vector<double>> xs;  // (side, row) -> x
  std::set<std::pair<std::string, bool>> labelled;
  std::size_t leaders = 0;
  for (const Element& c : body->children) {
    if (c.name == "line" && c.attr("class") == "leader") {
      ++leaders;
      EXPECT_NEAR(std::stod(c.attr("y1")), vb.y, 1e-3);
      // It ends on a station's top end, inside the frame and off the centre line.
      EXPECT_GE(std::stod(c.attr("y2")), vb.y - 1e-3);
      EXPECT_LE(std::stod(c.attr("y2")), vb.y + vb.h);
      EXPECT_GT(std::abs(std::stod(c.attr("x2")) - cx), 1.0);
    }
    if (c.name != "text" || c.attr("class") != "small") continue;
    const double x = std::stod(c.attr("x")), y = std::stod(c.attr("y"));
    const bool fwd = x > cx;
    EXPECT_LT(y, vb.y) << c.text;
    EXPECT_TRUE(labelled.insert({c.text, fwd}).second) << c.text;
    xs[{fwd, y}].push_back(x);
  }
  EXPECT_EQ(labelled, drawn);
  EXPECT_LE(xs.size(), 4u);  // at most two rows a side
  for (auto& [row, v] : xs) {
    std::sort(v.begin(), v.end());
    for (std::size_t i = 1; i < v.size(); ++i) EXPECT_GE(v[i] - v[i - 1], 3.0 - 1e-6) << row.first;
  }
  EXPECT_GT(leaders, 0u);
}

}  // namespace
}  // namespace loftsman
