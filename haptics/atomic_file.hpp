#pragma once
// A file replaced at once (a JUnit report, a scene whose expect_hash is rewritten): a reader, a
// Ctrl-C or a full disk leaves the old file or the whole new one, never a part.
#include <string>
#include <string_view>

namespace graspsim::haptics {

/// Writes `bytes` to a new file beside `path` (every write, the fsync and the close checked),
/// then renames it over `path`. A symbolic link is followed: the file it names is replaced. An
/// existing file keeps its permissions; a new one gets 0666 less the umask. SIGINT, SIGTERM and
/// SIGHUP are held back on the calling thread from the temporary file's creation to the rename
/// (a program whose other threads block them stops after the rename, not between). Throws
/// std::runtime_error "<what> '<path>': <why>", the temporary file removed.
void replace_file_atomically(const std::string& path, std::string_view bytes, std::string_view what);

/// Shows, before the work whose result goes there, that `path` can be replaced so: it is not a
/// folder or a device, FIFO or socket, and a file can be created in its folder. Throws
/// std::runtime_error "<what> '<path>': <why>".
void check_can_replace(const std::string& path, std::string_view what);

}  // namespace graspsim::haptics
