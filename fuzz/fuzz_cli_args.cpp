// libFuzzer target: the CLI option parser (apps/cli_args). The input is argv without
// the program name, arguments separated by NUL bytes. parse_args must return or throw
// UsageError; a --faces value then goes through parse_face_list and select_faces
// (against a face count taken from the first byte, so that selections stay small),
// which may only throw UsageError too.
//
// The command table is a copy of the shape of apps/commands.cpp's (common flags;
// commands with 0..1 positionals, flags and value options, shared and distinct names),
// not the table itself: that one drags in every command and so all of the libraries
// and OCCT, while the parser's behaviour depends only on the table's shape.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "apps/cli_args.h"
#include "fuzz_support.h"

namespace {

using regionmill::cli::CommandSpec;
using regionmill::cli::OptionSpec;

const std::vector<OptionSpec> kCommon = {
    {"--help", "", ""}, {"--version", "", ""}, {"--flip-normals", "", ""}, {"--quiet", "", ""}};
const OptionSpec kFaces{"--faces", "LIST", ""};
const std::vector<CommandSpec> kCommands = {
    {"info", {"SURFACE"}, {kFaces}, "", ""},
    {"classify",
     {"SURFACE"},
     {kFaces, {"--points", "CSV", ""}, {"--tolerance", "T", ""}, {"--out", "DIR", ""}},
     "",
     ""},
    {"mesh", {"SURFACE"}, {kFaces, {"--chordal", "T", ""}, {"--format", "F", ""}}, "", ""},
    {"mill",
     {"SURFACE"},
     {kFaces, {"--tool-radius", "R", ""}, {"--scallop", "H", ""}, {"--out", "DIR", ""}},
     "",
     ""},
    {"verify", {"SURFACE"}, {{"--toolpath", "FILE", ""}, {"--json", "", ""}}, "", ""},
    {"example", {"NAME"}, {}, "", ""},
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regionmill;
  using namespace regionmill::cli;
  const std::size_t face_count = size > 0 ? data[0] : 0;
  std::vector<std::string> args(1);
  for (std::size_t k = 0; k < size; ++k) {
    if (data[k] == 0)
      args.emplace_back();
    else
      args.back() += static_cast<char>(data[k]);
  }
  fuzz::expect_only<UsageError>([&] {
    const ParsedArgs a = parse_args(args, kCommands, kCommon);
    if (!a.has("--help") && !a.has("--version")) {
      if (a.command == nullptr) fuzz::finding("parse_args returned without a command");
      if (a.positionals.size() != a.command->positionals.size())
        fuzz::finding("parse_args returned a wrong positional count");
    }
    if (const std::string* faces = a.value("--faces")) {
      const std::string cmd = a.command ? a.command->name : "";
      const std::vector<FaceRange> r = parse_face_list(*faces, cmd);
      for (std::size_t i : select_faces(r, face_count, "fuzz.step", cmd))
        if (i >= face_count) fuzz::finding("select_faces returned a face that does not exist");
    }
  });
  // The argv adapter: argc/argv as main gets them, with null entries.
  std::vector<const char*> argv{"regionmill"};
  for (const std::string& s : args) argv.push_back(s.c_str());
  argv.push_back(nullptr);
  const std::vector<std::string> back = arguments(static_cast<int>(argv.size()), argv.data());
  if (back.size() != args.size()) fuzz::finding("arguments() lost or added an argument");
  return 0;
}
