// costate._costate: the run API (run/) for Python. Model, Model.solve -> Result, load, solvers and
// the exception types; tracks are in tracks.cpp. The Python package python/costate/__init__.py
// re-exports these names.
//
// A solve runs on a worker thread with the GIL released, so other Python threads (another solve
// included) go on; the calling thread waits, and every 0.1 s takes the GIL to run Python's signal
// handlers (PyErr_CheckSignals): Ctrl-C sets the run's interrupt flag, and the solve returns its
// last iterate with the status "interrupted" instead of raising.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include "costate/errors.hpp"
#include "costate/idas/shooting_verification.hpp"
#include "costate/output_file.hpp"
#include "costate/registry/registry.hpp"
#include "costate/run/output.hpp"
#include "costate/run/run.hpp"
#include "costate/run/verify.hpp"
#include "costate/symbolic/generator.hpp"
#include "module.hpp"

namespace costate::python {

namespace fs = std::filesystem;

std::mutex& BuildMutex() {
  static std::mutex mutex;
  return mutex;
}

py::array_t<double> ToArray(const std::vector<double>& values) {
  py::array_t<double> array(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

std::string FsPath(const py::handle& path) { return py::str(py::module_::import("os").attr("fspath")(path)); }

std::vector<double> ToVector(const py::handle& object, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> array;
  try {
    array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  } catch (const py::error_already_set&) {
  }
  if (!array || array.ndim() != 1) throw py::value_error(what + ": expected a 1-D sequence of numbers");
  return std::vector<double>(array.data(), array.data() + array.size());
}

LineSink::~LineSink() {
  if (!line_.empty() && !failed_) Emit();
}

void LineSink::Rethrow() {
  if (failed_ && error_) std::rethrow_exception(error_);
}

int LineSink::overflow(int ch) {
  if (ch == traits_type::eof()) return 0;
  if (ch == '\n') {
    Emit();
  } else {
    line_ += static_cast<char>(ch);
  }
  return ch;
}

void LineSink::Emit() {
  std::string line;
  line.swap(line_);
  if (failed_) return;
  py::gil_scoped_acquire gil;
  try {
    sink_(line);
  } catch (...) {
    failed_ = true;
    error_ = std::current_exception();
    *stop_ = true;
  }
}

namespace {

// ---- exceptions: ModelError(ValueError) with file, line, column; InputError(ValueError); ... ----

PyObject* g_model_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_build_error = nullptr;
PyObject* g_output_error = nullptr;

void RaiseModelError(const symbolic::ModelError& e) {
  py::object error = py::reinterpret_borrow<py::object>(g_model_error)(e.what());
  error.attr("file") = e.file();
  error.attr("line") = e.line();
  error.attr("column") = e.column();
  error.attr("message") = e.message();
  PyErr_SetObject(g_model_error, error.ptr());
}

void TranslateErrors(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const symbolic::ModelError& e) {
    RaiseModelError(e);
  } catch (const InputError& e) {
    PyErr_SetString(g_input_error, e.what());
  } catch (const symbolic::BuildError& e) {
    PyErr_SetString(g_build_error, e.what());
  } catch (const OutputError& e) {
    PyErr_SetString(g_output_error, e.what());
  }
}

// ---- Model ----

struct PyModel {
  std::shared_ptr<const Model> model;
};

symbolic::BuildOptions BuildOptionsFrom(const std::optional<std::string>& cache) {
  symbolic::BuildOptions options;
  if (cache) options.cache_dir = *cache;
  return options;
}

PyModel LoadModel(const std::function<Model()>& load) {
  py::gil_scoped_release release;
  std::lock_guard<std::mutex> lock(BuildMutex());
  return PyModel{std::make_shared<const Model>(load())};
}

// "model.yaml" or a path-like object: a file; a string with a newline: the model's text.
PyModel ModelFrom(const py::object& source, const std::optional<std::string>& cache) {
  const std::string text = FsPath(source);
  const symbolic::BuildOptions options = BuildOptionsFrom(cache);
  if (py::isinstance<py::str>(source) && text.find('\n') != std::string::npos)
    return LoadModel([&] { return Model::FromText(text, "<string>", fs::current_path().string(), options); });
  return LoadModel([&] { return Model::FromFile(text, options); });
}

py::dict ConstantsOf(const Problem& problem, const std::vector<double>& values) {
  py::dict constants;
  const std::vector<std::string> names = problem.ConstantNames();
  for (size_t i = 0; i < names.size(); ++i) constants[py::str(names[i])] = values[i];
  return constants;
}

// ---- Result ----

struct PyResult {
  std::shared_ptr<const Model> model;
  Solution solution;
  std::string summary_json;   // summary.json's text
  std::vector<double> constants;  // of the solve, in the model's order
  std::map<std::string, DataTable> tables;
  std::string status, message;
  double objective = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  std::vector<std::pair<std::string, double>> sensitivity;
};

py::dict Columns(const Solution& s, bool costates) {
  py::dict out;
  const int n = s.NumStates(), nodes = s.Intervals() + 1;
  for (int i = 0; i < n; ++i) {
    std::vector<double> column(nodes);
    for (int k = 0; k < nodes; ++k) column[k] = costates ? s.Costate(k, i) : s.State(k, i);
    out[py::str(s.state_names[i])] = ToArray(column);
  }
  return out;
}

py::dict Controls(const Solution& s, bool midpoints) {
  py::dict out;
  const int m = s.NumControls(), count = midpoints ? s.Intervals() : s.Intervals() + 1;
  const std::vector<double>& values = midpoints ? s.u_midpoints : s.u_nodes;
  for (int i = 0; i < m; ++i) {
    std::vector<double> column(count);
    for (int k = 0; k < count; ++k) column[k] = values.empty() ? std::nan("") : values[k * m + i];
    out[py::str(s.control_names[i])] = ToArray(column);
  }
  return out;
}

std::vector<double> Midpoints(const std::vector<double>& t) {
  std::vector<double> mid;
  for (size_t k = 0; k + 1 < t.size(); ++k) mid.push_back(0.5 * (t[k] + t[k + 1]));
  return mid;
}

py::object ParseJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

// ---- solve ----

DataTable TableFrom(const std::string& name, const py::handle& value, const std::string& interpolation) {
  DataTableOptions options;
  options.interpolation = InterpolationFromString(interpolation);
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__")) {
    const std::string file = FsPath(value);
    if (!fs::exists(file)) throw InputError("data file " + file + " for data function '" + name + "' does not exist");
    return DataTable::FromCsv(file, options);
  }
  std::vector<double> z, v;
  if (py::isinstance<py::tuple>(value) && py::len(value) == 2) {
    z = ToVector(value[py::int_(0)], "data['" + name + "'][0]");
    v = ToVector(value[py::int_(1)], "data['" + name + "'][1]");
  } else {
    auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!array || array.ndim() != 2 || array.shape(1) != 2)
      throw py::value_error("data['" + name + "']: expected a CSV file, a pair (z, values) or an array of shape (n, 2)");
    for (py::ssize_t i = 0; i < array.shape(0); ++i) {
      z.push_back(array.at(i, 0));
      v.push_back(array.at(i, 1));
    }
  }
  if (z.size() != v.size())
    throw py::value_error("data['" + name + "']: " + std::to_string(z.size()) + " abscissae but " +
                          std::to_string(v.size()) + " values");
  return DataTable(std::move(z), std::move(v), options, "data['" + name + "']");
}

// data: a folder of NAME.csv files, a Track or SpeedProfile (anything with a `tables()` method giving
// {name: (z, values)}), a dict {name: file | (z, values) | array (n, 2)}, or a list of those: a later
// table wins over an earlier one, and every table given so wins over a folder's files.
void AddData(const py::handle& data, const std::string& interpolation, RunOptions* options) {
  if (data.is_none()) return;
  if (py::isinstance<py::list>(data)) {
    for (const py::handle& item : data) AddData(item, interpolation, options);
    return;
  }
  if (py::isinstance<py::str>(data) || py::hasattr(data, "__fspath__")) {
    options->data.push_back({"", FsPath(data)});
    return;
  }
  if (AddTrackTables(data, &options->tables)) return;
  py::object dict = py::reinterpret_borrow<py::object>(data);
  if (py::hasattr(data, "tables")) dict = data.attr("tables")();
  if (!py::isinstance<py::dict>(dict))
    throw py::value_error("data: expected a folder, a Track, a dict {name: table} or a list of those");
  for (const auto& [key, value] : py::cast<py::dict>(dict)) {
    const std::string name = py::str(key);
    options->tables.insert_or_assign(name, TableFrom(name, value, interpolation));
  }
}

std::string OptionText(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::float_>(value)) return py::str(py::repr(value));
  return py::str(value);
}

