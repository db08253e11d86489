#include <catch2/catch.hpp>
#include <fstream>

#include "costate/loader.hpp"
#include "test_support.hpp"

using costate::Plugin;
using costate::PluginError;

namespace {

std::string LoadError(const std::string& path, const std::string& hash = "") {
  try {
    Plugin::Load(path, hash);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "(loaded)";
}

std::string ValidateError(const costate_model& model) {
  try {
    costate::ValidateModel(model, "memory");
  } catch (const PluginError& e) {
    return e.what();
  }
  return "(valid)";
}

}  // namespace

TEST_CASE("a well-formed plugin loads and exposes its table", "[plugin][loader]") {
  Plugin plugin = Plugin::Load(COSTATE_FIXTURE_DADEBO, "dadebo-fixture-1");
  const costate_model& m = plugin.Model();
  CHECK(std::string(m.name) == "dadebo");
  CHECK(m.n_states == 1);
  CHECK(m.n_controls == 1);
  CHECK(plugin.Path() == COSTATE_FIXTURE_DADEBO);

  // Movable, and the table stays valid through the move.
  Plugin moved = std::move(plugin);
  CHECK(std::string(moved.Model().name) == "dadebo");
  Plugin other = Plugin::Load(COSTATE_FIXTURE_DADEBO_NEWTON);
  other = std::move(moved);
  CHECK(other.Model().control_mode == COSTATE_CONTROLS_CLOSED_FORM);
  static_assert(!std::is_copy_constructible<Plugin>::value, "Plugin must not be copyable");
}

TEST_CASE("every loader rejection names the file and the reason", "[plugin][loader]") {
  SECTION("missing file") {
    CHECK(LoadError("/nonexistent/model.so") == "cannot load plugin '/nonexistent/model.so': no such file");
  }
  SECTION("dlopen failure carries dlerror's text") {
    const std::string path = costate_test::TmpPath("not_a_plugin.so");
    std::ofstream(path) << std::string(256, '#') << "\n";  // longer than an ELF header, so dlopen reads it
    const std::string msg = LoadError(path);
    CHECK_THAT(msg, Catch::StartsWith("cannot load plugin '" + path + "': "));
    CHECK_THAT(msg, Catch::Contains("invalid ELF header"));
  }
  SECTION("missing entry symbol") {
    const std::string path = COSTATE_FIXTURE_DADEBO_NO_ENTRY;
    CHECK(LoadError(path) == "plugin '" + path +
                                 "' does not export costate_model_entry_v1: it is not a costate plugin of ABI version 1");
  }
  SECTION("wrong ABI version") {
    const std::string path = COSTATE_FIXTURE_DADEBO_BAD_ABI;
    CHECK(LoadError(path) == "plugin '" + path + "' has ABI version 7, this costate expects 1: regenerate it");
  }
  SECTION("short struct_size") {
    const std::string path = COSTATE_FIXTURE_DADEBO_SHORT_STRUCT;
    const std::string size = std::to_string(sizeof(costate_model));
    const std::string shorter = std::to_string(sizeof(costate_model) - 8);
    CHECK(LoadError(path) == "plugin '" + path + "' has struct_size " + shorter + ", this costate expects at least " +
                                 size + ": regenerate it");
  }
  SECTION("a NULL function the dimensions require") {
    const std::string path = COSTATE_FIXTURE_DADEBO_NULL_DG_DU;
    CHECK(LoadError(path) == "plugin '" + path + "' does not define eval_dg_du, which its 1 control(s) require");
  }
  SECTION("stale hash") {
    const std::string path = COSTATE_FIXTURE_DADEBO;
    CHECK(LoadError(path, "0123abcd") ==
          "plugin '" + path + "' is stale: expected hash 0123abcd, found dadebo-fixture-1: regenerate it");
  }
}

TEST_CASE("ValidateModel checks pointers, names and patterns of any table", "[plugin][loader]") {
  Plugin plugin = Plugin::Load(COSTATE_FIXTURE_DADEBO);
  const costate_model& good = plugin.Model();
  CHECK(ValidateError(good) == "(valid)");

  costate_model m = good;
  SECTION("eval_u_closed is required in closed form") {
    m.eval_u_closed = nullptr;
    CHECK(ValidateError(m) ==
          "plugin 'memory' does not define eval_u_closed, which control_mode COSTATE_CONTROLS_CLOSED_FORM requires");
  }
  SECTION("eval_u_closed is optional with Newton controls") {
    m.eval_u_closed = nullptr;
    m.control_mode = COSTATE_CONTROLS_NEWTON;
    CHECK(ValidateError(m) == "(valid)");
  }
  SECTION("control evaluators are not needed without controls") {
    m.n_controls = 0;
    m.control_mode = COSTATE_CONTROLS_NONE;
    m.eval_g = nullptr;
    m.eval_dg_du = nullptr;
    m.eval_u_closed = nullptr;
    m.dn_du.cols = 0;
    m.dn_du.nnz = 0;
    m.dg_dy.rows = 0;
    m.dg_dy.nnz = 0;
    m.dg_du = costate_pattern{0, 0, 0, nullptr, nullptr};
    CHECK(ValidateError(m) == "(valid)");
  }
  SECTION("always-required members") {
    m.eval_bc = nullptr;
    CHECK(ValidateError(m) == "plugin 'memory' does not define eval_bc, which every model requires");
  }
  SECTION("parameters need their evaluators") {
    m.n_params = 1;
    CHECK_THAT(ValidateError(m), Catch::Contains("does not define eval_bc_rho, which its 1 boundary parameter(s) require"));
  }
  SECTION("pattern size") {
    m.dn_dy.rows = 3;
    CHECK(ValidateError(m) == "plugin 'memory' has pattern dn_dy of size 3 x 2, expected 2 x 2");
  }
  SECTION("pattern order") {
    static const int32_t row[] = {0, 1}, col[] = {1, 0};
    m.M.row = row;
    m.M.col = col;
    CHECK(ValidateError(m) ==
          "plugin 'memory' has pattern M entry 1 (row 1, col 0) out of compressed-column order or duplicated");
  }
  SECTION("pattern range") {
    static const int32_t row[] = {2}, col[] = {0};
    m.dn_dy.row = row;
    m.dn_dy.col = col;
    CHECK(ValidateError(m) == "plugin 'memory' has pattern dn_dy entry 0 (row 2, col 0) out of range");
  }
  SECTION("names") {
    static const char* const names[] = {"costate x", nullptr};
    m.equation_names = names;
    CHECK(ValidateError(m) == "plugin 'memory' has an empty equation_names[1]");
  }
  SECTION("constant kinds") {
    static const int32_t kinds[] = {0, 0, 0, 0, 0, 0, 9};
    m.constant_kinds = kinds;
    CHECK(ValidateError(m) == "plugin 'memory' has constant 'fixed_final' of unknown kind 9");
  }
  SECTION("abi version first") {
    m.abi_version = 2;
    m.eval_bc = nullptr;
    CHECK(ValidateError(m) == "plugin 'memory' has ABI version 2, this costate expects 1: regenerate it");
  }
}
