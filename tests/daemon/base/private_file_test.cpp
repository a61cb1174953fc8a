#include "daemon/base/private_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "daemon/base/config_reader.hpp"

namespace mwd::daemon {
namespace {

std::string temp_dir() {
  std::string tmpl = ::testing::TempDir() + "private_file_XXXXXX";
  if (!::mkdtemp(tmpl.data())) ADD_FAILURE() << "mkdtemp: " << std::strerror(errno);
  return tmpl;
}

std::string secret(const std::string& path, const std::string& bytes, mode_t mode) {
  std::ofstream(path, std::ios::binary) << bytes;
  if (::chmod(path.c_str(), mode) != 0) ADD_FAILURE() << "chmod: " << std::strerror(errno);
  return path;
}

std::string refusal(const std::string& path, std::size_t max_bytes = 4096) {
  try {
    read_private_file(path, "[x] secret file", max_bytes);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PrivateFile, ReadsTheSecretWithoutItsLineEnd) {
  const std::string dir = temp_dir();
  EXPECT_EQ(read_private_file(secret(dir + "/s", "pass word\r\n", 0600), "[x] secret file"), "pass word");
  EXPECT_EQ(read_private_file(secret(dir + "/r", "ro", 0400), "[x] secret file"), "ro");
}

TEST(PrivateFile, RefusesWhatOthersMayReadLinksOtherFilesAndLongOnes) {
  const std::string dir = temp_dir();
  const std::string open = secret(dir + "/open", "pw", 0640);
  EXPECT_EQ(refusal(open), "[x] secret file " + open +
                               ": readable by others (mode 640): make it 0600 or 0400, or give it through "
                               "LoadCredential=");
  const std::string good = secret(dir + "/good", "pw", 0600);
  ASSERT_EQ(::symlink(good.c_str(), (dir + "/link").c_str()), 0);
  EXPECT_EQ(refusal(dir + "/link"), "[x] secret file " + dir + "/link: " + std::strerror(ELOOP));
  EXPECT_EQ(refusal(dir + "/none"), "[x] secret file " + dir + "/none: " + std::strerror(ENOENT));
  EXPECT_EQ(refusal(dir), "[x] secret file " + dir + ": not a regular file");
  const std::string longer = secret(dir + "/long", std::string(11, 'x'), 0600);
  EXPECT_EQ(refusal(longer, 10), "[x] secret file " + longer + ": longer than 10 bytes");
  EXPECT_EQ(read_private_file(longer, "[x] secret file", 11), std::string(11, 'x'));
}

}  // namespace
}  // namespace mwd::daemon
