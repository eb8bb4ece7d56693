// Configuration: defaults in the struct, a JSON file overrides them, flags override the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "fg/common/config.hpp"

namespace {

struct DemoConfig {
  double rate_hz = 60.0;
  int retries = 3;
  bool verbose = false;
  std::string object = "cube";
};

struct Fixture {
  DemoConfig cfg;
  fg::ConfigBinder bind;
  CLI::App app{"demo"};
  Fixture() {
    bind.add("rate_hz", &cfg.rate_hz, "rate, Hz");
    bind.add("retries", &cfg.retries, "count");
    bind.add("verbose", &cfg.verbose, "flag");
    bind.add("object", &cfg.object, "name");
    bind.add_to_cli(app);
  }
  void parse(std::vector<std::string> args) {
    std::reverse(args.begin(), args.end());
    app.parse(args);
    bind.apply_file();
  }
};

// A file of its own per test and process (ctest runs tests in parallel, and two suites may run at once),
// removed when the test is done with it.
struct TempFile {
  std::string path;
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() { std::remove(path.c_str()); }
  operator const std::string&() const { return path; }
};

TempFile write_file(const std::string& text) {
  static int n = 0;
  std::string path = ::testing::TempDir() + "/fg_config_" +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                     std::to_string(::getpid()) + "_" + std::to_string(n++) + ".json";
  std::ofstream(path) << text;
  return TempFile{path};
}

TEST(Config, DefaultsStandWithoutFileOrFlags) {
  Fixture f;
  f.parse({});
  EXPECT_DOUBLE_EQ(f.cfg.rate_hz, 60.0);
  EXPECT_EQ(f.cfg.object, "cube");
}

TEST(Config, FileOverridesDefaultsAndFlagsOverrideFile) {
  const auto path = write_file(R"({"rate_hz": 30.5, "retries": 7, "object": "duck"})");
  Fixture f;
  f.parse({"--config", path, "--retries", "9"});
  EXPECT_DOUBLE_EQ(f.cfg.rate_hz, 30.5);
  EXPECT_EQ(f.cfg.retries, 9);
  EXPECT_EQ(f.cfg.object, "duck");
  EXPECT_EQ(f.bind.to_json()["retries"], 9);
}

TEST(Config, UnknownKeyWrongTypeAndMissingFileAreClearErrors) {
  {
    Fixture f;
    const auto path = write_file(R"({"rate": 30})");
    try {
      f.parse({"--config", path});
      FAIL() << "unknown key accepted";
    } catch (const fg::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("unknown config key 'rate'"), std::string::npos);
    }
  }
  {
    Fixture f;
    const auto path = write_file(R"({"retries": "many"})");
    EXPECT_THROW(f.parse({"--config", path}), fg::ConfigError);
  }
  {
    Fixture f;
    const auto path = write_file("{not json");
    EXPECT_THROW(f.parse({"--config", path}), fg::ConfigError);
  }
  {
    Fixture f;
    EXPECT_THROW(f.parse({"--config", "/nonexistent/fg.json"}), fg::ConfigError);
  }
}

TEST(Config, BadFlagValueIsRejectedByTheParser) {
  Fixture f;
  EXPECT_THROW(f.parse({"--rate_hz", "fast"}), CLI::ParseError);
}

}  // namespace
