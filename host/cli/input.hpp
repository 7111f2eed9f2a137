// The input options every command that reads one volume takes (extract, interval): a file, a
// time series or an expression, with their shape options; parsed once, loaded once.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include <isohull/io/volume.hpp>

namespace isohull::cli {

struct InputArgs {
    std::string input;
    std::vector<std::string> inputs;  // with several_inputs (extract): every INPUT given
    std::string expr;
    std::string dims;
    std::string bounds;
    std::string type;
    std::vector<std::string> coords;
    std::string time_series;
    std::string times;
    std::string var;
};

// INPUT, --expr, --dims, --bounds, --time-series, --times, --coords, --type, --var. With
// several_inputs, INPUT takes one file or more, into `inputs`, and `input` is the first.
void add_input_options(CLI::App& cmd, InputArgs& in, bool several_inputs = false);

// Throws std::invalid_argument unless exactly one of INPUT, --expr and --time-series is given.
void check_one_input(const InputArgs& in);

// Reads the file or series, or samples the expression, with progress on stderr unless quiet;
// `layers`: ReadOptions::layers (an MPI rank's part).
Volume load_volume(const InputArgs& in, int threads, bool quiet, const std::function<std::pair<int64_t, int64_t>(const GridShape&)>& layers = {});

}  // namespace isohull::cli
