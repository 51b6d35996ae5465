#include <regionmill/io/input_error.h>

#include <utility>

namespace regionmill {

namespace {
std::string compose(const std::string& file, const std::string& place, const std::string& detail) {
  std::string s = file + ": ";
  if (!place.empty()) s += place + ": ";
  return s + detail;
}
}  // namespace

InputError::InputError(std::string file, std::string place, std::string detail)
    : Error(compose(file, place, detail)),
      file_(std::move(file)),
      place_(std::move(place)),
      detail_(std::move(detail)) {}

std::string line_place(long line) {
  return "line " + std::to_string(line);
}

std::string line_column_place(long line, long column) {
  return line_place(line) + ", column " + std::to_string(column);
}

}  // namespace regionmill
