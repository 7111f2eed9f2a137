// The climate files of tests/data/fetch.sh ($ISOHULL_DATA, else ~/.cache/isohull-data), for the
// tests that use real data and skip without it.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace isohull::test {

// The path of climate/NAME, or "" when it is not there.
inline std::string climate_file(const std::string& name) {
    namespace fs = std::filesystem;
    const char* env = std::getenv("ISOHULL_DATA");
    const char* home = std::getenv("HOME");
    const fs::path dir = env ? fs::path(env) : fs::path(home ? home : "") / ".cache" / "isohull-data";
    const fs::path p = dir / "climate" / name;
    return fs::exists(p) ? p.string() : "";
}

}  // namespace isohull::test
