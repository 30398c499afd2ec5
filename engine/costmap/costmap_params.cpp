#include "costmap/costmap_params.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace lidarmap::costmap {

namespace {

// The documented keys of costmap_2d (ROS 1) and nav2_costmap_2d that have no meaning for this
// program (frames, rates, topics, ROS plumbing, 3D voxel settings), accepted and ignored. The one
// place they are listed. Scopes: the costmap level, a layer section, an observation source.
struct IgnoredKey {
  const char* scope;
  const char* key;
};
constexpr IgnoredKey kIgnoredKeys[] = {
    {"costmap", "global_frame"},
    {"costmap", "robot_base_frame"},
    {"costmap", "update_frequency"},
    {"costmap", "publish_frequency"},
    {"costmap", "transform_tolerance"},
    {"costmap", "map_topic"},
    {"costmap", "map_type"},
    {"costmap", "always_send_full_costmap"},
    {"costmap", "footprint_topic"},
    {"costmap", "use_sim_time"},
    {"costmap", "initial_transform_timeout"},
    {"costmap", "map_vis_z"},
    {"costmap", "filters"},
    {"costmap", "first_map_only"},
    {"costmap", "subscribe_to_updates"},
    {"costmap", "max_obstacle_height"},
    {"costmap", "min_obstacle_height"},
    {"costmap", "origin_z"},
    {"costmap", "z_resolution"},
    {"costmap", "z_voxels"},
    {"costmap", "unknown_threshold"},
    {"costmap", "mark_threshold"},
    {"costmap", "publish_voxel_map"},
    {"static_layer", "map_topic"},
    {"static_layer", "first_map_only"},
    {"static_layer", "subscribe_to_updates"},
    {"static_layer", "map_subscribe_transient_local"},
    {"static_layer", "transform_tolerance"},
    {"obstacle_layer", "max_obstacle_height"},
    {"obstacle_layer", "min_obstacle_height"},
    {"obstacle_layer", "transform_tolerance"},
    {"obstacle_layer", "publish_voxel_map"},
    {"obstacle_layer", "origin_z"},
    {"obstacle_layer", "z_resolution"},
    {"obstacle_layer", "z_voxels"},
    {"obstacle_layer", "unknown_threshold"},
    {"obstacle_layer", "mark_threshold"},
    {"source", "topic"},
    {"source", "sensor_frame"},
    {"source", "observation_persistence"},
    {"source", "expected_update_rate"},
    {"source", "min_obstacle_height"},
    {"source", "max_obstacle_height"},
};

// Keys that hold a costmap under them.
const std::set<std::string> kWrapperKeys = {"global_costmap", "local_costmap", "costmap"};

// yaml-cpp: a missing key of a const node is an invalid node whose IsScalar()/IsMap() throw;
// these ask IsDefined() first.
bool isScalarAt(const YAML::Node& n, const std::string& key) {
  const YAML::Node c = n[key];
  return c.IsDefined() && c.IsScalar();
}
bool isMapAt(const YAML::Node& n, const std::string& key) {
  const YAML::Node c = n[key];
  return c.IsDefined() && c.IsMap();
}

bool ignored(const char* scope, const std::string& key) {
  for (const IgnoredKey& k : kIgnoredKeys) {
    if (key == k.key && std::string(scope) == k.scope) return true;
  }
  return false;
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  return n.IsSequence() ? "a list" : "a mapping";
}

Status wrong(const std::string& key, const char* what, const YAML::Node& n) {
  return Status::failure(key + ": must be " + what + ", got " + describe(n));
}

Status readDouble(const YAML::Node& n, const std::string& key, double& out) {
  if (!n.IsScalar()) return wrong(key, "a number", n);
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) return wrong(key, "a finite number", n);
    out = v;
  } catch (const YAML::Exception&) {
    return wrong(key, "a number", n);
  }
  return Status::success();
}

