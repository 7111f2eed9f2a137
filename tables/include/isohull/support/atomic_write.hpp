// Writing a file so that a failure never leaves a partial one: write to a temporary name in
// the same folder, then rename over the target.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace isohull {

// Calls write(stream) and renames the result to path. Throws std::runtime_error naming the
// file (one line) when it cannot be written; the temporary is removed then.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace isohull
