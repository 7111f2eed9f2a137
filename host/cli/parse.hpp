// Parsing of the options the commands share: numbers, --dims and --bounds, one-line errors
// naming the option; and the escaping of strings in their --stats JSON.
#pragma once

#include <CLI/CLI.hpp>

#include <isohull/extractor.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace isohull::cli {

// A string for a JSON value between quotes: quotes and backslashes escaped, control
// characters dropped.
inline std::string json_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) >= 0x20) out += c;
    }
    return out;
}

// A JSON list of numbers.
inline std::string json_list(const std::vector<double>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) {
        if (i) s += ',';
        s += std::to_string(v[i]);
    }
    return s + "]";
}

// An MPI job's ranks' seconds a step (read, balance, extract, scan, then write or gather), as
// --stats prints them: {"read":[...],...}, a value a rank.
inline std::string rank_seconds_json(const std::vector<std::array<double, 5>>& ranks, bool gathered) {
    const char* names[5] = {"read", "balance", "extract", "scan", gathered ? "gather" : "write"};
    std::string json = "{";
    for (size_t k = 0; k < 5; ++k) {
        std::vector<double> column;
        for (const auto& rank : ranks) column.push_back(rank[k]);
        json += (k ? ",\"" : "\"") + std::string(names[k]) + "\":" + json_list(column);
    }
    return json + "}";
}

// For file options: an empty name is refused (it would write nothing, or a file named "").
inline const CLI::Validator& file_name_given() {
    static const CLI::Validator v([](std::string& name) { return name.empty() ? std::string("an empty file name") : std::string(); }, "FILE");
    return v;
}

// --backend NAME and --device D as the extractor's and slicer's options; a bad name is a
// one-line error naming the option.
inline ExtractorOptions backend_options(const std::string& backend, const std::string& device) {
    ExtractorOptions o{.vulkan = {.device = device}};
    try {
        o.backend = parse_backend(backend);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--") + e.what());
    }
    return o;
}

inline std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, sep);) out.push_back(item);
    return out;
}

inline double parse_number(const std::string& text, const std::string& what) {
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != text.size() || !std::isfinite(v)) throw std::invalid_argument(what + " '" + text + "' is not a number");
    return v;
}

// For count options: a whole number from lo to hi (at most 2^53), written as any number (1e3);
// the text is rewritten as the integer for CLI11 to store (so a transform, not a check).
inline CLI::Validator whole_number(uint64_t lo, uint64_t hi) {
    return CLI::Validator(
        [lo, hi](std::string& text) {
            const std::string range = "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
            double v = 0;
            try {
                v = parse_number(text, "");
            } catch (const std::invalid_argument&) {
                return "'" + text + "' is not " + range;
            }
            if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi)) return text + " is not " + range;
            text = std::to_string(static_cast<uint64_t>(v));
            return std::string();
        },
        "N");
}

// For seeds: digits only, any 64-bit value (a minus sign would wrap).
inline const CLI::Validator& unsigned_digits() {
    static const CLI::Validator v(
        [](std::string& text) {
            const bool digits = !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
            if (digits && (text.size() < 20 || text <= "18446744073709551615")) return std::string();
            return "'" + text + "' is not a whole number from 0 to 18446744073709551615";
        },
        "N");
    return v;
}

inline std::vector<int64_t> parse_dims(const std::string& text) {
    std::vector<int64_t> dims;
    for (const auto& item : split(text, ',')) {
        const double v = parse_number(item, "--dims value");
        if (v != std::floor(v) || v < 1 || v > 1e12) throw std::invalid_argument("--dims value '" + item + "' is not a positive integer");
        dims.push_back(static_cast<int64_t>(v));
    }
    if (dims.empty() || dims.size() > 6) throw std::invalid_argument("--dims needs 1 to 6 sizes");
    return dims;
}

// --bounds LO:HI,LO:HI,...; empty for none.
inline std::vector<std::pair<double, double>> parse_bounds(const std::string& text) {
    std::vector<std::pair<double, double>> bounds;
    if (!text.empty())
        for (const auto& range : split(text, ',')) {
            const auto parts = split(range, ':');
            if (parts.size() != 2) throw std::invalid_argument("--bounds range '" + range + "' is not LO:HI");
            bounds.emplace_back(parse_number(parts[0], "--bounds value"), parse_number(parts[1], "--bounds value"));
        }
    return bounds;
}

}  // namespace isohull::cli
