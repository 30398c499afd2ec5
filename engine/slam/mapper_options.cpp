#include "slam/mapper_options.h"

#include <algorithm>
#include <cstdio>

namespace lidarmap::slam {

OptionSpec intSpec(std::string name, int min, int max, std::string help, bool control) {
  OptionSpec s;
  s.name = std::move(name);
  s.type = OptionType::kInt;
  s.min = min;
  s.max = max;
  s.step = 1;
  s.decimals = 0;
  s.help = std::move(help);
  s.control = control;
  return s;
}

OptionSpec realSpec(std::string name, double min, double max, double step, int decimals,
                    std::string unit, std::string help, bool control) {
  OptionSpec s;
  s.name = std::move(name);
  s.type = OptionType::kDouble;
  s.min = min;
  s.max = max;
  s.step = step;
  s.decimals = decimals;
  s.unit = std::move(unit);
  s.help = std::move(help);
  s.control = control;
  return s;
}

OptionSpec boolSpec(std::string name, std::string help, bool control) {
  OptionSpec s;
  s.name = std::move(name);
  s.type = OptionType::kBool;
  s.max = 1;
  s.help = std::move(help);
  s.control = control;
  return s;
}

OptionSpec choiceSpec(std::string name, std::vector<std::string> choices, std::string help,
                      bool control) {
  OptionSpec s;
  s.name = std::move(name);
  s.type = OptionType::kChoice;
  s.choices = std::move(choices);
  s.help = std::move(help);
  s.control = control;
  return s;
}

const OptionSpec* MapperOptions::spec(const std::string& name) const {
  for (const OptionSpec& s : describe())
    if (s.name == name) return &s;
  return nullptr;
}

std::string formatOptionValue(const OptionSpec& spec, const OptionValue& value) {
  if (const std::string* text = std::get_if<std::string>(&value)) return *text;
  const double x = std::get<double>(value);
  char buf[64];
  switch (spec.type) {
    case OptionType::kBool:
      return x != 0.0 ? "true" : "false";
    case OptionType::kInt:
      std::snprintf(buf, sizeof buf, "%lld", std::llround(x));
      return buf;
    case OptionType::kDouble:
    case OptionType::kChoice:
      break;
  }
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

Status checkOptionKind(const OptionSpec& spec, const OptionValue& v) {
  const bool text = std::holds_alternative<std::string>(v);
  if (spec.type == OptionType::kChoice) {
    if (!text) return Status::failure(spec.name + ": wants one of its choices, not a number");
    const std::string& t = std::get<std::string>(v);
    if (std::find(spec.choices.begin(), spec.choices.end(), t) == spec.choices.end()) {
      std::string list;
      for (const std::string& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
      return Status::failure(spec.name + ": '" + t + "' is not one of " + list);
    }
    return Status::success();
  }
  if (text) return Status::failure(spec.name + ": wants a number");
  const double x = std::get<double>(v);
  if (!std::isfinite(x)) return Status::failure(spec.name + ": wants a finite number");
  if (spec.type == OptionType::kInt && x != std::round(x))
    return Status::failure(spec.name + ": wants an integer");
  if (spec.type == OptionType::kBool && x != 0.0 && x != 1.0)
    return Status::failure(spec.name + ": wants true or false");
  return Status::success();
}

}  // namespace lidarmap::slam
