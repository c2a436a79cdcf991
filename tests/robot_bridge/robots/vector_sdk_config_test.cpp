#include "robot_bridge/robots/vector_sdk_config.h"

#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/robots/ini_file.h"
#include "robot_bridge/robots/vector_driver.h"
#include "tests/robot_bridge/robots/fake_vector_server.h"

namespace sam::bridge {
namespace {

std::filesystem::path TestDir() {
  const char* tmp = std::getenv("TMPDIR");
  std::filesystem::path dir =
      std::filesystem::path(tmp ? tmp : "/tmp") / ("sam_vector_sdk_config_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

void WriteFile(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

// As Python's configparser writes it for `python3 -m anki_vector.configure`.
constexpr char kTwoRobots[] =
    "[00e20100]\n"
    "cert = Vector-A1B2-00e20100.cert\n"
    "ip = 192.168.1.20\n"
    "name = Vector-A1B2\n"
    "guid = Z3VpZC1vbmU=\n"
    "\n"
    "[00e20199]\n"
    "cert = /abs/Vector-C3D4-00e20199.cert\n"
    "ip = 192.168.1.21\n"
    "name = Vector-C3D4\n"
    "guid = Z3VpZC10d28=\n";

TEST(IniFileTest, ReadsSectionsKeysCommentsAndContinuations) {
  const IniSections sections =
      ParseIni("# comment\n; other\n[one]\nKey = a value \nother: b\n  continued\n[two]\nempty =\n", "test.ini");
  ASSERT_EQ(sections.size(), 2u);
  EXPECT_EQ(sections.at("one").at("key"), "a value");
  EXPECT_EQ(sections.at("one").at("other"), "b\ncontinued");
  EXPECT_EQ(sections.at("two").at("empty"), "");
}

TEST(IniFileTest, ErrorsNameTheLine) {
  EXPECT_THROW(
      {
        try {
          ParseIni("[a]\nno separator here\n", "x.ini");
        } catch (const ConfigError& e) {
          EXPECT_STREQ(e.what(), "x.ini line 2: 'no separator here' is neither [section] nor key = value");
          throw;
        }
      },
      ConfigError);
  EXPECT_THROW(ParseIni("key = 1\n", "x.ini"), ConfigError);
  EXPECT_THROW(ParseIni("[open\n", "x.ini"), ConfigError);
}

TEST(VectorSdkConfigTest, FindsTheRobotByNameAsTheSdkDoes) {
  const std::filesystem::path dir = TestDir();
  WriteFile(dir / "sdk_config.ini", kTwoRobots);
  const VectorSdkEntry entry = LoadVectorSdkEntry(dir / "sdk_config.ini", "Vector-A1B2");
  EXPECT_EQ(entry.serial, "00e20100");
  EXPECT_EQ(entry.name, "Vector-A1B2");
  EXPECT_EQ(entry.ip, "192.168.1.20");
  EXPECT_EQ(entry.guid, "Z3VpZC1vbmU=");
  EXPECT_EQ(entry.cert_path, dir / "Vector-A1B2-00e20100.cert");
  EXPECT_EQ(LoadVectorSdkEntry(dir / "sdk_config.ini", "vector-c3d4").cert_path, "/abs/Vector-C3D4-00e20199.cert");
  EXPECT_EQ(LoadVectorSdkEntry(dir / "sdk_config.ini", "00e20199").name, "Vector-C3D4");
}

TEST(VectorSdkConfigTest, ErrorsNameTheFileTheRobotAndWhatIsThere) {
  const std::filesystem::path dir = TestDir();
  WriteFile(dir / "sdk_config.ini", kTwoRobots);
  try {
    LoadVectorSdkEntry(dir / "sdk_config.ini", "Vector-ZZZZ");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "sdk_config.ini").string() +
                                         " has no robot named 'Vector-ZZZZ'; it lists: Vector-A1B2 [00e20100], "
                                         "Vector-C3D4 [00e20199] (run `python3 -m anki_vector.configure` to add one)");
  }
  WriteFile(dir / "no_guid.ini", "[00e2]\ncert = c\nip = 1.2.3.4\nname = Vector-A1B2\n");
  try {
    LoadVectorSdkEntry(dir / "no_guid.ini", "Vector-A1B2");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("[00e2] has no 'guid'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadVectorSdkEntry(dir / "missing.ini", "Vector-A1B2"), ConfigError);
  EXPECT_THROW(EndpointFromSdkEntry(LoadVectorSdkEntry(dir / "sdk_config.ini", "Vector-A1B2")), ConfigError);
}

TEST(VectorSdkConfigTest, AnSdkEntryConnectsToTheRobotItNames) {
  const std::filesystem::path dir = TestDir();
  const testing::CertificateAndKey tls = testing::MakeSelfSignedCertificate("Vector-A1B2");
  testing::FakeVectorServer server(tls, "Z3VpZC1vbmU=");
  WriteFile(dir / "Vector-A1B2-00e20100.cert", tls.cert_pem);
  WriteFile(dir / "sdk_config.ini",
            std::string(kTwoRobots).replace(std::string(kTwoRobots).find("192.168.1.20"), 12, "127.0.0.1"));
  const VectorSdkEntry entry = LoadVectorSdkEntry(dir / "sdk_config.ini", "Vector-A1B2");
  const int port = std::stoi(server.address().substr(server.address().find(':') + 1));
  VectorDriver driver(EndpointFromSdkEntry(entry, port), RobotLimits{},
                      {.connect_timeout_s = 2, .control_grant_timeout_s = 2});
  EXPECT_TRUE(driver.SetWheelSpeeds(0.05, 0.05));
  EXPECT_EQ(server.record().drives.size(), 1u);
  EXPECT_EQ(server.record().unauthenticated_calls, 0);
}

}  // namespace
}  // namespace sam::bridge
