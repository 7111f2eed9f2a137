// Writing a file so that a failure never leaves a partial one: write to a temporary name in
// the same folder, then rename over the target. The temporary's name is short and fixed in
// length (".isohull-PID-N.tmp" beside the target), so any name the file system takes for the
// target works, and it is removed if the process is interrupted (RemovedOnSignal).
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

// A fresh temporary name beside path, as those above use: for a writer that makes the file
// itself (the ranks of an MPI job writing one file together) and renames it when it is whole.
std::string temporary_path(const std::string& path);

// A path removed (a file, or an empty folder) if the process is ended by SIGINT, SIGTERM or
// SIGHUP while this object lives: the signal's handler unlinks every such path, folders after
// files, then lets the signal end the process as it would have. Handlers are installed on first
// use, for the signals whose action is still the default: a host program's own (Python's
// SIGINT) are left alone, and then nothing is removed for that signal. At most 4096 paths of up
// to 1023 bytes are held at once; past that a path is not held (the object says so).
class RemovedOnSignal {
public:
    explicit RemovedOnSignal(const std::string& path, bool folder = false);
    ~RemovedOnSignal();
    RemovedOnSignal(const RemovedOnSignal&) = delete;
    RemovedOnSignal& operator=(const RemovedOnSignal&) = delete;
    bool held() const { return slot_ >= 0; }

private:
    int slot_ = -1;
};

}  // namespace isohull
