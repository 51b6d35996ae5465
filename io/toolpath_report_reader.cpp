#include <regionmill/io/toolpath_report_reader.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include <regionmill/io/input_error.h>
#include <regionmill/io/number_text.h>
#include <regionmill/io/text_file.h>

namespace regionmill {
namespace {

using nlohmann::json;

std::string at_index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}
std::string at_key(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}

/// Checks the DOM against what verify needs, naming the JSON path of each problem.
class ReportReader {
 public:
  explicit ReportReader(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& place, const std::string& detail) const {
    throw InputError(file_, place, detail);
  }

  const json& member(const json& obj, const std::string& path, const char* key) const {
    const auto it = obj.find(key);
    if (it == obj.end())
      fail(path.empty() ? "top level" : path, std::string("missing \"") + key + "\"");
    return *it;
  }
  const json& object(const json& j, const std::string& path) const {
    if (!j.is_object()) fail(path, "expected an object");
    return j;
  }
  const json& array(const json& j, const std::string& path) const {
    if (!j.is_array()) fail(path, "expected an array");
    return j;
  }
  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number");
    const double x = j.get<double>();
    if (!std::isfinite(x)) fail(path, "expected a finite number");
    return x;
  }
  double positive(const json& j, const std::string& path) const {
    const double x = number(j, path);
    if (!(x > 0)) fail(path, "expected a number > 0, not " + j.dump());
    return x;
  }
  long long index(const json& j, const std::string& path) const {
    if (!j.is_number_integer() && !j.is_number_unsigned()) fail(path, "expected an integer index");
    const long long x = j.get<long long>();
    if (x < 0 || x > 1'000'000'000) fail(path, "index out of range: " + j.dump());
    return x;
  }
  /// An array of `count` rows of N finite numbers (the points of a pass), as 3-D points
  /// (N = 3) or not kept (N = 2).
  template <std::size_t N>
  std::vector<Vec3> rows(const json& j, const std::string& path, std::size_t count) const {
    array(j, path);
    if (j.size() != count)
      fail(path,
           "has " + std::to_string(j.size()) + " points, \"cl\" has " + std::to_string(count));
    std::vector<Vec3> out;
    for (std::size_t k = 0; k < j.size(); ++k) {
      const std::string rowpath = at_index(path, k);
      const json& row = array(j[k], rowpath);
      if (row.size() != N)
        fail(rowpath,
             "expected " + std::to_string(N) + " numbers, not " + std::to_string(row.size()));
      double x[N];
      for (std::size_t c = 0; c < N; ++c) x[c] = number(row[c], at_index(rowpath, c));
      if constexpr (N == 3) out.emplace_back(x[0], x[1], x[2]);
    }
    return out;
  }
  std::string text(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string");
    return j.get<std::string>();
  }

  Tool tool(const json& tools, const char* name, ToolKind kind) const {
    const std::string path = at_key("tools", name);
    const json& t = object(tools.at(name), path);
    Tool out;
    out.kind = kind;
    out.radius = positive(member(t, path, "radius"), at_key(path, "radius"));
    if (const auto it = t.find("type"); it != t.end() && text(*it, at_key(path, "type")) != name)
      fail(at_key(path, "type"), std::string("expected \"") + name + "\"");
    if (const auto it = t.find("number"); it != t.end())
      out.number = static_cast<int>(index(*it, at_key(path, "number")));
    return out;
  }

  ToolpathReport read(const json& root) const {
    object(root, "");
    ToolpathReport r;
    const json& format = member(root, "", "format");
    if (text(format, "format") != "regionmill-toolpath")
      fail("format", "expected \"regionmill-toolpath\", not " + format.dump());
    const json& version = member(root, "", "version");
    if (!version.is_number_integer() || version.get<long long>() != 1)
      fail("version", "expected 1 (the version this program reads), not " + version.dump());
    if (const auto it = root.find("surface_file"); it != root.end())
      r.surface_file = text(*it, "surface_file");
    if (const auto it = root.find("units"); it != root.end()) r.units = text(*it, "units");
    ToolpathDescription& tp = r.toolpath;
    if (const auto it = root.find("flip_normals"); it != root.end()) {
      if (!it->is_boolean()) fail("flip_normals", "expected true or false");
      tp.flip_normals = it->get<bool>();
    }
    if (const auto it = root.find("faces"); it != root.end()) {
      array(*it, "faces");
      for (std::size_t i = 0; i < it->size(); ++i)
        tp.faces.push_back(static_cast<int>(index((*it)[i], at_index("faces", i))));
      std::sort(tp.faces.begin(), tp.faces.end());
      tp.faces.erase(std::unique(tp.faces.begin(), tp.faces.end()), tp.faces.end());
    }
    // The surfaces the plan milled from the other side of their normal (its tool side,
    // found on top of flip_normals); absent in reports that predate it.
    if (const auto it = root.find("tool_sides"); it != root.end()) {
      array(*it, "tool_sides");
      for (std::size_t i = 0; i < it->size(); ++i) {
        const std::string path = at_index("tool_sides", i);
        const json& t = object((*it)[i], path);
        const int surface =
            static_cast<int>(index(member(t, path, "surface"), at_key(path, "surface")));
        const json& flipped = member(t, path, "flipped");
        if (!flipped.is_boolean()) fail(at_key(path, "flipped"), "expected true or false");
        if (flipped.get<bool>()) tp.flipped_surfaces.push_back(surface);
      }
      std::sort(tp.flipped_surfaces.begin(), tp.flipped_surfaces.end());
      tp.flipped_surfaces.erase(std::unique(tp.flipped_surfaces.begin(), tp.flipped_surfaces.end()),
                                tp.flipped_surfaces.end());
    }
    const json& tools = object(member(root, "", "tools"), "tools");
    if (tools.contains("flat")) {
      tp.has_flat = true;
      tp.flat = tool(tools, "flat", ToolKind::Flat);
    }
    if (tools.contains("ball")) {
      tp.has_ball = true;
      tp.ball = tool(tools, "ball", ToolKind::Ball);
    }
    if (!tp.has_flat && !tp.has_ball) fail("tools", "expected a \"flat\" or a \"ball\" tool");
    const json& parameters = object(member(root, "", "parameters"), "parameters");
    tp.scallop = positive(member(parameters, "parameters", "scallop"), "parameters.scallop");
    // The interference check's tool model (absent in reports without the check).
    if (const auto it = parameters.find("tool_length"); it != parameters.end()) {
      tp.tool_length = number(*it, "parameters.tool_length");
      if (!(tp.tool_length >= 0)) fail("parameters.tool_length", "expected a number >= 0");
    }
    if (const auto it = parameters.find("max_tilt_degrees"); it != parameters.end()) {
      const double deg = number(*it, "parameters.max_tilt_degrees");
      if (!(deg >= 0 && deg <= 90)) fail("parameters.max_tilt_degrees", "expected 0 to 90");
      tp.max_tilt = deg * 3.14159265358979323846 / 180;
    }
    const json& passes = array(member(root, "", "passes"), "passes");
    for (std::size_t i = 0; i < passes.size(); ++i) {
      const std::string path = at_index("passes", i);
      const json& p = object(passes[i], path);
      CheckPass pass;
      pass.surface = static_cast<int>(index(member(p, path, "surface"), at_key(path, "surface")));
      const std::string t = text(member(p, path, "tool"), at_key(path, "tool"));
      if (t == "flat")
        pass.tool = ToolKind::Flat;
      else if (t == "ball")
        pass.tool = ToolKind::Ball;
      else
        fail(at_key(path, "tool"), "expected \"flat\" or \"ball\", not \"" + t + "\"");
      if ((pass.tool == ToolKind::Flat && !tp.has_flat) ||
          (pass.tool == ToolKind::Ball && !tp.has_ball))
        fail(at_key(path, "tool"), "\"" + t + "\" is not among \"tools\"");
      const std::string clpath = at_key(path, "cl");
      const json& cl = array(member(p, path, "cl"), clpath);
      for (std::size_t k = 0; k < cl.size(); ++k) {
        const std::string rowpath = at_index(clpath, k);
        const json& row = array(cl[k], rowpath);
        if (row.size() != 6)
          fail(rowpath,
               "expected [x, y, z, i, j, k] (6 numbers), not " + std::to_string(row.size()));
        double x[6];
        for (std::size_t c = 0; c < 6; ++c) x[c] = number(row[c], at_index(rowpath, c));
        ClPoint q;
        q.tip = Vec3(x[0], x[1], x[2]);
        const Vec3 a(x[3], x[4], x[5]);
        const double n = a.norm();
        // report.json writes unit axes; anything but their rounding is not one.
        if (!(std::abs(n - 1) <= 1e-6))
          fail(rowpath, "the tool axis (i, j, k) has length " + format_double(n) + ", not 1");
        q.axis = a / n;
        pass.cl.push_back(q);
      }
      // One point is a collapsed iso curve (a pole, an apex): mill cuts it so.
      if (cl.empty()) fail(clpath, "expected at least one CL point");
      std::vector<Vec3> cc_points;
      if (const auto it = p.find("cc"); it != p.end())
        cc_points = rows<3>(*it, at_key(path, "cc"), cl.size());
      if (const auto it = p.find("uv"); it != p.end()) rows<2>(*it, at_key(path, "uv"), cl.size());
      r.cc.push_back(std::move(cc_points));
      tp.passes.push_back(std::move(pass));
    }
    if (const auto it = root.find("unreachable"); it != root.end())
      r.unreachable = array(*it, "unreachable").size();
    return r;
  }

 private:
  std::string file_;
};

/// "line L, column C" of the byte at index `at` of `text`.
std::string place_of(const std::string& text, std::size_t at) {
  at = std::min(at, text.size());
  const long line =
      1 + static_cast<long>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  const std::size_t nl = text.rfind('\n', at == 0 ? 0 : at - 1);
  const long column = static_cast<long>(nl == std::string::npos || at == 0 ? at + 1 : at - nl);
  return line_column_place(line, column);
}

/// Where the first number too large for a double (1e999) starts: json::parse reports it
/// without a position, the SAX interface hands it over.
class OverflowFinder : public nlohmann::json_sax<json> {
 public:
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception&) override {
    at = position >= last_token.size() ? position - last_token.size() : 0;
    token = last_token;
    return false;
  }
  std::size_t at = 0;
  std::string token;
};

}  // namespace

ToolpathReport parse_toolpath_report(const std::string& text, const std::string& file) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    // Position of the byte where parsing stopped, as line and column.
    std::string what = e.what();
    const std::size_t colon = what.find(": ", what.find("column "));
    throw InputError(
        file, place_of(text, e.byte > 0 ? e.byte - 1 : 0),
        "not valid JSON: " + (colon == std::string::npos ? what : what.substr(colon + 2)));
  } catch (const json::out_of_range& e) {
    OverflowFinder f;
    if (e.id == 406 && !json::sax_parse(text, &f))
      throw InputError(file, place_of(text, f.at),
                       "number is out of the range of a double: '" + f.token + "'");
    throw InputError(file, "", std::string("not valid JSON: ") + e.what());
  } catch (const json::exception& e) {
    throw InputError(file, "", std::string("not valid JSON: ") + e.what());
  }
  return ReportReader(file).read(root);
}

ToolpathReport read_toolpath_report(const std::string& path) {
  return parse_toolpath_report(read_text_file(path), path);
}

}  // namespace regionmill
