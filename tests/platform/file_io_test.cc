// The atomic writer and the durable directory maker (platform/file_io.h):
// on the real file system they write what they are given, leave no
// temporary behind and keep the FileSystem's codes; on the fault-injecting
// one, crashed at every step of a write and brought back in every state a
// power loss allows, a reader finds the old or the new content, whole, and
// the new one whenever the write had returned OK.
#include "platform/file_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "tests/support/crash_sweep.h"
#include "tests/support/fault_injecting_file_system.h"

namespace swarmproof {
namespace {

using test_support::CrashPoint;
using test_support::FaultInjectingFileSystem;
using test_support::SweepCrashes;

std::span<const uint8_t> Bytes(const std::string& s) { return {reinterpret_cast<const uint8_t*>(s.data()), s.size()}; }

std::optional<std::string> Contents(FileSystem& fs, const std::string& path) {
  auto bytes = fs.ReadFile(path, 1 << 20);
  if (bytes.Is(ErrorCode::kNotFound)) return std::nullopt;
  EXPECT_TRUE(bytes.ok()) << bytes.error();
  return bytes.ok() ? std::optional<std::string>(std::string(bytes->begin(), bytes->end())) : std::nullopt;
}

TEST(FileIoTest, WriteFileAtomicReplacesTheFileAndLeavesNoTemporary) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("file-io-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "f").string();
  ASSERT_TRUE(WriteFileAtomic(path, std::string("old")).ok());
  ASSERT_TRUE(WriteFileAtomic(path, std::string("new content")).ok());
  auto text = ReadFileText(path);
  ASSERT_TRUE(text.ok()) << text.error();
  EXPECT_EQ(*text, "new content");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  // Into a directory that does not exist: the temporary cannot be made.
  const Status s = WriteFileAtomic((dir / "none" / "f").string(), std::string("x"));
  EXPECT_EQ(s.code(), ErrorCode::kNotFound);
  EXPECT_EQ(s.error().rfind("cannot create " + (dir / "none" / ".f.tmp.").string(), 0), 0u) << s.error();
  EXPECT_EQ(ReadFileText((dir / "none").string()).code(), ErrorCode::kNotFound);
  std::filesystem::remove_all(dir);
}

TEST(FileIoTest, CreateDirDurablyMakesEveryMissingParent) {
  FaultInjectingFileSystem fs;
  ASSERT_TRUE(CreateDirDurably(fs, "a/b/c").ok());
  EXPECT_TRUE(*fs.Exists("a/b/c"));
  ASSERT_TRUE(CreateDirDurably(fs, "a/b/c/").ok()) << "an existing directory is fine";
  ASSERT_TRUE(WriteFileAtomic(fs, "a/f", Bytes("x")).ok());
  // A file in the way is ENOTDIR to POSIX: the directory to make it in is not there.
  EXPECT_EQ(CreateDirDurably(fs, "a/f/g").code(), ErrorCode::kNotFound);
}

// A write that returned OK survives whatever a power loss then keeps; one
// that was cut short leaves the old content or the new, never a part.
void ExpectOldOrNew(FaultInjectingFileSystem& fs, const CrashPoint& at, const std::string& path,
                    const std::optional<std::string>& old, const std::string& now) {
  auto bytes = fs.ReadFile(path, 1 << 20);
  if (bytes.Is(ErrorCode::kNotFound)) {
    EXPECT_FALSE(old.has_value()) << "the old content was lost: " << at.Describe();
    EXPECT_FALSE(at.write_succeeded) << "the new content was lost: " << at.Describe();
    return;
  }
  ASSERT_TRUE(bytes.ok()) << bytes.error() << ": " << at.Describe();
  const std::string got(bytes->begin(), bytes->end());
  if (at.write_succeeded) {
    EXPECT_EQ(got, now) << at.Describe();
  } else {
    EXPECT_TRUE(got == now || (old && got == *old)) << "read \"" << got << "\": " << at.Describe();
  }
}

TEST(FileIoCrashTest, AReplacedFileIsTheOldOrTheNewAfterAPowerLossAtAnyStep) {
  const std::string old = "the old content, long enough to tear";
  const std::string now = "the new content, of another length";
  auto counts = SweepCrashes(
      [&](FaultInjectingFileSystem& fs) {
        ASSERT_TRUE(CreateDirDurably(fs, "d").ok());
        ASSERT_TRUE(WriteFileAtomic(fs, "d/f", Bytes(old)).ok());
      },
      [&](FaultInjectingFileSystem& fs) { return WriteFileAtomic(fs, "d/f", Bytes(now)); },
      [&](FaultInjectingFileSystem& fs, const CrashPoint& at) { ExpectOldOrNew(fs, at, "d/f", old, now); });
  // create, append, fsync, rename, fsync the directory
  EXPECT_EQ(counts.steps, 5u);
  EXPECT_GT(counts.checked, counts.steps + 1) << "power losses with a choice were tried";
}

TEST(FileIoCrashTest, ANewFileInANewDirectoryIsThereOnceWrittenAndWholeIfThere) {
  const std::string now = "a first file";
  auto counts = SweepCrashes(
      [](FaultInjectingFileSystem&) {},
      [&](FaultInjectingFileSystem& fs) {
        if (Status s = CreateDirDurably(fs, "x/y"); !s.ok()) return s;
        return WriteFileAtomic(fs, "x/y/f", Bytes(now));
      },
      [&](FaultInjectingFileSystem& fs, const CrashPoint& at) { ExpectOldOrNew(fs, at, "x/y/f", std::nullopt, now); });
  EXPECT_EQ(counts.steps, 4u + 5u);
}

TEST(FileIoCrashTest, AnInjectedReadErrorIsAnIoErrorAndTheFileStays) {
  FaultInjectingFileSystem fs;
  ASSERT_TRUE(WriteFileAtomic(fs, "f", Bytes("x")).ok());
  fs.FailReadsOf("f");
  EXPECT_EQ(fs.ReadFile("f", 10).code(), ErrorCode::kIoError);
  EXPECT_TRUE(*fs.Exists("f"));
  EXPECT_EQ(Contents(fs, "g"), std::nullopt);
}

}  // namespace
}  // namespace swarmproof
