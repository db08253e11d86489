// Generating and compiling a model into a plugin, cached by content hash (issue: a user never runs
// the compiler by hand; a changed model file is rebuilt, an unchanged one is not).
#include <sys/personality.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "costate/symbolic/ocp.hpp"
#include "emit.hpp"
#include "symbolic_util.hpp"

namespace costate::symbolic {

namespace fs = std::filesystem;

namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string Tail(const std::string& path, size_t max_chars) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  return text.size() > max_chars ? "...\n" + text.substr(text.size() - max_chars) : text;
}

// The size and checksum (HashHex) of a file: the stamp records both, so that a cached library
// truncated on disk (a full disk, a killed copy) or replaced by another file is rebuilt instead of
// loaded (dlopen of a truncated ELF file dies of SIGBUS).
bool Fingerprint(const fs::path& file, std::uintmax_t* size, std::string* checksum) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  *size = bytes.str().size();
  *checksum = HashHex(bytes.str());
  return true;
}

}  // namespace

std::string CacheDirectory(const BuildOptions& options) {
  if (!options.cache_dir.empty()) return options.cache_dir;
  if (const char* env = std::getenv("COSTATE_CACHE_DIR"); env && *env) return env;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::string(xdg) + "/costate";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/costate";
  return (fs::temp_directory_path() / "costate-cache").string();
}

GeneratedSources Generate(const std::string& model_path, const std::string& out_dir, const GenerateOptions& options) {
  auto start = std::chrono::steady_clock::now();
  Ocp ocp = ParseModel(model_path);
  DeriveConditions(ocp);
  double derive = SecondsSince(start);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw BuildError("cannot create " + out_dir + ": " + ec.message());
  auto emit_start = std::chrono::steady_clock::now();
  Emitter emitter(ocp, options, out_dir);
  GeneratedSources sources = emitter.Emit();
  sources.derive_seconds = derive;
  sources.emit_seconds = SecondsSince(emit_start);
  return sources;
}

BuildResult BuildPlugin(const std::string& model_path, const BuildOptions& options) {
  BuildResult result;
  result.hash = ModelHash(model_path);
  const fs::path dir = fs::path(CacheDirectory(options)) / result.hash;
  const fs::path stamp = dir / "plugin";  // names the current library file and the model
  if (!options.force && fs::exists(stamp)) {
    std::ifstream in(stamp);
    std::string file, name, size_line, checksum;
    if (std::getline(in, file) && std::getline(in, name) && fs::exists(dir / file)) {
      std::uintmax_t size = 0;
      std::string actual;
      if (std::getline(in, size_line) && std::getline(in, checksum) && Fingerprint(dir / file, &size, &actual) &&
          size_line == std::to_string(size) && checksum == actual) {
        result.plugin_path = (dir / file).string();
        result.model_name = name;
        result.from_cache = true;
        return result;
      }
      result.cache_note = "the cached plugin " + (dir / file).string() + " is damaged or foreign (" +
                          (size_line.empty() ? std::string("no checksum in its stamp") :
                           "size " + std::to_string(size) + " and checksum " + actual + " instead of " + size_line + " and " + checksum) +
                          "): rebuilt";
    }
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw BuildError("cannot create the plugin cache " + dir.string() + ": " + ec.message() +
                           " (choose another with COSTATE_CACHE_DIR)");
  if (::access(dir.c_str(), W_OK) != 0)
    throw BuildError("the plugin cache " + dir.string() + " is not writable: " + std::strerror(errno) +
                     " (choose another with COSTATE_CACHE_DIR)");

  // A fresh source directory and a unique library name per build: dlopen of a path that is already
  // open would return the old library (docs/architecture.md "Toolchain facts").
  std::random_device rd;
  const std::string unique = std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000);
  const fs::path src = dir / ("src-" + unique);
  auto start = std::chrono::steady_clock::now();
  GeneratedSources sources = Generate(model_path, src.string(), options.generate);
  result.generate_seconds = SecondsSince(start);
  result.model_name = sources.model_name;

  const std::string library = "libcostate_" + sources.model_name + "_" + result.hash + "_" + unique + ".so";
  std::string compiler = options.compiler;
  if (compiler.empty()) compiler = std::getenv("CXX") && *std::getenv("CXX") ? std::getenv("CXX") : "c++";
  int jobs = options.jobs > 0 ? options.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const fs::path log = src / "build.log";
  std::string command = "make -C " + ShellQuote(src.string()) + " -j" + std::to_string(jobs) +
                        " CXX=" + ShellQuote(compiler) + " OPT=" + ShellQuote(options.optimisation + " " + kPluginSanitizeFlags) +
                        " TARGET=" + ShellQuote(library) + (options.verbose ? "" : " -s") + " > " +
                        ShellQuote(log.string()) + " 2>&1";
  auto compile_start = std::chrono::steady_clock::now();
  int rc = std::system(command.c_str());
  result.compile_seconds = SecondsSince(compile_start);
  if (rc != 0)
    throw BuildError("compiling the plugin of " + model_path + " failed (sources and log kept in " + src.string() +
                     "):\n" + Tail(log.string(), 4000));
  fs::rename(src / library, dir / library, ec);
  if (ec) throw BuildError("cannot move the plugin into the cache: " + ec.message());
  {
    // Two runs compiling the same new model at once each write their own library (unique names)
    // and stamp file; the renames are atomic, so a reader sees one complete stamp or the other.
    std::uintmax_t size = 0;
    std::string checksum;
    if (!Fingerprint(dir / library, &size, &checksum))
      throw BuildError("cannot read the plugin just built: " + (dir / library).string());
    const fs::path tmp = dir / ("plugin.tmp-" + unique);
    std::ofstream out(tmp);
    out << library << "\n" << sources.model_name << "\n" << size << "\n" << checksum << "\n";
    out.close();
    if (!out) throw BuildError("cannot write the plugin stamp " + tmp.string() + " (disk full?)");
    fs::rename(tmp, stamp, ec);  // atomic: a concurrent reader sees the old or the new stamp
    if (ec) throw BuildError("cannot write the plugin stamp: " + ec.message());
  }
  fs::remove_all(src, ec);
  result.plugin_path = (dir / library).string();
  return result;
}

void ReexecForReproducibleGeneration(char** argv) {
  const int current = personality(0xffffffff);
  if (current == -1 || (current & ADDR_NO_RANDOMIZE)) return;
  if (personality(static_cast<unsigned long>(current) | ADDR_NO_RANDOMIZE) == -1) return;
  execv("/proc/self/exe", argv);  // only returns on failure: carry on, output stays correct
}

}  // namespace costate::symbolic
