#include "analyzer/json_util.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analyzer/error.h"

namespace graspscore {

void CheckRegularFile(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) ThrowInput(path, "", "no such file");
  if (std::filesystem::is_directory(st)) ThrowInput(path, "", "is a directory, expected a file");
  if (!std::filesystem::is_regular_file(st)) ThrowInput(path, "", "is not a regular file");
}

nlohmann::json ReadJsonFile(const std::string& path) {
  CheckRegularFile(path);
  std::ifstream in(path);
  if (!in) ThrowInput(path, "", "cannot open file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    ThrowInput(path, "", std::string("malformed JSON: ") + e.what());
  }
}

void WriteJsonFile(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) ThrowInput(path, "", "cannot write file");
    out << j.dump(1) << '\n';
    if (!out) ThrowInput(path, "", "write failed");
  }
  std::filesystem::rename(tmp, path);
}

void CheckSchema(const nlohmann::json& j, const std::string& expected, const std::string& where) {
  if (!j.is_object()) ThrowInput(where, "", "expected a JSON object");
  if (!j.contains("schema")) ThrowInput(where, "schema", "missing (expected \"" + expected + "\")");
  if (j["schema"] != expected)
    ThrowInput(where, "schema", "expected \"" + expected + "\", got " + j["schema"].dump());
}

const nlohmann::json& Require(const nlohmann::json& j, const std::string& key,
                              const std::string& where, const std::string& prefix) {
  const std::string field = prefix.empty() ? key : prefix + "." + key;
  if (!j.is_object()) ThrowInput(where, prefix, "expected a JSON object, got " + j.dump());
  auto it = j.find(key);
  if (it == j.end()) ThrowInput(where, field, "missing");
  return *it;
}

std::string String(const nlohmann::json& j, const std::string& key, const std::string& where,
                   const std::string& fallback) {
  if (!j.is_object()) ThrowInput(where, "", "expected a JSON object, got " + j.dump());
  auto it = j.find(key);
  if (it == j.end()) return fallback;
  if (!it->is_string()) ThrowInput(where, key, "expected a string, got " + it->dump());
  return it->get<std::string>();
}

double Number(const nlohmann::json& j, const std::string& key, const std::string& where,
              double fallback) {
  if (!j.is_object()) ThrowInput(where, "", "expected a JSON object, got " + j.dump());
  auto it = j.find(key);
  if (it == j.end()) return fallback;
  if (!it->is_number()) ThrowInput(where, key, "expected a number, got " + it->dump());
  const double v = it->get<double>();
  if (!std::isfinite(v)) ThrowInput(where, key, "must be finite, got " + FormatNumber(v));
  return v;
}

double PositiveNumber(const nlohmann::json& j, const std::string& key, const std::string& where,
                      double fallback) {
  const double v = Number(j, key, where, fallback);
  if (!(v > 0)) ThrowInput(where, key, "must be > 0, got " + FormatNumber(v));
  return v;
}

std::string FormatNumber(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string FormatShort(double v, int significant) {
  std::ostringstream s;
  s.precision(significant);
  s << v;
  return s.str();
}

nlohmann::json FiniteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace graspscore
