// Writes the NetCDF file the command-line tests read: two variables a and b on (z, y, x) =
// (8, 9, 10), with a coordinate variable for each axis, so that `extract` needs --var.
//
//   isohull-test-make-netcdf PATH
#include <netcdf.h>

#include <cstdio>
#include <vector>

namespace {

int fail(int status) {
    std::fprintf(stderr, "isohull-test-make-netcdf: %s\n", nc_strerror(status));
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: isohull-test-make-netcdf PATH\n");
        return 2;
    }
    const size_t n[3] = {8, 9, 10};
    const char* names[3] = {"z", "y", "x"};
    int file = -1, dims[3], coords[3], a = -1, b = -1, s = NC_NOERR;
    if ((s = nc_create(argv[1], NC_CLOBBER | NC_NETCDF4, &file))) return fail(s);
    for (int k = 0; k < 3; ++k) {
        if ((s = nc_def_dim(file, names[k], n[k], &dims[k])) || (s = nc_def_var(file, names[k], NC_DOUBLE, 1, &dims[k], &coords[k])))
            return fail(s);
    }
    if ((s = nc_def_var(file, "a", NC_FLOAT, 3, dims, &a)) || (s = nc_def_var(file, "b", NC_FLOAT, 3, dims, &b))) return fail(s);
    // Coordinates from -1 to 1; a is a sphere, b an ellipsoid.
    std::vector<float> va, vb;
    for (size_t z = 0; z < n[0]; ++z)
        for (size_t y = 0; y < n[1]; ++y)
            for (size_t x = 0; x < n[2]; ++x) {
                const double p[3] = {2.0 * z / (n[0] - 1) - 1, 2.0 * y / (n[1] - 1) - 1, 2.0 * x / (n[2] - 1) - 1};
                va.push_back(static_cast<float>(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]));
                vb.push_back(static_cast<float>(2 * p[0] * p[0] + p[1] * p[1] + 0.5 * p[2] * p[2]));
            }
    for (int k = 0; k < 3; ++k) {
        std::vector<double> c;
        for (size_t i = 0; i < n[k]; ++i) c.push_back(2.0 * i / (n[k] - 1) - 1);
        if ((s = nc_put_var_double(file, coords[k], c.data()))) return fail(s);
    }
    if ((s = nc_put_var_float(file, a, va.data())) || (s = nc_put_var_float(file, b, vb.data())) || (s = nc_close(file))) return fail(s);
    return 0;
}
