#include <regionmill/io/apt_writer.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include <regionmill/io/number_text.h>
#include <regionmill/kernel/error.h>

namespace regionmill {

namespace {

std::string apt_units(const std::string& u) {
  if (u == "mm") return "MM";
  if (u == "inch" || u == "in") return "INCHES";
  throw ArgumentError("write_apt: units must be mm or inch, not '" + u + "'");
}

std::string upper(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return s;
}

}  // namespace

std::string write_apt(const Toolpath& tp, const std::vector<Move>& moves, const AptOptions& o) {
  for (char c : o.partno)
    if (c < 0x20 || c > 0x7e) throw ArgumentError("write_apt: partno must be printable ASCII");
  // One string, appended to (an ostringstream's per-insertion overhead was most of
  // the time for a few megabytes of GOTO lines).
  std::string s;
  s.reserve(64 + moves.size() * 112);
  s += "PARTNO/" + o.partno + "\n";
  s += "UNITS/" + apt_units(tp.units) + "\n";
  s += "MULTAX/ON\n";
  auto put = [&](double x) { append_double(s, x); };
  auto xyz = [&](const Vec3& v) {
    put(v.x());
    s += ',';
    put(v.y());
    s += ',';
    put(v.z());
  };
  bool loaded = false;
  double feed = -1;  // the FEDRAT in force; none yet
  int pass = -1;
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const Move& m = moves[k];
    if (m.kind == MoveKind::ToolChange) {
      const Tool& t = m.tool_kind == ToolKind::Flat ? tp.flat : tp.ball;
      const double corner = t.kind == ToolKind::Ball ? t.radius : 0.0;
      if (o.comments)
        s += "PPRINT/TOOL " + std::to_string(t.number) + " " + upper(to_string(t.kind)) + " END\n";
      s += "CUTTER/";
      put(2 * t.radius);
      s += ',';
      put(corner);
      s += "\nLOADTL/" + std::to_string(m.tool) + "\n";
      loaded = true;
      feed = -1;  // a new tool starts without a feed
      continue;
    }
    if (!loaded) throw ArgumentError("write_apt: a move comes before the first tool change");
    if (!m.tip.allFinite() || !m.axis.allFinite() || !std::isfinite(m.feed))
      throw ArgumentError("write_apt: move " + std::to_string(k) +
                          " has a number that is not finite (tip, axis or feed)");
    if (m.pass >= 0 && m.pass != pass) {
      if (static_cast<std::size_t>(m.pass) >= tp.passes.size())
        throw ArgumentError("write_apt: move refers to pass " + std::to_string(m.pass) + " of " +
                            std::to_string(tp.passes.size()));
      pass = m.pass;
      const Pass& p = tp.passes[static_cast<std::size_t>(pass)];
      if (o.comments) {
        s += "PPRINT/PASS " + std::to_string(pass) + " SURFACE " + std::to_string(p.surface) + " " +
             upper(to_string(p.tool)) + " " + upper(to_string(p.reason)) + " ALONG " +
             (p.direction == Direction::U ? "U AT V=" : "V AT U=");
        put(p.iso);
        s += '\n';
      }
    }
    if (m.kind == MoveKind::Rapid || m.kind == MoveKind::Retract) {
      s += "RAPID\n";  // applies to the next motion only
    } else if (m.feed != feed) {
      s += "FEDRAT/";
      put(m.feed);
      s += '\n';
      feed = m.feed;
    }
    s += "GOTO/";
    xyz(m.tip);
    s += ',';
    xyz(m.axis);
    s += '\n';
  }
  s += "END\nFINI\n";
  return s;
}

}  // namespace regionmill