Status readInt(const YAML::Node& n, const std::string& key, int& out) {
  double v = 0.0;
  if (Status s = readDouble(n, key, v); !s) return s;
  if (v != std::floor(v) || std::abs(v) > 1e9) return wrong(key, "a whole number", n);
  out = static_cast<int>(v);
  return Status::success();
}

Status readBool(const YAML::Node& n, const std::string& key, bool& out) {
  if (!n.IsScalar()) return wrong(key, "true or false", n);
  try {
    out = n.as<bool>();
  } catch (const YAML::Exception&) {
    return wrong(key, "true or false", n);
  }
  return Status::success();
}

Status readString(const YAML::Node& n, const std::string& key, std::string& out) {
  if (!n.IsScalar()) return wrong(key, "a text", n);
  out = n.Scalar();
  return Status::success();
}

// A footprint as "[[x, y], ...]" text or as a YAML list of [x, y] pairs; "[]" or an empty list
// means "use robot_radius".
Status readFootprint(const YAML::Node& n, const std::string& key, std::vector<Point2D>& out) {
  out.clear();
  if (n.IsScalar()) {
    std::string text = n.Scalar();
    std::string compact;
    for (char c : text) {
      if (c != ' ' && c != '\t') compact += c;
    }
    if (compact.empty() || compact == "[]") return Status::success();
    Result<std::vector<Point2D>> pts = parseFootprintString(text);
    if (!pts) return Status::failure(key + ": " + pts.error());
    out = *pts;
    return Status::success();
  }
  if (!n.IsSequence()) return wrong(key, "a list of [x, y] points", n);
  if (n.size() == 0) return Status::success();
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node p = n[i];
    const std::string pk = key + "[" + std::to_string(i) + "]";
    if (!p.IsSequence() || p.size() != 2) return wrong(pk, "a point [x, y]", p);
    Point2D q;
    if (Status s = readDouble(p[0], pk + ".x", q.x); !s) return s;
    if (Status s = readDouble(p[1], pk + ".y", q.y); !s) return s;
    out.push_back(q);
  }
  if (out.size() < 3) {
    return Status::failure(key + ": a footprint polygon needs at least 3 points, got " +
                           std::to_string(out.size()));
  }
  return Status::success();
}

std::optional<LayerKind> kindFromType(const std::string& type) {
  if (type.find("StaticLayer") != std::string::npos) return LayerKind::kStatic;
  if (type.find("ObstacleLayer") != std::string::npos) return LayerKind::kObstacle;
  if (type.find("VoxelLayer") != std::string::npos) return LayerKind::kObstacle;
  if (type.find("InflationLayer") != std::string::npos) return LayerKind::kInflation;
  return std::nullopt;
}

std::optional<LayerKind> kindFromName(const std::string& name) {
  if (name == "static_layer" || name == "static_map") return LayerKind::kStatic;
  if (name == "obstacle_layer" || name == "obstacles" || name == "voxel_layer") {
    return LayerKind::kObstacle;
  }
  if (name == "inflation_layer" || name == "inflation") return LayerKind::kInflation;
  return std::nullopt;
}

const char* scopeOf(LayerKind k) {
  switch (k) {
    case LayerKind::kStatic:
      return "static_layer";
    case LayerKind::kObstacle:
      return "obstacle_layer";
    case LayerKind::kInflation:
      return "inflation_layer";
  }
  return "";
}

using Setter = std::function<Status(const YAML::Node&, const std::string&)>;
using Setters = std::map<std::string, Setter>;

Setter number(double& v) {
  return [&v](const YAML::Node& n, const std::string& k) { return readDouble(n, k, v); };
}
Setter integer(int& v) {
  return [&v](const YAML::Node& n, const std::string& k) { return readInt(n, k, v); };
}
Setter boolean(bool& v) {
  return [&v](const YAML::Node& n, const std::string& k) { return readBool(n, k, v); };
}

