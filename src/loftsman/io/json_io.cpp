#include "loftsman/io/json_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "loftsman/core/errors.h"
#include "loftsman/io/atomic_file.h"
#include "loftsman/knots/builders.h"

namespace loftsman {
namespace {

using json = nlohmann::json;

// -- JSON pointers (RFC 6901) ---------------------------------------------------------------------

class Pointer {
 public:
  Pointer() = default;
  Pointer operator/(std::string_view key) const {
    Pointer p = *this;
    p.text_ += '/';
    for (char c : key) {
      if (c == '~')
        p.text_ += "~0";
      else if (c == '/')
        p.text_ += "~1";
      else
        p.text_ += c;
    }
    return p;
  }
  Pointer operator/(std::size_t index) const {
    Pointer p = *this;
    p.text_ += '/' + std::to_string(index);
    return p;
  }
  const std::string& str() const { return text_; }

 private:
  std::string text_;  // "" is the whole document
};

// -- Parsing: a DOM builder over nlohmann's SAX interface -----------------------------------------
// nlohmann's own DOM parser keeps the last of two equal keys silently; a strict builder turns a
// duplicated key (a copy-and-paste slip that would drop data) into an error with its pointer.

class StrictDomBuilder {
 public:
  json root;
  std::size_t error_byte = 0;  // 1-based offset of the syntax error; 0 if none
  std::string error_reason;
  std::string duplicate_pointer;  // set when a key repeats
  std::string duplicate_key;

  bool null() { return scalar(json(nullptr)); }
  bool boolean(bool v) { return scalar(json(v)); }
  bool number_integer(json::number_integer_t v) { return scalar(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return scalar(json(v)); }
  bool number_float(json::number_float_t v, const std::string&) { return scalar(json(v)); }
  bool string(std::string& v) { return scalar(json(std::move(v))); }
  bool binary(json::binary_t&) { return false; }  // not produced by JSON text
  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(std::string& k) {
    if (stack_.back()->contains(k)) {
      Pointer p = path() / k;
      duplicate_pointer = p.str();
      duplicate_key = k;
      return false;
    }
    key_ = std::move(k);
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token, const json::exception& ex) {
    error_byte = position;
    if (ex.id == 406) {  // out_of_range: the number overflows a double
      error_reason = "the number " + last_token +
                     " is out of the range of a double (magnitude up to about 1.8e308)";
    } else {
      // nlohmann's text is "[json.exception.parse_error.101] parse error at line L, column C: why";
      // the caller puts its own line and column.
      std::string what = ex.what();
      const auto colon = what.find(": ");
      error_reason = colon == std::string::npos ? what : what.substr(colon + 2);
    }
    return false;
  }

 private:
  json* insert(json v) {
    if (stack_.empty()) {
      root = std::move(v);
      return &root;
    }
    json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(v));
      return &top.back();
    }
    json& slot = top[key_];
    slot = std::move(v);
    return &slot;
  }
  bool scalar(json v) {
    insert(std::move(v));
    return true;
  }
  bool open(json empty) {
    std::string token;
    if (!stack_.empty())
      token = stack_.back()->is_array() ? std::to_string(stack_.back()->size()) : key_;
    stack_.push_back(insert(std::move(empty)));
    tokens_.push_back(std::move(token));
    return true;
  }
  bool close() {
    stack_.pop_back();
    tokens_.pop_back();
    return true;
  }
  Pointer path() const {
    Pointer p;
    for (std::size_t i = 1; i < tokens_.size(); ++i) p = p / tokens_[i];
    return p;
  }

  std::vector<json*> stack_;         // open containers; children of an array are its last element
  std::vector<std::string> tokens_;  // pointer token of each open container within its parent
  std::string key_;
};

// -- Reading --------------------------------------------------------------------------------------

std::string describe(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return std::string("a boolean (") + (v.get<bool>() ? "true" : "false") + ")";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return "the number " + v.dump();
    case json::value_t::string: {
      std::string s = v.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return "a string (" + json(s).dump(-1, ' ', false, json::error_handler_t::replace) + ")";
    }
    case json::value_t::array:
      return "an array";
    case json::value_t::object:
      return "an object";
    default:
      return "a value of unexpected type";
  }
}

