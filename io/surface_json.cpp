#include <regionmill/io/surface_json.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>
#include <vector>

#include <regionmill/io/input_error.h>
#include <regionmill/io/text_file.h>
#include <regionmill/kernel/nurbs_error.h>

namespace regionmill {

namespace {

using nlohmann::json;

std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}
std::string key_path(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}

/// JSON text of a value; invalid UTF-8 in names (possible for models built in code)
/// is replaced rather than thrown on.
std::string dump(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

/// "line L, column C" of the 0-based byte index `at` (clamped to the end of the text).
std::string byte_place(std::string_view text, std::size_t at) {
  at = std::min(at, text.size());
  const std::string_view before = text.substr(0, at);
  const long line = 1 + static_cast<long>(std::count(before.begin(), before.end(), '\n'));
  const std::size_t nl = before.rfind('\n');
  const long column = static_cast<long>(nl == std::string_view::npos ? at + 1 : at - nl);
  return line_column_place(line, column);
}

/// nlohmann's message without its "[json.exception...] parse error at line L, column C: "
/// prefix (the place is reported separately).
std::string syntax_error_detail(const std::string& what) {
  const std::size_t col = what.find("column ");
  const std::size_t colon = col == std::string::npos ? std::string::npos : what.find(": ", col);
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

/// Builds the DOM like json::parse, but keeps the position of the first error.
/// json::parse reports a number too large for a double (1e999) as out_of_range
/// without any position; through the SAX interface the parser hands it over.
class DomBuilder {
 public:
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  bool null() { return add(nullptr); }
  bool boolean(bool b) { return add(b); }
  bool number_integer(number_integer_t x) { return add(x); }
  bool number_unsigned(number_unsigned_t x) { return add(x); }
  bool number_float(number_float_t x, const string_t& /*text*/) { return add(x); }
  bool string(string_t& s) { return add(std::move(s)); }
  bool binary(binary_t& b) { return add(json::binary(std::move(b))); }
  bool start_object(std::size_t /*size*/) { return open(json::object()); }
  bool key(string_t& k) {
    key_ = std::move(k);
    return true;
  }
  bool end_object() { return close(); }
  bool start_array(std::size_t /*size*/) { return open(json::array()); }
  bool end_array() { return close(); }

  /// `position` is the number of bytes read, so the last one read has index
  /// position - 1; a number that overflows is reported at its first byte.
  bool parse_error(std::size_t position, const std::string& last_token, const json::exception& ex) {
    if (ex.id == 406) {
      error_at_ = position >= last_token.size() ? position - last_token.size() : 0;
      error_ = "number is out of the range of a double: '" + last_token + "'";
    } else {
      error_at_ = position == 0 ? 0 : position - 1;
      error_ = syntax_error_detail(ex.what());
    }
    return false;
  }

  json& root() { return root_; }
  std::size_t error_at() const { return error_at_; }
  const std::string& error() const { return error_; }

 private:
  /// Adds a value to the innermost open container (or makes it the root) and
  /// returns where it now lives. Containers below the innermost one are not
  /// modified while it is open, so the stored pointers stay valid.
  json* place(json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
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
  bool add(json&& v) {
    place(std::move(v));
    return true;
  }
  bool open(json&& v) {
    stack_.push_back(place(std::move(v)));
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  json root_;
  std::vector<json*> stack_;
  std::string key_;
  std::size_t error_at_ = 0;
  std::string error_;
};

/// Checks JSON values against the schema, reporting the JSON path of each problem.
class SchemaReader {
 public:
  explicit SchemaReader(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& place, const std::string& detail) const {
    throw InputError(file_, place, detail);
  }

  static std::string found(const json& j) { return std::string("found ") + j.type_name(); }

  const json& object(const json& j, const std::string& path) const {
    if (!j.is_object()) fail(path.empty() ? "top level" : path, "expected an object, " + found(j));
    return j;
  }

  /// The member `key` of object `obj` (at `path`), or nullptr when optional and absent.
  const json* member(const json& obj, const std::string& path, const char* key,
                     bool required) const {
    const auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) fail(key_path(path, key), "required key is missing");
      return nullptr;
    }
    return &*it;
  }

  const json& array(const json& j, const std::string& path) const {
    if (!j.is_array()) fail(path, "expected an array, " + found(j));
    return j;
  }

  /// An array with exactly `n` elements; `why` explains where n comes from.
  const json& array_of(const json& j, const std::string& path, std::size_t n,
                       const std::string& why) const {
    array(j, path);
    if (j.size() != n)
      fail(path, "expected " + std::to_string(n) + " elements (" + why + "), found " +
                     std::to_string(j.size()));
    return j;
  }

  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number, " + found(j));
    const double x = j.get<double>();
    // JSON has no NaN or infinity literals, and DomBuilder already rejects 1e999 with its
    // position; this guards against nlohmann versions that turn an overflow into inf.
    if (!std::isfinite(x)) fail(path, "number is not finite (outside the range of a double)");
    return x;
  }

  long long integer(const json& j, const std::string& path, long long lo, long long hi) const {
    if (!j.is_number_integer()) fail(path, "expected an integer, " + found(j));
    // Unsigned values above the signed range are out of [lo, hi] anyway.
    const bool too_big =
        j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(hi);
    const long long v = too_big ? hi : j.get<long long>();
    if (too_big || v < lo || v > hi)
      fail(path, "must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
                     ", found " + j.dump());
    return v;
  }

  std::string string(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string, " + found(j));
    return j.get<std::string>();
  }

  bool boolean(const json& j, const std::string& path) const {
    if (!j.is_boolean()) fail(path, "expected true or false, " + found(j));
    return j.get<bool>();
  }

  /// A knot vector: finite numbers, non-decreasing (reported at the first knot that
  /// decreases), then the kernel's structural rules (reported at the array).
  KnotVector knots(const json& j, const std::string& path, int degree) const {
    array(j, path);
    std::vector<double> t;
    t.reserve(j.size());
    for (std::size_t k = 0; k < j.size(); ++k) {
      const double x = number(j[k], index_path(path, k));
      if (k > 0 && x < t.back())
        fail(index_path(path, k), "knots decrease: " + j[k].dump() + " after " + j[k - 1].dump());
      t.push_back(x);
    }
    try {
      return KnotVector(degree, std::move(t));
    } catch (const NurbsError& e) {
      fail(path, e.what());
    }
  }

  ModelSurface surface(const json& s, const std::string& path, std::size_t index) const {
    object(s, path);
    std::string name = "surface " + std::to_string(index);
    if (const json* n = member(s, path, "name", false)) name = string(*n, key_path(path, "name"));

    const std::string dpath = key_path(path, "degree");
    const json& d = array_of(*member(s, path, "degree", true), dpath, 2, "[p, q]");
    const int p = static_cast<int>(integer(d[0], index_path(dpath, 0), 1, kMaxDegree));
    const int q = static_cast<int>(integer(d[1], index_path(dpath, 1), 1, kMaxDegree));

    const KnotVector ku = knots(*member(s, path, "knots_u", true), key_path(path, "knots_u"), p);
    const KnotVector kv = knots(*member(s, path, "knots_v", true), key_path(path, "knots_v"), q);
    const std::size_t nu = static_cast<std::size_t>(ku.count());
    const std::size_t nv = static_cast<std::size_t>(kv.count());
    const std::string why_u = "nu = len(knots_u) - p - 1 = " + std::to_string(ku.size()) + " - " +
                              std::to_string(p) + " - 1";
    const std::string why_v = "nv = len(knots_v) - q - 1 = " + std::to_string(kv.size()) + " - " +
                              std::to_string(q) + " - 1";

    const std::string cpath = key_path(path, "control_points");
    // Before anything is reserved: a few kB of knots can ask for gigabytes of points.
    if (nu * nv > static_cast<std::size_t>(kMaxControlPoints))
      fail(cpath, "too many control points: nu x nv = " + std::to_string(nu) + " x " +
                      std::to_string(nv) + " = " + std::to_string(nu * nv) + " (at most " +
                      std::to_string(kMaxControlPoints) + ")");
    const json& cp = array_of(*member(s, path, "control_points", true), cpath, nu, why_u);
    std::vector<Vec3> points;
    points.reserve(nu * nv);
    for (std::size_t i = 0; i < nu; ++i) {
      const std::string rpath = index_path(cpath, i);
      const json& row = array_of(cp[i], rpath, nv, why_v);
      for (std::size_t j = 0; j < nv; ++j) {
        const std::string ppath = index_path(rpath, j);
        const json& pt = array_of(row[j], ppath, 3, "[x, y, z]");
        points.emplace_back(number(pt[0], index_path(ppath, 0)),
                            number(pt[1], index_path(ppath, 1)),
                            number(pt[2], index_path(ppath, 2)));
      }
    }

    std::vector<double> weights;
    if (const json* w = member(s, path, "weights", false)) {
      const std::string wpath = key_path(path, "weights");
      array_of(*w, wpath, nu, why_u);
      weights.reserve(nu * nv);
      for (std::size_t i = 0; i < nu; ++i) {
        const std::string rpath = index_path(wpath, i);
        const json& row = array_of((*w)[i], rpath, nv, why_v);
        for (std::size_t j = 0; j < nv; ++j) {
          const double x = number(row[j], index_path(rpath, j));
          if (!(x > 0)) fail(index_path(rpath, j), "weight must be > 0, found " + row[j].dump());
          weights.push_back(x);
        }
      }
    }

    bool flip = false;
    if (const json* f = member(s, path, "flip_normal", false))
      flip = boolean(*f, key_path(path, "flip_normal"));

    try {
      return ModelSurface{
          name, NurbsSurface(ku, kv, std::move(points), std::move(weights)), flip, {}, {}, {}};
    } catch (const NurbsError& e) {
      fail(path + " (" + dump(name) + ")", e.what());
    }
  }

  Model model(const json& root) const {
    object(root, "");
    const std::string format = string(*member(root, "", "format", true), "format");
    if (format != kSurfaceJsonFormat)
      fail("format",
           "expected \"" + std::string(kSurfaceJsonFormat) + "\", found " + json(format).dump());
    const json& ver = *member(root, "", "version", true);
    if (!ver.is_number_integer()) fail("version", "expected an integer, " + found(ver));
    if (ver != kSurfaceJsonVersion)
      fail("version", "unsupported version " + ver.dump() + " (this reader supports version " +
                          std::to_string(kSurfaceJsonVersion) + ")");
    Model m;
    if (const json* u = member(root, "", "units", false)) m.units = string(*u, "units");
    const json& surfaces = array(*member(root, "", "surfaces", true), "surfaces");
    if (surfaces.empty()) fail("surfaces", "no surfaces (at least one is required)");
    m.surfaces.reserve(surfaces.size());
    for (std::size_t i = 0; i < surfaces.size(); ++i)
      m.surfaces.push_back(surface(surfaces[i], index_path("surfaces", i), i));
    return m;
  }

 private:
  const std::string& file_;
};

template <class F>
std::string list(std::size_t n, F item) {
  std::string s = "[";
  for (std::size_t k = 0; k < n; ++k) s += (k ? ", " : "") + item(k);
  return s + "]";
}

std::string number_list(const std::vector<double>& v) {
  return list(v.size(), [&](std::size_t k) { return dump(v[k]); });
}

}  // namespace

Model parse_surface_json(std::string_view text, const std::string& file) {
  DomBuilder dom;
  if (!json::sax_parse(text.begin(), text.end(), &dom))
    throw InputError(file, byte_place(text, dom.error_at()), dom.error());
  return SchemaReader(file).model(dom.root());
}

Model read_surface_json(const std::string& path) {
  return parse_surface_json(read_text_file(path), path);
}

std::string write_surface_json(const Model& model) {
  // Hand-laid-out so that one control-point row is one line: nlohmann's pretty
  // printer would put every coordinate on its own line.
  std::string out = "{\n";
  out += "  \"format\": " + dump(kSurfaceJsonFormat) + ",\n";
  out += "  \"version\": " + std::to_string(kSurfaceJsonVersion) + ",\n";
  out += "  \"units\": " + dump(model.units) + ",\n";
  out += "  \"surfaces\": [";
  for (std::size_t k = 0; k < model.surfaces.size(); ++k) {
    const ModelSurface& ms = model.surfaces[k];
    const NurbsSurface& s = ms.surface;
    const int nu = s.count_u(), nv = s.count_v();
    out += k ? ",\n    {\n" : "\n    {\n";
    out += "      \"name\": " + dump(ms.name) + ",\n";
    out += "      \"degree\": [" + std::to_string(s.degree_u()) + ", " +
           std::to_string(s.degree_v()) + "],\n";
    out += "      \"knots_u\": " + number_list(s.knots_u().knots()) + ",\n";
    out += "      \"knots_v\": " + number_list(s.knots_v().knots()) + ",\n";
    out += "      \"control_points\": [\n";
    for (int i = 0; i < nu; ++i) {
      out += "        " + list(static_cast<std::size_t>(nv), [&](std::size_t j) {
               const Vec3& p = s.point(i, static_cast<int>(j));
               return "[" + dump(p.x()) + ", " + dump(p.y()) + ", " + dump(p.z()) + "]";
             });
      out += i + 1 < nu ? ",\n" : "\n";
    }
    out += "      ],\n";
    if (s.rational()) {
      out += "      \"weights\": [\n";
      for (int i = 0; i < nu; ++i) {
        out += "        " + list(static_cast<std::size_t>(nv), [&](std::size_t j) {
                 return dump(s.weight(i, static_cast<int>(j)));
               });
        out += i + 1 < nu ? ",\n" : "\n";
      }
      out += "      ],\n";
    }
    out += std::string("      \"flip_normal\": ") + (ms.flip_normal ? "true" : "false") + "\n    }";
  }
  out += model.surfaces.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

}  // namespace regionmill