Setters staticSetters(StaticLayerOptions& o) {
  return {{"enabled", boolean(o.enabled)},
          {"lethal_cost_threshold", integer(o.lethal_cost_threshold)},
          {"unknown_cost_value", integer(o.unknown_cost_value)},
          {"trinary_costmap", boolean(o.trinary_costmap)},
          {"track_unknown_space", boolean(o.track_unknown_space)},
          {"use_maximum", boolean(o.use_maximum)}};
}

Setters rangeSetters(ObstacleLayerOptions& o) {
  return {{"obstacle_range", number(o.obstacle_range)},
          {"obstacle_max_range", number(o.obstacle_range)},
          {"obstacle_min_range", number(o.obstacle_min_range)},
          {"raytrace_range", number(o.raytrace_range)},
          {"raytrace_max_range", number(o.raytrace_range)},
          {"raytrace_min_range", number(o.raytrace_min_range)}};
}

Setter combination(ObstacleLayerOptions& o) {
  return [&o](const YAML::Node& n, const std::string& k) {
    std::string text;
    if (Status s = readString(n, k, text); !s) return s;
    const std::optional<CombinationMethod> m = parseCombinationMethod(text);
    if (!m) return wrong(k, "0 (overwrite), 1 (maximum) or 2 (max without unknown overwrite)", n);
    o.combination_method = *m;
    return Status::success();
  };
}

Setters obstacleSetters(ObstacleLayerOptions& o) {
  Setters s = rangeSetters(o);
  s["enabled"] = boolean(o.enabled);
  s["marking"] = boolean(o.marking);
  s["clearing"] = boolean(o.clearing);
  s["inf_is_valid"] = boolean(o.inf_is_valid);
  s["footprint_clearing_enabled"] = boolean(o.footprint_clearing_enabled);
  s["combination_method"] = combination(o);
  s["track_unknown_space"] = [&o](const YAML::Node& n, const std::string& k) {
    bool v = false;
    if (Status st = readBool(n, k, v); !st) return st;
    o.track_unknown_space = v;
    return Status::success();
  };
  return s;
}

Setters inflationSetters(InflationOptions& o) {
  return {{"enabled", boolean(o.enabled)},
          {"inflation_radius", number(o.inflation_radius)},
          {"cost_scaling_factor", number(o.cost_scaling_factor)},
          {"inflate_unknown", boolean(o.inflate_unknown)},
          {"inflate_around_unknown", boolean(o.inflate_around_unknown)}};
}

// Layer keys also accepted at the costmap level (costmap_2d's pre-Hydro flat files, and nav2's
// costmap-level static keys).
Setters flatLayerSetters(CostmapParams& p) {
  Setters s;
  for (auto& [k, f] : staticSetters(p.static_layer)) {
    if (k != "enabled" && k != "track_unknown_space") s[k] = f;
  }
  for (auto& [k, f] : obstacleSetters(p.obstacle_layer)) {
    if (k != "enabled" && k != "track_unknown_space" && k != "marking" && k != "clearing") s[k] = f;
  }
  for (auto& [k, f] : inflationSetters(p.inflation_layer)) {
    if (k != "enabled") s[k] = f;
  }
  return s;
}

std::vector<std::string> splitSources(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == ' ' || c == '\t' || c == ',' || c == '[' || c == ']' || c == '"' || c == '\'') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

Status readSources(const YAML::Node& n, const std::string& key, std::vector<std::string>& out) {
  if (n.IsSequence()) {
    for (const auto& e : n) {
      if (!e.IsScalar()) return wrong(key, "source names", n);
      out.push_back(e.Scalar());
    }
    return Status::success();
  }
  if (!n.IsScalar()) return wrong(key, "source names separated by spaces", n);
  out = splitSources(n.Scalar());
  return Status::success();
}

class Parser {
 public:
  explicit Parser(LoadedCostmapParams& out) : out_(out), p_(out.params) {}

