// The channel table agrees with lcmtypes/ and with docs/ARCHITECTURE.md.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "fg/common/channels.hpp"

namespace {
namespace fs = std::filesystem;

std::set<std::string> lcm_type_files() {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(FG_SOURCE_DIR) / "lcmtypes")) {
    if (e.path().extension() == ".lcm") out.insert(e.path().stem().string());
  }
  return out;
}

TEST(Channels, NamesAreUniqueAndTypesExist) {
  std::set<std::string> names;
  const auto types = lcm_type_files();
  for (const auto& c : fg::channels::table()) {
    EXPECT_TRUE(names.insert(std::string(c.name)).second) << "duplicate channel " << c.name;
    EXPECT_TRUE(types.count(std::string(c.type))) << c.name << " has unknown type " << c.type;
    EXPECT_FALSE(c.publisher.empty());
    EXPECT_FALSE(c.rate.empty());
  }
}

TEST(Channels, EveryTypeIsCarriedByAChannel) {
  std::set<std::string> carried;
  for (const auto& c : fg::channels::table()) carried.insert(std::string(c.type));
  for (const auto& t : lcm_type_files()) EXPECT_TRUE(carried.count(t)) << t << " is on no channel";
}

TEST(Channels, ArchitectureDocHoldsTheSameTable) {
  std::ifstream in(fs::path(FG_SOURCE_DIR) / "docs" / "ARCHITECTURE.md");
  ASSERT_TRUE(in) << "docs/ARCHITECTURE.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find(fg::channels::markdown_table()), std::string::npos)
      << "docs/ARCHITECTURE.md does not contain the channel table; regenerate it with build/bin/fg_channels:\n"
      << fg::channels::markdown_table();
}

}  // namespace
