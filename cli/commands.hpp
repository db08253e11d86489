// The sub-commands of `costate` (see main.cpp for the usage text). Each returns the exit code.
#pragma once

#include <string>
#include <vector>

namespace costate::cli {

int Gen(const std::vector<std::string>& args);
int Build(const std::vector<std::string>& args);
int Solve(const std::vector<std::string>& args);
int Plot(const std::vector<std::string>& args);
int Track(const std::vector<std::string>& args);   // track_command.cpp: show, export, info
int Verify(const std::vector<std::string>& args);  // verify_command.cpp: --shooting OUTDIR
int VerifyDirect(const std::vector<std::string>& args);  // direct_command.cpp: verify --direct OUTDIR

// Exit codes (documented in `costate --help`).
constexpr int kExitConverged = 0;
constexpr int kExitNotConverged = 1;
constexpr int kExitBadInput = 2;

}  // namespace costate::cli