  Status parseCostmap(const YAML::Node& node) {
    if (!node.IsMap())
      return Status::failure("the costmap parameters must be a mapping of key: value");
    // Pass 1: what names the other keys.
    if (const YAML::Node plugins = node["plugins"]; plugins.IsDefined()) {
      if (Status s = readPlugins(plugins); !s) return s;
    }
    if (const YAML::Node src = node["observation_sources"]; src.IsDefined()) {
      if (Status s = readSources(src, "observation_sources", top_sources_); !s) return s;
    }
    resolvePlugins(node);
    // Pass 2: the costmap's own keys and the flat layer keys; sections are collected.
    Setters costmap = costmapSetters();
    Setters flat = flatLayerSetters(p_);
    struct Section {
      LayerKind kind;
      std::string name;
      YAML::Node node;
    };
    std::vector<Section> sections;
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      const YAML::Node& value = kv.second;
      if (!seen.insert(key).second) return Status::failure("duplicate key '" + key + "'");
      if (key == "plugins" || key == "observation_sources") continue;
      if (auto it = costmap.find(key); it != costmap.end()) {
        if (Status s = it->second(value, key); !s) return s;
        continue;
      }
      if (auto it = flat.find(key); it != flat.end()) {
        if (Status s = it->second(value, key); !s) return s;
        continue;
      }
      if (ignored("costmap", key)) continue;
      if (value.IsMap()) {
        if (isTopSource(key)) continue;  // read with the obstacle layer
        if (declared_.count(key)) {
          const std::optional<LayerKind> kind = declaredKind(key);
          if (kind) sections.push_back({*kind, key, value});
          continue;  // an unsupported plugin was reported by resolvePlugins
        }
        std::optional<LayerKind> kind = kindFromName(key);
        if (isScalarAt(value, "plugin")) kind = kindFromType(value["plugin"].Scalar());
        if (kind && !declared_.empty()) {
          out_.warnings.push_back("layer section '" + key +
                                  "' is not named in plugins and is left out");
          continue;
        }
        if (kind) {
          sections.push_back({*kind, key, value});
          continue;
        }
      }
      return Status::failure("unknown key '" + key +
                             "' (not a costmap_2d parameter, a layer named in plugins or an "
                             "observation source)");
    }
    // Pass 3: the layer sections, which win over the flat keys.
    std::set<LayerKind> configured;
    for (const Section& s : sections) {
      if (!configured.insert(s.kind).second) {
        out_.warnings.push_back("a second " + std::string(scopeOf(s.kind)) + " ('" + s.name +
                                "') is left out: this costmap has one layer of each kind");
        continue;
      }
      if (Status st = parseSection(s.kind, s.name, s.node); !st) return st;
    }
    // Pass 4: observation sources (the obstacle section's, else the costmap level's).
    if (Status s = applySources(node); !s) return s;

