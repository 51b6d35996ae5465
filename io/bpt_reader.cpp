#include <regionmill/io/bpt_reader.h>

#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

#include <regionmill/io/input_error.h>
#include <regionmill/io/number_text.h>
#include <regionmill/io/text_file.h>

namespace regionmill {

namespace {

struct Token {
  std::string_view text;
  long line;
};

/// Blank-separated tokens with the line each starts on.
class Tokenizer {
 public:
  explicit Tokenizer(std::string_view text) : text_(text) {}

  std::optional<Token> next() {
    while (pos_ < text_.size() && is_blank(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ == text_.size()) return std::nullopt;
    const std::size_t b = pos_;
    while (pos_ < text_.size() && !is_blank(text_[pos_])) ++pos_;
    return Token{text_.substr(b, pos_ - b), line_};
  }

  /// The last line that has any character (where a truncated file ends).
  long last_line() const {
    std::string_view t = text_;
    while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.remove_suffix(1);
    return 1 + static_cast<long>(std::count(t.begin(), t.end(), '\n'));
  }

 private:
  static bool is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  long line_ = 1;
};

/// At most this many characters of a bad token are quoted back.
std::string quote(std::string_view t) {
  constexpr std::size_t kMax = 40;
  return "'" + std::string(t.substr(0, kMax)) + (t.size() > kMax ? "...'" : "'");
}

class BptParser {
 public:
  BptParser(std::string_view text, const std::string& file) : tokens_(text), file_(file) {}

  Model parse() {
    const long long count = integer("the patch count", 1, kMaxBptPatches);
    Model m;
    for (long long k = 0; k < count; ++k) m.surfaces.push_back(patch(static_cast<int>(k)));
    if (const std::optional<Token> extra = tokens_.next())
      fail(extra->line, "unexpected " + quote(extra->text) +
                            " after the last patch (the file declares " + std::to_string(count) +
                            (count == 1 ? " patch)" : " patches)"));
    return m;
  }

 private:
  [[noreturn]] void fail(long line, const std::string& detail) const {
    throw InputError(file_, line_place(line), detail);
  }

  Token expect(const std::string& what) {
    const std::optional<Token> t = tokens_.next();
    if (!t) fail(tokens_.last_line(), "unexpected end of file: expected " + what);
    return *t;
  }

  long long integer(const std::string& what, long long lo, long long hi) {
    const Token t = expect(what);
    const ParsedInteger r = parse_integer(t.text);
    if (r.status == NumberStatus::NotANumber)
      fail(t.line, "expected " + what + " (an integer), found " + quote(t.text));
    if (r.status != NumberStatus::Ok || r.value < lo || r.value > hi)
      fail(t.line, what + " must be in " + std::to_string(lo) + ".." + std::to_string(hi) +
                       ", found " + quote(t.text));
    return r.value;
  }

  double number(const std::string& what) {
    const Token t = expect(what);
    const ParsedDouble r = parse_double(t.text);
    if (r.status == NumberStatus::NotANumber)
      fail(t.line, "expected " + what + " (a number), found " + quote(t.text));
    if (r.status == NumberStatus::NotFinite)
      fail(t.line, what + " is not finite: " + quote(t.text));
    return r.value;
  }

  ModelSurface patch(int k) {
    const std::string of = " of patch " + std::to_string(k);
    const int p = static_cast<int>(integer("the u degree" + of, 1, kMaxDegree));
    const int q = static_cast<int>(integer("the v degree" + of, 1, kMaxDegree));
    const int n = (p + 1) * (q + 1);
    std::vector<Vec3> pts;
    pts.reserve(static_cast<std::size_t>(n));
    for (int c = 0; c < n; ++c) {
      const std::string pt = " coordinate of point " + std::to_string(c) + of;
      const double x = number("the x" + pt);
      const double y = number("the y" + pt);
      const double z = number("the z" + pt);
      pts.emplace_back(x, y, z);
    }
    auto bezier = [](int d) {
      std::vector<double> t(static_cast<std::size_t>(d + 1), 0.0);
      t.resize(static_cast<std::size_t>(2 * (d + 1)), 1.0);
      return t;
    };
    // Values were all checked above; the kernel cannot object.
    return ModelSurface{"patch " + std::to_string(k),
                        NurbsSurface(p, q, bezier(p), bezier(q), std::move(pts)),
                        false,
                        {},
                        {},
                        {}};
  }

  Tokenizer tokens_;
  const std::string& file_;
};

}  // namespace

Model parse_bpt(std::string_view text, const std::string& file) {
  return BptParser(text, file).parse();
}

Model read_bpt(const std::string& path) {
  return parse_bpt(read_text_file(path), path);
}

}  // namespace regionmill
