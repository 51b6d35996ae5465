#pragma once
// OCCT itself as the oracle for the CAD reader's tests: reads a part with OCCT's
// own readers (independently of io/occt/cad_reader_occt.cpp) and lists its faces in
// TopExp_Explorer order, the order the reader promises.
#include <BRepBndLib.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <Bnd_Box.hxx>
#include <IGESControl_Reader.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace regionmill::test {

/// The OCCT sample parts (Debian package occt-misc).
inline std::string occt_data(const std::string& rel) {
  return std::string(REGIONMILL_OCCT_DATA) + "/" + rel;
}
/// The parts in ../shared/data, read in place.
inline std::string shared_data(const std::string& name) {
  return std::string(REGIONMILL_SHARED_DATA) + "/" + name;
}
inline bool have_shared_data() {
  return std::filesystem::is_directory(REGIONMILL_SHARED_DATA);
}

struct OcctPart {
  TopoDS_Shape shape;
  std::vector<TopoDS_Face> faces;  ///< TopExp_Explorer order
  double diagonal = 0.0;           ///< tight bounding box of the faces
};

/// Reads `path` with OCCT's default settings, as an OCCT user would.
inline OcctPart occt_read(const std::string& path) {
  // OCCT's IGES reader prints a count on stdout; the test output stays readable.
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  OcctPart part;
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".step" || ext == ".stp") {
    STEPControl_Reader r;
    if (r.ReadFile(path.c_str()) != IFSelect_RetDone)
      throw std::runtime_error("OCCT cannot read " + path);
    r.TransferRoots();
    part.shape = r.OneShape();
  } else if (ext == ".iges" || ext == ".igs") {
    IGESControl_Reader r;
    if (r.ReadFile(path.c_str()) != IFSelect_RetDone)
      throw std::runtime_error("OCCT cannot read " + path);
    r.TransferRoots();
    part.shape = r.OneShape();
  } else {
    BRep_Builder b;
    if (!BRepTools::Read(part.shape, path.c_str(), b))
      throw std::runtime_error("OCCT cannot read " + path);
  }
  for (TopExp_Explorer ex(part.shape, TopAbs_FACE); ex.More(); ex.Next())
    part.faces.push_back(TopoDS::Face(ex.Current()));
  Bnd_Box box;
  BRepBndLib::AddOptimal(part.shape, box, false, false);
  part.diagonal = std::sqrt(box.SquareExtent());
  return part;
}

}  // namespace regionmill::test
