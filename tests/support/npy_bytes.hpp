// The bytes of a version-1 .npy file, for the tests that write their own inputs: the header
// dictionary padded to 64 bytes as NumPy pads it, then the data as given.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace isohull::test {

// descr as NumPy spells it ('<f4', '>u2', ...); shape the tuple's inside ("3, 4, 5" or "6,").
inline std::string npy_bytes(const std::string& descr, const std::string& shape, bool fortran, const std::string& data) {
    std::string h = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': (" + shape + "), }";
    h.append((64 - (10 + h.size() + 1) % 64) % 64, ' ');
    h += '\n';
    const auto len = static_cast<uint16_t>(h.size());
    return std::string("\x93NUMPY\x01\x00", 8) + std::string(reinterpret_cast<const char*>(&len), 2) + h + data;
}

// The shape's inside for sizes in NumPy order, a trailing comma after each ("7, 8, 9, ").
template <class Int>
std::string npy_shape(const std::vector<Int>& sizes) {
    std::string s;
    for (Int n : sizes) s += std::to_string(n) + ", ";
    return s;
}

// float32 samples as bytes.
inline std::string float_bytes(const std::vector<float>& v) { return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float)); }

}  // namespace isohull::test
