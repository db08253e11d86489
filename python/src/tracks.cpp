// costate.Track: a road (roads/) for the lap models: from a centre-line CSV, a segment list or an
// embedded circuit; its samples and data tables as arrays, and its quasi-steady speed profile.
// Both a Track and a SpeedProfile are accepted as `data=` of Model.solve (the same tables as
// `costate track export`, without files).
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>

#include "costate/roads/speed_profile.hpp"
#include "costate/roads/track.hpp"
#include "module.hpp"

namespace costate::python {

namespace {

struct PyTrack {
  std::shared_ptr<const Road> road;
  // The road's data tables (kappa, wL, wR) at the track's step (RoadTableOptions::step), made once.
  std::shared_ptr<const std::map<std::string, DataTable>> tables;
  const std::map<std::string, DataTable>& Tables() const { return *tables; }
};

struct PySpeedProfile {
  SpeedProfile profile;
  std::map<std::string, DataTable> Tables() const {
    return {{"V_qss", DataTable(profile.s, profile.speed, {}, "V_qss")},
            {"ax_qss", DataTable(profile.s, profile.ax, {}, "ax_qss")},
            {"ay_qss", DataTable(profile.s, profile.ay, {}, "ay_qss")}};
  }
};

PyTrack Load(const std::string& spec, const py::kwargs& fit) {
  TrackOptions options;
  double step = 1.0;
  for (const auto& [key, value] : fit) {
    const std::string k = py::str(key);
    const double v = value.cast<double>();
    if (k == "target_rms") {
      options.fit.target_rms = v;
    } else if (k == "max_error") {
      options.fit.max_error = v;
    } else if (k == "smoothing") {
      options.fit.rule = SmoothingRule::kFixed;
      options.fit.smoothing = v;
    } else if (k == "width_cutoff") {
      options.fit.width_cutoff = v;
    } else if (k == "step") {
      step = v;
    } else {
      throw py::value_error("Track: unknown option '" + k + "' (target_rms, max_error, smoothing, width_cutoff, step)");
    }
  }
  if (!(step > 0)) throw py::value_error("Track: step must be positive");
  PyTrack track;
  py::gil_scoped_release release;
  track.road = std::make_shared<const Road>(LoadRoad(spec, options));
  RoadTableOptions table_options;
  table_options.step = step;
  track.tables = std::make_shared<const std::map<std::string, DataTable>>(track.road->ToDataTables(table_options));
  return track;
}

py::dict Samples(const PyTrack& t, double step) {
  if (!(step > 0)) throw py::value_error("sample: step must be positive");
  const std::vector<RoadPoint> points = t.road->Sample(step);
  std::map<std::string, std::vector<double>> c;
  for (const RoadPoint& p : points) {
    for (auto [name, value] : {std::pair<const char*, double>{"s", p.s}, {"x", p.x}, {"y", p.y}, {"psi", p.psi},
                               {"kappa", p.kappa}, {"wL", p.width_left}, {"wR", p.width_right}, {"x_left", p.LeftX()},
                               {"y_left", p.LeftY()}, {"x_right", p.RightX()}, {"y_right", p.RightY()}})
      c[name].push_back(value);
  }
  py::dict out;
  for (const char* name : {"s", "x", "y", "psi", "kappa", "wL", "wR", "x_left", "y_left", "x_right", "y_right"})
    out[name] = ToArray(c[name]);
  return out;
}

py::dict TablesDict(const std::map<std::string, DataTable>& tables) {
  py::dict out;
  for (const auto& [name, table] : tables) out[py::str(name)] = py::make_tuple(ToArray(table.Z()), ToArray(table.Values()));
  return out;
}

}  // namespace

bool AddTrackTables(const py::handle& data, std::map<std::string, DataTable>* tables) {
  std::map<std::string, DataTable> given;
  if (py::isinstance<PyTrack>(data))
    given = data.cast<const PyTrack&>().Tables();
  else if (py::isinstance<PySpeedProfile>(data))
    given = data.cast<const PySpeedProfile&>().Tables();
  else
    return false;
  for (auto& [name, table] : given) tables->insert_or_assign(name, std::move(table));
  return true;
}

void BindTracks(py::module_& m) {
  py::class_<PySpeedProfile>(m, "SpeedProfile")
      .def_property_readonly("s", [](const PySpeedProfile& p) { return ToArray(p.profile.s); })
      .def_property_readonly("speed", [](const PySpeedProfile& p) { return ToArray(p.profile.speed); })
      .def_property_readonly("ax", [](const PySpeedProfile& p) { return ToArray(p.profile.ax); })
      .def_property_readonly("ay", [](const PySpeedProfile& p) { return ToArray(p.profile.ay); })
      .def_property_readonly("lap_time", [](const PySpeedProfile& p) { return p.profile.lap_time; })
      .def_property_readonly("start_too_fast", [](const PySpeedProfile& p) { return p.profile.start_too_fast; })
      .def("tables", [](const PySpeedProfile& p) { return TablesDict(p.Tables()); });

  py::class_<PyTrack>(m, "Track")
      .def(py::init(&Load), py::arg("spec"))
      .def_static("from_csv", &Load, py::arg("path"))
      .def_static("from_yaml", &Load, py::arg("path"))
      .def_static("embedded", [](const std::string& name) { return Load(kEmbeddedPrefix + name, py::kwargs()); },
                  py::arg("name") = kDefaultCircuitName)
      .def_static("embedded_names", &EmbeddedTrackNames)
      .def_property_readonly("name", [](const PyTrack& t) { return t.road->Name(); })
      .def_property_readonly("length", [](const PyTrack& t) { return t.road->Length(); })
      .def_property_readonly("closed", [](const PyTrack& t) { return t.road->Closed(); })
      .def_property_readonly("info", [](const PyTrack& t) { return t.road->Info().BriefReport(); })
      .def_property_readonly("s", [](const PyTrack& t) { return ToArray(t.Tables().at("kappa").Z()); })
      .def_property_readonly("kappa", [](const PyTrack& t) { return ToArray(t.Tables().at("kappa").Values()); })
      .def_property_readonly("wL", [](const PyTrack& t) { return ToArray(t.Tables().at("wL").Values()); })
      .def_property_readonly("wR", [](const PyTrack& t) { return ToArray(t.Tables().at("wR").Values()); })
      .def("sample", &Samples, py::arg("step") = 1.0)
      .def("tables", [](const PyTrack& t) { return TablesDict(t.Tables()); })
      .def(
          "qss",
          [](const PyTrack& t, double grip, double power, double drag, double top, std::optional<double> start) {
            SpeedLimits limits;
            limits.grip = grip;
            limits.power = power;
            limits.drag = drag;
            limits.top_speed = top;
            limits.start_speed = start;
            limits.Check("Track.qss");
            if (!start && !t.road->Closed())
              throw py::value_error("Track.qss: the road is open, so the lap needs its start speed (start=V)");
            const DataTable& kappa = t.Tables().at("kappa");
            return PySpeedProfile{QuasiSteadySpeed(kappa.Z(), kappa.Values(), limits)};
          },
          py::arg("grip"), py::arg("power") = std::numeric_limits<double>::infinity(), py::arg("drag") = 0.0,
          py::arg("top") = std::numeric_limits<double>::infinity(), py::arg("start") = py::none())
      .def("__repr__", [](const PyTrack& t) {
        return "<costate.Track '" + t.road->Name() + "': " + std::to_string(t.road->Length()) + " m, " +
               (t.road->Closed() ? "closed" : "open") + ">";
      });
}

}  // namespace costate::python
