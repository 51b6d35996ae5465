#include <regionmill/io/surface_reader.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <regionmill/io/bpt_reader.h>
#include <regionmill/io/cad_reader.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/surface_json.h>

namespace regionmill {

const char* supported_surface_extensions() {
  return ".json, .bpt, .step, .stp, .iges, .igs, .brep";
}

Model read_model(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".json") return read_surface_json(path);
  if (ext == ".bpt") return read_bpt(path);
  if (const std::optional<CadFormat> cad = cad_format_for_path(path)) return read_cad(path, *cad);
  throw InputError(path, "",
                   (ext.empty() ? std::string("file name has no extension")
                                : "unsupported file type '" + ext + "'") +
                       "; supported extensions: " + supported_surface_extensions());
}

CadModel read_surface_file(const std::string& path) {
  if (const std::optional<CadFormat> format = cad_format_for_path(path)) {
    CadModel m = read_cad_model(path, *format);
    // STEP and BREP describe solids by their oriented faces; IGES files mostly hold
    // surfaces without a side.
    m.model.oriented = *format == CadFormat::Step || *format == CadFormat::Brep;
    return m;
  }
  CadModel out;
  out.model = read_model(path);
  return out;
}

}  // namespace regionmill
