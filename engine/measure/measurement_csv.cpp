#include "measure/measurement_csv.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <locale>
#include <sstream>

#include "common/pending_file.h"

namespace lidarmap::measure {

namespace {

constexpr const char* kHeader = "id,kind,value,unit,sigma,uncertainty_k,k,points";
constexpr double kPi = 3.14159265358979323846;

// Fixed-point text independent of the global C++ locale (a std::ostringstream imbued with
// the classic locale).
std::string fixed(double v, int decimals) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << v;
  return out.str();
}

bool parseNumber(const std::string& text, double* v) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  in >> *v;
  if (in.fail()) return false;
  in >> std::ws;
  return in.eof() && std::isfinite(*v);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

Result<std::string> formatMeasurementsCsv(const std::vector<NumberedMeasurement>& items,
                                          const UncertaintyModel& model) {
  std::string text = std::string(kHeader) + "\n";
  for (const NumberedMeasurement& item : items) {
    const Result<MeasuredValue> v = evaluate(item.measurement, model);
    if (!v) {
      return Result<std::string>::failure("measurement " + std::to_string(item.id) + ": " +
                                          v.error());
    }
    const bool angle = item.measurement.kind == MeasurementKind::kAngle;
    const double f = angle ? 180.0 / kPi : 1.0;
    text += std::to_string(item.id) + "," + kindName(item.measurement.kind) + "," +
            fixed(v->value * f, 6) + "," + (angle ? "deg" : "m") + "," + fixed(v->sigma * f, 6) +
            "," + fixed(v->expanded * f, 6) + "," + fixed(model.coverage_factor, 2) + ",";
    for (std::size_t i = 0; i < item.measurement.points.size(); ++i) {
      const MapPoint& p = item.measurement.points[i];
      text += (i ? ";" : "") + fixed(p.x, 6) + " " + fixed(p.y, 6);
    }
    text += "\n";
  }
  return text;
}

Status writeMeasurementsCsv(const std::string& path, const std::vector<NumberedMeasurement>& items,
                            const UncertaintyModel& model) {
  const Result<std::string> text = formatMeasurementsCsv(items, model);
  if (!text) return Status::failure(text.error());
  PendingFile file;
  if (Status s = file.write(path, *text); !s) return s;
  if (Status s = file.commit(); !s) return s;
  syncDirectory(std::filesystem::absolute(path).parent_path());
  return Status::success();
}

Result<std::vector<NumberedMeasurement>> parseMeasurementsCsv(const std::string& text) {
  using R = Result<std::vector<NumberedMeasurement>>;
  std::vector<NumberedMeasurement> out;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    line = trim(line);
    if (line.empty()) continue;
    const std::string where = "line " + std::to_string(number) + ": ";
    if (!header) {
      if (line != kHeader) return R::failure(where + "expected the header \"" + kHeader + "\"");
      header = true;
      continue;
    }
    const std::vector<std::string> f = split(line, ',');
    if (f.size() != 8)
      return R::failure(where + "expected 8 fields, found " + std::to_string(f.size()));
    NumberedMeasurement item;
    double id = 0.0;
    if (!parseNumber(f[0], &id) || id != std::floor(id) || std::abs(id) > 1e9)
      return R::failure(where + "id \"" + f[0] + "\" is not an integer");
    item.id = static_cast<int>(id);
    if (!parseMeasurementKind(trim(f[1]), &item.measurement.kind))
      return R::failure(where + "unknown kind \"" + f[1] + "\" (distance, polyline, angle)");
    for (int k : {2, 4, 5, 6}) {
      double v = 0.0;
      if (!parseNumber(f[k], &v)) return R::failure(where + "\"" + f[k] + "\" is not a number");
    }
    const std::string unit = trim(f[3]);
    const bool angle = item.measurement.kind == MeasurementKind::kAngle;
    if (unit != (angle ? "deg" : "m"))
      return R::failure(where + "unit \"" + unit + "\" does not fit a " + trim(f[1]));
    for (const std::string& pair : split(f[7], ';')) {
      std::istringstream ps(pair);
      ps.imbue(std::locale::classic());
      MapPoint p;
      ps >> p.x >> p.y;
      if (ps.fail() || !std::isfinite(p.x) || !std::isfinite(p.y) || !(ps >> std::ws).eof())
        return R::failure(where + "point \"" + trim(pair) + "\" is not \"x y\"");
      item.measurement.points.push_back(p);
    }
    if (Status s = validate(item.measurement); !s) return R::failure(where + s.error());
    out.push_back(std::move(item));
  }
  if (!header)
    return R::failure("empty file: expected the header \"" + std::string(kHeader) + "\"");
  return out;
}

Result<std::vector<NumberedMeasurement>> readMeasurementsCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<std::vector<NumberedMeasurement>>::failure("cannot open " + path);
  std::ostringstream buf;
  buf << in.rdbuf();
  Result<std::vector<NumberedMeasurement>> r = parseMeasurementsCsv(buf.str());
  if (!r) return Result<std::vector<NumberedMeasurement>>::failure(path + ": " + r.error());
  return r;
}

}  // namespace lidarmap::measure
