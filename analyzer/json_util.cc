#include "analyzer/json_util.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analyzer/command_files.h"
#include "analyzer/error.h"

namespace graspscore {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Serialised JSON; invalid UTF-8 in strings (file names) is replaced rather than thrown on.
std::string Dumped(const json& j, int indent) {
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

std::string SystemError() { return std::strerror(errno); }

// Follows a chain of symlinks to the path they end at (which may not exist yet).
fs::path FinalTarget(fs::path p, const std::string& flag) {
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) ThrowInput(flag, "", "\"" + p.string() + "\": cannot read the symlink: " + ec.message());
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  ThrowInput(flag, "", "\"" + p.string() + "\": too many levels of symlinks");
}

// Writes all of `content` to an open file and closes it; false (errno set) on any failure.
bool WriteAndClose(std::FILE* f, std::string_view content) {
  const bool wrote = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool flushed = wrote && std::fflush(f) == 0;
  const int saved = errno;
  const bool closed = std::fclose(f) == 0;
  if (!flushed) errno = saved;
  return flushed && closed;
}

}  // namespace

size_t Utf8Length(std::string_view s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  size_t n = 0;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c >= 0xE0 && c <= 0xEF) n = 3;
  else if (c >= 0xF0 && c <= 0xF4) n = 4;
  else return 0;
  if (i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k)
    if ((b(i + k) & 0xC0) != 0x80) return 0;
  // Overlong forms, surrogates and code points above U+10FFFF.
  if (n == 3 && c == 0xE0 && b(i + 1) < 0xA0) return 0;
  if (n == 3 && c == 0xED && b(i + 1) >= 0xA0) return 0;
  if (n == 4 && c == 0xF0 && b(i + 1) < 0x90) return 0;
  if (n == 4 && c == 0xF4 && b(i + 1) >= 0x90) return 0;
  return n;
}

size_t FirstInvalidUtf8(std::string_view s) {
  for (size_t i = 0; i < s.size();) {
    const size_t n = Utf8Length(s, i);
    if (n == 0) return i;
    i += n;
  }
  return std::string_view::npos;
}

void CheckRegularFile(const std::string& path) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (path.empty()) ThrowInput("\"\"", "", "an empty file name");
  if (ec || !fs::exists(st)) ThrowInput(path, "", "no such file");
  if (fs::is_directory(st)) ThrowInput(path, "", "is a directory, expected a file");
  if (!fs::is_regular_file(st)) ThrowInput(path, "", "is not a regular file");
  RecordInput(path);
}

std::string ReadTextFile(const std::string& path) {
  CheckRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowInput(path, "", "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) ThrowInput(path, "", "read failed");
  return s.str();
}

json ReadJsonFile(const std::string& path) {
  const std::string text = ReadTextFile(path);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    ThrowInput(path, "", std::string("malformed JSON: ") + e.what());
  }
}

void ForEachJsonLine(const std::string& path, PartialLine partial,
                     const std::function<void(const json&, int, const std::string&)>& fn) {
  std::string text = ReadTextFile(path);
  const size_t last_newline = text.rfind('\n');
  const size_t complete = last_newline == std::string::npos ? 0 : last_newline + 1;
  if (partial == PartialLine::kRemoveFromFile && complete < text.size()) {
    fs::resize_file(path, complete);  // a run killed while writing its last line
    text.resize(complete);
  }
  std::istringstream lines(text);
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ": line " + std::to_string(n);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      ThrowInput(where, "", std::string("malformed JSON: ") + e.what());
    }
    if (!j.is_object()) ThrowInput(where, "", "expected a JSON object, got " + Shown(j));
    fn(j, n, where);
  }
}

OutputFile ResolveOutputFile(const std::string& path, const std::string& flag) {
  if (path.empty()) ThrowInput(flag, "", "an empty file name");
  const fs::path target = FinalTarget(path, flag);
  const std::string shown = "\"" + path + "\"";
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);
  if (fs::is_directory(st)) ThrowInput(flag, "", shown + " is a directory; name a file to write");
  if (fs::is_fifo(st) || fs::is_socket(st) || fs::is_block_file(st))
    ThrowInput(flag, "", shown + " is a pipe, socket or block device; name a regular file");
  if (fs::is_character_file(st)) return {target.string(), true};
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(fs::status(parent, ec)))
    ThrowInput(flag, "", shown + ": the folder " + parent.string() + " does not exist");
  ClaimOutput(path, flag);
  return {target.string(), false};
}

