#include <isohull/io/volume.hpp>

#include <map>
#include <stdexcept>

#include "io_support.hpp"

namespace isohull {

using namespace io_detail;

ScalarType parse_scalar_type(const std::string& name) {
    static const std::map<std::string, ScalarType> names = {
        {"u8", ScalarType::u8},         {"uint8", ScalarType::u8},       {"uchar", ScalarType::u8},
        {"unsigned char", ScalarType::u8}, {"uint8_t", ScalarType::u8},  {"i8", ScalarType::i8},
        {"int8", ScalarType::i8},       {"signed char", ScalarType::i8}, {"int8_t", ScalarType::i8},
        {"u16", ScalarType::u16},       {"uint16", ScalarType::u16},     {"ushort", ScalarType::u16},
        {"unsigned short", ScalarType::u16}, {"unsigned short int", ScalarType::u16}, {"uint16_t", ScalarType::u16},
        {"i16", ScalarType::i16},       {"int16", ScalarType::i16},      {"short", ScalarType::i16},
        {"short int", ScalarType::i16}, {"signed short", ScalarType::i16}, {"signed short int", ScalarType::i16},
        {"int16_t", ScalarType::i16},   {"u32", ScalarType::u32},        {"uint32", ScalarType::u32},
        {"uint", ScalarType::u32},      {"unsigned int", ScalarType::u32}, {"uint32_t", ScalarType::u32},
        {"i32", ScalarType::i32},       {"int32", ScalarType::i32},      {"int", ScalarType::i32},
        {"signed int", ScalarType::i32}, {"int32_t", ScalarType::i32},   {"f32", ScalarType::f32},
        {"float", ScalarType::f32},     {"float32", ScalarType::f32},    {"f64", ScalarType::f64},
        {"double", ScalarType::f64},    {"float64", ScalarType::f64}};
    const auto it = names.find(lower(trim(name)));
    if (it == names.end()) throw std::invalid_argument("unknown scalar type '" + name + "' (u8, i8, u16, i16, u32, i32, f32, f64)");
    return it->second;
}

Volume read_volume(const std::string& path, const std::vector<int64_t>& raw_dims, const std::string& raw_type, const ReadOptions& options) {
    const std::string ext = lower_extension(path);
    if (ext == ".nc" || ext == ".nc4" || ext == ".cdf" || ext == ".netcdf") {
        Volume v = read_netcdf(path, options.variable, options);
        hold_layers(path, v, options);  // read whole
        return v;
    }
    if (!options.variable.empty()) fail(path, "a variable to read is for NetCDF files only (.nc, .nc4, .cdf, .netcdf)");
    if (ext == ".nrrd" || ext == ".nhdr") return read_nrrd(path, options);
    if (ext == ".npy") return read_npy(path, options);
    if (raw_dims.empty() || raw_type.empty())
        fail(path, "unknown format '" + ext + "': give --dims and --type for raw data, or use .nrrd, .nhdr, .npy, .nc");
    return read_raw(path, raw_dims, scalar_type_in(path, raw_type), options);
}

}  // namespace isohull
