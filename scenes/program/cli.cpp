// What every subcommand shares.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include <CLI/CLI.hpp>

#include "scenes/program/cli.hpp"

namespace graspsim::cli {

std::string data_dir() {
  // an empty value is not a folder: it means the one built in, as an unset one does
  if (const char* dir = std::getenv("GRASPSIM_DATA_DIR"); dir != nullptr && *dir != '\0') return dir;
  return GRASPSIM_DATA_DIR;
}

CLI::Validator non_empty() {
  const auto check = [](std::string& value) {
    return value.empty() ? std::string("an empty value: give one, or leave the option out") : std::string();
  };
  return CLI::Validator(check, "", "NONEMPTY");
}

void add_allow_outside_paths(CLI::App& command, bool& allow) {
  command.add_flag("--allow-outside-paths", allow,
                   "let the scene name files by absolute paths or outside its folder (default: refused, as a "
                   "downloaded scene must not read other files; a NUL byte in a name is always refused)");
}

void refuse_outputs_onto_inputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  for (const NamedPath& out : outputs) {
    for (const NamedPath& in : inputs) {
      std::error_code ec;  // an output that does not exist yet cannot be an input that was read
      if (out.path.empty() || in.path.empty() || !std::filesystem::equivalent(out.path, in.path, ec)) continue;
      throw CliError(out.option + " " + printable(out.path) + " is " + in.option + " (" + printable(in.path) +
                     "): writing it would destroy it; write the output elsewhere");
    }
  }
}

std::string printable(std::string_view text, std::size_t max_bytes) {
  std::string out;
  const std::size_t kept = std::min(text.size(), max_bytes);
  for (std::size_t i = 0; i < kept; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (kept < text.size()) out += "... (" + std::to_string(text.size() - kept) + " more bytes not shown)";
  return out;
}

}  // namespace graspsim::cli