// For "did you mean": the Levenshtein distance of two short keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string pair_name(std::uint32_t a, std::uint32_t b) {
  return "vertices " + std::to_string(a) + " and " + std::to_string(b);
}

using VertexPair = std::pair<std::uint32_t, std::uint32_t>;  // (min, max)
VertexPair unordered(std::uint32_t a, std::uint32_t b) {
  return {std::min(a, b), std::max(a, b)};
}

class Reader {
 public:
  explicit Reader(std::string label) : label_(std::move(label)) {}

  Model model(const json& root) {
    const Pointer at;
    if (!root.is_object())
      fail(at, "a Loftsman file is a JSON object ({...}) at the top level, got " + describe(root));
    const json* format = find(root, "format");
    if (!format)
      fail(at,
           "missing key \"format\": this is not a Loftsman T-spline file (it should say "
           "\"format\": \"" +
               std::string(kFormatName) + "\")");
    if (!format->is_string() || format->get<std::string>() != kFormatName)
      fail(at / "format", "not a Loftsman T-spline file: format is " + describe(*format) +
                              ", expected \"" + kFormatName + "\"");
    const json& version = require(root, "version", at);
    const long long v = integer(version, at / "version", "the format version");
    if (v < 1)
      fail(at / "version", "unsupported version " + std::to_string(v) + ": versions start at 1");
    if (v > kFormatVersion)
      fail(at / "version", "unsupported version " + std::to_string(v) +
                               ": this build reads up to " + std::to_string(kFormatVersion) +
                               "; update Loftsman to open this file");
    check_keys(root, at, "the file",
               {"format", "version", "name", "units", "symmetry", "metadata", "surfaces"});

    Model m;
    if (const json* name = find(root, "name")) m.name = string(*name, at / "name");
    if (const json* units = find(root, "units")) m.units = string(*units, at / "units");
    if (const json* sym = find(root, "symmetry")) m.symmetry = symmetry(*sym, at / "symmetry");
    if (const json* meta = find(root, "metadata")) {
      if (!meta->is_object())
        fail(at / "metadata", "metadata is an object of text fields ({\"author\": \"...\"}), got " +
                                  describe(*meta));
      for (const auto& [k, val] : meta->items()) {
        if (!val.is_string())
          fail(at / "metadata" / k,
               "metadata values are text: write " + describe(val) + " as a string");
        m.metadata[k] = val.get<std::string>();
      }
    }
    const json& surfaces =
        array(require(root, "surfaces", at), at / "surfaces", "the list of surfaces");
    for (std::size_t i = 0; i < surfaces.size(); ++i)
      m.surfaces.push_back(surface(surfaces[i], at / "surfaces" / i));
    return m;
  }

 private:
  [[noreturn]] void fail(const Pointer& at, const std::string& reason) const {
    throw IoError(FileLocation{label_, 0, at.str()}, reason);
  }

  static const json* find(const json& obj, std::string_view key) {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }
  const json& require(const json& obj, std::string_view key, const Pointer& at) const {
    const json* v = find(obj, key);
    if (!v) fail(at, "missing key \"" + std::string(key) + "\"");
    return *v;
  }

  // Unknown keys are errors: a misspelt key would otherwise be ignored without a word.
  void check_keys(const json& obj, const Pointer& at, const std::string& what,
                  std::initializer_list<std::string_view> allowed) const {
    for (const auto& [k, val] : obj.items()) {
      if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
      std::string msg = "unknown key \"" + k + "\"";
      std::string_view best;
      std::size_t best_d = 3;  // suggest only close matches
      for (auto a : allowed) {
        const std::size_t d = edit_distance(k, a);
        if (d < best_d) best_d = d, best = a;
      }
      if (!best.empty()) msg += " (did you mean \"" + std::string(best) + "\"?)";
      msg += "; " + what + " has the keys ";
      bool first = true;
      for (auto a : allowed) msg += (first ? "" : ", ") + std::string(a), first = false;
      fail(at / k, msg);
    }
  }