    if (!declared_names_.empty()) {
      p_.plugins.clear();
      std::set<LayerKind> used;
      for (const auto& [name, kind] : declared_order_) {
        if (!used.insert(kind).second) continue;
        p_.plugins.push_back(kind);
      }
    } else if (static_map_ && !*static_map_) {
      p_.plugins = {LayerKind::kObstacle, LayerKind::kInflation};
    }
    if (footprint_given_ && radius_given_ && !p_.costmap.footprint.empty()) {
      out_.warnings.push_back(
          "both footprint and robot_radius are given; the footprint is used (as costmap_2d does)");
    }
    return Status::success();
  }

 private:
  Setters costmapSetters() {
    CostmapOptions& c = p_.costmap;
    Setters s = {{"resolution", number(c.resolution)},
                 {"width", number(c.width)},
                 {"height", number(c.height)},
                 {"origin_x", number(c.origin_x)},
                 {"origin_y", number(c.origin_y)},
                 {"rolling_window", boolean(c.rolling_window)},
                 {"track_unknown_space", boolean(c.track_unknown_space)},
                 {"footprint_padding", number(c.footprint_padding)}};
    s["robot_radius"] = [this](const YAML::Node& n, const std::string& k) {
      radius_given_ = true;
      return readDouble(n, k, p_.costmap.robot_radius);
    };
    s["footprint"] = [this](const YAML::Node& n, const std::string& k) {
      footprint_given_ = true;
      return readFootprint(n, k, p_.costmap.footprint);
    };
    s["static_map"] = [this](const YAML::Node& n, const std::string& k) {
      bool v = true;
      if (Status st = readBool(n, k, v); !st) return st;
      static_map_ = v;
      return Status::success();
    };
    return s;
  }

  // ROS 1: a list of {name: ..., type: ...}; nav2: a list of names (the type is in the section).
  Status readPlugins(const YAML::Node& n) {
    if (!n.IsSequence()) return wrong("plugins", "a list of layers", n);
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node e = n[i];
      std::string name, type;
      if (e.IsScalar()) {
        name = e.Scalar();
      } else if (e.IsMap() && isScalarAt(e, "name")) {
        name = e["name"].Scalar();
        if (isScalarAt(e, "type")) type = e["type"].Scalar();
        for (const auto& kv : e) {
          const std::string k = kv.first.as<std::string>();
          if (k != "name" && k != "type") {
            return Status::failure("plugins[" + std::to_string(i) + "]: unknown key '" + k + "'");
          }
        }
      } else {
        return wrong("plugins[" + std::to_string(i) + "]", "a name or {name, type}", e);
      }
      declared_[name] = type;
      declared_names_.push_back(name);
    }
    return Status::success();
  }

  // The kind of each plugin in `plugins`, from its type (ROS 1: in the list; nav2: the section's
  // `plugin` key) or else its name; unsupported ones are reported and left out.
  void resolvePlugins(const YAML::Node& top) {
    for (const std::string& name : declared_names_) {
      std::string type = declared_[name];
      if (type.empty()) {
        if (isMapAt(top, name) && isScalarAt(top[name], "plugin")) {
          type = top[name]["plugin"].Scalar();
        }
      }
      const std::optional<LayerKind> kind = type.empty() ? kindFromName(name) : kindFromType(type);
      if (!kind) {
        out_.warnings.push_back("plugin '" + name + "'" +
                                (type.empty() ? std::string(" has no known type")
                                              : " of type '" + type + "' is not supported") +
                                " and is left out");
        continue;
      }
      declared_order_.emplace_back(name, *kind);
    }
  }

  std::optional<LayerKind> declaredKind(const std::string& name) const {
    for (const auto& [n, k] : declared_order_) {
      if (n == name) return k;
    }
    return std::nullopt;
  }

  bool isTopSource(const std::string& key) const {
    for (const std::string& s : top_sources_) {
      if (s == key) return true;
    }
    return false;
  }

  Status parseSection(LayerKind kind, const std::string& name, const YAML::Node& node) {
    Setters setters;
    switch (kind) {
      case LayerKind::kStatic:
        setters = staticSetters(p_.static_layer);
        break;
      case LayerKind::kObstacle:
        setters = obstacleSetters(p_.obstacle_layer);
        break;
      case LayerKind::kInflation:
        setters = inflationSetters(p_.inflation_layer);
        break;
    }
    const char* scope = scopeOf(kind);
    if (kind == LayerKind::kObstacle) {
      obstacle_section_ = node;
      if (const YAML::Node src = node["observation_sources"]; src.IsDefined()) {
        section_sources_.clear();
        if (Status s = readSources(src, name + ".observation_sources", section_sources_); !s) {
          return s;
        }
        section_has_sources_ = true;
      }
    }
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      const std::string path = name + "." + key;
      if (key == "plugin") continue;  // its type, read above
      if (auto it = setters.find(key); it != setters.end()) {
        if (Status s = it->second(kv.second, path); !s) return s;
        continue;
      }
      if (ignored(scope, key)) continue;
      if (kind == LayerKind::kObstacle && key == "observation_sources") continue;
      if (kind == LayerKind::kObstacle && kv.second.IsMap() &&
          std::find(section_sources_.begin(), section_sources_.end(), key) !=
              section_sources_.end()) {
        continue;  // a source, read below
      }
      return Status::failure("unknown key '" + path + "'");
    }
    return Status::success();
  }

  Status applySources(const YAML::Node& top) {
    const std::vector<std::string>& names = section_has_sources_ ? section_sources_ : top_sources_;
    bool applied = false;
    for (const std::string& src : names) {
      YAML::Node node;
      if (section_has_sources_ && isMapAt(obstacle_section_, src)) {
        node = obstacle_section_[src];
      } else if (isMapAt(top, src)) {
        node = top[src];
      } else {
        return Status::failure("observation source '" + src +
                               "' is named in observation_sources "
                               "but has no section");
      }
      ObstacleLayerOptions o = p_.obstacle_layer;
      std::string data_type;
      Setters s = rangeSetters(o);
      s["marking"] = boolean(o.marking);
      s["clearing"] = boolean(o.clearing);
      s["inf_is_valid"] = boolean(o.inf_is_valid);
      s["data_type"] = [&data_type](const YAML::Node& n, const std::string& k) {
        return readString(n, k, data_type);
      };
      for (const auto& kv : node) {
        const std::string key = kv.first.as<std::string>();
        const std::string path = src + "." + key;
        if (auto it = s.find(key); it != s.end()) {
          if (Status st = it->second(kv.second, path); !st) return st;
          continue;
        }
        if (ignored("source", key)) continue;
        return Status::failure("unknown key '" + path + "'");
      }
      if (applied) {
        out_.warnings.push_back("observation source '" + src +
                                "' is not used: the obstacle layer takes the laser's scans, "
                                "configured from the first LaserScan source");
        continue;
      }
      if (!data_type.empty() && data_type != "LaserScan") {
        out_.warnings.push_back("observation source '" + src + "' has data_type " + data_type +
                                "; its settings are used for the laser's scans");
      }
      p_.obstacle_layer = o;
      applied = true;
    }
    return Status::success();
  }

  LoadedCostmapParams& out_;
  CostmapParams& p_;
  std::map<std::string, std::string> declared_;  // plugin name -> type ("" when not given)
  std::vector<std::string> declared_names_;
  std::vector<std::pair<std::string, LayerKind>> declared_order_;
  std::vector<std::string> top_sources_;
  std::vector<std::string> section_sources_;
  bool section_has_sources_ = false;
  YAML::Node obstacle_section_;
  std::optional<bool> static_map_;
  bool radius_given_ = false;
  bool footprint_given_ = false;
};

