// LoadRoad (roads/track.hpp): dispatch by extension and embedded names; `costate track` export
// read back the way `costate solve --data` reads it.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "costate/errors.hpp"
#include "costate/roads/track.hpp"

namespace {

std::string Temp(const std::string& name) { return std::string(COSTATE_TEST_TMP) + "/" + name; }

}  // namespace

TEST_CASE("LoadRoad: yaml, csv, embedded names and their errors", "[roads]") {
  std::ofstream(Temp("square.yml")) << "closed: true\nwidth: {left: 2, right: 2}\nsegments:\n"
                                       "  - arc: {radius: 10, angle: 360, direction: left}\n";
  CHECK(costate::LoadRoad(Temp("square.yml")).Name() == "square");
  std::ofstream(Temp("ring.csv")) << "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";
  {
    std::ofstream csv(Temp("ring.csv"), std::ios::app);
    for (int i = 0; i < 40; ++i)
      csv << 50 * std::cos(2 * M_PI * i / 40) << "," << 50 * std::sin(2 * M_PI * i / 40) << ",3,4\n";
  }
  const costate::Road ring = costate::LoadRoad(Temp("ring.csv"));
  CHECK(ring.Info().source_kind == "centre-line fit");
  CHECK(ring.Kappa(10) == Approx(0.02).epsilon(0.01));
  // Clean points: the target-error rule still smooths up to its 0.1 m RMS (the circle shrinks by
  // about that), and the widths re-expressed relative to the fitted line keep the edges in place.
  const costate::RoadPoint p = ring.At(10);
  CHECK(std::hypot(p.LeftX(), p.LeftY()) == Approx(46).margin(0.01));
  CHECK(std::hypot(p.RightX(), p.RightY()) == Approx(53).margin(0.01));

  const std::vector<std::string> names = costate::EmbeddedTrackNames();
  CHECK(std::find(names.begin(), names.end(), "costate_ring") != names.end());
  CHECK(std::find(names.begin(), names.end(), "u_curve") != names.end());
  CHECK_THROWS_WITH(costate::LoadRoad("embedded:costate_rng"), Catch::Contains("did you mean 'costate_ring'"));
  CHECK_THROWS_WITH(costate::LoadRoad("costate_ring"), Catch::Contains("embedded:costate_ring"));
  CHECK_THROWS_WITH(costate::LoadRoad(Temp("nope.yaml")), Catch::Contains("does not exist"));
  std::ofstream(Temp("track.txt")) << "x";
  CHECK_THROWS_WITH(costate::LoadRoad(Temp("track.txt")), Catch::Contains("unknown extension '.txt'"));
  // Errors inside an embedded track would name it.
  CHECK(costate::LoadRoad("embedded:costate_ring").Info().origin == "embedded:costate_ring");
}

TEST_CASE("costate track export writes tables that DataTable::FromCsv reads back", "[roads]") {
  const std::string dir = Temp("export_ring");
  std::filesystem::remove_all(dir);
  const std::string command = std::string("'") + COSTATE_CLI + "' track export embedded:costate_ring -o '" + dir +
                              "' --step 2 > '" + Temp("export.log") + "' 2>&1";
  REQUIRE(std::system(command.c_str()) == 0);
  const costate::Road road = costate::DefaultCircuit();
  costate::DataTableOptions options;
  options.column = "kappa";
  const costate::DataTable kappa = costate::DataTable::FromCsv(dir + "/kappa.csv", options);
  const costate::DataTable wl = costate::DataTable::FromCsv(dir + "/wL.csv");
  const costate::DataTable wr = costate::DataTable::FromCsv(dir + "/wR.csv");
  CHECK(kappa.End() == road.Length());  // 17 digits: the model domain can be the printed length exactly
  for (double s = 0; s < road.Length(); s += 3.7) {
    CHECK(kappa.Value(s) == Approx(road.Kappa(s)).margin(1e-10));
    CHECK(wl.Value(s) == Approx(road.WidthLeft(s)).margin(1e-10));
    CHECK(wr.Value(s) == Approx(road.WidthRight(s)).margin(1e-10));
  }
  CHECK(std::filesystem::exists(dir + "/road.csv"));
  std::ifstream log(Temp("export.log"));
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::Contains("length 3") && Catch::Contains("closure gap") && Catch::Contains("points") &&
                       Catch::Contains("model domain: [0, "));
  // A second export refuses to overwrite without --force.
  CHECK(std::system(command.c_str()) != 0);
  CHECK(std::system((std::string("'") + COSTATE_CLI + "' track export embedded:costate_ring -o '" + dir + "' --force > /dev/null").c_str()) == 0);
}

TEST_CASE("costate track show draws a PNG", "[roads]") {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    WARN("skipped: gnuplot is not installed");
    return;
  }
  const std::string png = Temp("u_curve.png");
  std::filesystem::remove(png);
  const std::string command =
      std::string("'") + COSTATE_CLI + "' track show embedded:u_curve -o '" + png + "' --profile > /dev/null 2>&1";
  REQUIRE(std::system(command.c_str()) == 0);
  REQUIRE(std::filesystem::exists(png));
  CHECK(std::filesystem::file_size(png) > 10000);
  std::ifstream in(png, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  CHECK(std::string(magic + 1, 3) == "PNG");
  CHECK(std::system((std::string("'") + COSTATE_CLI + "' track show embedded:u_curve > /dev/null 2>&1").c_str()) != 0);
}
