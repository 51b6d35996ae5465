// Fuzz smoke for the CAD reader: truncated and corrupted copies of sample parts,
// read by the CLI in a child process. Every one must end in a clean load (exit 0)
// or an InputError (exit 2, "regionmill: FILE: ..."), never a crash, an internal
// error or output on stdout from OCCT.
#include <catch2/catch.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>

#include "apps/cli_runner.h"
#include "cad_oracle.h"

using namespace regionmill::test;

namespace {

std::string bytes_of(const std::string& path) {
  return slurp(path);
}

/// Reads a mutated file and checks the outcome; returns the exit status.
int read_mutant(const std::string& path) {
  const CliResult r = run_cli({"info", path});
  INFO(path << ": status " << r.status << ", stderr: " << r.err.substr(0, 300));
  CHECK((r.status == 0 || r.status == 2));
  if (r.status == 2) {
    CHECK_THAT(r.err, Catch::StartsWith("regionmill: " + path + ": "));
    CHECK(r.out.empty());  // nothing from OCCT on stdout
  }
  if (r.status == 0) {
    const nlohmann::json j = nlohmann::json::parse(r.out);
    CHECK(j["surface_count"].get<int>() >= 1);
  }
  CHECK_THAT(r.err, !Catch::Contains("internal error"));
  return r.status;
}

struct Mutants {
  int loaded = 0, rejected = 0;
};

/// Truncations and random byte changes of `source`, deterministic.
Mutants fuzz(const std::string& source, const std::string& ext, unsigned seed) {
  const std::string data = bytes_of(source);
  REQUIRE(data.size() > 1000);
  std::mt19937_64 rng(seed);
  Mutants m;
  auto run = [&](const std::string& content, const std::string& tag) {
    const std::string path = scratch().write("mutant_" + tag + ext, content);
    (read_mutant(path) == 0 ? m.loaded : m.rejected) += 1;
  };
  for (int k = 1; k <= 6; ++k) run(data.substr(0, data.size() * k / 7), "cut" + std::to_string(k));
  static const std::string alphabet = "0123456789.,;()#=E-+ '\n";
  for (int k = 0; k < 8; ++k) {
    std::string d = data;
    for (int i = 0; i < 20; ++i)
      d[std::uniform_int_distribution<std::size_t>(0, d.size() - 1)(rng)] =
          alphabet[std::uniform_int_distribution<std::size_t>(0, alphabet.size() - 1)(rng)];
    run(d, "bytes" + std::to_string(k));
  }
  // A block of zeros in the middle.
  std::string z = data;
  std::fill(z.begin() + z.size() / 2, z.begin() + z.size() / 2 + 512, '\0');
  run(z, "zeros");
  return m;
}

/// One byte changed at `pos` (checked to hold `was`).
std::string changed(const std::string& source, std::size_t pos, char was, char now) {
  std::string d = bytes_of(source);
  REQUIRE(d.size() > pos);
  REQUIRE(d[pos] == was);
  d[pos] = now;
  return d;
}

}  // namespace

TEST_CASE("cad fuzz: one-byte corruptions that crash OCCT's readers are InputErrors",
          "[cad][fuzz]") {
  // Each of these makes OCCT 7.6 dereference a null handle (SIGSEGV) when it runs
  // without signal handling: in IGESGeom_BSplineCurve::Init (while loading) and in
  // StepToGeom::MakeBSplineCurve2d (while transferring; an undefined entity type).
  const std::string hammer = occt_data("iges/hammer.iges"),
                    linkrods = occt_data("step/linkrods.step");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {scratch().write("crash1.iges", changed(hammer, 645069, '0', '-')), "entity"},
      {scratch().write("crash2.iges", changed(hammer, 909698, '1', '2')), "entity"},
      {scratch().write("crash3.step", changed(linkrods, 351210, 'N', '5')), "MANIFOLD_SOLID_BREP"},
  };
  for (const auto& [path, detail] : cases) {
    CHECK(read_mutant(path) == 2);
    CHECK_THAT(run_cli({"info", path}).err,
               Catch::Contains("OCCT could not translate") && Catch::Contains(detail));
  }
}

TEST_CASE("cad fuzz: truncated and corrupted parts load cleanly or exit 2", "[cad][fuzz]") {
  const Mutants step = fuzz(occt_data("step/screw.step"), ".step", 11);
  const Mutants iges = fuzz(occt_data("iges/hammer.iges"), ".igs", 12);
  const Mutants brep = fuzz(occt_data("occ/hammer.brep"), ".brep", 13);
  std::printf("fuzz: STEP %d loaded / %d refused, IGES %d / %d, BREP %d / %d\n", step.loaded,
              step.rejected, iges.loaded, iges.rejected, brep.loaded, brep.rejected);
  // The truncations at least are refused (a STEP file without its end is not STEP).
  CHECK(step.rejected >= 6);
  CHECK(iges.rejected + iges.loaded == 15);
  CHECK(brep.rejected >= 1);
}
