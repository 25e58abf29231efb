// The readers' shared steps (mesh_readers.h).
#include "skinning/mesh_readers.h"

namespace autorig::mesh_readers {

bool read_xyz(std::string_view& rest, Vec3f& xyz, const std::string& path, std::string_view line,
              int line_number) {
  for (int c = 0; c < 3; ++c) {
    std::string_view token;
    if (!next_token(rest, token)) return false;
    if (!parse_number(token, xyz[c]))
      throw Error(path, "", "expected a number, found '" + std::string(token) + "'", line_number,
                  column_of(line, token));
  }
  return true;
}

}  // namespace autorig::mesh_readers
