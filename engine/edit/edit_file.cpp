#include "edit/edit_file.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "common/pending_file.h"
#include "common/yaml_options.h"

namespace lidarmap::edit {

namespace {

std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool needsValue(EditKind k) {
  return k == EditKind::kPaintPolygon || k == EditKind::kPaintLine || k == EditKind::kFill;
}

}  // namespace

std::string formatEdits(const MapEdits& edits) {
  std::ostringstream y;
  y << "# LidarMap map edits: applied in order to the raw map, each in the frame the ones before "
       "it leave\n";
  y << "speed_limit_type: "
    << (edits.speedLimitType() == SpeedLimitType::kPercent ? "percent" : "absolute") << "\n";
  y << "edits:" << (edits.empty() ? " []" : "") << "\n";
  for (const MapEdit& e : edits.edits()) {
    y << "  - {kind: " << editKindName(e.kind);
    if (needsValue(e.kind)) y << ", value: " << static_cast<int>(e.value);
    if (e.kind == EditKind::kRotate) y << ", angle: " << exact(e.angle);
    if (e.kind == EditKind::kSpeedZone) y << ", speed: " << exact(e.speed);
    if (e.kind != EditKind::kRotate) {
      y << ", points: [";
      for (std::size_t k = 0; k < e.points.size(); ++k)
        y << (k ? ", " : "") << "[" << exact(e.points[k].x) << ", " << exact(e.points[k].y) << "]";
      y << "]";
    }
    y << "}\n";
  }
  return y.str();
}

Result<MapEdits> parseEdits(const std::string& text) {
  using R = Result<MapEdits>;
  MapEdits out;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return R::failure("map edits: the file is not a YAML map");
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (key != "speed_limit_type" && key != "edits")
        return R::failure("map edits: unknown key '" + key + "'");
    }
    if (root["speed_limit_type"]) {
      const std::string t = root["speed_limit_type"].as<std::string>();
      if (t == "percent") {
        out.setSpeedLimitType(SpeedLimitType::kPercent);
      } else if (t == "absolute") {
        out.setSpeedLimitType(SpeedLimitType::kAbsolute);
      } else {
        return R::failure("map edits: speed_limit_type must be percent or absolute, not '" + t + "'");
      }
    }
    const YAML::Node list = root["edits"];
    if (!list) return R::failure("map edits: no 'edits' list");
    if (!list.IsSequence()) return R::failure("map edits: 'edits' is not a list");
    std::size_t n = 0;
    for (const YAML::Node& node : list) {
      ++n;
      const std::string where = "map edits: edit " + std::to_string(n);
      if (!node.IsMap()) return R::failure(where + " is not a map");
      if (!node["kind"]) return R::failure(where + ": no kind");
      MapEdit e;
      const std::string kind = node["kind"].as<std::string>();
      if (!parseEditKind(kind, &e.kind)) return R::failure(where + ": unknown kind '" + kind + "'");
      std::set<std::string> allowed = {"kind"};
      if (needsValue(e.kind)) allowed.insert("value");
      if (e.kind == EditKind::kRotate) allowed.insert("angle");
      if (e.kind == EditKind::kSpeedZone) allowed.insert("speed");
      if (e.kind != EditKind::kRotate) allowed.insert("points");
      for (const auto& kv : node) {
        const std::string key = kv.first.as<std::string>();
        if (!allowed.count(key)) return R::failure(where + " (" + kind + "): unknown key '" + key + "'");
      }
      for (const std::string& key : allowed) {
        if (!node[key]) return R::failure(where + " (" + kind + "): '" + key + "' is missing");
      }
      if (node["value"]) e.value = static_cast<int8_t>(node["value"].as<int>());
      if (node["angle"]) e.angle = node["angle"].as<double>();
      if (node["speed"]) e.speed = node["speed"].as<double>();
      if (node["points"]) {
        for (const YAML::Node& p : node["points"]) {
          if (!p.IsSequence() || p.size() != 2) return R::failure(where + ": a point is not [x, y]");
          e.points.push_back({p[0].as<double>(), p[1].as<double>()});
        }
      }
      if (Status s = out.push(e); !s) return R::failure(where + ": " + s.error());
    }
  } catch (const YAML::Exception& ex) {
    return R::failure(std::string("map edits: ") + ex.what());
  }
  return R(std::move(out));
}

std::string editsPathFor(const std::string& map_yaml) {
  const std::filesystem::path p(map_yaml);
  return (p.parent_path() / p.stem()).string() + ".edits.yaml";
}

Status saveEdits(const MapEdits& edits, const std::string& path) {
  PendingFile f;
  if (Status s = f.write(path, formatEdits(edits)); !s) return s;
  return f.commit();
}

Result<MapEdits> loadEdits(const std::string& path) {
  return loadOptionsFile<MapEdits>(path, &parseEdits);
}

}  // namespace lidarmap::edit
