// Internal: writes the C++ sources of one derived model (see emit.cpp).
#pragma once

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "costate/symbolic/ocp.hpp"

namespace costate::symbolic {

class Emitter {
 public:
  Emitter(const Ocp& ocp, const GenerateOptions& options, std::string out_dir);
  GeneratedSources Emit();

 private:
  struct Sparse {
    int rows = 0, cols = 0;
    std::vector<int> row, col;
    std::vector<GiNaC::ex> values;
  };
  static Sparse ToSparse(const GiNaC::matrix& m);
  // Emits `costate_<role>` (split into parts when large) and returns its name. Each output line is
  // commented with entry_names[i] (what it computes: an equation and an unknown).
  std::string Role(const std::string& role, const std::string& comment, const std::vector<GiNaC::ex>& outputs,
                   bool boundary, const std::vector<std::string>& entry_names, bool check_finite = true);
  std::string Header() const;
  void WriteFile(const std::string& name, const std::string& text);

  const Ocp& ocp_;
  GenerateOptions options_;
  std::string out_dir_;
  std::map<GiNaC::ex, std::string, GiNaC::ex_is_less> point_inputs_, boundary_inputs_;
  // The comment opening every function: which entry of each input array is what.
  std::string point_legend_, boundary_legend_;
  std::vector<std::string> files_, sources_;
  std::ostringstream declarations_;
};

}  // namespace costate::symbolic
