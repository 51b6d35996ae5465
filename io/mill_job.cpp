#include <regionmill/io/mill_job.h>

#include <future>
#include <utility>
#include <vector>

#include <regionmill/io/apt_writer.h>
#include <regionmill/io/classification_json.h>
#include <regionmill/io/model_documents.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/io/report_html.h>
#include <regionmill/io/toolpath_json.h>
#include <regionmill/toolpath/toolpath_linking.h>

namespace regionmill {
namespace {

bool all_vertical(const Toolpath& tp) {
  for (const Pass& p : tp.passes)
    for (const ClPoint& c : p.cl)
      if (c.axis != Vec3::UnitZ()) return false;
  return true;
}

// Phase: report.html from this plan's documents (its region map, report.json and
// toolpath.svg as generated here; nothing is planned again).
std::string report_html_text(const LoadedModel& m, const MillJobOptions& o, const MillResult& r,
                             const MillDocuments& d) {
  RegionMapOptions ro;
  ro.tolerance = o.plan.region_tolerance;
  ro.flip_normals = o.plan.flip_normals;
  ReportDocuments docs = report_documents(
      m, o.source, o.plan.flip_normals,
      write_classification_json(m.model, r.regions, classification_info(m, o.source, ro)),
      write_regions_svg(m.model, r.regions, regions_svg_options(m, o.source)),
      "regionmill mill --report");
  docs.toolpath_json = d.report_json;
  docs.toolpath_svg = d.svg;
  return write_report_html(docs);
}

// Phase: every document of a plan, in memory. The documents are independent and
// megabytes of text each: generated side by side.
MillDocuments generate_documents(const LoadedModel& m, const MillJobOptions& o, const MillResult& r,
                                 const std::vector<ToolSide>& sides) {
  GcodeOptions g = o.gcode;
  g.kinematics =
      o.machine ? *o.machine : (all_vertical(r.toolpath) ? Kinematics::Xyz : Kinematics::AcTable);
  if (g.kinematics == Kinematics::Xyz && !all_vertical(r.toolpath))
    throw MachineError(MachineError::Problem::AxisNotVertical,
                       "an xyz machine needs a vertical tool axis everywhere");
  LinkOptions lo;
  lo.feed_flat = o.plan.feed_flat;
  lo.feed_ball = o.plan.feed_ball;
  const std::vector<Move> moves = link_toolpath(r.toolpath, lo);
  const ToolpathReportInfo info{o.source, m.index, o.plan, o.orientation, sides};
  MillDocuments d;
  auto apt_job = std::async(std::launch::async, [&] { return write_apt(r.toolpath, moves); });
  auto svg_job = std::async(std::launch::async, [&] { return toolpath_svg_text(m, r); });
  auto json_job = std::async(std::launch::async, [&] { return write_toolpath_json(r, info); });
  std::string ngc_error;
  try {
    d.ngc = write_gcode(r.toolpath, moves, g);
  } catch (const ArgumentError& e) {
    ngc_error = e.what();
  }
  d.apt = apt_job.get();
  d.svg = svg_job.get();
  d.report_json = json_job.get();
  if (!ngc_error.empty())
    throw MachineError(MachineError::Problem::CannotFollow,
                       "the G-code machine cannot follow the toolpath: " + ngc_error);
  if (o.report_html) d.report_html = report_html_text(m, o, r, d);
  return d;
}

}  // namespace

GcodeOptions MillJobOptions::default_gcode_options() {
  GcodeOptions g;
  g.ac.a_min = -180;
  g.ac.a_max = 180;
  return g;
}

namespace {

// Phase: the tool side of every selected surface, found on the whole part.
std::vector<ToolSide> tool_sides(const LoadedModel& m, const MillJobOptions& o) {
  if (o.orientation != Orientation::Auto) return find_tool_sides(m.model, o.orientation);
  Model part = m.selection ? m.whole : m.model;
  if (o.plan.flip_normals)
    for (ModelSurface& s : part.surfaces) s.flip_normal = !s.flip_normal;
  const std::vector<ToolSide> all = find_tool_sides(part, Orientation::Auto);
  if (!m.selection) return all;
  std::vector<ToolSide> mine;
  for (const std::size_t k : m.index) mine.push_back(all.at(k));
  return mine;
}

}  // namespace

MillJob run_mill_job(const LoadedModel& m, const MillJobOptions& options) {
  MillJob job;
  MillJobOptions o = options;
  if (o.orientation == Orientation::Flip) o.plan.flip_normals = true;
  job.sides = tool_sides(m, o);
  const Model* obstacles = m.selection ? &m.whole : nullptr;
  if (o.orientation == Orientation::Auto)
    job.result = plan_toolpath(with_tool_sides(m.model, job.sides), o.plan, m.index, obstacles);
  else
    job.result = plan_toolpath(m.model, o.plan, m.index, obstacles);
  if (o.documents) job.documents = generate_documents(m, o, job.result, job.sides);
  return job;
}

const std::vector<std::string>& mill_document_names() {
  static const std::vector<std::string> names = {"toolpath.apt", "toolpath.ngc", "toolpath.svg",
                                                 "report.json", "report.html"};
  return names;
}

void write_mill_documents(const MillDocuments& documents, DocumentSet& set) {
  const std::pair<const char*, const std::string*> files[] = {
      {"toolpath.apt", &documents.apt},
      {"toolpath.ngc", &documents.ngc},
      {"toolpath.svg", &documents.svg},
      {"report.json", &documents.report_json},
      {"report.html", &documents.report_html}};
  // Side by side (each write ends with an fsync); a failure is reported in this order,
  // after every write has ended.
  std::vector<std::future<void>> writes;
  for (const auto& [name, text] : files) {
    if (text == &documents.report_html && text->empty()) continue;
    writes.push_back(std::async(std::launch::async,
                                [&set, name = name, text = text] { set.write(name, *text); }));
  }
  for (std::future<void>& w : writes) w.wait();
  for (std::future<void>& w : writes) w.get();
  set.commit();
}

void write_mill_documents(const MillDocuments& documents, const std::string& dir) {
  DocumentSet set(dir, mill_document_names());
  write_mill_documents(documents, set);
}

}  // namespace regionmill
