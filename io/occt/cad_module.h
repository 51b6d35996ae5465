#pragma once
// The interface between io/cad_reader.cpp (in regionmill_io) and the CAD module
// libregionmill_cad.so (io/occt/cad_reader_occt.cpp, which links OpenCASCADE): the
// module's one exported symbol, `regionmill_cad_module_api`, returns this table. Both
// sides are built from the same sources by the same compiler; the ABI number guards
// against a module left over from another version.
#include <string>

#include <regionmill/io/cad_reader.h>

namespace regionmill {

/// Bumped whenever CadModel (Model, ModelSurface, CadFace), CadReadOptions or this table
/// change.
constexpr int kCadModuleAbi = 5;

struct CadModuleApi {
  int abi;
  /// read_cad_model(), OCCT's side.
  CadModel (*read)(const std::string& path, CadFormat format, const CadReadOptions& options);
};

/// The module's implementation of read_cad_model().
CadModel occt_read_cad_model(const std::string& path, CadFormat format,
                             const CadReadOptions& options);

}  // namespace regionmill

extern "C" const regionmill::CadModuleApi* regionmill_cad_module_api();
