#pragma once
// The one error type for bad input files: it says which file, where in it, and
// what is wrong, so a user can fix the file without reading code.
#include <stdexcept>
#include <string>

#include <regionmill/kernel/error.h>

namespace regionmill {

/// Thrown by every reader for every bad-input condition (syntax, types, counts,
/// values, unreadable files).
///
/// `what()` is "FILE: PLACE: DETAIL", or "FILE: DETAIL" when the problem concerns
/// the whole file (not found, unsupported extension) and PLACE is empty.
class InputError : public Error {
 public:
  /// @param file  the file name as the user gave it
  /// @param place where in the file: "line 12", "line 3, column 7",
  ///              "surfaces[2].knots_u[5]", or empty for the whole file
  /// @param detail what is wrong, in words
  InputError(std::string file, std::string place, std::string detail);

  const std::string& file() const noexcept { return file_; }
  const std::string& place() const noexcept { return place_; }
  const std::string& detail() const noexcept { return detail_; }

 private:
  std::string file_, place_, detail_;
};

/// "line N".
std::string line_place(long line);
/// "line N, column C".
std::string line_column_place(long line, long column);

}  // namespace regionmill
