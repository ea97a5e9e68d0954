// Bad input, everywhere: every malformed map (tests/data/bad/) and every bad command line
// (tests/data/bad_args/catalogue.txt) must give exit 2 with a message naming the file, the
// feature and the fix, leave nothing in the output folder, never crash or abort, and — when
// run against the sanitizer build (build-asan/revisit, built by scripts/test) — make neither
// AddressSanitizer nor UBSan say anything.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const std::string kSource = REVISIT_SOURCE_DIR;

struct Binary {
  std::string label;  ///< test name suffix
  std::string path;
};

/// How gtest names a parameter in its reports.
void PrintTo(const Binary& b, std::ostream* os) { *os << b.label << " (" << b.path << ")"; }

/// The plain build, and the sanitizer build when it has been built.
std::vector<Binary> binaries() { return {{"release", REVISIT_BINARY}, {"asan", REVISIT_ASAN_BINARY}}; }

struct Outcome {
  int code = -1;        ///< exit status, or 128 + signal
  std::string out;      ///< stdout
  std::string err;      ///< stderr
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Outcome run(const std::string& binary, const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("revisit_bad_input_io_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // halt_on_error: the first UBSan report ends the run (with a non-2 exit code), and stderr
  // is checked for any report anyway. (The sanitizer build has UBSan's vptr check off for
  // CGAL's DCEL downcasts: see REVISIT_SANITIZE in CMakeLists.txt.)
  const std::string command = "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 " +
                              binary + " " + args + " >" + (dir / "out").string() + " 2>" + (dir / "err").string();
  const int status = std::system(command.c_str());
  Outcome r;
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.code = 128 + WTERMSIG(status);
  r.out = slurp(dir / "out");
  r.err = slurp(dir / "err");
  fs::remove_all(dir);
  return r;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// Checks common to every case: exit 2, a message, no sanitizer report, no crash, no output.
void expect_clean_refusal(const Outcome& r, const fs::path& out, const std::string& what) {
  const std::string all = r.out + r.err;
  EXPECT_EQ(r.code, 2) << what << "\n" << all;
  EXPECT_FALSE(r.err.empty()) << what << ": no message";
  for (const char* report : {"runtime error:", "AddressSanitizer", "LeakSanitizer", "UndefinedBehaviorSanitizer",
                             "internal error", "terminate called", "Aborted"})
    EXPECT_EQ(all.find(report), std::string::npos) << what << ": " << report << "\n" << all;
  EXPECT_FALSE(fs::exists(out)) << what << ": left " << out;
}

class BadInput : public ::testing::TestWithParam<Binary> {
 protected:
  void SetUp() override {
    if (!fs::exists(GetParam().path))
      GTEST_SKIP() << GetParam().path << " is not built (scripts/test builds it: cmake -B build-asan "
                   << "-DREVISIT_SANITIZE=ON, target revisit)";
    out_ = fs::temp_directory_path() / ("revisit_bad_input_out_" + std::to_string(::getpid()));
    fs::remove_all(out_);
  }
  void TearDown() override { fs::remove_all(out_); }
  fs::path out_;
};

TEST_P(BadInput, EveryBadMapIsRefusedByValidateAndRegmap) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kSource + "/tests/data/bad")) {
    const std::string map = entry.path().string();
    for (const std::string& args : {"validate " + map, "regmap " + map + " --landmark L1 --heading-deg 0 --out " + out_.string()}) {
      const Outcome r = run(GetParam().path, args);
      expect_clean_refusal(r, out_, args);
      // Every line of the message names the file; each problem says how to fix it ("; ").
      std::istringstream lines(r.err);
      std::size_t problems = 0;
      for (std::string line; std::getline(lines, line);) {
        if (line.rfind("revisit: error: ", 0) != 0) continue;
        ++problems;
        EXPECT_NE(line.find(map + ": "), std::string::npos) << args << "\n" << line;
        EXPECT_NE(line.find("; ", line.find(map) + map.size()), std::string::npos) << args << ": no fix in\n" << line;
      }
      EXPECT_GE(problems, 1u) << args << "\n" << r.err;
      if (entry.path().filename() != "many_problems.json") EXPECT_EQ(problems, 1u) << args << "\n" << r.err;
      else EXPECT_GE(problems, 5u) << args << "\n" << r.err;
    }
    ++count;
  }
  EXPECT_GE(count, 40);
}

TEST_P(BadInput, EveryBadCommandLineIsRefused) {
  std::ifstream catalogue(kSource + "/tests/data/bad_args/catalogue.txt");
  ASSERT_TRUE(catalogue) << "missing catalogue";
  int count = 0;
  for (std::string line; std::getline(catalogue, line);) {
    if (trim(line).empty() || line[0] == '#') continue;
    line = replace_all(line, "{src}", kSource);
    line = replace_all(line, "{map}", kSource + "/maps/default.json");
    line = replace_all(line, "{out}", out_.string());
    std::vector<std::string> parts;
    for (std::size_t at = 0;;) {
      const std::size_t bar = line.find("||", at);
      parts.push_back(trim(line.substr(at, bar == std::string::npos ? std::string::npos : bar - at)));
      if (bar == std::string::npos) break;
      at = bar + 2;
    }
    const Outcome r = run(GetParam().path, parts[0]);
    expect_clean_refusal(r, out_, parts[0]);
    for (std::size_t i = 1; i < parts.size(); ++i)
      EXPECT_NE((r.out + r.err).find(parts[i]), std::string::npos) << parts[0] << "\nwants: " << parts[i] << "\n" << r.err;
    ++count;
  }
  EXPECT_GE(count, 30);
}

TEST_P(BadInput, GoodMapsStillWork) {
  // The sanitizer build must also run the real thing cleanly, not only refuse.
  for (const std::string& args :
       {"validate " + kSource + "/maps/default.json", "validate " + kSource + "/maps/keywest.json",
        "regmap " + kSource + "/maps/default.json --landmark S1 --heading-deg 30 --out " + out_.string()}) {
    const Outcome r = run(GetParam().path, args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.out << r.err;
    for (const char* report : {"runtime error:", "AddressSanitizer", "LeakSanitizer"})
      EXPECT_EQ(r.err.find(report), std::string::npos) << args << "\n" << r.err;
  }
}

INSTANTIATE_TEST_SUITE_P(Build, BadInput, ::testing::ValuesIn(binaries()),
                         [](const ::testing::TestParamInfo<Binary>& info) { return info.param.label; });

}  // namespace
