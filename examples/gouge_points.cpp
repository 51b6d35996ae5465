// Library example: a CAM pipeline has its own cutter-contact points and
// a flat-end radius r and asks, per point, whether the cutter would come closer than r to
// the parabolic curves of the surface (where a flat end held along the normal starts to
// gouge). Built once per model, queried in batches; uses only the installed headers.
//
//   gouge_points --radius R [--strict] [--surface FILE] [--flip-normals] [POINTS_CSV]
//
// POINTS_CSV (or standard input): one point "x,y,z" per line; lines starting with '#' and
// a header line that is not numbers are skipped. Without --surface the model is the
// analytic torus R = 2, r = 1, whose parabolic circles are z = +-1 at radius 2.
// --strict also tests every concave and saddle face of the mesh, not only the curves.
// Prints a CSV: point,x,y,z,closer,clearance (closer is exact; clearance approximate).
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <regionmill/gouge/gouge_classifier.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/mesh/tessellation.h>

namespace rm = regionmill;

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: gouge_points --radius R [--strict] [--surface FILE] [--flip-normals] "
               "[POINTS_CSV]\n");
  return 2;
}

// "x,y,z" -> true and the point; anything else (header, blank) -> false.
bool parse_point(const std::string& line, rm::Vec3& p) {
  const char* s = line.c_str();
  for (int k = 0; k < 3; ++k) {
    char* end = nullptr;
    p[k] = std::strtod(s, &end);
    if (end == s) return false;
    s = end;
    while (*s == ' ' || *s == '\t') ++s;
    if (k < 2 && *s++ != ',') return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  double r = -1;
  bool strict = false;
  std::string surface, points_path;
  rm::TessellationOptions options;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--radius") && i + 1 < argc) {
      r = std::strtod(argv[++i], nullptr);
    } else if (!std::strcmp(argv[i], "--strict")) {
      strict = true;
    } else if (!std::strcmp(argv[i], "--surface") && i + 1 < argc) {
      surface = argv[++i];
    } else if (!std::strcmp(argv[i], "--flip-normals")) {
      options.flip_normals = true;
    } else if (argv[i][0] == '-' || !points_path.empty()) {
      return usage();
    } else {
      points_path = argv[i];
    }
  }
  if (!(r >= 0)) return usage();
  try {
    rm::Model model;
    if (!surface.empty())
      model = rm::read_model(surface);
    else
      model.surfaces.push_back(
          rm::ModelSurface{"torus", rm::analytic::torus(2.0, 1.0), false, {}, "", {}});

    // The pipeline's CC points.
    std::vector<rm::Vec3> points;
    std::ifstream file;
    if (!points_path.empty()) {
      file.open(points_path);
      if (!file) {
        std::fprintf(stderr, "gouge_points: cannot read %s\n", points_path.c_str());
        return 2;
      }
    }
    std::istream& in = points_path.empty() ? std::cin : file;
    for (std::string line; std::getline(in, line);) {
      rm::Vec3 p;
      if (!line.empty() && line[0] != '#' && parse_point(line, p)) points.push_back(p);
    }

    // Once per model: the tagged mesh, its parabolic segments (and, strict, the concave and
    // saddle faces), the classifier's AABB tree.
    const rm::TaggedMesh tm = rm::tessellate(model, options);
    const rm::GougeClassifier classifier(
        rm::parabolic_segments(tm),
        strict ? rm::concave_saddle_triangles(tm) : std::vector<std::array<rm::Vec3, 3>>{});
    std::fprintf(stderr,
                 "gouge_points: %zu parabolic segments, %zu triangles, chordal %.6g, r %.6g\n",
                 classifier.segment_count(), classifier.triangle_count(), tm.chordal, r);

    // Many times: one batch for all points (threads for large batches).
    rm::GougeClassifierOptions q;
    q.clearance = true;
    const std::vector<rm::GougeQueryResult> results = classifier.query_batch(points, r, q);
    std::printf("point,x,y,z,closer,clearance\n");
    for (std::size_t i = 0; i < points.size(); ++i)
      std::printf("%zu,%.17g,%.17g,%.17g,%d,%.10g\n", i, points[i].x(), points[i].y(),
                  points[i].z(), results[i].closer ? 1 : 0, results[i].clearance);
    return 0;
  } catch (const std::exception& e) {  // regionmill::Error: InputError, ArgumentError (r, points)
    std::fprintf(stderr, "gouge_points: %s\n", e.what());
    return 2;
  }
}
