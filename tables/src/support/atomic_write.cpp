#include <isohull/support/atomic_write.hpp>

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace isohull {

namespace {

std::string temporary_name(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

// Writes one temporary file; throws naming the target.
void write_temporary(const std::string& path, const std::function<void(std::ostream&)>& write) {
    std::ofstream out(temporary_name(path), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot create file: " + std::strerror(errno));
    write(out);
    out.flush();
    if (!out) throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
}

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) { write_files_atomically({{path, write}}); }

void write_files_atomically(const std::vector<std::pair<std::string, std::function<void(std::ostream&)>>>& files) {
    size_t written = 0, renamed = 0;
    try {
        for (; written < files.size(); ++written) write_temporary(files[written].first, files[written].second);
        for (; renamed < files.size(); ++renamed) {
            const std::string& path = files[renamed].first;
            if (std::rename(temporary_name(path).c_str(), path.c_str()) != 0)
                throw std::runtime_error(path + ": cannot rename temporary file: " + std::strerror(errno));
        }
    } catch (...) {
        // The files renamed already go too (an older file they replaced is lost with them).
        for (size_t k = 0; k < renamed; ++k) std::remove(files[k].first.c_str());
        for (size_t k = renamed; k <= written && k < files.size(); ++k) std::remove(temporary_name(files[k].first).c_str());
        throw;
    }
}

}  // namespace isohull
