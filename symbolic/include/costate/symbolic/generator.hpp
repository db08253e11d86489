// The symbolic half of costate: model file -> necessary conditions -> C++ -> compiled plugin.
//
//   costate::symbolic::BuildOptions options;              // cache directory, compiler, jobs
//   costate::symbolic::BuildResult r = costate::symbolic::BuildPlugin("pendulum.yaml", options);
//   // r.plugin_path is a shared library implementing plugin/include/costate/abi.h,
//   // cached by the content hash r.hash: an unchanged model file is not regenerated.
//
// Every problem with the model file is a ModelError whose message names the file, the line and
// what is wrong ("pendulum.yaml:12:5: error: ..."). The GiNaC-level view of a derived model is in
// ocp.hpp (for tests and tools; it includes GiNaC).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace costate::symbolic {

// The generated constant of the inner-Newton controls' homotopy term (DeriveConditions, method.md
// section 3 "Starts"): 0 by default, continued from 1 to 0 by `costate solve --start auto`.
inline constexpr const char* kControlRegularisation = "control_regularisation";


// An error in a model file; what() is "FILE:LINE:COLUMN: error: MESSAGE".
class ModelError : public std::runtime_error {
 public:
  ModelError(const std::string& file, int line, int column, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string message_;
};

// A failure of the compiler or the file system while building a plugin.
class BuildError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The version of the generator; part of every model hash, so a new generator rebuilds plugins.
extern const char* const kGeneratorVersion;

// Content hash (hex, 16 digits) of a model file's bytes and the generator version.
std::string ModelHash(const std::string& model_path);
// FNV-1a, 64 bit, as 16 hex digits: a cache key, not a cryptographic hash.
std::string HashHex(const std::string& bytes);

struct GenerateOptions {
  // Largest number of output entries emitted into one generated function before it is split into
  // parts in separate files (so they compile in parallel, docs/architecture.md "Toolchain facts").
  int max_outputs_per_part = 400;
};

struct GeneratedSources {
  std::string model_name;
  std::string hash;
  std::vector<std::string> files;  // absolute paths of the emitted .cpp/.h files
  double derive_seconds = 0;
  double emit_seconds = 0;
};

// Parses, derives and writes C++ sources (plus the ABI header and a Makefile) into out_dir.
GeneratedSources Generate(const std::string& model_path, const std::string& out_dir,
                          const GenerateOptions& options = {});

struct BuildOptions {
  std::string cache_dir;      // empty: $COSTATE_CACHE_DIR, else $XDG_CACHE_HOME/costate, else ~/.cache/costate
  std::string compiler;       // empty: $CXX, else "c++"
  std::string optimisation = "-O2";
  int jobs = 0;               // parallel compiler processes; 0: the number of cores
  bool force = false;         // rebuild even if cached
  bool verbose = false;       // echo compiler commands
  GenerateOptions generate;
};

struct BuildResult {
  std::string plugin_path;
  std::string hash;
  std::string model_name;
  bool from_cache = false;
  // Why a cached plugin was not used (damaged or foreign: its size or checksum differs from the
  // stamp's) and was rebuilt; empty otherwise.
  std::string cache_note;
  double generate_seconds = 0;  // derive + emit
  double compile_seconds = 0;
};

// The plugin cache: options.cache_dir, else $COSTATE_CACHE_DIR, else $XDG_CACHE_HOME/costate,
// else ~/.cache/costate.
std::string CacheDirectory(const BuildOptions& options = {});

// Generates and compiles the model into a plugin, or returns the cached one for the same hash.
BuildResult BuildPlugin(const std::string& model_path, const BuildOptions& options = {});

// Model-file settings that are not part of the plugin: the default mesh and continuation phases,
// read from the same file (the numeric side turns them into its own types).
struct MeshSegmentSetting {
  double to = 0;  // end of the segment in z (for a free final value: in [0, 1])
  int intervals = 0;
  double grading = 0;
  std::string grading_ends = "both";
};
struct MeshSetting {
  int intervals = 100;
  double grading = 0;
  std::string grading_ends = "both";
  std::vector<MeshSegmentSetting> segments;  // empty: uniform (or graded) with `intervals`
};
struct ContinuationBlend {
  std::string constant;
  double start = 0;
  double end = 0;
  bool geometric = false;  // blend log-linearly (values spanning decades, e.g. epsilon)
};
struct ContinuationPhaseSetting {
  std::string name;
  std::vector<ContinuationBlend> blends;
  double step = 0.0;  // first step in s of this phase (0: the step control's initial_step)
};
struct DataSetting {
  std::string name;
  std::string file;            // default table file (relative to the model file), may be empty
  std::string interpolation;   // "linear" or "spline"
};
struct ModelSettings {
  std::string name;
  MeshSetting mesh;
  std::vector<ContinuationPhaseSetting> continuation;
  std::vector<DataSetting> data;
};

// GiNaC's canonical forms depend on hash values seeded with memory addresses, so two processes
// may print the same model differently (the same mathematics, other bytes). Called first thing in
// main(), this re-executes the program once with address-space randomisation off (Linux
// personality ADDR_NO_RANDOMIZE), which makes generation byte-for-byte reproducible across runs.
// Returns normally when already reproducible or when re-execution is not possible.
void ReexecForReproducibleGeneration(char** argv);

// Reads only the settings (fast: no derivation). Throws ModelError.
ModelSettings ReadSettings(const std::string& model_path);

}  // namespace costate::symbolic