// continuation: None (the model file's), False or [] (none), or phases
// [{"name": ..., "blend": {constant: (start, end) or (start, end, "geometric")}, "step": s}].
std::optional<std::vector<ContinuationPhase>> PhasesFrom(const py::handle& continuation) {
  if (continuation.is_none()) return std::nullopt;
  std::vector<ContinuationPhase> phases;
  if (py::isinstance<py::bool_>(continuation)) {
    if (continuation.cast<bool>()) return std::nullopt;
    return phases;
  }
  if (py::isinstance<py::dict>(continuation)) return PhasesFrom(py::make_tuple(continuation));
  int index = 0;
  for (const py::handle& item : continuation) {
    ++index;
    if (!py::isinstance<py::dict>(item))
      throw py::value_error("continuation: each phase is a dict {'name': ..., 'blend': {constant: (start, end)}, 'step': s}");
    const py::dict phase_dict = py::cast<py::dict>(item);
    for (const auto& [key, value] : phase_dict) {
      const std::string k = py::str(key);
      if (k != "name" && k != "blend" && k != "step")
        throw py::value_error("continuation phase " + std::to_string(index) + ": unknown key '" + k + "' (name, blend, step)");
    }
    ContinuationPhase phase;
    phase.name = phase_dict.contains("name") ? std::string(py::str(phase_dict["name"])) : "phase " + std::to_string(index);
    if (phase_dict.contains("step")) phase.initial_step = phase_dict["step"].cast<double>();
    if (!phase_dict.contains("blend") || !py::isinstance<py::dict>(phase_dict["blend"]))
      throw py::value_error("continuation phase '" + phase.name + "' needs 'blend': {constant: (start, end)}");
    for (const auto& [key, value] : py::cast<py::dict>(phase_dict["blend"])) {
      ContinuationParameter p;
      p.name = py::str(key);
      const py::sequence range = py::cast<py::sequence>(value);
      if (range.size() < 2 || range.size() > 3)
        throw py::value_error("continuation phase '" + phase.name + "': '" + p.name + "' needs (start, end) or (start, end, 'geometric')");
      p.start = range[0].cast<double>();
      p.end = range[1].cast<double>();
      if (range.size() == 3) {
        const std::string blend = py::str(range[2]);
        if (blend != "geometric" && blend != "linear")
          throw py::value_error("continuation phase '" + phase.name + "': '" + p.name + "' blends 'linear' or 'geometric', not '" + blend + "'");
        p.blend = blend == "geometric" ? Blend::kGeometric : Blend::kLinear;
      }
      phase.parameters.push_back(p);
    }
    phases.push_back(std::move(phase));
  }
  return phases;
}

