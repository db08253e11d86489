// The pieces of the Python module `costate._costate` that its two sources share: exception
// translation, the conversion of arrays and the line sink that hands a C++ stream's lines to a
// Python callable (python/README.md has the API).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <map>
#include <atomic>
#include <exception>
#include <mutex>
#include <streambuf>
#include <string>
#include <vector>

#include "costate/data_table.hpp"

namespace costate::python {

namespace py = pybind11;

// One thread at a time derives and compiles a model (GiNaC is not thread-safe); solves run in parallel.
std::mutex& BuildMutex();

py::array_t<double> ToArray(const std::vector<double>& values);
// os.fspath(path): a str or path-like object as a file name.
std::string FsPath(const py::handle& path);
// A 1-D float array (any sequence of numbers); ValueError naming `what` otherwise.
std::vector<double> ToVector(const py::handle& object, const std::string& what);

// A streambuf that collects characters and calls `sink(line)` (the line without its newline) with the
// GIL held, from whichever thread writes. The first Python exception the sink raises is kept
// (Failed(), Rethrow()), *stop is set (the solve ends at its next evaluation) and later lines are
// dropped, so a solve on another thread is never unwound by Python.
class LineSink : public std::streambuf {
 public:
  LineSink(py::object sink, std::atomic<bool>* stop) : sink_(std::move(sink)), stop_(stop) {}
  ~LineSink() override;
  bool Failed() const { return failed_; }
  void Rethrow();  // with the GIL held

 protected:
  int overflow(int ch) override;

 private:
  void Emit();
  py::object sink_;
  std::atomic<bool>* stop_;
  std::string line_;
  bool failed_ = false;
  std::exception_ptr error_;
};

void BindTracks(py::module_& m);
// When `data` is a Track or a speed profile of one (tracks.cpp): its tables into *tables, true.
bool AddTrackTables(const py::handle& data, std::map<std::string, DataTable>* tables);

}  // namespace costate::python
