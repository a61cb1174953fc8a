#include "daemon/base/small_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace mwd::daemon {
namespace {

std::string temp_dir() {
  std::string tmpl = ::testing::TempDir() + "small_file_XXXXXX";
  if (!::mkdtemp(tmpl.data())) ADD_FAILURE() << "mkdtemp: " << std::strerror(errno);
  return tmpl;
}

std::string write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

TEST(SmallFile, ReadsTheWholeFileByteForByte) {
  const std::string dir = temp_dir();
  std::string bytes(200000, '\0');  // several read chunks, with NULs and no newline at the end
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 31 % 256);
  const SmallFile f = read_small_file(write(dir + "/f", bytes));
  ASSERT_TRUE(f.ok()) << f.error;
  EXPECT_EQ(f.bytes, bytes);
  EXPECT_TRUE(f.error.empty());
  EXPECT_TRUE(S_ISREG(f.mode));
  const SmallFile empty = read_small_file(write(dir + "/empty", ""));
  ASSERT_TRUE(empty.ok()) << empty.error;
  EXPECT_TRUE(empty.bytes.empty());
}

TEST(SmallFile, AMissingFileIsToldApartFromOneThatCannotBeOpened) {
  const std::string dir = temp_dir();
  const SmallFile missing = read_small_file(dir + "/nothing");
  EXPECT_EQ(missing.status, SmallFileStatus::missing);
  EXPECT_EQ(missing.error_number, ENOENT);
  EXPECT_EQ(missing.error, "cannot open " + dir + "/nothing: " + std::strerror(ENOENT));

  const std::string target = write(dir + "/target", "secret");
  ASSERT_EQ(::symlink(target.c_str(), (dir + "/link").c_str()), 0);
  EXPECT_TRUE(read_small_file(dir + "/link").ok());  // followed unless asked not to
  SmallFileOptions no_links;
  no_links.no_follow = true;
  const SmallFile link = read_small_file(dir + "/link", no_links);
  EXPECT_EQ(link.status, SmallFileStatus::cannot_open);
  EXPECT_EQ(link.error_number, ELOOP);
  EXPECT_TRUE(link.bytes.empty());
}

TEST(SmallFile, TheSizeCapAdmitsExactlyMaxBytes) {
  const std::string dir = temp_dir();
  SmallFileOptions o;
  o.max_bytes = 100;
  const SmallFile at = read_small_file(write(dir + "/at", std::string(100, 'x')), o);
  ASSERT_TRUE(at.ok()) << at.error;
  EXPECT_EQ(at.bytes.size(), 100u);
  const SmallFile over = read_small_file(write(dir + "/over", std::string(101, 'x')), o);
  EXPECT_EQ(over.status, SmallFileStatus::too_long);
  EXPECT_TRUE(over.bytes.empty());
  EXPECT_EQ(over.error, dir + "/over: longer than 100 bytes");
  // No cap to speak of: the whole file.
  o.max_bytes = static_cast<std::size_t>(-1);
  const SmallFile whole = read_small_file(dir + "/over", o);
  ASSERT_TRUE(whole.ok()) << whole.error;
  EXPECT_EQ(whole.bytes.size(), 101u);
}

TEST(SmallFile, RegularOnlyRefusesADirectoryAndAFifoWithoutReading) {
  const std::string dir = temp_dir();
  SmallFileOptions o;
  o.regular_only = true;
  const SmallFile d = read_small_file(dir, o);
  EXPECT_EQ(d.status, SmallFileStatus::not_regular);
  EXPECT_EQ(d.error, dir + ": not a regular file");
  EXPECT_TRUE(S_ISDIR(d.mode));
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0600), 0);
  const SmallFile fifo = read_small_file(dir + "/fifo", o);  // would wait for a writer if it opened it blocking
  EXPECT_EQ(fifo.status, SmallFileStatus::not_regular);
  // Without regular_only a directory is a read error.
  const SmallFile plain = read_small_file(dir);
  EXPECT_EQ(plain.status, SmallFileStatus::cannot_read);
  EXPECT_EQ(plain.error_number, EISDIR);
  EXPECT_EQ(plain.error, "cannot read " + dir + ": " + std::strerror(EISDIR));
}

TEST(SmallFile, ReportsTheModeForTheCallersOwnRules) {
  const std::string dir = temp_dir();
  const std::string path = write(dir + "/secret", "pw\n");
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  const SmallFile f = read_small_file(path);
  ASSERT_TRUE(f.ok()) << f.error;
  EXPECT_EQ(f.mode & 0777u, 0640u);
  EXPECT_EQ(f.bytes, "pw\n");
}

}  // namespace
}  // namespace mwd::daemon
