// The extension module tausynth._core: call(command, request_json, progress) -> result_json.
// Long work runs on a worker thread without the GIL (two Python threads design at once on two
// cores); the calling thread waits in steps of 20 ms, taking the GIL only to hand queued progress
// events to the callable and to run PyErr_CheckSignals, whose KeyboardInterrupt requests the stop
// (synth/stop_token.h, checked in every backend iteration); the worker then returns within one
// iteration and the interrupt is raised. Bad input raises ValueError (UsageError, InputError,
// std::invalid_argument: the message names the argument or the file, line and key).

#include <pybind11/pybind11.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "call.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"

namespace py = pybind11;

namespace tausynth::python {
namespace {

struct Shared {
  std::mutex mu;
  std::condition_variable cv;
  bool done = false;
  std::deque<nlohmann::json> events;
  nlohmann::json result;
  std::exception_ptr error;
};

nlohmann::json EventJson(const synth::ProgressEvent& e) {
  return {{"kind", e.kind}, {"detail", e.detail}, {"done", e.done}, {"total", e.total},
          {"certified", e.certified}, {"best", contract::NumberOrNull(e.best)}, {"elapsed_s", e.elapsed_s}};
}

std::string Call(const std::string& name, const std::string& request_text, py::object progress) {
  const Command* command = FindCommand(name);
  if (!command) throw std::invalid_argument("unknown command '" + name + "'");
  nlohmann::json request;
  try {
    request = nlohmann::json::parse(request_text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("request: not JSON: ") + e.what());
  }
  synth::StopSource source;
  auto shared = std::make_shared<Shared>();
  CallContext context;
  context.stop = source.token();
  if (!progress.is_none()) {
    context.progress = [shared](const synth::ProgressEvent& e) {
      std::lock_guard<std::mutex> lock(shared->mu);
      if (shared->events.size() < 10000) shared->events.push_back(EventJson(e));
      shared->cv.notify_all();
    };
  }
  std::thread worker([shared, command, request, context]() {
    nlohmann::json result;
    std::exception_ptr error;
    try {
      result = (*command)(request, context);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(shared->mu);
    shared->result = std::move(result);
    shared->error = error;
    shared->done = true;
    shared->cv.notify_all();
  });
  std::optional<py::error_already_set> raised;  // a KeyboardInterrupt, or the callable's exception
  for (;;) {
    std::deque<nlohmann::json> events;
    bool done = false;
    {
      py::gil_scoped_release no_gil;
      std::unique_lock<std::mutex> lock(shared->mu);
      shared->cv.wait_for(lock, std::chrono::milliseconds(20), [&]() { return shared->done || !shared->events.empty(); });
      events.swap(shared->events);
      done = shared->done;
    }
    for (const nlohmann::json& e : events) {
      if (raised) break;
      try {
        progress(py::module_::import("json").attr("loads")(e.dump()));
      } catch (py::error_already_set& err) {
        raised.emplace(std::move(err));
        source.RequestStop();
      }
    }
    if (!raised && PyErr_CheckSignals() != 0) {
      raised.emplace();
      source.RequestStop();
    }
    if (done) break;
  }
  {
    py::gil_scoped_release no_gil;
    worker.join();
  }
  if (raised) throw *raised;
  if (shared->error) std::rethrow_exception(shared->error);
  return shared->result.dump();
}

}  // namespace
}  // namespace tausynth::python

PYBIND11_MODULE(_core, m) {
  using namespace tausynth;
  m.doc() = "tausynth's engine: the commands of the file contract, JSON in and out (use the tausynth package).";
  python::RegisterDesignCommands();
  python::RegisterGainCommands();
  python::RegisterSweepCommands();
  m.attr("__version__") = TAUSYNTH_VERSION;
  m.def("call", &python::Call, py::arg("command"), py::arg("request"), py::arg("progress") = py::none(),
        "Run a command on a worker thread (the GIL released); JSON in and out.");
  m.def("versions", []() { return contract::Versions().dump(); });
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const contract::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const contract::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}
