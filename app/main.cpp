// The turnlab command line. Exit status: 0 success, 1 a run that failed inside (status
// "error"), 2 bad input (scenario file, CSV, flags), always with a message on stderr.
#include <cstdio>
#include <exception>

#include "app/cli.h"
#include "common/error.h"

int main(int argc, char** argv) {
  using namespace turnlab::app;
  CLI::App app{"turnlab: a physics-backed testbed for unprotected left-turn planners"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help for every subcommand");
  Action action;
  AddRunCommands(app, action);
  AddDataCommands(app, action);
  AddIntentCommands(app, action);
  AddScoreCommands(app, action);
  AddPeerCommands(app, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help or the error
    return code == 0 ? kExitOk : kExitBadInput;
  }
  if (!action) return kExitOk;
  try {
    return action();
  } catch (const std::invalid_argument& e) {  // turnlab::InputError (common/error.h) and the
                                              // argument checks of the libraries
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRunError;
  }
}