  const json& array(const json& v, const Pointer& at, const std::string& what) const {
    if (!v.is_array()) fail(at, "expected an array (" + what + "), got " + describe(v));
    return v;
  }
  const json& object(const json& v, const Pointer& at, const std::string& what) const {
    if (!v.is_object()) fail(at, "expected an object (" + what + "), got " + describe(v));
    return v;
  }
  std::string string(const json& v, const Pointer& at) const {
    if (!v.is_string()) fail(at, "expected a string, got " + describe(v));
    return v.get<std::string>();
  }
  double number(const json& v, const Pointer& at, const std::string& what = "") const {
    if (!v.is_number())
      fail(at, (what.empty() ? "expected a number" : what + " must be a number") + ", got " +
                   describe(v));
    return v.get<double>();
  }
  // Integers may be written 3 or 3.0 (as JSON Schema's "integer" allows).
  long long integer(const json& v, const Pointer& at, const std::string& what) const {
    if (v.is_number_integer()) {
      if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
        fail(at, what + " " + v.dump() + " is too large");
      return v.get<long long>();
    }
    if (v.is_number_float()) {
      const double d = v.get<double>();
      if (d == std::floor(d) && std::abs(d) < 9e15) return static_cast<long long>(d);
    }
    fail(at, "expected an integer (" + what + "), got " + describe(v));
  }
  // A vertex index; `n` vertices exist.
  std::uint32_t vertex(const json& v, const Pointer& at, std::size_t n) const {
    const long long i = integer(v, at, "a vertex index");
    if (i < 0) fail(at, "expected a vertex index (an integer >= 0), got " + describe(v));
    if (static_cast<unsigned long long>(i) >= n)
      fail(at, "vertex " + std::to_string(i) + " does not exist: the surface has " +
                   std::to_string(n) + (n == 1 ? " vertex" : " vertices") +
                   (n ? " (0 to " + std::to_string(n - 1) + ")" : ""));
    return static_cast<std::uint32_t>(i);
  }

  SymmetryPlane symmetry(const json& v, const Pointer& at) const {
    const std::string s = string(v, at);
    for (auto p :
         {SymmetryPlane::kNone, SymmetryPlane::kXZ, SymmetryPlane::kXY, SymmetryPlane::kYZ})
      if (s == to_string(p)) return p;
    fail(at, "unknown symmetry plane \"" + s +
                 "\": use none, xz (mirror in y = 0), xy (z = 0) or yz (x = 0)");
  }

  NamedSurface surface(const json& s, const Pointer& at) const {
    object(s, at, "a surface");
    check_keys(s, at, "a surface",
               {"name", "degree", "knot_origin", "vertices", "faces", "edges", "phantoms"});
    NamedSurface out;
    out.name = string(require(s, "name", at), at / "name");

    const json& degree = array(require(s, "degree", at), at / "degree", "[3, 3]");
    if (degree.size() != 2)
      fail(at / "degree",
           "degree is [s degree, t degree], got " + std::to_string(degree.size()) + " values");
    const long long ds = integer(degree[0], at / "degree" / 0, "a degree");
    const long long dt = integer(degree[1], at / "degree" / 1, "a degree");
    if (ds != 3 || dt != 3)
      fail(at / "degree", "only bicubic surfaces are supported: degree must be [3, 3], got [" +
                              std::to_string(ds) + ", " + std::to_string(dt) + "]");

    FaceList fl;
    const Pointer vat = at / "vertices";
    const json& vertices = array(require(s, "vertices", at), vat, "of [x, y, z] or [x, y, z, w]");
    bool rational = false;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const json& p = vertices[i];
      if (!p.is_array() || p.size() < 3 || p.size() > 4)
        fail(vat / i, "a vertex is [x, y, z] or [x, y, z, w] (w the weight), got " +
                          (p.is_array() ? std::to_string(p.size()) + " values" : describe(p)));
      fl.points.push_back(
          {number(p[0], vat / i / 0), number(p[1], vat / i / 1), number(p[2], vat / i / 2)});
      fl.weights.push_back(p.size() == 4 ? number(p[3], vat / i / 3, "weight") : 1.0);
      rational = rational || p.size() == 4;
    }
    if (!rational) fl.weights.clear();
    const std::size_t n = fl.points.size();

