// Files kept to a folder (see folder_paths.hpp).
#include "scenes/format/folder_paths.hpp"

#include <system_error>

namespace graspsim::scenes {
namespace {

namespace fs = std::filesystem;

// True if every component of `base` begins `p` (a prefix by path components, not characters:
// /data/mesh is not inside /data/me).
bool inside(const fs::path& p, const fs::path& base) {
  auto b = base.begin(), q = p.begin();
  for (; b != base.end(); ++b, ++q) {
    if (b->empty()) continue;  // the trailing "" of "/data/mesh/"
    if (q == p.end() || *q != *b) return false;
  }
  return true;
}

}  // namespace

FolderPath confine_to_folder(const fs::path& folder, std::string_view name, const FolderRule& rule) {
  FolderPath out;
  const std::string owner(rule.owner);
  const std::string allow = rule.allow_hint.empty() ? "" : " (or, for a scene you trust, give " + std::string(rule.allow_hint) + ")";
  const auto refuse = [&out](std::string why) {
    out.refusal = std::move(why);
    return out;
  };
  if (name.empty()) return refuse("is empty: name a file beside the " + owner);
  // a name cut at its NUL by the system would open another file than the one checked
  if (name.find('\0') != std::string_view::npos) return refuse("holds a NUL byte, which no file name can: remove it");
  const fs::path written{std::string(name)};
  if (written.is_absolute()) {
    if (!rule.allow_outside) return refuse("is an absolute path: name the file relative to the " + owner + "'s folder" + allow);
    out.path = written.lexically_normal();
  } else {
    if (folder.empty()) return refuse("names a file, and this " + owner + " has no folder to read files from");
    const fs::path relative = written.lexically_normal();
    if (!rule.allow_outside && !relative.empty() && *relative.begin() == "..") {
      return refuse("leaves the " + owner + "'s folder: files a " + owner + " names must be in its folder or below it" + allow);
    }
    out.path = (folder / relative).lexically_normal();
  }
  std::error_code ec;
  if (rule.allow_outside) {
    out.canonical = fs::weakly_canonical(out.path, ec);
    if (ec) out.canonical = out.path;  // opened as written; the open says what is wrong
    return out;
  }
  const fs::path base = fs::weakly_canonical(fs::absolute(folder), ec);
  if (ec) return refuse("cannot be resolved: the " + owner + "'s folder cannot be read (" + ec.message() + ")");
  // symlinks followed: a link inside the folder to a file or folder outside it is refused as well
  out.canonical = fs::weakly_canonical(base / written.lexically_normal(), ec).lexically_normal();
  if (ec) return refuse("cannot be resolved (" + ec.message() + ")");
  if (!inside(out.canonical, base)) {
    return refuse("leaves the " + owner + "'s folder (through a symbolic link): files a " + owner +
                  " names must be in its folder or below it" + allow);
  }
  return out;
}

}  // namespace graspsim::scenes
