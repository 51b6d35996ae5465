// STEP/IGES fuzz smoke, the suite's short version of fuzz/cad_smoke: linkrods.step and
// hammer.iges with truncations, arbitrary byte values, bit flips and deleted chunks,
// read by `regionmill info`. Each must exit 0 or 2, never die by a signal, hang or
// report an internal error. (tests/io/test_cad_robustness mutates screw.step,
// hammer.iges and a BREP with syntax-preserving bytes; these mutations are cruder.)
#include <catch2/catch.hpp>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "cli_runner.h"

using namespace regionmill::test;

namespace {

struct Mutant {
  std::string name, content;
};

std::vector<Mutant> mutants(const std::string& data, const std::string& tag, unsigned seed) {
  std::mt19937_64 rng(seed);
  auto pos = [&] { return std::uniform_int_distribution<std::size_t>(0, data.size() - 1)(rng); };
  std::vector<Mutant> m;
  // Cut in the header, in the entity section and just before the end.
  for (std::size_t cut : {std::size_t{40}, data.size() / 3, data.size() - 10})
    m.push_back({tag + "_cut" + std::to_string(cut), data.substr(0, cut)});
  for (int k = 0; k < 2; ++k) {
    std::string d = data;
    for (int i = 0; i < 16; ++i) d[pos()] = static_cast<char>(rng() & 0xff);
    m.push_back({tag + "_bytes" + std::to_string(k), d});
  }
  std::string b = data;
  for (int i = 0; i < 8; ++i) b[pos()] ^= static_cast<char>(1 << (rng() % 8));
  m.push_back({tag + "_bits", b});
  const std::size_t at = pos();
  m.push_back(
      {tag + "_delete", data.substr(0, at) + data.substr(std::min(data.size(), at + 4000))});
  return m;
}

}  // namespace

TEST_CASE("cad mutations: crude corruptions of linkrods.step and hammer.iges exit 0 or 2",
          "[apps][cad][fuzz]") {
  std::vector<Mutant> all =
      mutants(slurp(REGIONMILL_OCCT_DATA "/step/linkrods.step"), "linkrods.step", 71);
  for (Mutant& x : mutants(slurp(REGIONMILL_OCCT_DATA "/iges/hammer.iges"), "hammer.iges", 72))
    all.push_back(std::move(x));
  REQUIRE(all.size() == 14);
  // A time budget keeps the test well under a minute on a loaded (or sanitized) build;
  // the order alternates formats so a cut-off run still covers both.
  const auto start = std::chrono::steady_clock::now();
  int run = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Mutant& x = all[i % 2 == 0 ? i / 2 : all.size() / 2 + i / 2];
    if (run >= 4 && std::chrono::steady_clock::now() - start > std::chrono::seconds(40)) break;
    const bool step = x.name.rfind("linkrods", 0) == 0;
    const std::string path =
        scratch().write("mutation_" + x.name + (step ? ".step" : ".iges"), x.content);
    // A signal death shows as status -1 (run_cli: not a normal exit).
    const CliResult r = run_cli({"info", path});
    INFO(x.name << ": status " << r.status << ", stderr: " << r.err.substr(0, 300));
    CHECK((r.status == 0 || r.status == 2));
    CHECK_THAT(r.err, !Catch::Contains("internal error"));
    if (r.status == 2) CHECK_THAT(r.err, Catch::StartsWith("regionmill: " + path + ": "));
    ++run;
  }
  CHECK(run >= 4);
}
