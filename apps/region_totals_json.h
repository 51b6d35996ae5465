#pragma once
// Region areas (model units squared) by label, as mesh.json and the report's JSON give
// them: "convex", "concave", "saddle", "developable", "flat", "undecided", "total".
#include <nlohmann/json.hpp>

#include <regionmill/classification/region_map.h>

namespace regionmill::cli {

inline nlohmann::ordered_json region_totals_json(const RegionTotals& t) {
  return {{"convex", t.convex}, {"concave", t.concave},
          {"saddle", t.saddle}, {"developable", t.developable},
          {"flat", t.flat},     {"undecided", t.undecided},
          {"total", t.total()}};
}

}  // namespace regionmill::cli
