// Small checked accessors for reading graspscore's JSON files.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace graspscore {

// Throws InputError naming the path when it is missing, a directory or not a regular file.
void CheckRegularFile(const std::string& path);

// Parses a JSON file; throws InputError naming the file for a missing file or bad JSON.
nlohmann::json ReadJsonFile(const std::string& path);

// Writes JSON to a file (pretty, indent 1) atomically (temp file + rename).
void WriteJsonFile(const std::string& path, const nlohmann::json& j);

// Checks j["schema"] == expected.
void CheckSchema(const nlohmann::json& j, const std::string& expected, const std::string& where);

// j[key], or InputError "<where>: <prefix.key>: missing".
const nlohmann::json& Require(const nlohmann::json& j, const std::string& key,
                              const std::string& where, const std::string& prefix);

// A string at j[key]; `fallback` when absent.
std::string String(const nlohmann::json& j, const std::string& key, const std::string& where,
                   const std::string& fallback);

// A finite number at j[key]; `fallback` when absent.
double Number(const nlohmann::json& j, const std::string& key, const std::string& where,
              double fallback);

// A finite number > 0 at j[key]; `fallback` when absent.
double PositiveNumber(const nlohmann::json& j, const std::string& key, const std::string& where,
                      double fallback);

// A number printed for messages (10 significant digits).
std::string FormatNumber(double v);

// A number printed for people: `significant` digits (12.3 mm, 0.0417 N·m).
std::string FormatShort(double v, int significant = 3);

// v, or null when it is not finite (NaN, ±∞).
nlohmann::json FiniteOrNull(double v);

}  // namespace graspscore
