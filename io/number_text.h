#pragma once
// Strict, locale-independent conversion between numbers and text for the text
// formats (.bpt, CSV): a token is a number only if all of it is. Writing a number
// (format_double, append_double) is the kernel's, included here for io's callers.
#include <string>
#include <string_view>

#include <regionmill/kernel/number_text.h>

namespace regionmill {

/// Outcome of parsing one token as a number.
enum class NumberStatus {
  Ok,
  NotANumber,  ///< empty, junk, or junk after the digits
  NotFinite,   ///< "nan", "inf", or a magnitude outside the double range
};

struct ParsedDouble {
  NumberStatus status;
  double value;  ///< meaningful when status == Ok
};

struct ParsedInteger {
  NumberStatus status;  ///< NotFinite means: an integer too large for long long
  long long value;      ///< meaningful when status == Ok
};

/// Decimal floating-point number ("1", "-2.5", "+3e-2"); no surrounding blanks.
ParsedDouble parse_double(std::string_view token);
/// Decimal integer ("12", "-3", "+4"); no surrounding blanks, no fraction or exponent.
ParsedInteger parse_integer(std::string_view token);

/// `s` without leading and trailing spaces, tabs, carriage returns and newlines.
std::string_view trim(std::string_view s);

}  // namespace regionmill
