// Classifies a point of the unit-sphere octant built here and checks the answer; then
// mills the octant through the library's mill job (no file written).
#include <cmath>
#include <cstdio>

#include <regionmill/classification/point_classifier.h>
#include <regionmill/io/mill_job.h>

int main() {
  using namespace regionmill;
  // Rational biquadratic octant of the unit sphere (weights 1, 1, 2 per direction).
  const double m[3][2] = {{1, 0}, {1, 1}, {0, 1}};
  const double wm[3] = {1, 1, 2};
  std::vector<Vec3> pts;
  std::vector<double> w;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      pts.emplace_back(m[i][0] * m[j][0], m[i][0] * m[j][1], m[i][1]);
      w.push_back(wm[i] * wm[j]);
    }
  const NurbsSurface s(2, 2, {0, 0, 0, 1, 1, 1}, {0, 0, 0, 1, 1, 1}, pts, w);
  const PointLabel l = classify_point(s, 0.25, 0.5);
  const bool ok = (l.label == SurfaceLabel::Convex || l.label == SurfaceLabel::Concave) &&
                  std::fabs(l.K - 1.0) < 1e-9;
  std::printf("label %s K %.17g\n", to_string(l.label), l.K);

  // S_u x S_v points into the sphere (the label above is concave): flipped, the tool comes
  // from outside, where the octant is convex.
  LoadedModel part;
  part.model.surfaces.push_back(
      ModelSurface{"octant", s, l.label == SurfaceLabel::Concave, {}, ""});
  part.index = {0};
  part.file_count = 1;
  MillJobOptions o;
  o.plan.tool_radius = 0.1;
  o.plan.scallop = 0.005;
  o.source = "octant";
  const MillJob job = run_mill_job(part, o);
  const bool milled = job.result.summary.flat_passes > 0 && !job.documents.apt.empty() &&
                      job.documents.ngc.find("M2") != std::string::npos;
  std::printf("mill: %ld flat, %ld ball passes\n", job.result.summary.flat_passes,
              job.result.summary.ball_passes);
  return ok && milled ? 0 : 1;
}