    // Faces; remember how many faces use each vertex pair to check edges and phantoms.
    const Pointer fat = at / "faces";
    const json& faces = array(require(s, "faces", at), fat, "of faces");
    std::map<VertexPair, int> face_uses;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const json& face = faces[f];
      const Pointer here = fat / f;
      FaceLoop loop;
      Pointer loop_at = here;
      if (face.is_array()) {
        if (face.size() != 4)
          fail(here, "a face written as a list has exactly 4 corners, got " +
                         std::to_string(face.size()) +
                         " vertices; write a face with T-junctions as {\"loop\": [...], "
                         "\"corners\": [...]}");
      } else if (face.is_object()) {
        check_keys(face, here, "a face with T-junctions", {"loop", "corners"});
        loop_at = here / "loop";
        array(require(face, "loop", here), loop_at, "the face's vertices, counter-clockwise");
        array(require(face, "corners", here), here / "corners",
              "positions of the 4 corners in the loop");
      } else {
        fail(here, "a face is [v0, v1, v2, v3] or {\"loop\": [...], \"corners\": [...]}, got " +
                       describe(face));
      }
      const json& lv = face.is_array() ? face : face.at("loop");
      for (std::size_t k = 0; k < lv.size(); ++k) {
        const VertexId v(vertex(lv[k], loop_at / k, n));
        if (std::find(loop.loop.begin(), loop.loop.end(), v) != loop.loop.end())
          fail(loop_at / k, "vertex " + std::to_string(v.idx()) +
                                " appears twice in the face; a face visits each vertex once");
        loop.loop.push_back(v);
      }
      if (face.is_object()) {
        const json& corners = face.at("corners");
        if (corners.size() != 4)
          fail(here / "corners",
               "a face has exactly 4 corners, got " + std::to_string(corners.size()));
        for (std::size_t k = 0; k < 4; ++k) {
          const long long c = integer(corners[k], here / "corners" / k, "a position in the loop");
          if (c < 0 || static_cast<std::size_t>(c) >= lv.size())
            fail(here / "corners" / k,
                 "corner position " + std::to_string(c) + " is outside the loop, which has " +
                     std::to_string(lv.size()) + " vertices (positions 0 to " +
                     std::to_string(lv.size() - 1) + ")");
          if (k > 0 && c <= loop.corners.back())
            fail(here / "corners" / k,
                 "corner positions must increase along the loop: " + std::to_string(c) +
                     " follows " + std::to_string(loop.corners.back()));
          loop.corners.push_back(static_cast<int>(c));
        }
      }
      for (std::size_t k = 0; k < loop.loop.size(); ++k)
        ++face_uses[unordered(loop.loop[k].idx(), loop.loop[(k + 1) % loop.loop.size()].idx())];
      fl.faces.push_back(std::move(loop));
    }

    const Pointer eat = at / "edges";
    const json& edges =
        array(require(s, "edges", at), eat, "of [vertex a, vertex b, knot interval]");
    std::map<VertexPair, std::size_t> listed;
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const json& ed = edges[e];
      if (!ed.is_array() || ed.size() != 3)
        fail(eat / e, "an edge is [vertex a, vertex b, knot interval], got " +
                          (ed.is_array() ? std::to_string(ed.size()) + " values" : describe(ed)));
      const std::uint32_t a = vertex(ed[0], eat / e / 0, n), b = vertex(ed[1], eat / e / 1, n);
      const double d = number(ed[2], eat / e / 2, "the knot interval");
      check_pair(a, b, eat / e, face_uses, listed, e, eat, "knot interval");
      fl.intervals.push_back({VertexId(a), VertexId(b), d});
    }
    for (const auto& [pair, uses] : face_uses)
      if (!listed.count(pair))
        fail(eat, "the edge between " + pair_name(pair.first, pair.second) +
                      " has no knot interval: list every edge of the faces once");

    if (const json* ph = find(s, "phantoms")) {
      const Pointer pat = at / "phantoms";
      array(*ph, pat, "of [vertex a, vertex b, interval 1, interval 2]");
      std::map<VertexPair, std::size_t> seen;
      for (std::size_t e = 0; e < ph->size(); ++e) {
        const json& p = (*ph)[e];
        if (!p.is_array() || p.size() != 4)
          fail(pat / e, "a phantom entry is [vertex a, vertex b, interval 1, interval 2], got " +
                            (p.is_array() ? std::to_string(p.size()) + " values" : describe(p)));
        const std::uint32_t a = vertex(p[0], pat / e / 0, n), b = vertex(p[1], pat / e / 1, n);
        const double e1 = number(p[2], pat / e / 2, "a phantom interval");
        const double e2 = number(p[3], pat / e / 3, "a phantom interval");
        check_pair(a, b, pat / e, face_uses, seen, e, pat, "phantom interval");
        if (face_uses.at(unordered(a, b)) > 1)
          fail(pat / e, "the edge between " + pair_name(a, b) +
                            " is shared by two faces; phantom (end-condition) intervals belong to "
                            "boundary edges");
        fl.phantoms.push_back({VertexId(a), VertexId(b), {e1, e2}});
      }
    }

    if (const json* o = find(s, "knot_origin")) {
      const Pointer oat = at / "knot_origin";
      object(*o, oat, "{\"vertex\": v, \"s\": s, \"t\": t}");
      check_keys(*o, oat, "the knot origin", {"vertex", "s", "t"});
      // The vertex's existence is a semantic check (validate() explains it), not a syntax one.
      const long long v = integer(require(*o, "vertex", oat), oat / "vertex", "a vertex index");
      if (v < 0 || v >= static_cast<long long>(VertexId::kInvalid))
        fail(oat / "vertex", "expected a vertex index (an integer >= 0), got " + std::to_string(v));
      fl.origin.vertex = VertexId(static_cast<std::uint32_t>(v));
      fl.origin.value = {number(require(*o, "s", oat), oat / "s"),
                         number(require(*o, "t", oat), oat / "t")};
    }

    try {
      out.surface = tspline_from_face_list(fl);
    } catch (const TopologyError& e) {
      fail(fat, e.what());
    } catch (const InvalidInput& e) {
      fail(eat, e.what());
    }
    return out;
  }

  // A vertex pair of an edge or phantom entry: two different vertices, joined by a face edge,
  // listed once.
  void check_pair(std::uint32_t a, std::uint32_t b, const Pointer& here,
                  const std::map<VertexPair, int>& face_uses,
                  std::map<VertexPair, std::size_t>& listed, std::size_t index,
                  const Pointer& list_at, const char* what) const {
    if (a == b)
      fail(here, "an edge joins two different vertices; both ends are vertex " + std::to_string(a));
    const VertexPair key = unordered(a, b);
    if (!face_uses.count(key))
      fail(here, pair_name(a, b) + " are not joined by an edge of any face");
    auto [it, fresh] = listed.emplace(key, index);
    if (!fresh)
      fail(here, std::string("the ") + what + " of the edge between " + pair_name(a, b) +
                     " is given twice (first at " + (list_at / it->second).str() + ")");
  }

  std::string label_;
};

