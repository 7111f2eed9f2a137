// The NetCDF front end on classic-format bytes (CDF-1, CDF-2 offsets, CDF-5): any input that
// starts with "CDF" is written to a .nc file and read through read_netcdf (io/netcdf.cpp,
// which checks the classic header with io/netcdf_classic.cpp before libnetcdf reads it),
// letting the reader pick the variable, and again for variable "temp" (the seeds' own). NetCDF-4 (HDF5) inputs are skipped: libhdf5 1.10 is
// known to crash on corrupt files (host/README.md, "Reading volumes"). Every error must be a
// std::exception; a volume must hold every sample its shape names, and its coordinates one
// value per vertex of their axis.
#include <cstdlib>
#include <exception>
#include <string_view>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace isohull;
    if (size < 4 || std::string_view(reinterpret_cast<const char*>(data), 3) != "CDF") return -1;  // not added to the corpus
    const std::string path = fuzz::scratch_file("f.nc", std::string_view(reinterpret_cast<const char*>(data), size));
    for (const char* variable : {"", "temp"}) {  // the one candidate; the seeds' variable of several
        try {
            const Volume v = read_netcdf(path, variable);
            fuzz::touch_samples(v);
            for (int a = 0; a < v.shape.dim; ++a)
                if (!v.coordinates[a].empty() && static_cast<int64_t>(v.coordinates[a].size()) != v.shape.size[a]) std::abort();
        } catch (const std::exception&) {
        }
    }
    return 0;
}
