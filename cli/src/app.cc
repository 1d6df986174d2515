#include "app.h"

#include <iostream>

#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"
#include "tausynth/roads/road_profile_io.h"

namespace tausynth::cli {

void AddCommonOptions(CLI::App* sub, CommonOptions* o, bool config_required) {
  CommonFlagsSpec spec;
  spec.config_required = config_required;
  AddCommonOptions(sub, o, spec);
}

void AddCommonOptions(CLI::App* sub, CommonOptions* o, const CommonFlagsSpec& spec) {
  if (spec.config) {
    auto* c = sub->add_option("-c,--config", o->config_path,
                              "TOML config: [plant], [weights], [gain], [design], [simulation], [road], [sweep] "
                              "(see data/quarter_car.toml)");
    if (spec.config_required) c->required();
  }
  if (spec.output) sub->add_option("-o,--output", o->output_path, spec.output_help);
  if (spec.json) sub->add_flag("--json", o->json, "print the JSON result instead of a text summary: on stdout, or with -o only to that file");
  sub->add_flag("-q,--quiet", o->quiet, "no progress lines on stderr");
  o->given = GivenFlags(sub);
}

int RunApp(int argc, char** argv) {
  CLI::App app{
      "tausynth: delay-dependent state-feedback H-infinity design for systems with an unknown\n"
      "constant input delay tau in [0, tau_bar], certified from the matrices and validated in an\n"
      "independent simulator.\n\n"
      "Typical use:\n"
      "  tausynth analyze --config data/quarter_car.toml --gain \"-3292,-6361,-10125,-20\"\n"
      "  tausynth design  --config data/quarter_car.toml -o design.json\n"
      "  tausynth tables  --config data/quarter_car.toml --gain-file design.json\n"
      "  tausynth search  --config data/quarter_car.toml --max-tau-bar --gamma 11\n"
      "Every command has --help.\n"
      "Exit codes: 0 ok; 1 ran but not certified / a check failed; 2 bad usage, config or input;\n"
      "3 internal error; 4 incomplete (reproduce: results written, figures not drawn; simulate: the step does not resolve the loop).",
      "tausynth"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("tausynth ") + TAUSYNTH_VERSION + " (" +
                                        Versions().dump() + ")");
  app.fallthrough(false);
  CommandRunner run;
  AddAnalyzeCommand(app, &run);
  AddSimulateCommand(app, &run);
  AddRmsCommand(app, &run);
  AddTablesCommand(app, &run);
  AddDesignCommand(app, &run);
  AddSearchCommand(app, &run);
  AddRoadCommand(app, &run);
  AddCheckCommand(app, &run);
  AddSweepCommand(app, &run);
  AddMergeCommand(app, &run);
  AddReproduceCommand(app, &run);
  // The first line of a command's description is its summary in the list; the rest is shown
  // under the command's own --help.
  std::function<void(CLI::App*)> split = [&split](CLI::App* a) {
    for (CLI::App* sub : a->get_subcommands({})) {
      const std::string d = sub->get_description();
      const auto nl = d.find('\n');
      if (nl != std::string::npos) {
        sub->description(d.substr(0, nl));
        sub->footer("\n" + d.substr(nl + 1));
      }
      split(sub);
    }
  };
  split(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11's own errors (an unknown flag, a missing or malformed value) in the same form as ours.
    if (argc > 1 && argv[1][0] != '-') {
      bool known = false;
      std::string names;
      for (const CLI::App* sub : app.get_subcommands({})) {
        known = known || sub->get_name() == argv[1];
        names += (names.empty() ? "" : ", ") + sub->get_name();
      }
      if (!known) {
        std::cerr << "tausynth: error: '" << argv[1] << "' is not a command (the commands: " << names << ")\n";
        return kExitBadInput;
      }
    }
    std::cerr << "tausynth: error: " << e.what() << "\n"
              << "run 'tausynth --help' or 'tausynth <command> --help' for the options\n";
    return kExitBadInput;
  }
  try {
    if (!run) {
      std::cerr << "tausynth: error: no command given; see tausynth --help\n";
      return kExitBadInput;
    }
    return run();
  } catch (const InputError& e) {
    std::cerr << "tausynth: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const roads::InputError& e) {
    std::cerr << "tausynth: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const UsageError& e) {
    std::cerr << "tausynth: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "tausynth: error: invalid input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "tausynth: internal error: " << e.what() << "\n";
    return kExitInternal;
  } catch (...) {
    std::cerr << "tausynth: internal error (unknown exception)\n";
    return kExitInternal;
  }
}

}  // namespace tausynth::cli
