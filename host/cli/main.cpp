// isohull: isosurfaces in any dimension from canonical convex-hull tables.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "extract_command.hpp"
#include "interval_command.hpp"
#include "morph_command.hpp"
#include "slice_command.hpp"
#include "table_command.hpp"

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
    CLI::App app{
        "isohull: isosurfaces in any dimension from canonical convex-hull lookup tables\n"
        "(Bhaniramka, Wenger, Crawfis: Isosurface Construction in Any Dimension Using Convex Hulls)."};
    app.name("isohull");
    app.require_subcommand(1);
    isohull::cli::add_extract_command(app);
    isohull::cli::add_interval_command(app);
    isohull::cli::add_morph_command(app);
    isohull::cli::add_slice_command(app);
    isohull::cli::add_table_commands(app);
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
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isohull: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