namespace {

// Writes `content` to a temporary file beside `out` and returns its name; on failure removes it
// and throws an InputError naming `path` and the reason.
std::string WriteTemporary(const OutputFile& out, const std::string& path, std::string_view content) {
  const std::string tmp = out.path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) ThrowInput(path, "", "cannot write in its folder: " + SystemError());
  if (!WriteAndClose(f, content)) {
    const std::string why = SystemError();
    std::error_code ec;
    fs::remove(tmp, ec);
    ThrowInput(path, "", "write failed: " + why);
  }
  return tmp;
}

}  // namespace

void WriteFileAtomically(const std::string& path, std::string_view content, const std::string& flag) {
  WriteFilesAtomically({{path, content}}, flag);
}

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string_view>>& files, const std::string& flag) {
  std::vector<OutputFile> outs;
  for (const auto& [path, content] : files) outs.push_back(ResolveOutputFile(path, flag));
  std::vector<std::string> tmps(files.size());
  const auto remove_temporaries = [&] {
    std::error_code ec;
    for (const std::string& t : tmps)
      if (!t.empty()) fs::remove(t, ec);
  };
  try {
    for (size_t i = 0; i < files.size(); ++i)
      if (!outs[i].in_place) tmps[i] = WriteTemporary(outs[i], files[i].first, files[i].second);
    for (size_t i = 0; i < files.size(); ++i) {
      if (!outs[i].in_place) continue;
      std::FILE* f = std::fopen(outs[i].path.c_str(), "wb");
      if (f == nullptr) ThrowInput(files[i].first, "", "cannot open for writing: " + SystemError());
      if (!WriteAndClose(f, files[i].second)) ThrowInput(files[i].first, "", "write failed: " + SystemError());
    }
  } catch (const InputError&) {
    remove_temporaries();
    throw;
  }
  for (size_t i = 0; i < files.size(); ++i) {
    if (tmps[i].empty()) continue;
    std::error_code ec;
    fs::rename(tmps[i], outs[i].path, ec);
    if (ec) {
      remove_temporaries();
      ThrowInput(files[i].first, "", "write failed: cannot rename into place");
    }
    tmps[i].clear();
  }
}

std::string JsonFileText(const json& j) { return Dumped(j, 1) + '\n'; }

void WriteJsonFile(const std::string& path, const json& j, const std::string& flag) {
  WriteFileAtomically(path, JsonFileText(j), flag);
}

void CreateOutputDir(const std::string& path, const std::string& flag) {
  if (path.empty()) ThrowInput(flag, "", "an empty folder name");
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    ThrowInput(flag, "", "\"" + path + "\" exists and is not a folder");
  fs::create_directories(path, ec);
  if (ec) ThrowInput(flag, "", "cannot create the folder \"" + path + "\": " + ec.message());
  if (::access(path.c_str(), W_OK) != 0)
    ThrowInput(flag, "", "the folder \"" + path + "\" is not writable: " + SystemError());
}

void CheckNotSameFile(const std::string& out, const std::string& input, const std::string& flag) {
  if (out.empty() || input.empty()) return;
  std::error_code ec1, ec2;
  const bool same = fs::equivalent(out, input, ec1);
  const fs::path a = fs::weakly_canonical(out, ec1), b = fs::weakly_canonical(input, ec2);
  if (same || (!ec1 && !ec2 && a == b))
    ThrowInput(flag, "", "\"" + out + "\" is an input of this command (" + input +
                             "); choose another output");
}

JsonLinesWriter::JsonLinesWriter(const std::string& path, bool append) : path_(path) {
  const OutputFile out = ResolveOutputFile(path);
  file_ = std::fopen(out.path.c_str(), append && !out.in_place ? "ab" : "wb");
  if (file_ == nullptr) ThrowInput(path, "", "cannot open for writing: " + SystemError());
}

JsonLinesWriter::~JsonLinesWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void JsonLinesWriter::Write(const json& value) {
  const std::string line = Dumped(value, -1) + '\n';
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0)
    ThrowInput(path_, "", "write failed: " + SystemError());
}