// A callable for a stream's lines: True prints to sys.stdout, a callable is called with each line.
py::object LineCallback(const py::object& what) {
  if (what.is_none() || (py::isinstance<py::bool_>(what) && !what.cast<bool>())) return py::none();
  if (py::isinstance<py::bool_>(what))
    return py::cpp_function([](const std::string& line) {
      py::object out = py::module_::import("sys").attr("stdout");
      out.attr("write")(line + "\n");
      out.attr("flush")();
    });
  if (!PyCallable_Check(what.ptr())) throw py::value_error("progress and log take True, False or a callable(line)");
  return what;
}

// Runs `work` on a worker thread with the GIL released; Ctrl-C in the main thread sets *interrupt.
void RunReleased(const std::function<void()>& work, std::atomic<bool>* interrupt) {
  std::mutex mutex;
  std::condition_variable done_signal;
  bool done = false;
  std::exception_ptr error;
  py::gil_scoped_release release;
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
    done_signal.notify_all();
  });
  std::unique_lock<std::mutex> lock(mutex);
  while (!done_signal.wait_for(lock, std::chrono::milliseconds(100), [&] { return done; })) {
    lock.unlock();
    {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {  // a KeyboardInterrupt (or another handler's exception)
        PyErr_Clear();
        *interrupt = true;
      }
    }
    lock.lock();
  }
  lock.unlock();
  worker.join();
  if (error) std::rethrow_exception(error);
}

