#include "apps/cli_args.h"

#include <algorithm>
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

}  // namespace regionmill::cli
