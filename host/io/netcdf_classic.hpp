// The one fact about classic-format NetCDF files (CDF-1, CDF-2, CDF-5) that libnetcdf does not
// tell: where a variable's data starts. Internal to isohull::io.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace isohull::io_detail {

// The file offset of each variable's data (of its first record, for a record variable), in
// variable id order, read from the header of the classic-format file `path` of `file_size`
// bytes. Fails with one line naming the file when the header is not one or is cut short.
std::vector<uint64_t> classic_data_offsets(const std::string& path, uint64_t file_size);

}  // namespace isohull::io_detail
