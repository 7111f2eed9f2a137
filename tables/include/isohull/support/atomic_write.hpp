// Writing a file so that a failure never leaves a partial one: write to a temporary name in
// the same folder, then rename over the target.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace isohull {

// Calls write(stream) and renames the result to path. Throws std::runtime_error naming the
// file (one line) when it cannot be written; the temporary is removed then.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// The same for files that belong together (a mesh as .npy arrays): every one is written to its
// temporary name before any is renamed, and a rename that fails removes those renamed before
// it: a failure leaves none of them.
void write_files_atomically(const std::vector<std::pair<std::string, std::function<void(std::ostream&)>>>& files);

}  // namespace isohull
