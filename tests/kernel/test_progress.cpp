// Progress reports (kernel/progress.h): about a hundred per phase, the last one at the
// total, from many threads at once; and the stages report every phase to its end.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/kernel/progress.h>

using namespace regionmill;

TEST_CASE("ProgressCounter: reports each hundredth and the end, also from several threads",
          "[kernel][progress]") {
  for (long total : {1L, 7L, 100L, 1234L, 100000L}) {
    CAPTURE(total);
    std::mutex m;
    std::vector<long> seen;
    const ProgressFn fn = [&](const char* phase, long done, long t) {
      CHECK(std::string(phase) == "work");
      CHECK(t == total);
      const std::lock_guard<std::mutex> lock(m);
      seen.push_back(done);
    };
    ProgressCounter c(fn, "work", total);
    std::vector<std::thread> threads;
    for (int k = 0; k < 4; ++k)
      threads.emplace_back([&, k] {
        for (long i = k; i < total; i += 4) c.step();
      });
    for (std::thread& t : threads) t.join();
    REQUIRE(!seen.empty());
    CHECK(*std::max_element(seen.begin(), seen.end()) == total);
    CHECK(seen.size() <= 101);
    if (total >= 100) CHECK(seen.size() >= 50);
  }
  // No function: nothing happens.
  const ProgressFn none;
  ProgressCounter quiet(none, "x", 10);
  for (int i = 0; i < 10; ++i) quiet.step();
}

TEST_CASE("The region map reports its patches to the last", "[kernel][progress]") {
  const Model teapot = read_model(REGIONMILL_SOURCE_DIR "/data/teapot.bpt");
  RegionMapOptions o;
  std::mutex m;
  long last = 0, total = 0;
  o.progress = [&](const char* phase, long done, long t) {
    CHECK(std::string(phase) == "region map");
    const std::lock_guard<std::mutex> lock(m);
    last = std::max(last, done);
    total = t;
  };
  compute_region_map(teapot, o);
  CHECK(total == 32);
  CHECK(last == 32);
}
