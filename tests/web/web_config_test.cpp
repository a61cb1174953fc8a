#include "web/web_config.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "daemon/base/config_reader.hpp"

using mwd::daemon::ConfigError;
using mwd::web::load_web_config_string;

namespace {

std::string error_of(const std::string& text) {
  try {
    load_web_config_string(text, "t.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return {};
}

std::string temp_token(const std::string& token, mode_t mode) {
  char path[] = "/tmp/mwd-web-token-XXXXXX";
  const int fd = mkstemp(path);
  EXPECT_GE(fd, 0);
  EXPECT_EQ(write(fd, token.data(), token.size()), static_cast<ssize_t>(token.size()));
  close(fd);
  chmod(path, mode);
  return path;
}

}  // namespace

TEST(WebConfig, Defaults) {
  const mwd::web::WebConfig c = load_web_config_string("", "t.toml");
  EXPECT_EQ(c.bind, "127.0.0.1");
  EXPECT_EQ(c.port, 8080);
  EXPECT_TRUE(c.loopback_bind());
  EXPECT_EQ(c.display_socket, "/run/mwdd/display.sock");
  EXPECT_DOUBLE_EQ(c.survey_rate_hz, 10.0);
  EXPECT_EQ(c.toolface_history, 10);
  EXPECT_FALSE(c.commands_enabled);
  EXPECT_TRUE(c.token.empty());
  EXPECT_FALSE(c.tls());
}

TEST(WebConfig, RefusesWhatIsWrongWithFileLineAndKey) {
  EXPECT_NE(error_of("[web]\nbind = \"rig-lan\"\n").find("t.toml:2: web.bind"), std::string::npos);
  EXPECT_NE(error_of("[web]\nport = 70000\n").find("web.port"), std::string::npos);
  EXPECT_NE(error_of("[web]\nhost_names = [\"a/b\"]\n").find("not a host name"), std::string::npos);
  EXPECT_NE(error_of("[web]\ntls_certificate = \"/x.pem\"\n").find("both"), std::string::npos);
  EXPECT_NE(error_of("[web]\nsurvey_rate_hz = 0\n").find("web.survey_rate_hz"), std::string::npos);
  EXPECT_NE(error_of("[webb]\nport = 1\n").find("webb"), std::string::npos) << "unknown table";
  EXPECT_NE(error_of("[web]\nprot = 1\n").find("prot"), std::string::npos) << "unknown key";
  EXPECT_NE(error_of("[wellpath]\nunits = \"yards\"\n").find("units"), std::string::npos);
  EXPECT_NE(error_of("[log]\nlevel = \"loud\"\n").find("log.level"), std::string::npos);
  EXPECT_NE(error_of("[web]\ntls_certificate = \"/nonexistent/c.pem\"\ntls_key = \"/nonexistent/k.pem\"\n")
                .find("web.tls_certificate: /nonexistent/c.pem: No such file"),
            std::string::npos)
      << "checked at --check-config, not only at start";
  // The table goes to a page whole: the browser's buffer must hold it.
  EXPECT_NE(error_of("[page]\ntable_rows = 1000\n").find("page.table_rows"), std::string::npos);
  EXPECT_TRUE(error_of("[page]\ntable_rows = 1000\n[web]\nbrowser_buffer_bytes = 4194304\n").empty());
}

TEST(WebConfig, CommandsNeedAPrivateToken) {
  unsetenv("CREDENTIALS_DIRECTORY");
  EXPECT_NE(error_of("[commands]\nenabled = true\n").find("needs a token"), std::string::npos);
  const std::string good = temp_token("0123456789abcdef0123\n", 0600);
  const mwd::web::WebConfig c =
      load_web_config_string("[commands]\nenabled = true\ntoken_file = \"" + good + "\"\n", "t.toml");
  EXPECT_EQ(c.token, "0123456789abcdef0123");
  const std::string open_to_all = temp_token("0123456789abcdef0123\n", 0644);
  EXPECT_NE(error_of("[commands]\nenabled = true\ntoken_file = \"" + open_to_all + "\"\n").find("readable by others"),
            std::string::npos);
  const std::string short_token = temp_token("short\n", 0600);
  EXPECT_NE(error_of("[commands]\nenabled = true\ntoken_file = \"" + short_token + "\"\n").find("16 to 256"),
            std::string::npos);
  // From systemd's credential directory when no file is named.
  char dir[] = "/tmp/mwd-web-cred-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  { std::ofstream(std::string(dir) + "/mwd-web-token") << "fedcba9876543210fedcba\n"; }
  chmod((std::string(dir) + "/mwd-web-token").c_str(), 0400);
  setenv("CREDENTIALS_DIRECTORY", dir, 1);
  EXPECT_EQ(load_web_config_string("[commands]\nenabled = true\n", "t.toml").token, "fedcba9876543210fedcba");
  unsetenv("CREDENTIALS_DIRECTORY");
  for (const auto& p : {good, open_to_all, short_token, std::string(dir) + "/mwd-web-token"}) std::remove(p.c_str());
  rmdir(dir);
}
