#include "slam/mapper_registry.h"

#include "slam/mappers/hector_adapter.h"
#include "slam/mappers/odometry_adapter.h"
#include "slam/mappers/rbpf_adapter.h"

namespace lidarmap::slam {

MapperRegistry& MapperRegistry::global() {
  static MapperRegistry registry;
  return registry;
}

MapperRegistry::MapperRegistry() {
  // The built-in mappers, one line each; their order is the order of menus and --help.
  add(hectorMapperType());
  add(rbpfMapperType());
  add(odometryMapperType());
}

Status MapperRegistry::add(MapperType type) {
  if (type.name.empty() || !type.defaults || !type.make)
    return Status::failure("a mapper needs a name, defaults and a make function");
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& t : types_)
    if (t->name == type.name) return Status::failure("a mapper '" + type.name + "' exists");
  types_.push_back(std::make_unique<const MapperType>(std::move(type)));
  return Status::success();
}

const MapperType* MapperRegistry::find(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& t : types_)
    if (t->name == name) return t.get();
  return nullptr;
}

std::vector<const MapperType*> MapperRegistry::types() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<const MapperType*> out;
  for (const auto& t : types_) out.push_back(t.get());
  return out;
}

std::vector<std::string> MapperRegistry::names() const {
  std::vector<std::string> out;
  for (const MapperType* t : types()) out.push_back(t->name);
  return out;
}

std::string MapperRegistry::namesText() const {
  const std::vector<std::string> n = names();
  std::string out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (i > 0) out += i + 1 == n.size() ? " or " : ", ";
    out += n[i];
  }
  return out;
}

Result<MapperConfig> MapperRegistry::defaults(const std::string& name) const {
  const MapperType* t = find(name);
  if (!t)
    return Result<MapperConfig>::failure("unknown mapper '" + name + "' (" + namesText() + ")");
  return MapperConfig(t->name, t->defaults());
}

Result<MapperConfig> MapperRegistry::load(const std::string& name,
                                          const std::string& yaml_path) const {
  Result<MapperConfig> c = defaults(name);
  if (!c || yaml_path.empty()) return c;
  if (Status s = c->options().load(yaml_path); !s) return Result<MapperConfig>::failure(s.error());
  return c;
}

Result<std::unique_ptr<Mapper>> MapperRegistry::make(const MapperConfig& config) const {
  using R = Result<std::unique_ptr<Mapper>>;
  if (config.empty()) return R::failure("no mapper chosen");
  const MapperType* t = find(config.name());
  if (!t) return R::failure("unknown mapper '" + config.name() + "' (" + namesText() + ")");
  if (Status s = config.options().validate(); !s) return R::failure(t->name + ": " + s.error());
  std::unique_ptr<Mapper> mapper = t->make(config.options());
  if (!mapper) return R::failure(t->name + ": the options are another mapper's");
  return R(std::move(mapper));
}

}  // namespace lidarmap::slam
