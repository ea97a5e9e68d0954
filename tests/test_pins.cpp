// Pinned outputs: plan.json and the layers that `revisit plan` writes, byte for byte, on the
// default map, Key West, a 100-landmark field and the default tour, and the launch regions of
// the default map and Key West. A refactoring must leave them identical;
// a change that is meant to change a plan (a tighter set, a cheaper search) updates the pins in the same
// commit and says why. To update: REVISIT_UPDATE_PINS=1 ctest -R Pins. Also the suite's one thread-count
// test: every file written on one thread and on two.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "run_binary.h"

namespace {

namespace fs = std::filesystem;
const fs::path kSource = REVISIT_SOURCE_DIR;
const fs::path kPins = kSource / "tests/data/pins/pins.sha256";

/// The pinned runs: a name, and the map as given on the command line (relative to the source
/// folder, since plan.json records it as given).
const std::vector<std::pair<std::string, std::string>> kCases = {
    {"default", "maps/default.json"},
    {"keywest", "maps/keywest.json"},
    {"field-100", "tests/data/pins/field-100.json"},
    {"default-tour", "maps/default-tour.json"},
};
/// The pinned launch regions (`revisit launch`), the same way.
const std::vector<std::pair<std::string, std::string>> kLaunchCases = {
    {"default-launch", "maps/default.json"},
    {"keywest-launch", "maps/keywest.json"},
};

/// Output of a shell command (stdout only).
std::string shell(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  pclose(pipe);
  return out;
}

/// "<sha256>  <case>/<file>" lines (sha256sum's format), sorted by file name.
std::map<std::string, std::string> digests(const fs::path& root, const std::string& name) {
  std::map<std::string, std::string> result;
  for (const fs::directory_entry& e : fs::directory_iterator(root / name)) {
    const std::string line = shell("sha256sum '" + e.path().string() + "'");
    result[name + "/" + e.path().filename().string()] = line.substr(0, 64);
  }
  return result;
}

std::map<std::string, std::string> read_pins() {
  std::map<std::string, std::string> pins;
  std::ifstream in(kPins);
  std::string hash, file;
  while (in >> hash >> file) pins[file] = hash;
  return pins;
}

TEST(Pins, PlanAndLayersAreByteIdenticalToThePinnedOnes) {
  const fs::path out = fs::temp_directory_path() / ("revisit-pins-" + std::to_string(getpid()));
  fs::remove_all(out);
  std::map<std::string, std::string> now;
  for (const auto& [command, cases] : {std::pair{"plan ", &kCases}, std::pair{"launch ", &kLaunchCases}})
    for (const auto& [name, map] : *cases) {
      const std::string dir = (out / name).string();
      const revisit::testing::RunResult r =
          revisit::testing::run_revisit(command + map + " --threads 2 --out " + dir, kSource.string());
      ASSERT_EQ(r.code, 0) << name << ": " << r.output;
      for (const auto& [file, hash] : digests(out, name)) now[file] = hash;
    }
  if (std::getenv("REVISIT_UPDATE_PINS")) {
    std::ofstream pins(kPins);
    for (const auto& [file, hash] : now) pins << hash << "  " << file << "\n";
    GTEST_SKIP() << "pins rewritten: " << kPins;
  }
  const std::map<std::string, std::string> pinned = read_pins();
  ASSERT_FALSE(pinned.empty()) << "no pins in " << kPins;
  for (const auto& [file, hash] : pinned) {
    const auto it = now.find(file);
    ASSERT_NE(it, now.end()) << file << " is pinned but was not written";
    EXPECT_EQ(it->second, hash) << file << " differs from its pin; the run is kept in " << out;
  }
  for (const auto& [file, hash] : now)
    EXPECT_TRUE(pinned.count(file)) << file << " is written but not pinned";
  if (!HasFailure()) fs::remove_all(out);
}

// With a margin other than the default: the worker threads' Scenes were once built with the
// default margin, so such a plan depended on which thread evaluated which edge.
TEST(Pins, OneThreadWritesTheSameBytesAsTwo) {
  const fs::path out = fs::temp_directory_path() / ("revisit-pins-threads-" + std::to_string(getpid()));
  fs::remove_all(out);
  for (const char* threads : {"1", "2"}) {
    const revisit::testing::RunResult r =
        revisit::testing::run_revisit(std::string("plan maps/default.json --margin-m 0.05 --threads ") +
                                          threads + " --out " + (out / threads).string(),
                                      kSource.string());
    ASSERT_EQ(r.code, 0) << r.output;
  }
  const auto one = digests(out, "1"), two = digests(out, "2");
  ASSERT_EQ(one.size(), two.size());
  for (auto a = one.begin(), b = two.begin(); a != one.end(); ++a, ++b) {
    EXPECT_EQ(a->first.substr(2), b->first.substr(2));
    EXPECT_EQ(a->second, b->second) << a->first;
  }
  fs::remove_all(out);
}

}  // namespace
