#include "analyzer/command_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "tests/analyzer/test_util.h"

namespace graspscore {
namespace {
namespace fs = std::filesystem;
using testing::ErrorOf;

// A file read through the file layer is an input: writing it again, under its own name, through a
// symlink, as ./name or through a hard link, is refused naming both paths, and the input is intact.
TEST(CommandFiles, AnOutputThatIsAnInputUnderAnyNameIsRefusedNamingBoth) {
  const fs::path d = testing::TempDir("command_files_same");
  const std::string in = testing::WriteText(d / "in.json", "{\"a\": 1}");
  fs::create_symlink(d / "in.json", d / "alias.json");
  fs::create_hard_link(d / "in.json", d / "hard.json");
  const CommandFiles files;
  ReadJsonFile(in);
  for (const fs::path& out : {d / "in.json", d / "alias.json", d / "." / "in.json", d / "hard.json"}) {
    const std::string e = ErrorOf([&] { WriteJsonFile(out.string(), {{"b", 2}}); });
    EXPECT_NE(e.find(out.string()), std::string::npos) << e;
    EXPECT_NE(e.find(in), std::string::npos) << e;
  }
  EXPECT_EQ(ReadJsonFile(in), nlohmann::json({{"a", 1}}));
  EXPECT_NO_THROW(WriteJsonFile((d / "out.json").string(), {{"b", 2}}));
  EXPECT_EQ(RecordedInputs(), std::vector<std::string>{in});
}

// A file the command claimed as its output before reading it (a resumed file, a cache) stays its
// output: reading it back does not make it an input.
TEST(CommandFiles, AClaimedOutputReadBackStaysAnOutput) {
  const fs::path d = testing::TempDir("command_files_own");
  const std::string own = testing::WriteText(d / "own.jsonl", "{\"a\": 1}\n");
  const CommandFiles files;
  ClaimOutput(own, "--out");
  ForEachJsonLine(own, PartialLine::kRemoveFromFile, [](const nlohmann::json&, int, const std::string&) {});
  EXPECT_NO_THROW(JsonLinesWriter(own, true).Write({{"b", 2}}));
  EXPECT_TRUE(RecordedInputs().empty());
}

// Each command starts with an empty record (a nested one shares it); outside one nothing is checked.
TEST(CommandFiles, EachCommandHasItsOwnRecord) {
  const fs::path d = testing::TempDir("command_files_scope");
  const std::string in = testing::WriteText(d / "in.json", "{}");
  {
    const CommandFiles first;
    ReadJsonFile(in);
    {
      const CommandFiles nested;
      EXPECT_THROW(WriteJsonFile(in, {}), InputError);
    }
    EXPECT_THROW(WriteJsonFile(in, {}), InputError);
  }
  {
    const CommandFiles second;
    EXPECT_NO_THROW(WriteJsonFile(in, {{"c", 3}}));
  }
  ReadJsonFile(in);
  EXPECT_NO_THROW(WriteJsonFile(in, {}));
}

}  // namespace
}  // namespace graspscore
