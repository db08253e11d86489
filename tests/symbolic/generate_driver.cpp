// symbolic_generate MODEL OUT_DIR       : parse, derive and emit the sources of MODEL into OUT_DIR
// symbolic_generate --build MODEL CACHE : BuildPlugin(MODEL) with the cache directory CACHE
// Prints one line "derive_s emit_s" (or "generate_s compile_s from_cache plugin_path") for the
// benchmark bench/chain_generation.py; model errors go to stderr with exit code 1.
#include <cstdio>
#include <cstring>
#include <exception>

#include "costate/symbolic/generator.hpp"

int main(int argc, char** argv) {
  namespace sym = costate::symbolic;
  sym::ReexecForReproducibleGeneration(argv);  // as the costate command does
  try {
    if (argc == 4 && std::strcmp(argv[1], "--build") == 0) {
      sym::BuildOptions options;
      options.cache_dir = argv[3];
      sym::BuildResult r = sym::BuildPlugin(argv[2], options);
      std::printf("%.6f %.6f %d %s\n", r.generate_seconds, r.compile_seconds, r.from_cache ? 1 : 0,
                  r.plugin_path.c_str());
      return 0;
    }
    if (argc != 3) {
      std::fprintf(stderr, "usage: %s MODEL OUT_DIR | --build MODEL CACHE_DIR\n", argv[0]);
      return 2;
    }
    sym::GeneratedSources s = sym::Generate(argv[1], argv[2]);
    std::printf("%.6f %.6f %zu\n", s.derive_seconds, s.emit_seconds, s.files.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
