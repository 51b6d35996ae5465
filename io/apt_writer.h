#pragma once
// toolpath.apt: the linked moves as ISO 4343 CLDATA in APT source form,
// for any post-processor: PARTNO, UNITS, MULTAX/ON, per tool group CUTTER/ and
// LOADTL/, GOTO/x,y,z,i,j,k (tool tip and unit tool axis, part coordinates) per
// move, RAPID before every rapid or retract, FEDRAT/ when the feed changes, END, FINI.
#include <string>
#include <vector>

#include <regionmill/kernel/error.h>
#include <regionmill/toolpath/toolpath.h>
#include <regionmill/toolpath/toolpath_linking.h>

namespace regionmill {

struct AptOptions {
  std::string partno = "REGIONMILL";  ///< PARTNO text (printable ASCII, no newlines)
  bool comments = true;               ///< PPRINT/ a line before every pass (surface, tool, reason)
};

/// One GOTO per move that is not a tool change, in order; numbers are written with
/// round-trip precision (so lines may be longer than the 72 columns of card images:
/// no `$` continuation is used). CUTTER/d,r: diameter and corner radius (0 for the flat
/// end, the radius for the ball end). Units: "mm" -> UNITS/MM, "inch" or "in" -> UNITS/INCHES.
/// `moves` as link_toolpath(toolpath, ...) makes them; other moves are written as they
/// are, once they pass these checks.
/// @throws ArgumentError for other units, a move whose pass index is out of
///         range, a partno with non-printable characters, a move before the first
///         tool change, or a move with a non-finite number.
std::string write_apt(const Toolpath& toolpath, const std::vector<Move>& moves,
                      const AptOptions& options = {});

}  // namespace regionmill
