// How samples reach memory: mapped when they can be used in place, copied (and swapped on
// several threads) when not, inflated by libdeflate or zlib; and what a mapped file that
// shrinks during a run does (SIGBUS caught, zeros, intact() false) while other SIGBUS still
// end the process.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>

#include <isohull/io/volume.hpp>

#include "support/npy_bytes.hpp"
#include "support/temp_files.hpp"

namespace isohull {
namespace {

class MappedInput : public test::TempFiles {};

std::string npy_file(const std::string& descr, size_t n, const std::string& data) { return test::npy_bytes(descr, std::to_string(n) + ",", false, data); }

// n distinct 16-bit words, and the same words with their bytes swapped.
std::vector<uint16_t> words(size_t n) {
    std::vector<uint16_t> w(n);
    std::mt19937 rng(7);
    for (auto& x : w) x = static_cast<uint16_t>(rng());
    return w;
}

std::string bytes_of(const std::vector<uint16_t>& w) { return std::string(reinterpret_cast<const char*>(w.data()), w.size() * 2); }

std::string swapped(std::string s) {
    for (size_t i = 0; i + 1 < s.size(); i += 2) std::swap(s[i], s[i + 1]);
    return s;
}

std::string gzip(const std::string& raw) {
    std::string out(compressBound(static_cast<uLong>(raw.size())) + 64, '\0');
    z_stream z{};
    deflateInit2(&z, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
    z.avail_in = static_cast<uInt>(raw.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    deflate(&z, Z_FINISH);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

bool same_bytes(const Volume& v, const std::string& expect) {
    return v.data.size() == expect.size() && std::memcmp(v.data.data(), expect.data(), expect.size()) == 0;
}

TEST_F(MappedInput, NativeSamplesAreMappedAndTheRestCopied) {
    const auto w = words(1000);
    const std::string raw = bytes_of(w);
    std::pair<int64_t, int64_t> last{};
    const Volume mapped = read_npy(write("le.npy", npy_file("<u2", w.size(), raw)), {.progress = [&](int64_t d, int64_t t) { last = {d, t}; }});
    EXPECT_EQ(last, (std::pair<int64_t, int64_t>(2000, 2000)));  // the samples' bytes, not the header's
    EXPECT_TRUE(mapped.data.mapped());
    EXPECT_TRUE(mapped.data.intact());
    EXPECT_TRUE(same_bytes(mapped, raw));

    const Volume big = read_npy(write("be.npy", npy_file(">u2", w.size(), swapped(raw))));
    EXPECT_FALSE(big.data.mapped());
    EXPECT_TRUE(same_bytes(big, raw));

    const Volume copied = read_npy(write("le2.npy", npy_file("<u2", w.size(), raw)), {.map = false});
    EXPECT_FALSE(copied.data.mapped());
    EXPECT_TRUE(same_bytes(copied, raw));

    // Attached NRRD data after a header of odd length starts at an odd offset: 16-bit samples
    // there are copied, since the extractors read whole aligned words.
    const std::string header = "NRRD0004\n#a\ntype: ushort\ndimension: 1\nsizes: 1000\nencoding: raw\n\n";
    ASSERT_EQ(header.size() % 2, 1u);
    const Volume odd = read_nrrd(write("odd.nrrd", header + raw));
    EXPECT_FALSE(odd.data.mapped());
    EXPECT_TRUE(same_bytes(odd, raw));
    const std::string even_header = "NRRD0004\ntype: ushort\ndimension: 1\nsizes: 1000\nencoding: raw\n\n";
    ASSERT_EQ(even_header.size() % 2, 0u);
    const Volume even = read_nrrd(write("even.nrrd", even_header + raw));
    EXPECT_TRUE(even.data.mapped());
    EXPECT_TRUE(same_bytes(even, raw));

    // A copy of a volume shares its bytes; the mapping lives as long as one of them.
    Volume kept;
    {
        const Volume v = read_raw(write("r.raw", raw), {1000}, ScalarType::u16);
        kept = v;
    }
    EXPECT_TRUE(kept.data.mapped());
    EXPECT_TRUE(same_bytes(kept, raw));
}

TEST_F(MappedInput, SwappedCopiesDoNotDependOnTheThreadCount) {
    // Several of the reader's 4 MiB pieces, and a last one that is not whole.
    const auto w = words((size_t(9) << 20) / 2 + 3);
    const std::string raw = bytes_of(w);
    const std::string path = write("big.npy", npy_file(">u2", w.size(), swapped(raw)));
    for (int threads : {1, 2, 3}) {
        std::vector<int64_t> reports;
        const Volume v = read_npy(path, {.threads = threads, .progress = [&](int64_t done, int64_t) { reports.push_back(done); }});
        EXPECT_TRUE(same_bytes(v, raw)) << threads << " threads";
        ASSERT_FALSE(reports.empty());
        EXPECT_TRUE(std::is_sorted(reports.begin(), reports.end()));
    }
    const std::string gz_header = "NRRD0004\ntype: ushort\ndimension: 1\nsizes: " + std::to_string(w.size()) + "\nendian: big\nencoding: gzip\n\n";
    const Volume g = read_nrrd(write("big.nrrd", gz_header + gzip(swapped(raw))), {.threads = 2});
    EXPECT_TRUE(same_bytes(g, raw));
}

TEST_F(MappedInput, GzipMembersZlibStreamsAndBadStreams) {
    const auto w = words(5000);
    const std::string raw = bytes_of(w);
    const std::string header = "NRRD0004\ntype: ushort\ndimension: 1\nsizes: 5000\nencoding: gzip\n\n";
    EXPECT_TRUE(same_bytes(read_nrrd(write("one.nrrd", header + gzip(raw))), raw));
    // Concatenated members (what `cat a.gz b.gz` gives) and bytes after the last member.
    const std::string two = gzip(raw.substr(0, 3001)) + gzip(raw.substr(3001));
    EXPECT_TRUE(same_bytes(read_nrrd(write("two.nrrd", header + two)), raw));
    EXPECT_TRUE(same_bytes(read_nrrd(write("tail.nrrd", header + gzip(raw) + "\n\n")), raw));
    // A zlib-wrapped stream: libdeflate's gzip decoder refuses it, zlib takes it.
    uLongf n = compressBound(static_cast<uLong>(raw.size()));
    std::string z(n, '\0');
    ASSERT_EQ(compress2(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 6), Z_OK);
    z.resize(n);
    EXPECT_TRUE(same_bytes(read_nrrd(write("zlib.nrrd", header + z)), raw));

    auto error_of = [&](const std::string& name, const std::string& bytes) {
        try {
            read_nrrd(write(name, bytes));
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string gz = gzip(raw);
    EXPECT_NE(error_of("short.nrrd", header + gz.substr(0, gz.size() / 2)).find("truncated gzip data"), std::string::npos);
    EXPECT_NE(error_of("long.nrrd", header + gzip(raw + "xx")).find("more than the 10000 bytes"), std::string::npos);
    EXPECT_NE(error_of("less.nrrd", header + gzip(raw.substr(2))).find("holds 9998 bytes, expected 10000"), std::string::npos);
    std::string flipped = gz;
    flipped[flipped.size() / 2] ^= 0x55;
    EXPECT_NE(error_of("flip.nrrd", header + flipped).find("flip.nrrd: "), std::string::npos);
}

// Shrinks the file under a live mapping, then reads every sample: the pages past the new end
// read as zeros, nothing is killed, and the volume says it is damaged.
TEST_F(MappedInput, AFileThatShrinksUnderItsMappingReadsAsZerosAndIsReported) {
    const size_t page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
    std::vector<uint16_t> w(page * 4, 0x1234);
    const std::string path = write("shrink.raw", bytes_of(w));
    const Volume v = read_raw(path, {static_cast<int64_t>(w.size())}, ScalarType::u16);
    ASSERT_TRUE(v.data.mapped());
    const uint64_t faults_before = mapped_input_faults();
    std::filesystem::resize_file(path, page);  // keeps the first page: its page / 2 words
    const auto* p = reinterpret_cast<const uint16_t*>(v.data.data());
    uint64_t sum = 0, zeros = 0;
    for (size_t i = 0; i < w.size(); ++i) {
        sum += p[i];
        zeros += p[i] == 0;
    }
    EXPECT_FALSE(v.data.intact());
    EXPECT_GT(mapped_input_faults(), faults_before);
    EXPECT_EQ(zeros, w.size() - page / 2);
    EXPECT_EQ(sum, uint64_t(0x1234) * (page / 2));
}

// The handler is only for isohull's mappings: a shrunk file that someone else mapped still
// ends the process with SIGBUS, and so does a SIGBUS sent by kill.
TEST_F(MappedInput, OtherBusErrorsStillEndTheProcess) {
    const std::string path = write("other.raw", std::string(size_t(1) << 16, 'x'));
    const Volume v = read_raw(path, {1 << 16}, ScalarType::u8);  // installs the handler
    ASSERT_TRUE(v.data.mapped());
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_EXIT(
        {
            const int fd = ::open(path.c_str(), O_RDONLY);
            auto* q = static_cast<volatile const char*>(::mmap(nullptr, size_t(1) << 16, PROT_READ, MAP_PRIVATE, fd, 0));
            if (::ftruncate(::open(path.c_str(), O_RDWR), 0) != 0) std::_Exit(3);
            std::_Exit(q[60000] == 'x' ? 4 : 5);
        },
        ::testing::KilledBySignal(SIGBUS), "");
    EXPECT_EXIT(::kill(::getpid(), SIGBUS), ::testing::KilledBySignal(SIGBUS), "");
}

}  // namespace
}  // namespace isohull