// -- Writing --------------------------------------------------------------------------------------
// One vertex, face, edge or phantom per line, so that files diff well under version control.

class Writer {
 public:
  explicit Writer(std::string label) : label_(std::move(label)) {}

  std::string model(const Model& m) {
    const Pointer at;
    std::string o = "{\n";
    o += "  \"format\": " + text(kFormatName, at / "format") + ",\n";
    o += "  \"version\": " + std::to_string(kFormatVersion) + ",\n";
    o += "  \"name\": " + text(m.name, at / "name") + ",\n";
    o += "  \"units\": " + text(m.units, at / "units") + ",\n";
    o += "  \"symmetry\": " + text(to_string(m.symmetry), at / "symmetry") + ",\n";
    std::vector<std::string> meta;
    for (const auto& [k, v] : m.metadata)
      meta.push_back(text(k, at / "metadata") + ": " + text(v, at / "metadata" / k));
    o += "  \"metadata\": " + block('{', meta, '}', "  ") + ",\n";
    std::vector<std::string> surfaces;
    for (std::size_t i = 0; i < m.surfaces.size(); ++i)
      surfaces.push_back(surface(m.surfaces[i], i, at / "surfaces" / i));
    o += "  \"surfaces\": " + block('[', surfaces, ']', "  ") + "\n}\n";
    return o;
  }