void CheckSchema(const json& j, const std::string& expected, const std::string& where) {
  if (!j.is_object()) ThrowInput(where, "", "expected a JSON object, got " + Shown(j));
  if (!j.contains("schema")) ThrowInput(where, "schema", "missing (expected \"" + expected + "\")");
  if (j["schema"] != expected)
    ThrowInput(where, "schema", "expected \"" + expected + "\", got " + Shown(j["schema"]));
}

const json& Require(const json& j, const std::string& key, const std::string& where,
                    const std::string& prefix) {
  const std::string field = prefix.empty() ? key : prefix + "." + key;
  if (!j.is_object()) ThrowInput(where, prefix, "expected a JSON object, got " + Shown(j));
  auto it = j.find(key);
  if (it == j.end()) ThrowInput(where, field, "missing");
  return *it;
}

double NumberValue(const json& v, const std::string& where, const std::string& field) {
  if (!v.is_number()) ThrowInput(where, field, "expected a number, got " + Shown(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) ThrowInput(where, field, "must be finite, got " + FormatNumber(x));
  return x;
}

std::string StringValue(const json& v, const std::string& where, const std::string& field) {
  if (!v.is_string()) ThrowInput(where, field, "expected a string, got " + Shown(v));
  return v.get<std::string>();
}

bool BoolValue(const json& v, const std::string& where, const std::string& field) {
  if (!v.is_boolean()) ThrowInput(where, field, "expected true or false, got " + Shown(v));
  return v.get<bool>();
}

double RequiredNumber(const json& j, const std::string& key, const std::string& where) {
  return NumberValue(Require(j, key, where), where, key);
}

std::string RequiredString(const json& j, const std::string& key, const std::string& where) {
  return StringValue(Require(j, key, where), where, key);
}

bool RequiredBool(const json& j, const std::string& key, const std::string& where) {
  return BoolValue(Require(j, key, where), where, key);
}

double Number(const json& j, const std::string& key, const std::string& where, double fallback) {
  if (!j.is_object()) ThrowInput(where, "", "expected a JSON object, got " + Shown(j));
  auto it = j.find(key);
  return it == j.end() ? fallback : NumberValue(*it, where, key);
}

bool Bool(const json& j, const std::string& key, const std::string& where, bool fallback) {
  if (!j.is_object()) ThrowInput(where, "", "expected a JSON object, got " + Shown(j));
  auto it = j.find(key);
  return it == j.end() ? fallback : BoolValue(*it, where, key);
}

std::string String(const json& j, const std::string& key, const std::string& where,
                   const std::string& fallback) {
  if (!j.is_object()) ThrowInput(where, "", "expected a JSON object, got " + Shown(j));
  auto it = j.find(key);
  return it == j.end() ? fallback : StringValue(*it, where, key);
}

double PositiveNumber(const json& j, const std::string& key, const std::string& where,
                      double fallback) {
  const double v = Number(j, key, where, fallback);
  if (!(v > 0)) ThrowInput(where, key, "must be > 0, got " + FormatNumber(v));
  return v;
}

double OptionalNumber(const json& j, const std::string& key, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::numeric_limits<double>::quiet_NaN();
  return NumberValue(*it, where, key);
}

std::string Shown(const json& v) {
  std::string s = Dumped(v, -1);
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

namespace {

// printf of one double, or the text for NaN and infinities.
std::string Printed(const char* format, int digits, double v, const char* nan, const char* inf,
                    const char* minus_inf) {
  if (std::isnan(v)) return nan;
  if (std::isinf(v)) return v > 0 ? inf : minus_inf;
  char s[64];
  std::snprintf(s, sizeof s, format, digits, v);
  return s;
}

}  // namespace

std::string FormatNumber(double v) { return Printed("%.*g", 10, v, "nan", "inf", "-inf"); }

std::string FormatSig(double v, int digits) {
  return Printed("%.*g", digits, v, "\u2013", "\u221e", "\u2212\u221e");
}

std::string FormatFixed(double v, int decimals) {
  return Printed("%.*f", decimals, v, "\u2013", "\u221e", "\u2212\u221e");
}

json FiniteOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace graspscore
