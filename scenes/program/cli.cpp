// What every subcommand shares.
#include <cstdlib>

#include "scenes/program/cli.hpp"

namespace graspsim::cli {

std::string data_dir() {
  // an empty value is not a folder: it means the one built in, as an unset one does
  if (const char* dir = std::getenv("GRASPSIM_DATA_DIR"); dir != nullptr && *dir != '\0') return dir;
  return GRASPSIM_DATA_DIR;
}

}  // namespace graspsim::cli
