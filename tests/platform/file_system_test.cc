// The POSIX FileSystem (platform/file_system.h) on a real temporary
// directory: each operation does what it says, and each failure comes with
// the code a caller acts on (kNotFound, kIoError, kCorruption for a file
// over its bound) and one line naming the path.
#include "platform/file_system.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace swarmproof {
namespace {

class FileSystemTest : public ::testing::Test {
 protected:
  FileSystemTest()
      : dir_((std::filesystem::temp_directory_path() / ("file-system-test-" + std::to_string(::getpid()))).string()) {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~FileSystemTest() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }

  Status Write(const std::string& path, const std::string& text) {
    auto f = fs_.NewWritableFile(path);
    if (!f.ok()) return f.failure();
    if (Status s = (*f)->Append({reinterpret_cast<const uint8_t*>(text.data()), text.size()}); !s.ok()) return s;
    if (Status s = (*f)->Sync(); !s.ok()) return s;
    return (*f)->Close();
  }
  std::string Read(const std::string& path) {
    auto bytes = fs_.ReadFile(path, 1 << 20);
    EXPECT_TRUE(bytes.ok()) << bytes.error();
    return bytes.ok() ? std::string(bytes->begin(), bytes->end()) : "";
  }

  FileSystem& fs_ = *FileSystem::Default();
  std::string dir_;
};

TEST_F(FileSystemTest, WritesReadsRenamesAndRemoves) {
  ASSERT_TRUE(Write(Path("a"), "first").ok());
  EXPECT_EQ(Read(Path("a")), "first");
  ASSERT_TRUE(Write(Path("a"), "2nd").ok());
  EXPECT_EQ(Read(Path("a")), "2nd") << "a new writable file starts empty";
  ASSERT_TRUE(Write(Path("b"), "other").ok());
  ASSERT_TRUE(fs_.Rename(Path("b"), Path("a")).ok());
  EXPECT_EQ(Read(Path("a")), "other");
  EXPECT_FALSE(*fs_.Exists(Path("b")));
  EXPECT_TRUE(fs_.SyncDir(dir_).ok());
  ASSERT_TRUE(fs_.Remove(Path("a")).ok());
  EXPECT_FALSE(*fs_.Exists(Path("a")));
}

TEST_F(FileSystemTest, AMissingFileIsNotFound) {
  auto r = fs_.ReadFile(Path("none"), 100);
  EXPECT_EQ(r.code(), ErrorCode::kNotFound);
  EXPECT_EQ(r.error(), "cannot open: No such file or directory");
  EXPECT_EQ(fs_.Remove(Path("none")).code(), ErrorCode::kNotFound);
  EXPECT_EQ(fs_.Rename(Path("none"), Path("x")).code(), ErrorCode::kNotFound);
  EXPECT_EQ(fs_.NewWritableFile(Path("no/such/dir")).code(), ErrorCode::kNotFound);
  EXPECT_EQ(fs_.SyncDir(Path("none")).code(), ErrorCode::kNotFound);
  auto exists = fs_.Exists(Path("none"));
  ASSERT_TRUE(exists.ok());
  EXPECT_FALSE(*exists);
}

TEST_F(FileSystemTest, ReadingADirectoryIsAnIoError) {
  auto r = fs_.ReadFile(dir_, 100);
  EXPECT_EQ(r.code(), ErrorCode::kIoError);
  EXPECT_EQ(r.error(), "cannot read: Is a directory");
}

TEST_F(FileSystemTest, AFileOverTheBoundIsRefusedAsCorrupt) {
  ASSERT_TRUE(Write(Path("big"), "12345").ok());
  EXPECT_TRUE(fs_.ReadFile(Path("big"), 5).ok());
  auto r = fs_.ReadFile(Path("big"), 4);
  EXPECT_EQ(r.code(), ErrorCode::kCorruption);
  EXPECT_EQ(r.error(), "larger than 4 bytes, refused");
}

TEST_F(FileSystemTest, CreateDirMakesOneLevelAndAcceptsAnExistingDirectory) {
  ASSERT_TRUE(fs_.CreateDir(Path("d")).ok());
  EXPECT_TRUE(std::filesystem::is_directory(Path("d")));
  EXPECT_TRUE(fs_.CreateDir(Path("d")).ok());
  EXPECT_EQ(fs_.CreateDir(Path("x/y")).code(), ErrorCode::kNotFound) << "no parents are made";
  ASSERT_TRUE(Write(Path("f"), "").ok());
  const Status s = fs_.CreateDir(Path("f"));
  EXPECT_EQ(s.code(), ErrorCode::kIoError);
  EXPECT_NE(s.error().find("exists and is not a directory"), std::string::npos) << s.error();
}

TEST_F(FileSystemTest, AFileWhereADirectoryIsCannotBeCreatedOrRenamedOver) {
  ASSERT_TRUE(fs_.CreateDir(Path("d")).ok());
  auto f = fs_.NewWritableFile(Path("d"));
  EXPECT_EQ(f.code(), ErrorCode::kIoError);
  EXPECT_EQ(f.error(), "cannot create " + Path("d") + ": Is a directory");
  ASSERT_TRUE(Write(Path("f"), "x").ok());
  const Status s = fs_.Rename(Path("f"), Path("d"));
  EXPECT_EQ(s.code(), ErrorCode::kIoError);
  EXPECT_EQ(s.error(), "cannot rename " + Path("f") + " to " + Path("d") + ": Is a directory");
  EXPECT_EQ(Read(Path("f")), "x") << "a failed rename moved nothing";
}

}  // namespace
}  // namespace swarmproof
