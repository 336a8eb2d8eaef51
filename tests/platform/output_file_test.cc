// The rules of platform/output_file.h on the real file system: each kind of
// target a command must not write over is refused with a line naming it and
// is left exactly as it was; what may be written is written whole.
#include "platform/output_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "platform/file_io.h"

namespace swarmproof {
namespace {

namespace fs = std::filesystem;

class OutputFileTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("output-file-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Put(const std::string& name, const std::string& text) const { std::ofstream(Path(name)) << text; }
  std::string Get(const std::string& name) const { return *ReadFileText(Path(name)); }
  fs::path dir_;
};

TEST_F(OutputFileTest, WritesANewFileAndRefusesToReplaceItWithoutForce) {
  auto out = CheckOutputFile(Path("t"), false);
  ASSERT_TRUE(out.ok()) << out.error();
  ASSERT_TRUE(WriteOutputFile(*out, std::string("first")).ok());
  EXPECT_EQ(Get("t"), "first");
  auto again = CheckOutputFile(Path("t"), false);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(again.error(), Path("t") + ": exists; pass --force to replace it");
  // The check at write time catches a file that appeared after the first.
  Put("late", "mine");
  auto early = CheckOutputFile(Path("late2"), false);
  ASSERT_TRUE(early.ok());
  fs::rename(Path("late"), Path("late2"));
  EXPECT_FALSE(WriteOutputFile(*early, std::string("theirs")).ok());
  EXPECT_EQ(Get("late2"), "mine");
  auto forced = CheckOutputFile(Path("t"), true);
  ASSERT_TRUE(forced.ok());
  ASSERT_TRUE(WriteOutputFile(*forced, std::string("second")).ok());
  EXPECT_EQ(Get("t"), "second");
}

TEST_F(OutputFileTest, RefusesItsOwnInputEvenWithForceThroughAnyName) {
  Put("in", "mission");
  ASSERT_EQ(::link(Path("in").c_str(), Path("hard").c_str()), 0);
  for (const std::string& target : {Path("in"), Path("hard"), (dir_ / "." / "in").string()}) {
    auto out = CheckOutputFile(target, true, {Path("in")});
    ASSERT_FALSE(out.ok()) << target;
    EXPECT_NE(out.error().find("this command's input"), std::string::npos) << out.error();
  }
  EXPECT_EQ(Get("in"), "mission");
}

TEST_F(OutputFileTest, RefusesEveryTargetThatIsNotARegularFileEvenWithForce) {
  Put("real", "kept");
  fs::create_symlink(Path("real"), Path("link"));
  ASSERT_EQ(::mkfifo(Path("fifo").c_str(), 0644), 0);
  fs::create_directories(Path("sub"));
  const std::pair<std::string, std::string> cases[] = {
      {Path("link"), "a symbolic link"}, {Path("fifo"), "a FIFO"}, {Path("sub"), "a directory"}, {"/dev/null", "a device"}};
  for (const auto& [path, kind] : cases) {
    auto out = CheckOutputFile(path, true);
    ASSERT_FALSE(out.ok()) << path;
    EXPECT_EQ(out.error().rfind(path + ": is " + kind, 0), 0u) << out.error();
  }
  EXPECT_TRUE(fs::is_symlink(Path("link")));
  EXPECT_TRUE(fs::is_fifo(Path("fifo")));
  EXPECT_EQ(Get("real"), "kept");
}

TEST_F(OutputFileTest, RefusesATargetInADirectoryThatDoesNotExist) {
  auto out = CheckOutputFile(Path("none/t"), false);
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.code(), ErrorCode::kNotFound);
  EXPECT_NE(out.error().find(Path("none")), std::string::npos);
}

TEST_F(OutputFileTest, DashIsStandardOutput) {
  auto out = CheckOutputFile("-", false);
  ASSERT_TRUE(out.ok());
  EXPECT_TRUE(out->to_stdout());
  EXPECT_FALSE(fs::exists("-"));
}

TEST_F(OutputFileTest, OutputDirIsCreatedReusedByItsToolAndOtherwiseLeftAlone) {
  auto made = PrepareOutputDir(Path("a/b"), "tool", false);
  ASSERT_TRUE(made.ok()) << made.error();
  EXPECT_FALSE(made->reused);
  EXPECT_TRUE(fs::exists(Path(std::string("a/b/") + kOutputDirMarker)));
  auto again = PrepareOutputDir(Path("a/b"), "tool", false);
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->reused);
  EXPECT_FALSE(PrepareOutputDir(Path("a/b"), "other tool", true).ok()) << "another tool's directory";

  fs::create_directories(Path("empty"));
  EXPECT_TRUE(PrepareOutputDir(Path("empty"), "tool", false).ok());

  Put("notes.txt", "my notes");
  auto refused = PrepareOutputDir(dir_.string(), "tool", false);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("--force"), std::string::npos) << refused.error();
  EXPECT_FALSE(fs::exists(dir_ / kOutputDirMarker));
  auto forced = PrepareOutputDir(dir_.string(), "tool", true);
  ASSERT_TRUE(forced.ok());
  EXPECT_FALSE(forced->reused);
  EXPECT_EQ(Get("notes.txt"), "my notes");

  EXPECT_FALSE(PrepareOutputDir(Path("notes.txt"), "tool", true).ok()) << "a file is not a directory";
  fs::create_directory_symlink(Path("empty"), Path("dirlink"));
  EXPECT_FALSE(PrepareOutputDir(Path("dirlink"), "tool", true).ok()) << "a symlink";
  EXPECT_EQ(Get("notes.txt"), "my notes");
}

TEST_F(OutputFileTest, FileLockKeepsASecondHolderOut) {
  auto first = FileLock::Acquire(Path("lock"));
  ASSERT_TRUE(first.ok()) << first.error();
  // flock locks belong to the open file description: a second open in the
  // same process is refused as another process would be.
  auto second = FileLock::Acquire(Path("lock"));
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.code(), ErrorCode::kMismatch);
  EXPECT_NE(second.error().find("pid " + std::to_string(::getpid())), std::string::npos) << second.error();
  { FileLock released = std::move(first).value(); }
  EXPECT_TRUE(FileLock::Acquire(Path("lock")).ok());
}

}  // namespace
}  // namespace swarmproof
