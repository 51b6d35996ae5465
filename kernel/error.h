#pragma once
// The one family of exceptions regionmill throws for conditions a caller can act on.
// `catch (const regionmill::Error&)` takes them all; the kinds below say whose fault it is,
// so a program (the CLI among them) can tell bad input from a bug without parsing messages:
//   ArgumentError  a call's documented precondition does not hold (NurbsError: invalid
//                  NURBS data) — bad input when the values came from the user;
//   InputError     a file is malformed or unreadable (io/input_error.h: file, place, detail);
//   LimitError     a bound on work or size would be exceeded; an option raises it;
//   EnvironmentError  the machine failed the call: a file cannot be written, no space.
// Anything else that escapes (std::logic_error, std::bad_alloc) is a fault of the program
// or of the machine's memory, not of the input.
#include <stdexcept>
#include <string>

namespace regionmill {

/// Base of every exception regionmill throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A documented precondition of a call does not hold: a value out of its documented
/// range, sizes that do not match, a non-finite number.
class ArgumentError : public Error {
 public:
  using Error::Error;
};

/// A bound on the work, memory or output of a call would be exceeded; the message names
/// the estimate, the bound and what raises it.
class LimitError : public Error {
 public:
  using Error::Error;
};

/// The environment failed the call: a file could not be written (no space, no
/// permission) or read.
class EnvironmentError : public Error {
 public:
  using Error::Error;
};

}  // namespace regionmill