PyResult ResultFrom(const std::shared_ptr<const Model>& model, RunResult run, std::map<std::string, DataTable> tables) {
  PyResult r;
  r.model = model;
  r.summary_json = run.summary.ToJson();
  r.status = ToString(run.summary.status);
  r.message = run.summary.message;
  if (run.summary.objective_ok) r.objective = run.summary.objective.total;
  r.iterations = run.summary.total_iterations;
  r.sensitivity = run.summary.sensitivity;
  for (const auto& [name, value] : run.summary.constants) r.constants.push_back(value);
  r.tables = std::move(tables);
  r.solution = std::move(run.solution);
  return r;
}

PyResult SolveModel(const PyModel& self, const std::optional<int>& mesh, const std::optional<py::dict>& set,
                    const py::object& data, const std::string& interpolation, const std::string& solver,
                    const std::optional<py::dict>& options, const py::object& guess, const std::string& start,
                    const py::object& continuation, const std::optional<py::dict>& continuation_options,
                    double time_limit, const py::object& progress, const py::object& log) {
  RunOptions run;
  if (mesh) {
    if (*mesh < 1) throw py::value_error("mesh: a positive number of intervals, got " + std::to_string(*mesh));
    run.intervals = *mesh;
  }
  if (set)
    for (const auto& [key, value] : *set) {
      const std::string name = py::str(key);
      if (py::isinstance<py::str>(value) || !PyNumber_Check(value.ptr()))
        throw py::value_error("set['" + name + "']: a number, not " + std::string(py::str(py::repr(value))));
      run.constants.push_back({name, PyFloat_AsDouble(value.ptr())});
    }
  run.interpolation = interpolation;
  AddData(data, interpolation, &run);
  run.solver = solver;
  if (options)
    for (const auto& [key, value] : *options) run.solver_options.push_back({py::str(key), OptionText(value)});
  if (start == "auto" || start == "guess" || start == "direct")
    run.start = start == "direct" ? Start::kDirect : start == "guess" ? Start::kGuess : Start::kAuto;
  else
    throw py::value_error("start: 'auto', 'guess' or 'direct', not '" + start + "'");
  run.continuation = PhasesFrom(continuation);
  if (continuation_options)
    for (const auto& [key, value] : *continuation_options) {
      std::string why;
      if (!run.continuation_options.Set(py::str(key), py::float_(py::reinterpret_borrow<py::object>(value)), &why))
        throw py::value_error("continuation_options: " + why);
    }
  if (!guess.is_none()) {
    const Problem& problem = self.model->GetProblem();
    if (py::isinstance<PyResult>(guess)) {
      const PyResult& previous = guess.cast<const PyResult&>();
      if (previous.solution.model_name != problem.Name())
        throw py::value_error("guess: a result of model '" + previous.solution.model_name + "', not of '" +
                              problem.Name() + "'");
      run.guess = previous.solution;
      run.guess_origin = "previous result";
      // By default a warm start continues from the guess's constants to these (nothing when equal).
      const std::vector<std::string> names = problem.ConstantNames();
      run.guess_constants.emplace();
      for (size_t k = 0; k < names.size(); ++k) run.guess_constants->push_back({names[k], previous.constants[k]});
    } else {
      const std::string file = FsPath(guess);
      std::vector<std::string> notes;
      run.guess = ReadGuess(file, problem, &notes);
      // A solution file is solved at once, as if at this run's constants.
      run.guess_constants = run.constants;
    }
  }
  if (!(time_limit >= 0)) throw py::value_error("time_limit: seconds >= 0");
  run.time_limit = time_limit;

  std::atomic<bool> interrupt{false};
  run.interrupt = &interrupt;
  const py::object progress_callback = LineCallback(progress), log_callback = LineCallback(log);
  LineSink progress_sink(progress_callback, &interrupt), log_sink(log_callback, &interrupt);
  std::ostream progress_stream(&progress_sink), log_stream(&log_sink);
  if (!progress_callback.is_none()) run.progress = &progress_stream;
  if (!log_callback.is_none()) run.log = &log_stream;

  RunResult result;
  std::map<std::string, DataTable> tables;
  RunReleased(
      [&] {
        Run solve(*self.model, run);
        tables = solve.GetDiscretisation().Tables();
        result = solve.Solve();
        progress_stream.flush();
        log_stream.flush();
      },
      &interrupt);
  progress_sink.Rethrow();
  log_sink.Rethrow();
  return ResultFrom(self.model, std::move(result), std::move(tables));
}

