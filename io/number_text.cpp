#include <regionmill/io/number_text.h>

#include <charconv>
#include <cmath>
#include <system_error>

namespace regionmill {

namespace {
// from_chars does not take a leading '+', which people do write.
std::string_view drop_plus(std::string_view t) {
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  return t;
}
}  // namespace

ParsedDouble parse_double(std::string_view token) {
  const std::string_view t = drop_plus(token);
  if (t.empty()) return {NumberStatus::NotANumber, 0.0};
  double x = 0.0;
  const char* end = t.data() + t.size();
  const std::from_chars_result r = std::from_chars(t.data(), end, x, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) return {NumberStatus::NotFinite, 0.0};
  if (r.ec != std::errc() || r.ptr != end) return {NumberStatus::NotANumber, 0.0};
  if (!std::isfinite(x)) return {NumberStatus::NotFinite, 0.0};
  return {NumberStatus::Ok, x};
}

ParsedInteger parse_integer(std::string_view token) {
  const std::string_view t = drop_plus(token);
  if (t.empty()) return {NumberStatus::NotANumber, 0};
  long long x = 0;
  const char* end = t.data() + t.size();
  const std::from_chars_result r = std::from_chars(t.data(), end, x, 10);
  if (r.ec == std::errc::result_out_of_range && r.ptr == end) return {NumberStatus::NotFinite, 0};
  if (r.ec != std::errc() || r.ptr != end) return {NumberStatus::NotANumber, 0};
  return {NumberStatus::Ok, x};
}

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r\n";
  const std::size_t b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

}  // namespace regionmill