 private:
  [[noreturn]] void fail(const Pointer& at, const std::string& reason) const {
    throw IoError(FileLocation{label_, 0, at.str()}, reason);
  }

  // `open items close`, one item per line indented one level deeper than `indent`.
  static std::string block(char open, const std::vector<std::string>& items, char close,
                           const std::string& indent) {
    if (items.empty()) return std::string{open, close};
    std::string o(1, open);
    for (std::size_t i = 0; i < items.size(); ++i)
      o += (i ? ",\n" : "\n") + indent + "  " + items[i];
    return o + "\n" + indent + close;
  }

  std::string text(std::string_view s, const Pointer& at) const {
    try {
      return json(std::string(s)).dump();
    } catch (const json::type_error&) {
      fail(at, "the text is not valid UTF-8; JSON files store UTF-8 text");
    }
  }

  // Shortest round-trip form (std::to_chars), always with a '.' or an exponent so that it reads
  // back as a double (-0.0 keeps its sign).
  static std::string real(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    std::string s(buf, r.ptr);
    if (s.find_first_of(".en") == std::string::npos) s += ".0";
    return s;
  }
  std::string finite(double v, const Pointer& at, const std::string& what) const {
    if (!std::isfinite(v))
      fail(at, what + " " + real(v) +
                   ": JSON cannot store NaN or infinity; give it a finite value before saving");
    return real(v);
  }

  std::string surface(const NamedSurface& ns, std::size_t index, const Pointer& at) const {
    const TSpline& ts = ns.surface;
    const TMesh& mesh = ts.mesh();
    const KnotData& k = ts.knots();
    const std::string who =
        ns.name.empty() ? "surface " + std::to_string(index) : "surface '" + ns.name + "'";
    const std::string in = "      ";
    std::vector<std::string> fields;
    fields.push_back("\"name\": " + text(ns.name, at / "name"));
    fields.push_back("\"degree\": [3, 3]");
    const Pointer oat = at / "knot_origin";
    fields.push_back(
        "\"knot_origin\": {\"vertex\": " + std::to_string(k.origin.vertex.idx()) +
        ", \"s\": " + finite(k.origin.value.s, oat / "s", who + ": the knot origin's s =") +
        ", \"t\": " + finite(k.origin.value.t, oat / "t", who + ": the knot origin's t =") + "}");

    const Pointer vat = at / "vertices";
    std::vector<std::string> items;
    for (std::size_t i = 0; i < ts.n_control_points(); ++i) {
      const Point3 p = ts.points()[i];
      const double w = ts.weights().empty() ? 1.0 : ts.weights()[i];
      const std::string v = who + ": vertex " + std::to_string(i);
      std::string s = "[" + finite(p.x, vat / i / 0, v + " has x =") + ", " +
                      finite(p.y, vat / i / 1, v + " has y =") + ", " +
                      finite(p.z, vat / i / 2, v + " has z =");
      if (w != 1.0) s += ", " + finite(w, vat / i / 3, v + " has a weight =");
      items.push_back(s + "]");
    }
    fields.push_back("\"vertices\": " + block('[', items, ']', in));

    items.clear();
    for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
      std::string loop, corners;
      std::size_t pos = 0;
      for (HalfedgeId h : mesh.face_halfedges(FaceId(f))) {  // from corner 0
        loop += (pos ? ", " : "") + std::to_string(mesh.from_vertex(h).idx());
        if (mesh.starts_at_corner(h))
          corners += (corners.empty() ? "" : ", ") + std::to_string(pos);
        ++pos;
      }
      items.push_back(pos == 4 ? "[" + loop + "]"
                               : "{\"loop\": [" + loop + "], \"corners\": [" + corners + "]}");
    }
    fields.push_back("\"faces\": " + block('[', items, ']', in));