// ---- save, load, verify ----

void SaveResult(const PyResult& r, const std::string& folder, bool force) {
  CheckOutputFolder(folder, force);
  PrepareOutputFolder(folder);
  const fs::path dir(folder);
  r.solution.WriteCsv((dir / "solution.csv").string(), (dir / "solution_midpoints.csv").string());
  WriteFileAtomically((dir / "summary.json").string(), r.summary_json);
}

PyResult LoadResult(const std::string& folder, const std::optional<std::string>& model_file,
                    const std::optional<std::string>& cache, const py::object& data, const std::string& interpolation) {
  LoadOptions options;
  if (model_file) options.model_file = *model_file;
  options.build = BuildOptionsFrom(cache);
  RunOptions tables;  // the data in the forms Model.solve takes
  AddData(data, interpolation, &tables);
  options.data = tables.data;
  options.tables = tables.tables;
  options.interpolation = interpolation;
  std::unique_ptr<SolvedOutput> solved;
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(BuildMutex());
    solved = std::make_unique<SolvedOutput>(LoadOutput(folder, options));
  }
  PyResult r;
  r.model = std::make_shared<const Model>(solved->model);
  r.solution = solved->solution;
  r.constants = solved->constants;
  r.tables = solved->tables;
  r.status = solved->status;
  std::ifstream in(solved->summary_path);
  std::stringstream text;
  text << in.rdbuf();
  r.summary_json = text.str();
  const py::dict summary = ParseJson(r.summary_json);
  r.message = summary.contains("message") ? std::string(py::str(summary["message"])) : "";
  if (summary.contains("objective") && py::isinstance<py::dict>(summary["objective"]) &&
      summary["objective"].contains("total") && !summary["objective"]["total"].is_none())
    r.objective = summary["objective"]["total"].cast<double>();
  if (summary.contains("total_iterations") && py::isinstance<py::int_>(summary["total_iterations"]))
    r.iterations = summary["total_iterations"].cast<int>();
  if (summary.contains("sensitivity_dJ_dc") && py::isinstance<py::dict>(summary["sensitivity_dJ_dc"]))
    for (const auto& [key, value] : py::cast<py::dict>(summary["sensitivity_dJ_dc"]))
      if (!value.is_none()) r.sensitivity.push_back({py::str(key), value.cast<double>()});
  return r;
}

py::dict ShootingDict(const ShootingReport& report) {
  py::dict d;
  d["passed"] = report.Passed();
  d["message"] = report.message;
  d["max_defect"] = report.max_defect;
  d["rms_defect"] = report.rms_defect;
  d["threshold"] = report.threshold;
  d["failed_windows"] = report.failed_windows;
  d["windows"] = report.windows.size();
  d["boundary_residual"] = report.boundary_residual;
  d["table"] = report.Table();
  return d;
}

