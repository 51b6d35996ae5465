#pragma once
// Numbers as text: the shortest decimal that reads back to the same double, independent
// of the locale. In the kernel so that every stage (messages naming a value) and io (the
// text formats) write numbers alike.
#include <string>

namespace regionmill {

/// The shortest decimal text that reads back to exactly `x` (std::to_chars),
/// independent of the locale. "nan", "inf", "-inf" for the non-finite values.
std::string format_double(double x);
/// Appends format_double(x) to `out` (no temporary string: for writers of large files).
void append_double(std::string& out, double x);

}  // namespace regionmill
