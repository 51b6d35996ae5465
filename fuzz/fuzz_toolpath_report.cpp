// libFuzzer target: report.json text -> parse_toolpath_report, what verify reads. Bad
// input must end in InputError; a report that parses must keep the reader's promises
// (every pass has CL points with finite tips and unit axes, tools it names exist, CC
// points one per CL point where given), which verify relies on without checking again.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include <regionmill/io/input_error.h>
#include <regionmill/io/toolpath_report_reader.h>
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regionmill;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_only<InputError>([&] {
    const ToolpathReport r = parse_toolpath_report(text, "fuzz.json");
    const ToolpathDescription& tp = r.toolpath;
    if (!(tp.scallop > 0) || !std::isfinite(tp.scallop)) fuzz::finding("scallop not > 0");
    if (!tp.has_flat && !tp.has_ball) fuzz::finding("no tool");
    if (r.cc.size() != tp.passes.size()) fuzz::finding("cc rows per pass missing");
    for (std::size_t i = 0; i < tp.passes.size(); ++i) {
      const CheckPass& p = tp.passes[i];
      if (p.cl.empty()) fuzz::finding("a pass without CL points");
      if (p.surface < 0) fuzz::finding("a negative surface");
      if ((p.tool == ToolKind::Flat && !tp.has_flat) || (p.tool == ToolKind::Ball && !tp.has_ball))
        fuzz::finding("a pass names a tool the report lacks");
      if (!r.cc[i].empty() && r.cc[i].size() != p.cl.size())
        fuzz::finding("cc and cl of different lengths");
      for (const ClPoint& c : p.cl)
        if (!c.tip.allFinite() || !(std::abs(c.axis.norm() - 1) <= 1e-9))
          fuzz::finding("a CL point not finite or its axis not a unit vector");
    }
  });
  return 0;
}
