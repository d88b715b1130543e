#pragma once
// Ctrl-C during a long C++ call from Python (issue 23, item 10): the work runs on a worker
// thread with the GIL released while Python's thread polls PyErr_CheckSignals, as the CLI's
// signal handler sets its stop flag; the plant and the runner poll the flag and end within a
// step, a study keeping its finished runs for --resume.
#include <atomic>
#include <chrono>
#include <future>
#include <utility>

#include <pybind11/pybind11.h>

namespace twip::python {

/// Runs `work(stop)` (stop: const std::atomic<bool>*) on a worker thread and returns its
/// result. A signal handler that raises (SIGINT's KeyboardInterrupt, or a SIGTERM handler the
/// caller installed) sets `stop`; once the work has ended, that Python exception is raised.
/// An exception of the work is rethrown here, with the GIL held (pybind11 translates it).
template <class Work>
auto run_interruptibly(Work&& work) {
  namespace py = pybind11;
  std::atomic<bool> stop{false};
  auto result = std::async(std::launch::async, [&work, &stop] { return work(&stop); });
  bool interrupted = false;
  for (;;) {
    {
      py::gil_scoped_release release;
      if (result.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready) break;
    }
    if (!interrupted && PyErr_CheckSignals() != 0) {  // the handler's exception is now set
      interrupted = true;
      stop.store(true);
    }
  }
  if (interrupted) {
    try {
      result.get();  // Interrupted (or a result): the Python exception says what happened
    } catch (...) {
    }
    throw py::error_already_set();
  }
  return result.get();
}

}  // namespace twip::python