    auto ends = [&](std::size_t e) {
      const HalfedgeId h = TMesh::halfedge(EdgeId(e), 0);
      return std::to_string(mesh.from_vertex(h).idx()) + ", " +
             std::to_string(mesh.to_vertex(h).idx());
    };
    auto edge_name = [&](std::size_t e) {
      return who + ": edge " + std::to_string(e) + " (vertices " + ends(e) + ")";
    };
    const Pointer eat = at / "edges";
    items.clear();
    for (std::size_t e = 0; e < mesh.n_edges(); ++e)
      items.push_back("[" + ends(e) + ", " +
                      finite(k.intervals[e], eat / e / 2, edge_name(e) + " has a knot interval =") +
                      "]");
    fields.push_back("\"edges\": " + block('[', items, ']', in));

    // Only end conditions other than the default clamped (0, 0), compared bit for bit so that a
    // -0.0 survives the round trip too.
    const Pointer pat = at / "phantoms";
    items.clear();
    for (std::size_t e = 0; e < mesh.n_edges() && e < k.phantoms.size(); ++e) {
      const auto ph = k.phantoms[e];
      const bool clamped =
          ph[0] == 0.0 && ph[1] == 0.0 && !std::signbit(ph[0]) && !std::signbit(ph[1]);
      if (!mesh.is_boundary(EdgeId(e)) || clamped) continue;
      const Pointer here = pat / items.size();
      items.push_back("[" + ends(e) + ", " +
                      finite(ph[0], here / 2, edge_name(e) + " has a phantom interval =") + ", " +
                      finite(ph[1], here / 3, edge_name(e) + " has a phantom interval =") + "]");
    }
    if (!items.empty()) fields.push_back("\"phantoms\": " + block('[', items, ']', in));
    return block('{', fields, '}', "    ");
  }

  std::string label_;
};

}  // namespace

nlohmann::json parse_json_strict(std::string_view text, const std::string& file_label) {
  StrictDomBuilder builder;
  const bool ok = json::sax_parse(text.begin(), text.end(), &builder);
  if (!ok) {
    if (!builder.duplicate_pointer.empty())
      throw IoError(
          FileLocation{file_label, 0, builder.duplicate_pointer},
          "the key \"" + builder.duplicate_key + "\" appears twice in the same object; keep one");
    // nlohmann counts bytes from 1 up to and including the offending one.
    const std::size_t end =
        std::min(builder.error_byte > 0 ? builder.error_byte - 1 : 0, text.size());
    const std::string_view before = text.substr(0, end);
    const int line = 1 + static_cast<int>(std::count(before.begin(), before.end(), '\n'));
    const std::size_t line_start =
        before.rfind('\n') == std::string_view::npos ? 0 : before.rfind('\n') + 1;
    throw IoError(FileLocation{file_label, line, ""}, "invalid JSON at column " +
                                                          std::to_string(end - line_start + 1) +
                                                          ": " + builder.error_reason);
  }
  return std::move(builder.root);
}

Model parse_model(std::string_view text, const std::string& file_label) {
  return Reader(file_label).model(parse_json_strict(text, file_label));
}

Model read_model(const std::filesystem::path& path) {
  return parse_model(read_file(path), path.string());
}

std::string to_json_string(const Model& m) {
  return Writer("<output>").model(m);
}

void write_model(const Model& m, const std::filesystem::path& path) {
  write_file_atomic(path, Writer(path.string()).model(m));
}

}  // namespace loftsman