// The node that holds the costmap's keys.
Result<YAML::Node> findCostmapNode(const YAML::Node& root, const std::string& section) {
  YAML::Node node = root;
  std::string last = section;
  if (!section.empty()) {
    if (!root.IsMap() || !root[section].IsDefined()) {
      return Result<YAML::Node>::failure("no section '" + section + "' in the file");
    }
    node = root[section];
  } else if (root.IsMap()) {
    std::vector<std::string> wrappers;
    for (const auto& kv : root) {
      const std::string k = kv.first.as<std::string>();
      if (kWrapperKeys.count(k)) wrappers.push_back(k);
    }
    if (wrappers.size() == 1 && root.size() == 1) {
      last = wrappers[0];
      node = root[last];
    } else if (!wrappers.empty()) {
      std::string list;
      for (const std::string& w : wrappers) list += (list.empty() ? "" : ", ") + w;
      return Result<YAML::Node>::failure(
          "the file holds more than one costmap or other "
          "sections next to " +
          list + "; choose the section to read");
    }
  }
  // nav2: <name>: <name>: ros__parameters: {...}
  for (int depth = 0; depth < 3 && node.IsMap() && node.size() == 1; ++depth) {
    const std::string k = node.begin()->first.as<std::string>();
    if (k != "ros__parameters" && k != last) break;
    node = node[k];
  }
  return node;
}

