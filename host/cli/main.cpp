// isohull: isosurfaces in any dimension from canonical convex-hull tables.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <new>
#include <optional>
#include <string>

#include <isohull/core/memory_budget.hpp>
#ifdef ISOHULL_HAVE_MPI
#include <isohull/mpi/extract_mpi.hpp>
#endif

#include "extract_command.hpp"
#include "interval_command.hpp"
#include "morph_command.hpp"
#ifdef ISOHULL_HAVE_RENDER
#include "render_command.hpp"
#endif
#include "slice_command.hpp"
#include "step.hpp"
#include "table_command.hpp"
#ifdef ISOHULL_HAVE_VIEW
#include "view_command.hpp"
#endif

namespace {

// CLI11 reads an unknown first word as a missing command; the error names it instead.
void check_command(const CLI::App& app, int argc, char** argv) {
    if (argc < 2 || argv[1][0] == '-') return;
    std::string names;
    for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; })) {
        if (c->get_name() == argv[1]) return;
        names += (names.empty() ? "" : ", ") + c->get_name();
    }
    throw CLI::ParseError("unknown command '" + std::string(argv[1]) + "' (commands: " + names + ")", CLI::ExitCodes::ExtrasError);
}

}  // namespace

int main(int argc, char** argv) {
#ifdef ISOHULL_HAVE_MPI
    // Under mpirun: an MPI job, in which `extract` and `interval` split the grid over the ranks and rank 0
    // speaks for all (the others' errors reach it: isohull::mpi::agree).
    std::optional<isohull::mpi::Job> job;
    if (isohull::mpi::launched()) job.emplace(argc, argv);
    if (job && job->rank() != 0 && !std::freopen("/dev/null", "w", stderr)) return 1;
    if (job && job->size() > 1 && (argc < 2 || (std::string(argv[1]) != "extract" && std::string(argv[1]) != "interval"))) {
        std::fprintf(stderr, "isohull: error: across the ranks of an MPI job isohull runs `extract` and `interval` only, not '%s'\n", argc < 2 ? "" : argv[1]);
        return 2;
    }
#endif
    CLI::App app{
        "isohull: isosurfaces in any dimension from canonical convex-hull lookup tables\n"
        "(Bhaniramka, Wenger, Crawfis: Isosurface Construction in Any Dimension Using Convex Hulls)."};
    app.name("isohull");
    app.require_subcommand(1);
    // The program's options (--max-memory) are read after a command's name too: the commands
    // inherit this, so it comes before them.
    app.fallthrough();
    isohull::cli::add_extract_command(app);
    isohull::cli::add_interval_command(app);
    isohull::cli::add_morph_command(app);
#ifdef ISOHULL_HAVE_RENDER
    isohull::cli::add_render_command(app);
#endif
    isohull::cli::add_slice_command(app);
    isohull::cli::add_table_commands(app);
#ifdef ISOHULL_HAVE_VIEW
    isohull::cli::add_view_command(app);
#endif
    app.add_option_function<std::string>(
           "--max-memory",
           [](const std::string& size) {
               try {
                   isohull::set_memory_budget(isohull::parse_bytes(size));
               } catch (const std::invalid_argument& e) {
                   throw CLI::ValidationError("--max-memory", e.what());
               }
           },
           "the memory a run may use, e.g. 8G (default: what the system has free: MemAvailable, the cgroup's limit, ulimit -v)")
        ->type_name("SIZE");
    try {
        check_command(app, argc, argv);
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // One line, like every other error: CLI11's own report adds a second.
        std::fprintf(stderr, "isohull: error: %s (see --help)\n", e.what());
        return 2;
    } catch (const isohull::MemoryError& e) {
        std::fprintf(stderr, "isohull: error: %s; --max-memory sets another budget\n", e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        // An allocation that no check foresaw: named by the step, with what was left.
        const std::string& step = isohull::cli::Step::current();
        const isohull::MemoryAvailable m = isohull::available_memory();
        std::fprintf(stderr, "isohull: error: out of memory%s%s (%s available, %s)\n", step.empty() ? "" : " while ", step.c_str(),
                     isohull::format_bytes(m.bytes).c_str(), m.source.c_str());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isohull: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
