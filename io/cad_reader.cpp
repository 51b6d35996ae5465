// The CAD reader's OCCT-free part: formats, parameter maps, and read_cad_model(), which
// loads the CAD module (libregionmill_cad.so, io/occt/) on first use. OpenCASCADE is
// linked into that module only, so a run that reads no CAD file never loads it.
#include <regionmill/io/cad_reader.h>

#include <dlfcn.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <regionmill/io/input_error.h>
#include <regionmill/io/text_file.h>
#include "occt/cad_module.h"

namespace regionmill {
namespace {

/// The module's table, loaded once; on failure, why (every candidate and its error).
struct Loaded {
  const CadModuleApi* api = nullptr;
  std::string error;
};

Loaded load_module() {
  // $REGIONMILL_CAD_MODULE alone when set; else the build tree's module, then the
  // installed one.
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("REGIONMILL_CAD_MODULE"); env && *env) {
    candidates.emplace_back(env);
  } else {
#ifdef REGIONMILL_CAD_MODULE_BUILD_PATH
    candidates.emplace_back(REGIONMILL_CAD_MODULE_BUILD_PATH);
#endif
#ifdef REGIONMILL_CAD_MODULE_INSTALL_PATH
    candidates.emplace_back(REGIONMILL_CAD_MODULE_INSTALL_PATH);
#endif
  }
  Loaded out;
  for (const std::string& path : candidates) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      out.error += (out.error.empty() ? "" : "; ") + path + ": no such file";
      continue;
    }
    // RTLD_NOW: a broken module fails here, not in the middle of a read.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* e = dlerror();
      out.error += (out.error.empty() ? "" : "; ") + path + ": " + (e ? e : "cannot load");
      continue;
    }
    using Entry = const CadModuleApi* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, "regionmill_cad_module_api"));
    const CadModuleApi* api = entry ? entry() : nullptr;
    if (!api || api->abi != kCadModuleAbi) {
      out.error += (out.error.empty() ? "" : "; ") + path + ": not a regionmill " +
                   "CAD module of this version";
      continue;  // never unloaded: a module's code may still be referenced
    }
    out.api = api;
    out.error.clear();
    return out;
  }
#ifdef REGIONMILL_WITHOUT_OCCT
  if (candidates.empty())
    out.error =
        "this regionmill was built without OpenCASCADE (REGIONMILL_WITH_OCCT=OFF); "
        "set REGIONMILL_CAD_MODULE to a libregionmill_cad.so built with it";
#else
  if (candidates.empty()) out.error = "no module path configured (set REGIONMILL_CAD_MODULE)";
#endif
  return out;
}

const CadModuleApi& cad_module(const std::string& path) {
  static std::once_flag once;
  static Loaded loaded;
  std::call_once(once, [] { loaded = load_module(); });
  if (!loaded.api)
    throw InputError(
        path, "",
        "cannot read CAD files: the CAD module (OpenCASCADE) is not available: " + loaded.error);
  return *loaded.api;
}

}  // namespace

std::optional<CadFormat> cad_format_for_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".step" || ext == ".stp") return CadFormat::Step;
  if (ext == ".iges" || ext == ".igs") return CadFormat::Iges;
  if (ext == ".brep") return CadFormat::Brep;
  return std::nullopt;
}

const char* to_string(CadFormat format) {
  switch (format) {
    case CadFormat::Step:
      return "STEP";
    case CadFormat::Iges:
      return "IGES";
    case CadFormat::Brep:
      return "BREP";
  }
  return "CAD";
}

CadModel read_cad_model(const std::string& path, CadFormat format, const CadReadOptions& options) {
  check_input_file(path);
  return cad_module(path).read(path, format, options);
}

Model read_cad(const std::string& path, CadFormat format) {
  return read_cad_model(path, format).model;
}

}  // namespace regionmill