// The shortest text that reads back as the same double (locale-independent), as a plain scalar.
std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

Status validate(const CostmapParams& p) {
  if (Status s = validate(p.costmap); !s) return s;
  if (Status s = validate(p.static_layer); !s) return Status::failure("static_layer." + s.error());
  if (Status s = validate(p.obstacle_layer); !s) {
    return Status::failure("obstacle_layer." + s.error());
  }
  if (Status s = validate(p.inflation_layer); !s) {
    return Status::failure("inflation_layer." + s.error());
  }
  return Status::success();
}

Result<LoadedCostmapParams> parseCostmapParams(const std::string& yaml_text,
                                               const std::string& section) {
  using R = Result<LoadedCostmapParams>;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return R::failure(std::string("malformed YAML: ") + e.what());
  }
  LoadedCostmapParams out;
  if (root.IsNull() && section.empty()) return out;
  Result<YAML::Node> node = findCostmapNode(root, section);
  if (!node) return R::failure(node.error());
  if (node->IsNull()) return out;
  try {
    Parser parser(out);
    if (Status s = parser.parseCostmap(*node); !s) return R::failure(s.error());
  } catch (const YAML::Exception& e) {
    return R::failure(std::string("malformed costmap parameters: ") + e.what());
  }
  if (Status s = validate(out.params); !s) return R::failure(s.error());
  return out;
}

