#include "cli_args.h"

#include <algorithm>
#include <charconv>
#include <utility>

namespace regionmill::cli {

namespace {

/// At most this many bytes of a user's argument are echoed in a message.
std::string quote(std::string_view s) {
  constexpr std::size_t kMax = 60;
  return "'" + std::string(s.substr(0, kMax)) + (s.size() > kMax ? "...'" : "'");
}

const OptionSpec* find_option(std::string_view name, const CommandSpec* cmd,
                              const std::vector<OptionSpec>& common) {
  for (const OptionSpec& o : common)
    if (o.name == name) return &o;
  if (cmd)
    for (const OptionSpec& o : cmd->options)
      if (o.name == name) return &o;
  return nullptr;
}

bool is_option(std::string_view a) {
  return a.size() > 1 && a[0] == '-';
}

}  // namespace

const std::string* ParsedArgs::value(std::string_view option) const {
  const auto it = values.find(option);
  return it == values.end() ? nullptr : &it->second;
}

ParsedArgs parse_args(const std::vector<std::string>& args,
                      const std::vector<CommandSpec>& commands,
                      const std::vector<OptionSpec>& common) {
  ParsedArgs out;
  // The command decides which options exist, so find it first. Common options
  // take no value, hence the first non-option argument before any "--" is it.
  std::size_t command_at = args.size();
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--") break;
    if (!is_option(args[k])) {
      command_at = k;
      break;
    }
  }
  if (command_at < args.size()) {
    const std::string& name = args[command_at];
    const auto it = std::find_if(commands.begin(), commands.end(),
                                 [&](const CommandSpec& c) { return c.name == name; });
    if (it == commands.end()) throw UsageError("unknown command " + quote(name), "");
    out.command = &*it;
  }
  const std::string cmd_name = out.command ? out.command->name : "";

  bool options_ended = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (k == command_at) continue;
    const std::string& a = args[k];
    if (options_ended || !is_option(a)) {
      out.positionals.push_back(a);
      continue;
    }
    if (a == "--") {
      options_ended = true;
      continue;
    }
    std::string name = a == "-h" ? "--help" : a;
    std::string value;
    bool inline_value = false;
    if (name.rfind("--", 0) == 0) {
      const std::size_t eq = name.find('=');
      if (eq != std::string::npos) {
        value = name.substr(eq + 1);
        name.resize(eq);
        inline_value = true;
      }
    }
    const OptionSpec* spec = find_option(name, out.command, common);
    if (!spec) throw UsageError("unknown option " + quote(name), cmd_name);
    if (spec->value_name.empty()) {
      if (inline_value) throw UsageError("option " + name + " takes no value", cmd_name);
      out.flags.insert(name);
      continue;
    }
    if (!inline_value) {
      if (k + 1 >= args.size() || k + 1 == command_at)
        throw UsageError("option " + name + " needs a value (" + spec->value_name + ")", cmd_name);
      value = args[++k];
    }
    if (!out.values.emplace(name, std::move(value)).second)
      throw UsageError("option " + name + " given more than once", cmd_name);
  }

  if (out.has("--help") || out.has("--version")) return out;
  if (!out.command) throw UsageError("no command given", "");
  const std::vector<std::string>& want = out.command->positionals;
  if (out.positionals.size() < want.size())
    throw UsageError("missing argument " + want[out.positionals.size()], cmd_name);
  if (out.positionals.size() > want.size())
    throw UsageError("unexpected argument " + quote(out.positionals[want.size()]), cmd_name);
  return out;
}

std::vector<std::string> arguments(int argc, const char* const* argv) {
  std::vector<std::string> a;
  if (argv == nullptr) return a;
  for (int k = 1; k < argc; ++k)
    if (argv[k] != nullptr) a.emplace_back(argv[k]);
  return a;
}

namespace {

/// A face index: decimal digits only, at most 9 of them (no file has a billion faces,
/// and the bound keeps every index and count exact).
bool face_index(std::string_view text, std::size_t& out) {
  if (text.empty() || text.size() > 9) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  const std::from_chars_result r = std::from_chars(text.data(), text.data() + text.size(), out);
  return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

}  // namespace

std::vector<FaceRange> parse_face_list(std::string_view text, const std::string& command) {
  std::vector<FaceRange> ranges;
  if (text.empty()) throw UsageError("--faces needs a list of face indices, e.g. 0,3,5-9", command);
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    const std::size_t dash = item.find('-');
    FaceRange r;
    const bool ok = dash == std::string_view::npos
                        ? face_index(item, r.first) && face_index(item, r.last)
                        : face_index(item.substr(0, dash), r.first) &&
                              face_index(item.substr(dash + 1), r.last);
    if (!ok)
      throw UsageError("--faces: " + (item.empty() ? std::string("empty item") : quote(item)) +
                           " is not a face index or range (a list looks like 0,3,5-9)",
                       command);
    if (r.last < r.first)
      throw UsageError("--faces: range " + quote(item) + " runs backwards", command);
    ranges.push_back(r);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return ranges;
}

std::vector<std::size_t> select_faces(const std::vector<FaceRange>& ranges, std::size_t count,
                                      const std::string& file, const std::string& command) {
  std::vector<std::size_t> out;
  for (const FaceRange& r : ranges) {
    if (r.last >= count)
      throw UsageError("--faces: face " + std::to_string(r.last) + " does not exist (" + file +
                           " has " + std::to_string(count) +
                           (count == 1 ? " face, index 0)"
                                       : " faces, indices 0.." + std::to_string(count - 1) + ")"),
                       command);
    for (std::size_t k = r.first; k <= r.last; ++k) out.push_back(k);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace regionmill::cli
