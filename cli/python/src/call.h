#pragma once
// The one entry point of the module: a command by name, its request and its result as JSON (the
// file contract's keys), run on a worker thread while the calling thread, holding the GIL only
// briefly, delivers progress and polls for Ctrl-C (PyErr_CheckSignals) to request the stop.

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "tausynth/synth/stop_token.h"

namespace tausynth::python {

/// What a command gets besides its request: the cancellation, and the progress sink (events are
/// queued and handed to the Python callable on the calling thread; empty without a callable).
struct CallContext {
  synth::StopToken stop;
  synth::ProgressSink progress;
};

using Command = std::function<nlohmann::json(const nlohmann::json& request, const CallContext& context)>;

/// The registered command, or null.
const Command* FindCommand(const std::string& name);

/// The commands (commands_*.cc).
void RegisterDesignCommands();
void RegisterGainCommands();
void RegisterSweepCommands();
void Register(const std::string& name, Command command);

}  // namespace tausynth::python
