// The .npy reader: any bytes as a .npy file. Every error must be a std::exception; a volume
// that is read must hold every sample its shape and strides name (C and Fortran order).
#include <exception>
#include <string_view>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace isohull;
    const std::string path = fuzz::scratch_file("f.npy", std::string_view(reinterpret_cast<const char*>(data), size));
    for (const bool map : {true, false}) {
        try {
            ReadOptions options;
            options.map = map;
            const Volume v = read_npy(path, options);
            fuzz::touch_samples(v);
        } catch (const std::exception&) {
        }
    }
    return 0;
}
