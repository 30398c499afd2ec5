#include "session/mapper_settings.h"

namespace lidarmap::session {

slam::MapperConfig* MapperSettings::find(const std::string& name) {
  for (slam::MapperConfig& c : configs)
    if (c.name() == name && !c.empty()) return &c;
  return nullptr;
}

const slam::MapperConfig* MapperSettings::find(const std::string& name) const {
  for (const slam::MapperConfig& c : configs)
    if (c.name() == name && !c.empty()) return &c;
  return nullptr;
}

double MapperSettings::resolution() const {
  const slam::MapperConfig* c = current();
  return c ? c->options().resolution() : 0.0;
}

void MapperSettings::setResolution(double metres) {
  for (slam::MapperConfig& c : configs)
    if (!c.empty()) c.options().setResolution(metres);
}

MapperSettings defaultMapperSettings(const std::string& mapper) {
  MapperSettings s;
  s.mapper = mapper;
  return normalized(std::move(s));
}

MapperSettings settingsFor(slam::MapperConfig config) {
  MapperSettings s;
  s.mapper = config.name();
  s.configs.push_back(std::move(config));
  return s;
}

MapperSettings normalized(MapperSettings settings) {
  const slam::MapperRegistry& registry = slam::MapperRegistry::global();
  for (const slam::MapperType* t : registry.types()) {
    if (!settings.find(t->name)) settings.configs.emplace_back(t->name, t->defaults());
  }
  if (const slam::MapperConfig* c = settings.current())
    settings.setResolution(c->options().resolution());
  return settings;
}

Status validate(const MapperSettings& settings) {
  const slam::MapperRegistry& registry = slam::MapperRegistry::global();
  if (!registry.find(settings.mapper))
    return Status::failure("unknown mapper '" + settings.mapper + "' (" + registry.namesText() +
                           ")");
  for (const slam::MapperConfig& c : normalized(settings).configs) {
    const slam::MapperType* t = registry.find(c.name());
    const std::string title = t ? t->title : c.name();
    if (const Status s = c.options().validate(); !s)
      return Status::failure(title + ": " + s.error());
  }
  return Status::success();
}

}  // namespace lidarmap::session