py::dict Verify(const PyResult& r, const std::string& method, const py::kwargs& kwargs) {
  auto number = [&](const char* name, double fallback) {
    return kwargs.contains(name) ? kwargs[name].cast<double>() : fallback;
  };
  for (const auto& [key, value] : kwargs) {
    const std::string k = py::str(key);
    const bool shooting_key = k == "window" || k == "rtol" || k == "atol" || k == "threshold" || k == "frozen_controls";
    const bool direct_key = k == "threshold" || k == "costate_threshold" || k == "from_solution";
    if ((method == "shooting" && !shooting_key) || (method == "direct" && !direct_key))
      throw py::value_error("verify('" + method + "'): unknown option '" + k + "'");
  }
  if (method == "shooting") {
    if (std::string why; !ShootingAvailable(&why)) throw InputError("verify('shooting'): built without IDAS (" + why + ")");
    ShootingOptions options;
    options.window = static_cast<int>(number("window", options.window));
    options.rtol = number("rtol", options.rtol);
    options.atol = number("atol", options.atol);
    options.threshold = number("threshold", options.threshold);
    options.frozen_controls = kwargs.contains("frozen_controls") && kwargs["frozen_controls"].cast<bool>();
    ShootingReport report;
    {
      py::gil_scoped_release release;
      ShootingVerification check(r.model->GetProblem(), r.constants, r.tables, options);
      report = check.Run(r.solution);
    }
    return ShootingDict(report);
  }
  if (method == "direct") {
    SolvedOutput solved(*r.model);
    solved.constants = r.constants;
    solved.solution = r.solution;
    solved.tables = r.tables;
    DirectCheckOptions options;
    options.threshold = number("threshold", options.threshold);
    options.costate_threshold = number("costate_threshold", options.costate_threshold);
    options.from_solution = !kwargs.contains("from_solution") || kwargs["from_solution"].cast<bool>();
    DirectCheck check;
    {
      py::gil_scoped_release release;
      check = CheckDirect(solved, options);
    }
    py::dict d;
    d["passed"] = check.passed;
    d["message"] = check.verdict;
    d["objective_ok"] = check.objective_ok;
    d["costates_ok"] = check.costates_ok;
    d["direct_objective"] = check.direct.objective;
    d["iterations"] = check.direct.iterations;
    return d;
  }
  throw py::value_error("verify: 'shooting' or 'direct', not '" + method + "'");
}

py::list Solvers() {
  py::list out;
  for (const BackendInfo& info : ListBackends()) {
    py::dict d;
    d["name"] = info.name;
    d["description"] = info.description;
    d["available"] = info.available;
    d["reason"] = info.reason;
    py::dict options;
    if (std::unique_ptr<SolverBackend> backend = MakeBackend(info.name))
      for (const OptionEntry& entry : backend->Options().Entries())
        options[py::str(entry.name)] = py::dict(py::arg("type") = entry.type, py::arg("default") = entry.get(),
                                                py::arg("help") = entry.help);
    d["options"] = options;
    out.append(d);
  }
  return out;
}

}  // namespace

}  // namespace costate::python