Result<LoadedCostmapParams> loadCostmapParams(const std::string& path, const std::string& section) {
  std::ifstream in(path);
  if (!in) return Result<LoadedCostmapParams>::failure("cannot open costmap parameters " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  Result<LoadedCostmapParams> r = parseCostmapParams(ss.str(), section);
  if (!r) return Result<LoadedCostmapParams>::failure(path + ": " + r.error());
  return r;
}

std::string formatCostmapParams(const CostmapParams& p) {
  YAML::Emitter e;
  const CostmapOptions& c = p.costmap;
  e << YAML::BeginMap;
  e << YAML::Key << "resolution" << YAML::Value << shortest(c.resolution);
  e << YAML::Key << "width" << YAML::Value << shortest(c.width);
  e << YAML::Key << "height" << YAML::Value << shortest(c.height);
  e << YAML::Key << "origin_x" << YAML::Value << shortest(c.origin_x);
  e << YAML::Key << "origin_y" << YAML::Value << shortest(c.origin_y);
  e << YAML::Key << "rolling_window" << YAML::Value << c.rolling_window;
  e << YAML::Key << "track_unknown_space" << YAML::Value << c.track_unknown_space;
  if (c.footprint.empty()) {
    e << YAML::Key << "robot_radius" << YAML::Value << shortest(c.robot_radius);
  } else {
    e << YAML::Key << "footprint" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const Point2D& q : c.footprint)
      e << YAML::Flow << YAML::BeginSeq << shortest(q.x) << shortest(q.y) << YAML::EndSeq;
    e << YAML::EndSeq;
  }
  e << YAML::Key << "footprint_padding" << YAML::Value << shortest(c.footprint_padding);
  e << YAML::Key << "plugins" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (LayerKind k : p.plugins) e << scopeOf(k);
  e << YAML::EndSeq;

  auto used = [&](LayerKind k) {
    return std::find(p.plugins.begin(), p.plugins.end(), k) != p.plugins.end();
  };
  const StaticLayerOptions& s = p.static_layer;
  if (used(LayerKind::kStatic)) {
    e << YAML::Key << "static_layer" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "plugin" << YAML::Value << "nav2_costmap_2d::StaticLayer";
    e << YAML::Key << "enabled" << YAML::Value << s.enabled;
    e << YAML::Key << "lethal_cost_threshold" << YAML::Value << s.lethal_cost_threshold;
    e << YAML::Key << "unknown_cost_value" << YAML::Value << s.unknown_cost_value;
    e << YAML::Key << "trinary_costmap" << YAML::Value << s.trinary_costmap;
    e << YAML::Key << "track_unknown_space" << YAML::Value << s.track_unknown_space;
    e << YAML::Key << "use_maximum" << YAML::Value << s.use_maximum;
    e << YAML::EndMap;
  }

  const ObstacleLayerOptions& o = p.obstacle_layer;
  if (used(LayerKind::kObstacle)) {
    e << YAML::Key << "obstacle_layer" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "plugin" << YAML::Value << "nav2_costmap_2d::ObstacleLayer";
    e << YAML::Key << "enabled" << YAML::Value << o.enabled;
    e << YAML::Key << "obstacle_range" << YAML::Value << shortest(o.obstacle_range);
    e << YAML::Key << "obstacle_min_range" << YAML::Value << shortest(o.obstacle_min_range);
    e << YAML::Key << "raytrace_range" << YAML::Value << shortest(o.raytrace_range);
    e << YAML::Key << "raytrace_min_range" << YAML::Value << shortest(o.raytrace_min_range);
    e << YAML::Key << "marking" << YAML::Value << o.marking;
    e << YAML::Key << "clearing" << YAML::Value << o.clearing;
    e << YAML::Key << "inf_is_valid" << YAML::Value << o.inf_is_valid;
    e << YAML::Key << "footprint_clearing_enabled" << YAML::Value << o.footprint_clearing_enabled;
    e << YAML::Key << "combination_method" << YAML::Value
      << formatCombinationMethod(o.combination_method);
    if (o.track_unknown_space) {
      e << YAML::Key << "track_unknown_space" << YAML::Value << *o.track_unknown_space;
    }
    e << YAML::EndMap;
  }

  const InflationOptions& f = p.inflation_layer;
  if (used(LayerKind::kInflation)) {
    e << YAML::Key << "inflation_layer" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "plugin" << YAML::Value << "nav2_costmap_2d::InflationLayer";
    e << YAML::Key << "enabled" << YAML::Value << f.enabled;
    e << YAML::Key << "inflation_radius" << YAML::Value << shortest(f.inflation_radius);
    e << YAML::Key << "cost_scaling_factor" << YAML::Value << shortest(f.cost_scaling_factor);
    e << YAML::Key << "inflate_unknown" << YAML::Value << f.inflate_unknown;
    e << YAML::Key << "inflate_around_unknown" << YAML::Value << f.inflate_around_unknown;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::vector<std::string> ignoredCostmapKeys() {
  std::vector<std::string> out;
  for (const IgnoredKey& k : kIgnoredKeys) out.push_back(std::string(k.scope) + "." + k.key);
  return out;
}

CostmapParams labRobotCostmapParams() {
  CostmapParams p;
  p.costmap.footprint = labRobotPolygon();
  p.inflation_layer.inflation_radius = 0.2;
  return p;
}

std::unique_ptr<LayeredCostmap> buildLayeredCostmap(const CostmapParams& params) {
  auto costmap = std::make_unique<LayeredCostmap>(params.costmap);
  for (LayerKind k : params.plugins) {
    switch (k) {
      case LayerKind::kStatic:
        costmap->addLayer(std::make_shared<StaticLayer>(params.static_layer));
        break;
      case LayerKind::kObstacle:
        costmap->addLayer(std::make_shared<ObstacleLayer>(params.obstacle_layer));
        break;
      case LayerKind::kInflation:
        costmap->addLayer(std::make_shared<InflationLayer>(params.inflation_layer));
        break;
    }
  }
  return costmap;
}

}  // namespace lidarmap::costmap
