// Flags read from the environment (ISOHULL_VULKAN_VALIDATION and the like), one rule for all.
#pragma once

#include <cstdlib>
#include <string>

namespace isohull {

// Set, not empty and not "0".
inline bool env_flag(const char* name) {
    const char* v = std::getenv(name);
    return v && *v && std::string(v) != "0";
}

}  // namespace isohull
