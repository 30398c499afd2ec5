#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/result.h"
#include "slam/mapper.h"
#include "slam/mapper_options.h"

namespace lidarmap::slam {

// A mapper by its registry name with its options: what MapperRegistry::make() builds a mapper
// from. A value: a copy copies the options.
class MapperConfig {
 public:
  MapperConfig() = default;  // no mapper (empty())
  MapperConfig(std::string name, std::unique_ptr<MapperOptions> options)
      : name_(std::move(name)), options_(std::move(options)) {}
  MapperConfig(const MapperConfig& other)
      : name_(other.name_), options_(other.options_ ? other.options_->clone() : nullptr) {}
  MapperConfig& operator=(const MapperConfig& other) {
    if (this != &other) *this = MapperConfig(other);
    return *this;
  }
  MapperConfig(MapperConfig&&) noexcept = default;
  MapperConfig& operator=(MapperConfig&&) noexcept = default;

  bool empty() const { return !options_; }
  const std::string& name() const { return name_; }
  // Only when !empty().
  const MapperOptions& options() const { return *options_; }
  MapperOptions& options() { return *options_; }
  // The typed options for code that knows the mapper (its own files, tests): the struct behind
  // StructOptions<T>, or null for another mapper's.
  template <typename T>
  T* as() {
    auto* s = dynamic_cast<StructOptions<T>*>(options_.get());
    return s ? &s->value : nullptr;
  }
  template <typename T>
  const T* as() const {
    auto* s = dynamic_cast<const StructOptions<T>*>(options_.get());
    return s ? &s->value : nullptr;
  }

 private:
  std::string name_;
  std::unique_ptr<MapperOptions> options_;
};

// One kind of mapper as the registry knows it.
struct MapperType {
  std::string name;          // "hector": --mapper, the RESULT line, the registry's key
  std::string title;         // "Hector": menus and boxes
  std::string description;   // one line for tooltips and --help
  std::string options_file;  // whose names its options files use, for --help: "hector_mapping"
  // Its default options.
  std::function<std::unique_ptr<MapperOptions>()> defaults;
  // A mapper from options that `defaults` made (possibly changed since) and that validate;
  // null for options of another kind.
  std::function<std::unique_ptr<Mapper>(const MapperOptions&)> make;
};

// The mappers by name: the one place that knows which mappers there are. Parses a name, makes
// its default options, loads and validates them, and makes the mapper. The built-in mappers are
// hector (Hector-style scan matching), rbpf (the gmapping-style particle filter on its odometry
// chain) and odometry (laser odometry alone, for comparison); others are added by add() (tests
// add theirs). Thread-safe.
class MapperRegistry {
 public:
  // The registry the whole program uses, with the built-in mappers.
  static MapperRegistry& global();

  // A registry with only the built-in mappers (tests).
  MapperRegistry();
  // Adds a mapper kind; fails for an empty name or one taken.
  Status add(MapperType type);

  // Null for a name not registered. The pointer stays valid for the registry's life.
  const MapperType* find(const std::string& name) const;
  // Every kind, in the order they were added (the built-in ones first).
  std::vector<const MapperType*> types() const;
  std::vector<std::string> names() const;
  // "hector, rbpf or odometry", for messages.
  std::string namesText() const;

  // The default options of `name`; fails naming the mappers there are.
  Result<MapperConfig> defaults(const std::string& name) const;
  // The same with the options of a YAML file in the mapper's format (an empty path: defaults).
  Result<MapperConfig> load(const std::string& name, const std::string& yaml_path) const;
  // Validates the options and makes the mapper; the message names the mapper and the option.
  Result<std::unique_ptr<Mapper>> make(const MapperConfig& config) const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<const MapperType>> types_;
};

}  // namespace lidarmap::slam
