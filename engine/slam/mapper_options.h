#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "common/result.h"

namespace lidarmap::slam {

enum class OptionType { kBool, kInt, kDouble, kChoice };

// An option's value: a number for kBool (0 or 1), kInt and kDouble, the text for kChoice.
using OptionValue = std::variant<double, std::string>;

// One option of a mapper that can be read and set by name: the Controls dock builds its rows
// from these, and command-line flags (--particles, --use-odometry, ...) set them. Named as in the
// mapper's options files.
struct OptionSpec {
  std::string name;  // the options file's key, e.g. "particles"
  OptionType type = OptionType::kDouble;
  // kInt, kDouble: the range a control offers, as the options' validate() allows it (an open
  // end bounded by what makes sense to type in).
  double min = 0.0;
  double max = 0.0;
  double step = 0.0;                 // a control's single step (0: 1)
  int decimals = 2;                  // kDouble: shown decimals
  std::string unit;                  // "m", "rad" or empty
  std::vector<std::string> choices;  // kChoice: the texts it takes
  std::string help;                  // one line, for tooltips and --help
  bool control = false;              // a main option: the Controls dock shows it
};

// Specs by kind, for the descriptions' tables. `control`: the Controls dock shows the option.
OptionSpec intSpec(std::string name, int min, int max, std::string help, bool control = true);
OptionSpec realSpec(std::string name, double min, double max, double step, int decimals,
                    std::string unit, std::string help, bool control = true);
OptionSpec boolSpec(std::string name, std::string help, bool control = true);
OptionSpec choiceSpec(std::string name, std::vector<std::string> choices, std::string help,
                      bool control = true);

// A mapper's options behind one face, so that the CLI, Compare, the session and the Controls
// dock need not know the mapper's options struct: named values of the options it describes,
// its map resolution, validation, and loading from its own options file format (strict, as
// every options file here). Made by the MapperRegistry (defaults) and copied with clone().
class MapperOptions {
 public:
  virtual ~MapperOptions() = default;
  virtual std::unique_ptr<MapperOptions> clone() const = 0;

  // The options that get() and set() know, in the order a user sees them.
  virtual const std::vector<OptionSpec>& describe() const = 0;
  const OptionSpec* spec(const std::string& name) const;
  // nullopt for a name describe() does not list.
  virtual std::optional<OptionValue> get(const std::string& name) const = 0;
  // Fails, changing nothing, for a name describe() does not list, a value of the wrong kind
  // (text for a number, a fraction for an integer) or a choice it does not offer. Ranges are
  // validate()'s business.
  virtual Status set(const std::string& name, const OptionValue& value) = 0;

  // The cell size of the finest map, m (hector's map_resolution, gmapping's delta). Every mapper
  // has one: the window's map_resolution and `--resolution` set it, whichever mapper runs.
  virtual double resolution() const = 0;
  virtual void setResolution(double metres) = 0;

  // Checks every option; the message names the option.
  virtual Status validate() const = 0;
  // Replaces the options with a YAML file's, in the mapper's own names (hector_mapping's,
  // gmapping's, ...); keys not in the file take their defaults; unknown keys and bad values fail
  // naming the key, changing nothing.
  virtual Status load(const std::string& yaml_path) = 0;

  // Whether mapping a recording with (`has_odometry`) or without odometry makes sense with these
  // options: a failure when they need odometry the recording does not have; `warning` (may be
  // null) gets a note when they ask for odometry they can do without.
  virtual Status checkOdometry(bool has_odometry, std::string* warning) const = 0;
};

// An option's value as text: "true"/"false", an integer, %g, or the choice.
std::string formatOptionValue(const OptionSpec& spec, const OptionValue& value);
// Whether `v` is a value of the kind `spec` describes (see MapperOptions::set).
Status checkOptionKind(const OptionSpec& spec, const OptionValue& v);

// One described option of an options struct `Options`: its spec and how to read and write it.
template <typename Options>
struct OptionField {
  OptionSpec spec;
  std::function<OptionValue(const Options&)> get;
  std::function<void(Options&, const OptionValue&)> set;
};

// A field for a bool, int or floating member reached by `access`, a generic lambda taking
// `auto& options` and returning a reference to the member (so that one lambda serves reading
// and writing), e.g. [](auto& o) -> auto& { return o.filter.particles; }.
template <typename Options, typename Access>
OptionField<Options> numberField(OptionSpec spec, Access access) {
  OptionField<Options> f;
  f.spec = std::move(spec);
  f.get = [access](const Options& o) { return OptionValue(static_cast<double>(access(o))); };
  f.set = [access](Options& o, const OptionValue& v) {
    auto& member = access(o);
    using T = std::decay_t<decltype(member)>;
    const double x = std::get<double>(v);
    if constexpr (std::is_same_v<T, bool>) {
      member = x != 0.0;
    } else if constexpr (std::is_integral_v<T>) {
      member = static_cast<T>(std::llround(x));
    } else {
      member = static_cast<T>(x);
    }
  };
  return f;
}

// The MapperOptions of a plain options struct: what a mapper defines once (its fields, how to
// validate and load the struct, its resolution and odometry needs), the rest is shared. The
// struct itself is `value`, for the mapper's own code (MapperConfig::as<Options>()).
template <typename Options>
class StructOptions : public MapperOptions {
 public:
  struct Traits {
    std::vector<OptionField<Options>> fields;
    std::function<Status(const Options&)> validate;
    std::function<Result<Options>(const std::string& yaml_path)> load;
    std::function<double(const Options&)> resolution;
    std::function<void(Options&, double)> set_resolution;
    std::function<Status(const Options&, bool has_odometry, std::string* warning)> check_odometry;
  };

  StructOptions(std::shared_ptr<const Traits> traits, Options options)
      : value(std::move(options)), traits_(std::move(traits)) {
    for (const OptionField<Options>& f : traits_->fields) specs_.push_back(f.spec);
  }

  std::unique_ptr<MapperOptions> clone() const override {
    return std::make_unique<StructOptions>(*this);
  }
  const std::vector<OptionSpec>& describe() const override { return specs_; }
  std::optional<OptionValue> get(const std::string& name) const override {
    const OptionField<Options>* f = field(name);
    if (!f) return std::nullopt;
    return f->get(value);
  }
  Status set(const std::string& name, const OptionValue& v) override {
    const OptionField<Options>* f = field(name);
    if (!f) return Status::failure(name + ": no such option");
    if (Status s = checkOptionKind(f->spec, v); !s) return s;
    f->set(value, v);
    return Status::success();
  }
  double resolution() const override { return traits_->resolution(value); }
  void setResolution(double metres) override { traits_->set_resolution(value, metres); }
  Status validate() const override { return traits_->validate(value); }
  Status load(const std::string& yaml_path) override {
    Result<Options> loaded = traits_->load(yaml_path);
    if (!loaded) return Status::failure(loaded.error());
    value = std::move(loaded).value();
    return Status::success();
  }
  Status checkOdometry(bool has_odometry, std::string* warning) const override {
    return traits_->check_odometry(value, has_odometry, warning);
  }

  Options value;

 private:
  const OptionField<Options>* field(const std::string& name) const {
    for (const OptionField<Options>& f : traits_->fields)
      if (f.spec.name == name) return &f;
    return nullptr;
  }
  std::shared_ptr<const Traits> traits_;
  std::vector<OptionSpec> specs_;
};

}  // namespace lidarmap::slam
