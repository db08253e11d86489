// The solve settings of a model file (mesh, continuation, default data tables): read without
// deriving anything, for the numeric side. docs/model-format.md documents them.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>

#include "costate/symbolic/generator.hpp"
#include "symbolic_util.hpp"

namespace costate::symbolic {

namespace {

struct SettingsReader {
  std::string file;
  [[noreturn]] void Fail(const YAML::Node& n, const std::string& message) const {
    throw ModelError(file, n.Mark().line + 1, n.Mark().column + 1, message);
  }
  double Number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) Fail(n, what + " must be a number");
    char* end = nullptr;
    double v = std::strtod(n.Scalar().c_str(), &end);
    if (end == n.Scalar().c_str() || *end != '\0' || !std::isfinite(v)) Fail(n, what + " must be a number, got '" + n.Scalar() + "'");
    return v;
  }
  int Count(const YAML::Node& n, const std::string& what) const {
    double v = Number(n, what);
    if (v < 1 || v != std::floor(v) || v > 1e8) Fail(n, what + " must be a positive integer");
    return static_cast<int>(v);
  }
  void Keys(const YAML::Node& n, const std::vector<std::string>& allowed, const std::string& where) const {
    if (!n.IsMap()) Fail(n, where + " must be a mapping");
    for (auto it = n.begin(); it != n.end(); ++it) {
      std::string key = it->first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        Fail(it->first, "unknown key '" + key + "' in " + where + DidYouMean(key, allowed));
    }
  }
  void Grading(const YAML::Node& n, double& grading, std::string& ends) const {
    if (n["grading"]) {
      grading = Number(n["grading"], "grading");
      if (!(grading >= 0 && grading < 1)) Fail(n["grading"], "grading must be in [0, 1)");
    }
    if (n["grading_ends"]) {
      ends = n["grading_ends"].as<std::string>();
      if (ends != "both" && ends != "initial" && ends != "final")
        Fail(n["grading_ends"], "grading_ends must be both, initial or final");
    }
  }
};

}  // namespace

namespace {

ModelSettings ReadSettingsSections(const std::string& model_path) {
  SettingsReader r{model_path};
  YAML::Node root;
  {
    const std::string text = ReadFileOrThrow(model_path);
    CheckModelText(model_path, text);
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw ModelError(model_path, e.mark.line + 1, e.mark.column + 1, "YAML syntax error: " + e.msg);
    }
    if (!root.IsMap())
      throw ModelError(model_path, root.Mark().line + 1, root.Mark().column + 1,
                       "a model file must be a YAML mapping of sections (name:, states:, ...)");
  }
  ModelSettings s;
  if (root["name"] && root["name"].IsScalar()) s.name = root["name"].Scalar();
  if (YAML::Node mesh = root["mesh"]) {
    r.Keys(mesh, {"intervals", "grading", "grading_ends", "segments"}, "'mesh'");
    if (mesh["intervals"]) s.mesh.intervals = r.Count(mesh["intervals"], "mesh intervals");
    r.Grading(mesh, s.mesh.grading, s.mesh.grading_ends);
    if (YAML::Node segs = mesh["segments"]) {
      if (!segs.IsSequence() || segs.size() == 0) r.Fail(segs, "'segments' must be a non-empty list of {to:, intervals:}");
      double last = -INFINITY;
      for (const auto& seg : segs) {
        r.Keys(seg, {"to", "intervals", "grading", "grading_ends"}, "a mesh segment");
        if (!seg["to"] || !seg["intervals"]) r.Fail(seg, "a mesh segment needs to: and intervals:");
        MeshSegmentSetting m;
        m.to = r.Number(seg["to"], "segment end 'to'");
        if (!(m.to > last)) r.Fail(seg["to"], "mesh segments must have increasing 'to'");
        last = m.to;
        m.intervals = r.Count(seg["intervals"], "segment intervals");
        r.Grading(seg, m.grading, m.grading_ends);
        s.mesh.segments.push_back(m);
      }
    }
  }
  if (YAML::Node cont = root["continuation"]) {
    if (!cont.IsSequence()) r.Fail(cont, "'continuation' must be a list of phases {name:, blend: {CONSTANT: [start, end]}}");
    for (const auto& phase : cont) {
      r.Keys(phase, {"name", "blend", "step"}, "a continuation phase");
      ContinuationPhaseSetting p;
      p.name = phase["name"] ? phase["name"].as<std::string>() : "phase " + std::to_string(s.continuation.size() + 1);
      if (phase["step"]) {
        p.step = r.Number(phase["step"], "step");
        if (!(p.step > 0 && p.step <= 1)) r.Fail(phase["step"], "a phase's step (its first step in s) must be in (0, 1]");
      }
      YAML::Node blend = phase["blend"];
      if (!blend || !blend.IsMap()) r.Fail(phase, "a continuation phase needs blend: {CONSTANT: [start, end], ...}");
      for (auto it = blend.begin(); it != blend.end(); ++it) {
        ContinuationBlend b;
        b.constant = it->first.as<std::string>();
        YAML::Node v = it->second;
        if (v.IsSequence() && v.size() == 2) {
          b.start = r.Number(v[0], "blend start");
          b.end = r.Number(v[1], "blend end");
          b.geometric = b.start > 0 && b.end > 0 && std::max(b.start, b.end) >= 10 * std::min(b.start, b.end);
        } else if (v.IsMap()) {
          r.Keys(v, {"from", "to", "geometric"}, "a blend");
          if (!v["from"] || !v["to"]) r.Fail(v, "a blend is [start, end] or {from:, to:, geometric:}");
          b.start = r.Number(v["from"], "from");
          b.end = r.Number(v["to"], "to");
          bool geometric = false;
          if (v["geometric"] && !(v["geometric"].IsScalar() && YAML::convert<bool>::decode(v["geometric"], geometric)))
            r.Fail(v["geometric"], "'geometric' must be true or false");
          b.geometric = geometric;
          if (b.geometric && !(b.start > 0 && b.end > 0)) r.Fail(v, "a geometric blend needs positive values");
        } else {
          r.Fail(v, "a blend is [start, end] or {from:, to:, geometric:}");
        }
        p.blends.push_back(b);
      }
      s.continuation.push_back(p);
    }
  }
  if (YAML::Node data = root["data"]; data && data.IsMap()) {
    for (auto it = data.begin(); it != data.end(); ++it) {
      DataSetting d;
      d.name = it->first.as<std::string>();
      if (it->second.IsMap()) {
        r.Keys(it->second, {"file", "interpolation"}, "data function '" + d.name + "'");
        if (it->second["file"]) d.file = it->second["file"].as<std::string>();
        if (it->second["interpolation"]) d.interpolation = it->second["interpolation"].as<std::string>();
        if (!d.interpolation.empty() && d.interpolation != "linear" && d.interpolation != "spline")
          r.Fail(it->second["interpolation"], "interpolation must be linear or spline");
      }
      s.data.push_back(d);
    }
  }
  return s;
}

}  // namespace

ModelSettings ReadSettings(const std::string& model_path) {
  try {
    return ReadSettingsSections(model_path);
  } catch (const YAML::Exception& e) {  // a node of another kind than the reader expects
    throw ModelError(model_path, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.column + 1, "unexpected YAML structure: " + e.msg);
  }
}

}  // namespace costate::symbolic
