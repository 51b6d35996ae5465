#include <regionmill/kernel/number_text.h>

#include <charconv>
#include <cmath>

namespace regionmill {

std::string format_double(double x) {
  std::string s;
  append_double(s, x);
  return s;
}

void append_double(std::string& out, double x) {
  if (std::isnan(x)) {
    out += "nan";  // never "-nan": the sign of a NaN carries no meaning here
    return;
  }
  if (std::isinf(x)) {
    out += x > 0 ? "inf" : "-inf";
    return;
  }
  char buf[64];
  // Shortest text that reads back to the same double.
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

}  // namespace regionmill
