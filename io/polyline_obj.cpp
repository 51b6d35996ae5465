#include <regionmill/io/polyline_obj.h>

#include <sstream>

#include <regionmill/io/number_text.h>

namespace regionmill {

std::string write_parabolic_obj(const std::vector<ParabolicCurve>& curves) {
  std::ostringstream s;
  s << "# regionmill parabolic curves (K = 0): " << curves.size() << " polylines\n";
  std::size_t base = 1;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const ParabolicCurve& c = curves[k];
    s << "o parabolic_" << k << "\n# kind " << to_string(c.kind)
      << (c.closed ? ", closed" : ", open") << ", length " << format_double(c.length) << "\n";
    std::size_t count = c.xyz.size();
    if (c.closed && count > 1) --count;  // the last vertex repeats the first
    for (std::size_t i = 0; i < count; ++i)
      s << "v " << format_double(c.xyz[i].x()) << " " << format_double(c.xyz[i].y()) << " "
        << format_double(c.xyz[i].z()) << "\n";
    if (count >= 2) {
      s << "l";
      for (std::size_t i = 0; i < count; ++i) s << " " << base + i;
      if (c.closed) s << " " << base;
      s << "\n";
    }
    base += count;
  }
  return s.str();
}

}  // namespace regionmill
