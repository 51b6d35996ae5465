#pragma once
// CSV files of parameter points (the input of `classify --points`) and of
// classified points (its output).
#include <string>
#include <string_view>
#include <vector>

#include <regionmill/kernel/vec.h>

namespace regionmill {

/// One input row: which surface, where in its parameter domain, and the file line
/// it came from (so later checks against the model can name the line).
struct ParamPoint {
  int surface;
  double u, v;
  int line;
};

/// Parses CSV text with a header row. The columns `surface`, `u` and `v` are found
/// by header name (case-insensitive, blanks trimmed, in any order); other columns
/// are ignored. Blank lines and lines whose first non-blank character is '#' are
/// skipped anywhere, before the header too. Fields are plain (no quoting).
/// A header without data rows gives an empty vector.
/// @param file the name to put in error messages
/// @throws InputError with place "line N" for: no header, a header missing one of
///         the three columns or naming one twice, a row whose field count differs
///         from the header's, a surface index that is not an integer in 0..INT_MAX,
///         and a u or v that is not a finite number.
std::vector<ParamPoint> parse_points_csv(std::string_view text, const std::string& file);

/// Reads and parses the file at `path`.
/// @throws InputError as parse_points_csv, and with an empty place when the file
///         cannot be read.
std::vector<ParamPoint> read_points_csv(const std::string& path);

/// One output row. `label` and `certificate` are the contract words ("convex", ...,
/// "interval" / "exact"); io does not depend on the algorithms that produce them.
struct ClassifiedPoint {
  int surface;
  double u, v;
  Vec3 xyz;
  double K;  ///< may be NaN (undefined curvature), written as "nan"
  std::string label;
  std::string certificate;
};

/// The header line of the output CSV, without the newline.
inline constexpr const char* kClassifiedCsvHeader = "surface,u,v,x,y,z,K,label,certificate";

/// The output CSV: the header, then one line per row; doubles in the shortest form
/// that reads back exactly, non-finite values as nan / inf / -inf.
std::string write_classified_csv(const std::vector<ClassifiedPoint>& rows);

}  // namespace regionmill
