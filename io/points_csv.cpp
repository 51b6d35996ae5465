#include <regionmill/io/points_csv.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <optional>

#include <regionmill/io/input_error.h>
#include <regionmill/io/number_text.h>
#include <regionmill/io/text_file.h>

namespace regionmill {

namespace {

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> f;
  std::size_t b = 0;
  for (;;) {
    const std::size_t c = line.find(',', b);
    f.push_back(trim(line.substr(b, c == std::string_view::npos ? std::string_view::npos : c - b)));
    if (c == std::string_view::npos) return f;
    b = c + 1;
  }
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](unsigned char x, unsigned char y) {
           return std::tolower(x) == std::tolower(y);
         });
}

std::string quote(std::string_view t) {
  constexpr std::size_t kMax = 40;
  return "'" + std::string(t.substr(0, kMax)) + (t.size() > kMax ? "...'" : "'");
}

constexpr std::array<const char*, 3> kColumns = {"surface", "u", "v"};

}  // namespace

std::vector<ParamPoint> parse_points_csv(std::string_view text, const std::string& file) {
  std::vector<ParamPoint> out;
  std::optional<std::array<std::size_t, 3>> columns;  // field index of surface, u, v
  std::size_t header_fields = 0;
  long header_line = 0;
  long line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view raw =
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_no;
    if (line_no > INT_MAX) throw InputError(file, line_place(line_no), "too many lines");
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    auto fail = [&](const std::string& detail) {
      throw InputError(file, line_place(line_no), detail);
    };
    const std::vector<std::string_view> fields = split_fields(line);

    if (!columns) {
      std::array<std::size_t, 3> idx;
      for (std::size_t c = 0; c < kColumns.size(); ++c) {
        std::optional<std::size_t> at;
        for (std::size_t f = 0; f < fields.size(); ++f) {
          if (!iequals(fields[f], kColumns[c])) continue;
          if (at)
            fail(std::string("header names column '") + kColumns[c] + "' twice (fields " +
                 std::to_string(*at + 1) + " and " + std::to_string(f + 1) + ")");
          at = f;
        }
        if (!at)
          fail(std::string("header has no column '") + kColumns[c] +
               "' (the header must name the columns surface, u and v; found " + quote(line) + ")");
        idx[c] = *at;
      }
      columns = idx;
      header_fields = fields.size();
      header_line = line_no;
      continue;
    }

    if (fields.size() != header_fields)
      fail("expected " + std::to_string(header_fields) + " fields as in the header (line " +
           std::to_string(header_line) + "), found " + std::to_string(fields.size()));
    const std::string_view s = fields[(*columns)[0]];
    const ParsedInteger si = parse_integer(s);
    if (si.status != NumberStatus::Ok || si.value < 0 || si.value > INT_MAX)
      fail("column 'surface': expected a surface index (an integer >= 0), found " + quote(s));
    ParamPoint p{static_cast<int>(si.value), 0.0, 0.0, static_cast<int>(line_no)};
    for (int c = 1; c <= 2; ++c) {
      const std::string_view t = fields[(*columns)[static_cast<std::size_t>(c)]];
      const ParsedDouble d = parse_double(t);
      const std::string col =
          std::string("column '") + kColumns[static_cast<std::size_t>(c)] + "': ";
      if (d.status == NumberStatus::NotANumber) fail(col + "expected a number, found " + quote(t));
      if (d.status == NumberStatus::NotFinite) fail(col + "number is not finite: " + quote(t));
      (c == 1 ? p.u : p.v) = d.value;
    }
    out.push_back(p);
  }
  if (!columns)
    throw InputError(file, line_place(std::max(line_no, 1L)),
                     "no header row (expected a line naming the columns surface, u and v)");
  return out;
}

std::vector<ParamPoint> read_points_csv(const std::string& path) {
  return parse_points_csv(read_text_file(path), path);
}

std::string write_classified_csv(const std::vector<ClassifiedPoint>& rows) {
  std::string out = kClassifiedCsvHeader;
  out += '\n';
  for (const ClassifiedPoint& r : rows) {
    out += std::to_string(r.surface);
    for (double x : {r.u, r.v, r.xyz.x(), r.xyz.y(), r.xyz.z(), r.K}) {
      out += ',';
      out += format_double(x);
    }
    out += ',' + r.label + ',' + r.certificate + '\n';
  }
  return out;
}

}  // namespace regionmill
