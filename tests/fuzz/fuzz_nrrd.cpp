// The NRRD reader: header, attached and detached raw data, gzip. The input is the .nhdr/.nrrd
// file; after a line "@@DATA@@" the rest is written to d.raw beside it, the detached data file
// the corpus's headers name ("data file: d.raw"). Every error must be a std::exception; a
// volume that is read must hold every sample its shape and strides name.
#include <cstring>
#include <exception>
#include <string_view>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace isohull;
    std::string_view input(reinterpret_cast<const char*>(data), size);
    std::string_view header = input, detached;
    constexpr std::string_view kSplit = "\n@@DATA@@\n";
    if (const size_t at = input.find(kSplit); at != std::string_view::npos) {
        header = input.substr(0, at + 1);
        detached = input.substr(at + kSplit.size());
    }
    fuzz::scratch_file("d.raw", detached);
    const std::string path = fuzz::scratch_file("f.nrrd", header);
    for (const bool map : {true, false}) {
        try {
            ReadOptions options;
            options.map = map;
            const Volume v = read_nrrd(path, options);
            fuzz::touch_samples(v);
        } catch (const std::exception&) {
        }
    }
    return 0;
}
