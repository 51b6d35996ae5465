#pragma once
// The project's surface file format: JSON with format
// "regionmill-surfaces", version 1, units, and the surfaces in file order.
#include <string>
#include <string_view>

#include <regionmill/kernel/model.h>

namespace regionmill {

/// The value of the "format" key.
inline constexpr const char* kSurfaceJsonFormat = "regionmill-surfaces";
/// The only "version" this reader understands and the one the writer emits.
inline constexpr int kSurfaceJsonVersion = 1;

/// Parses surface JSON text. Every value is checked before a kernel object is
/// built, so each problem is reported where it is in the file; unknown extra keys
/// are ignored (later versions and other tools may add their own).
/// @param file the name to put in error messages
/// @throws InputError with place
///   - "line L, column C" for JSON syntax errors (including NaN/Infinity literals),
///   - the JSON path ("surfaces[0].control_points[3][1]") for a missing key, a wrong
///     type, a non-finite number (1e999), a wrong count (the detail says expected
///     vs found), a degree outside 1..kMaxDegree, decreasing knots or a weight <= 0,
///   - "surfaces[i].knots_u" / "surfaces[i].knots_v" when the kernel rejects a knot
///     vector (clamping, multiplicity), with the kernel's message,
///   - `surfaces[i] ("name")` for any other NurbsError of the kernel constructors;
///   and for a wrong "format", an unsupported "version" or an empty "surfaces".
Model parse_surface_json(std::string_view text, const std::string& file);

/// Reads and parses the file at `path`.
/// @throws InputError as parse_surface_json, and with an empty place when the file
///         cannot be read.
Model read_surface_json(const std::string& path);

/// The model as surface JSON (version 1). Doubles are written in the shortest form
/// that reads back to the same value, so parse_surface_json(write_surface_json(m))
/// reproduces every knot, coordinate and weight bit for bit. Weights are written
/// only for rational surfaces (the others are all exactly 1). A model without
/// surfaces is written as such but does not read back (readers require one).
std::string write_surface_json(const Model& model);

}  // namespace regionmill
