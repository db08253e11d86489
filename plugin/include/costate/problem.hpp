// Problem: an immutable C++ view of a loaded model plugin (Pinocchio's split of
// an immutable Model and a mutable workspace; here the Discretisation carries the mutable state).
//
// Dimensions, names, constants and sparsity patterns are read once from the plugin's table
// (one source of truth: the plugin). The Problem keeps the plugin loaded; copies share it.
//
//   costate::Problem problem = costate::Problem::Load("dadebo.so");
//   int n = problem.NumStates();
//   int i = problem.ConstantIndex("mass");   // throws "unknown constant 'masss' (did you mean 'mass'?)"
//   const costate::BlockPattern& p = problem.Pattern(costate::Block::kDnDy);
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "costate/abi.h"
#include "costate/loader.hpp"
#include "costate/nonlinear_system.hpp"

namespace costate {

// The blocks of abi.h whose sparsity the plugin declares.
enum class Block { kM, kDMvDy, kDnDy, kDnDu, kDgDy, kDgDu, kA, kBcY0, kBcYN, kBcRho };
// The abi.h member name, e.g. "dn_dy".
const char* ToString(Block block);

// A sparsity pattern in coordinate form, compressed-column order (as abi.h), plus its column
// pointers. Evaluators write nnz() values in this order.
struct BlockPattern {
  int rows = 0;
  int cols = 0;
  std::vector<int> row;      // nnz
  std::vector<int> col;      // nnz
  std::vector<int> col_ptr;  // cols + 1
  int nnz() const { return static_cast<int>(row.size()); }
  SparsePattern ToSparsePattern() const;
};

enum class ControlMode { kNone, kClosedForm, kNewton };
const char* ToString(ControlMode mode);

enum class ConstantKind { kUser, kPenalty, kSwitch };
const char* ToString(ConstantKind kind);

struct ConstantInfo {
  std::string name;
  double default_value = 0.0;
  ConstantKind kind = ConstantKind::kUser;
};

class Problem {
 public:
  // Loads the plugin (Plugin::Load, throws PluginError) and wraps it.
  static Problem Load(const std::string& path, const std::string& expected_hash = "");
  explicit Problem(std::shared_ptr<const Plugin> plugin);

  const costate_model& Model() const { return plugin_->Model(); }
  const std::shared_ptr<const Plugin>& GetPlugin() const { return plugin_; }

  const std::string& Name() const { return name_; }
  const std::string& Hash() const { return hash_; }
  const std::string& SourceFile() const { return source_file_; }
  const std::string& Independent() const { return independent_; }

  int NumStates() const { return n_; }        // n
  int NumY() const { return 2 * n_; }         // 2n: y = (x, lambda)
  int NumControls() const { return m_; }      // m
  int NumParams() const { return r_; }        // r
  int NumBoundaryRows() const { return 2 * n_ + r_; }
  int NumConstants() const { return static_cast<int>(constants_.size()); }
  int NumData() const { return static_cast<int>(data_names_.size()); }
  bool FreeFinal() const { return free_final_; }
  // The domain of the model's independent variable; with FreeFinal() the mesh lives on [0, 1] and
  // ZFinal() is only the guess of the final value (held by the last state).
  double ZInitial() const { return z_initial_; }
  double ZFinal() const { return z_final_; }
  // The interval the mesh must span: [ZInitial(), ZFinal()], or [0, 1] when FreeFinal().
  double MeshBegin() const { return free_final_ ? 0.0 : z_initial_; }
  double MeshEnd() const { return free_final_ ? 1.0 : z_final_; }
  // `domain: [0, L]`: the index of the constant L that is the domain's end, else -1. The mesh then
  // spans [ZInitial(), value of L]; ZFinal() and MeshEnd() give L's default.
  int DomainConstant() const { return domain_constant_; }
  // The mesh's end for these constant values (L's value, or MeshEnd()).
  double MeshEnd(const std::vector<double>& constants) const;
  ControlMode GetControlMode() const { return control_mode_; }

  const std::vector<std::string>& StateNames() const { return state_names_; }
  // "lambda_<state>", in state order.
  const std::vector<std::string>& CostateNames() const { return costate_names_; }
  const std::vector<std::string>& ControlNames() const { return control_names_; }
  // Per control: H is 2 pi-periodic in it (an unbounded angle; abi.h control_periodic).
  const std::vector<bool>& ControlPeriodic() const { return control_periodic_; }
  const std::vector<std::string>& ParamNames() const { return param_names_; }
  const std::vector<std::string>& DataNames() const { return data_names_; }
  // 2n rows of M y' + n (costate rows first, then state rows).
  const std::vector<std::string>& EquationNames() const { return equation_names_; }
  // 2n + r rows of the boundary conditions.
  const std::vector<std::string>& BoundaryNames() const { return boundary_names_; }

  const std::vector<ConstantInfo>& Constants() const { return constants_; }
  std::vector<std::string> ConstantNames() const;
  std::vector<double> DefaultConstants() const;
  // Index of a constant; throws InputError "unknown constant 'masss' (did you mean 'mass'?)".
  int ConstantIndex(const std::string& name) const;
  // -1 when unknown.
  int FindConstant(const std::string& name) const;
  int DataIndex(const std::string& name) const;  // throws InputError like ConstantIndex
  int FindData(const std::string& name) const;   // -1 when unknown

  const BlockPattern& Pattern(Block block) const { return patterns_[static_cast<int>(block)]; }

 private:
  std::shared_ptr<const Plugin> plugin_;
  std::string name_, hash_, source_file_, independent_;
  int n_ = 0, m_ = 0, r_ = 0;
  bool free_final_ = false;
  double z_initial_ = 0.0, z_final_ = 1.0;
  int domain_constant_ = -1;
  ControlMode control_mode_ = ControlMode::kNone;
  std::vector<bool> control_periodic_;
  std::vector<std::string> state_names_, costate_names_, control_names_, param_names_, data_names_;
  std::vector<std::string> equation_names_, boundary_names_;
  std::vector<ConstantInfo> constants_;
  std::vector<BlockPattern> patterns_;
};

}  // namespace costate
