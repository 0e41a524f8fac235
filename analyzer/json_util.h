// graspscore's one JSON and file layer: checked accessors, JSON-lines reading and writing, and
// output files written so that a failure leaves neither a partial file nor a temporary one.
#pragma once

#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace graspscore {

// ---- Input files -----------------------------------------------------------------------

// Throws InputError naming the path when it is missing, a directory or not a regular file;
// records it as an input of the running command (analyzer/command_files.h).
void CheckRegularFile(const std::string& path);

// The whole of a regular file as text; InputError naming it otherwise.
std::string ReadTextFile(const std::string& path);

// Parses a JSON file; throws InputError naming the file for a missing file or bad JSON.
nlohmann::json ReadJsonFile(const std::string& path);

// What to do with a last line that has no newline (a run killed while writing it).
enum class PartialLine { kError, kRemoveFromFile };

// Calls fn(object, line number, "<path>: line N") for every non-blank line of a JSON-lines
// file, in order. Every line must be a JSON object (InputError naming file and line).
void ForEachJsonLine(const std::string& path, PartialLine partial,
                     const std::function<void(const nlohmann::json&, int, const std::string&)>& fn);

// ---- Output files ----------------------------------------------------------------------

// Where an output named `path` is written: a symlink's final target; "" paths, directories,
// pipes, sockets and block devices, a missing parent folder and an input of the running command
// (analyzer/command_files.h) are InputErrors naming `flag` (e.g. "--out"). `in_place` is set for character devices (/dev/null), which are written
// directly rather than through a temporary file.
struct OutputFile {
  std::string path;
  bool in_place = false;
};
OutputFile ResolveOutputFile(const std::string& path, const std::string& flag = "--out");

// Writes `content` to `path` atomically: a temporary file in the same folder, checked writes,
// flush and close, then a rename; on any failure the temporary file is removed and an
// InputError names the path and the reason.
void WriteFileAtomically(const std::string& path, std::string_view content,
                         const std::string& flag = "--out");

// Writes several files (path, content) together: each to a temporary file first, renamed into
// place only when every one was written, so that a failure (a full disk, a file-size limit)
// leaves none of them behind.
void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string_view>>& files,
                          const std::string& flag = "--out");

// The text WriteJsonFile writes for `j` (pretty, indent 1, a final newline).
std::string JsonFileText(const nlohmann::json& j);

// Writes JSON to a file (pretty, indent 1) with WriteFileAtomically.
void WriteJsonFile(const std::string& path, const nlohmann::json& j, const std::string& flag = "--out");

// Creates an output folder (and its parents); InputError naming `flag` and the path when it is
// "", exists as something else, or cannot be created.
void CreateOutputDir(const std::string& path, const std::string& flag = "--out");

// Throws InputError (naming `flag`) when `out` is the same file as `input` (symlinks and
// relative paths resolved), so that an output never overwrites an input.
void CheckNotSameFile(const std::string& out, const std::string& input, const std::string& flag);

// Appends JSON lines to a file, flushing after each so that a killed run keeps them.
class JsonLinesWriter {
 public:
  // Opens `path` (through ResolveOutputFile) for appending or truncates it. InputError.
  JsonLinesWriter(const std::string& path, bool append);
  ~JsonLinesWriter();
  JsonLinesWriter(const JsonLinesWriter&) = delete;
  JsonLinesWriter& operator=(const JsonLinesWriter&) = delete;

  // Writes one value as a line and flushes; InputError naming the file when that fails.
  void Write(const nlohmann::json& value);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

// ---- Checked accessors -----------------------------------------------------------------
// `where` names the file (and line), `field` the JSON path; every error reads
// "<where>: <field>: <what>".

// Checks j["schema"] == expected.
void CheckSchema(const nlohmann::json& j, const std::string& expected, const std::string& where);

// j[key], or InputError "<where>: <prefix.key>: missing".
const nlohmann::json& Require(const nlohmann::json& j, const std::string& key,
                              const std::string& where, const std::string& prefix = "");

// The value v as a finite number, a string, a boolean.
double NumberValue(const nlohmann::json& v, const std::string& where, const std::string& field);
std::string StringValue(const nlohmann::json& v, const std::string& where, const std::string& field);
bool BoolValue(const nlohmann::json& v, const std::string& where, const std::string& field);

// j[key] (required) as a finite number, a string, a boolean.
double RequiredNumber(const nlohmann::json& j, const std::string& key, const std::string& where);
std::string RequiredString(const nlohmann::json& j, const std::string& key, const std::string& where);
bool RequiredBool(const nlohmann::json& j, const std::string& key, const std::string& where);

// A boolean at j[key]; `fallback` when absent.
bool Bool(const nlohmann::json& j, const std::string& key, const std::string& where, bool fallback);

// A string at j[key]; `fallback` when absent.
std::string String(const nlohmann::json& j, const std::string& key, const std::string& where,
                   const std::string& fallback);

// A finite number at j[key]; `fallback` when absent.
double Number(const nlohmann::json& j, const std::string& key, const std::string& where,
              double fallback);

// A finite number > 0 at j[key]; `fallback` when absent.
double PositiveNumber(const nlohmann::json& j, const std::string& key, const std::string& where,
                      double fallback);

// A finite number at j[key]; NaN when absent or null.
double OptionalNumber(const nlohmann::json& j, const std::string& key, const std::string& where);

// A JSON value for messages, shortened to about 60 characters.
std::string Shown(const nlohmann::json& v);

// ---- Text ------------------------------------------------------------------------------

// Length of the valid UTF-8 sequence starting at s[i] (1 to 4), or 0 when none starts there
// (a stray byte, an overlong form, a surrogate, a code point above U+10FFFF, a cut sequence).
size_t Utf8Length(std::string_view s, size_t i);

// The offset of the first byte of `s` that starts no valid UTF-8 sequence, or npos.
size_t FirstInvalidUtf8(std::string_view s);

// ---- Numbers ---------------------------------------------------------------------------

// The one number formatter of the command line, the reports and the messages.

// A number for messages: up to 10 significant digits, exponent form when large (1e+308),
// "nan", "inf" and "-inf" as such.
std::string FormatNumber(double v);

// A number for people with `digits` significant digits ("%.*g": 12.3, 0.0417, 1.8e+05);
// "–" for NaN and "∞" for infinities.
std::string FormatSig(double v, int digits = 3);

// A number with `decimals` digits after the point ("%.*f"); "–" for NaN, "∞" for infinities.
std::string FormatFixed(double v, int decimals);

// v, or null when it is not finite (NaN, ±∞).
nlohmann::json FiniteOrNull(double v);

}  // namespace graspscore