PYBIND11_MODULE(_costate, m) {
  using namespace costate;
  using namespace costate::python;
  m.doc() = "costate: optimal control by the indirect method (the run API of costate's C++ library)";

  g_model_error = PyErr_NewException("costate.ModelError", PyExc_ValueError, nullptr);
  g_input_error = PyErr_NewException("costate.InputError", PyExc_ValueError, nullptr);
  g_build_error = PyErr_NewException("costate.BuildError", PyExc_RuntimeError, nullptr);
  g_output_error = PyErr_NewException("costate.OutputError", PyExc_OSError, nullptr);
  m.attr("ModelError") = py::handle(g_model_error);
  m.attr("InputError") = py::handle(g_input_error);
  m.attr("BuildError") = py::handle(g_build_error);
  m.attr("OutputError") = py::handle(g_output_error);
  py::register_exception_translator(&TranslateErrors);

  py::class_<PyModel>(m, "Model")
      .def(py::init(&ModelFrom), py::arg("source"), py::arg("cache") = py::none())
      .def_static(
          "from_yaml",
          [](const std::string& text, const std::string& name, const std::optional<std::string>& data_directory,
             const std::optional<std::string>& cache) {
            const std::string directory = data_directory ? *data_directory : fs::current_path().string();
            return LoadModel([&] { return Model::FromText(text, name, directory, BuildOptionsFrom(cache)); });
          },
          py::arg("text"), py::arg("name") = "<string>", py::arg("data_directory") = py::none(), py::arg("cache") = py::none())
      .def_property_readonly("name", [](const PyModel& s) { return s.model->GetProblem().Name(); })
      .def_property_readonly("file", [](const PyModel& s) { return s.model->File(); })
      .def_property_readonly("hash", [](const PyModel& s) { return s.model->Build().hash; })
      .def_property_readonly("plugin", [](const PyModel& s) { return s.model->Build().plugin_path; })
      .def_property_readonly("independent", [](const PyModel& s) { return s.model->GetProblem().Independent(); })
      .def_property_readonly("states", [](const PyModel& s) { return s.model->GetProblem().StateNames(); })
      .def_property_readonly("controls", [](const PyModel& s) { return s.model->GetProblem().ControlNames(); })
      .def_property_readonly("parameters", [](const PyModel& s) { return s.model->GetProblem().ParamNames(); })
      .def_property_readonly("data", [](const PyModel& s) { return s.model->GetProblem().DataNames(); })
      .def_property_readonly("mesh", [](const PyModel& s) { return s.model->Settings().mesh.intervals; })
      .def_property_readonly("constants", [](const PyModel& s) {
        return ConstantsOf(s.model->GetProblem(), s.model->GetProblem().DefaultConstants());
      })
      .def("solve", &SolveModel, py::arg("mesh") = py::none(), py::arg("set") = py::none(), py::arg("data") = py::none(),
           py::arg("interpolation") = "linear", py::arg("solver") = "newton", py::arg("options") = py::none(),
           py::arg("guess") = py::none(), py::arg("start") = "auto", py::arg("continuation") = py::none(),
           py::arg("continuation_options") = py::none(), py::arg("time_limit") = 0.0, py::arg("progress") = py::none(), py::arg("log") = py::none())
      .def("__repr__", [](const PyModel& s) {
        const Problem& p = s.model->GetProblem();
        return "<costate.Model '" + p.Name() + "': " + std::to_string(p.NumStates()) + " states, " +
               std::to_string(p.ControlNames().size()) + " controls, " + s.model->File() + ">";
      });

  py::class_<PyResult>(m, "Result")
      .def_readonly("status", &PyResult::status)
      .def_readonly("message", &PyResult::message)
      .def_readonly("objective", &PyResult::objective)
      .def_readonly("iterations", &PyResult::iterations)
      .def_property_readonly("converged", [](const PyResult& r) { return r.status == "converged"; })
      .def_property_readonly("model", [](const PyResult& r) { return PyModel{r.model}; })
      .def_property_readonly("independent", [](const PyResult& r) { return r.solution.independent; })
      .def_property_readonly("t", [](const PyResult& r) { return ToArray(r.solution.PhysicalNodes()); })
      .def_property_readonly("t_midpoints", [](const PyResult& r) { return ToArray(Midpoints(r.solution.PhysicalNodes())); })
      .def_property_readonly("states", [](const PyResult& r) { return Columns(r.solution, false); })
      .def_property_readonly("costates", [](const PyResult& r) { return Columns(r.solution, true); })
      .def_property_readonly("controls", [](const PyResult& r) { return Controls(r.solution, false); })
      .def_property_readonly("controls_midpoints", [](const PyResult& r) { return Controls(r.solution, true); })
      .def_property_readonly("parameters", [](const PyResult& r) {
        py::dict d;
        for (size_t i = 0; i < r.solution.param_names.size() && i < r.solution.rho.size(); ++i)
          d[py::str(r.solution.param_names[i])] = r.solution.rho[i];
        return d;
      })
      .def_property_readonly("constants", [](const PyResult& r) { return ConstantsOf(r.model->GetProblem(), r.constants); })
      .def_property_readonly("sensitivities", [](const PyResult& r) {
        py::dict d;
        for (const auto& [name, value] : r.sensitivity) d[py::str(name)] = value;
        return d;
      })
      .def_property_readonly("summary", [](const PyResult& r) { return ParseJson(r.summary_json); })
      .def("save", [](const PyResult& r, const py::object& folder, bool force) {
             SaveResult(r, FsPath(folder), force);
           }, py::arg("folder"), py::arg("force") = false)
      .def("verify", &Verify, py::arg("method") = "shooting")
      .def("__repr__", [](const PyResult& r) {
        return "<costate.Result '" + r.solution.model_name + "': " + r.status + ", objective " +
               py::str(py::float_(r.objective)).cast<std::string>() + ", " + std::to_string(r.iterations) +
               " iterations, " + std::to_string(r.solution.Intervals()) + " intervals>";
      });

  m.def("load", [](const py::object& folder, const std::optional<std::string>& model, const std::optional<std::string>& cache,
                   const py::object& data, const std::string& interpolation) {
          return LoadResult(FsPath(folder), model, cache, data, interpolation);
        }, py::arg("folder"), py::arg("model") = py::none(), py::arg("cache") = py::none(), py::arg("data") = py::none(),
        py::arg("interpolation") = "linear");
  m.def("solvers", &Solvers);
  m.def("cache_directory", [] { return symbolic::CacheDirectory(); });
  BindTracks(m);
}
