// Bad input, everywhere: every malformed map (tests/data/bad/) and every bad command line
// (tests/data/bad_args/catalogue.txt) must give exit 2 with a message naming the file, the
// feature and the fix, leave nothing in the output folder, never crash or abort, and — when
// run against the sanitizer build (build-asan/revisit, built by scripts/test) — make neither
// AddressSanitizer nor UBSan say anything.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include <fcntl.h>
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
  int code = -1;    ///< exit status, or 128 + signal
  std::string out;  ///< stdout
  std::string err;  ///< stderr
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
  const std::string command =
      "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 timeout 300 " + binary +
      " " + args + " >" + (dir / "out").string() + " 2>" + (dir / "err").string();
  const int status = std::system(command.c_str());
  Outcome r;
  if (WIFEXITED(status))
    r.code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    r.code = 128 + WTERMSIG(status);
  r.out = slurp(dir / "out");
  r.err = slurp(dir / "err");
  fs::remove_all(dir);
  return r;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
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
  for (const char* report : {"runtime error:", "AddressSanitizer", "LeakSanitizer",
                             "UndefinedBehaviorSanitizer", "internal error", "terminate called", "Aborted"})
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
    for (const std::string& args :
         {"validate " + map, "regmap " + map + " --landmark L1 --heading-deg 0 --out " + out_.string()}) {
      const Outcome r = run(GetParam().path, args);
      expect_clean_refusal(r, out_, args);
      // Every line of the message names the file; each problem says how to fix it ("; ").
      std::istringstream lines(r.err);
      std::size_t problems = 0;
      for (std::string line; std::getline(lines, line);) {
        if (line.rfind("revisit: error: ", 0) != 0) continue;
        ++problems;
        EXPECT_NE(line.find(map + ": "), std::string::npos) << args << "\n" << line;
        EXPECT_NE(line.find("; ", line.find(map) + map.size()), std::string::npos) << args << ": no fix in\n"
                                                                                   << line;
      }
      EXPECT_GE(problems, 1u) << args << "\n" << r.err;
      if (entry.path().filename() != "many_problems.json")
        EXPECT_EQ(problems, 1u) << args << "\n" << r.err;
      else
        EXPECT_GE(problems, 5u) << args << "\n" << r.err;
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
    for (std::size_t i = 1; i < parts.size(); ++i) {
      if (parts[i] == "{one line}") {
        EXPECT_TRUE(!r.err.empty() && r.err.find('\n') == r.err.size() - 1)
            << parts[0] << "\nwants a one-line message, got\n"
            << r.err;
        continue;
      }
      EXPECT_NE((r.out + r.err).find(parts[i]), std::string::npos)
          << parts[0] << "\nwants: " << parts[i] << "\n"
          << r.err;
    }
    ++count;
  }
  EXPECT_GE(count, 30);
}

TEST_P(BadInput, GoodMapsStillWork) {
  // The sanitizer build must also run the real thing cleanly, not only refuse.
  for (const std::string& args :
       {"validate " + kSource + "/maps/default.json", "validate " + kSource + "/maps/keywest.json",
        "regmap " + kSource + "/maps/default.json --landmark S1 --heading-deg 30 --out " + out_.string(),
        // Worker threads (MPFR's per-thread caches leaked before they were freed at the end of
        // each worker: LeakSanitizer, detect_leaks=1 in run(), must stay quiet).
        "plan " + kSource + "/maps/default.json --threads 2 --out " + out_.string() + "/plan"}) {
    const Outcome r = run(GetParam().path, args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.out << r.err;
    for (const char* report : {"runtime error:", "AddressSanitizer", "LeakSanitizer"})
      EXPECT_EQ(r.err.find(report), std::string::npos) << args << "\n" << r.err;
  }
}

// ---- issue 16: hostile and oversized input -------------------------------------------------

/// Every line of a refusal names the file and says how to fix it ("; ").
void expect_named_refusal(const Outcome& r, const fs::path& out, const std::string& file,
                          const std::string& what) {
  expect_clean_refusal(r, out, what);
  EXPECT_NE(r.err.find(file + ": "), std::string::npos) << what << "\n" << r.err;
  EXPECT_NE(r.err.find("; "), std::string::npos) << what << ": no fix in\n" << r.err;
}

TEST_P(BadInput, EveryBadPlanIsRefused) {
  // tests/data/bad_plans: tampered copies of tests/data/plans/default.plan.json (a plan of
  // maps/default.json): wrong types, unknown keys, numbers that overflow or underflow, ids
  // with control characters, invalid UTF-8.
  const std::string map = kSource + "/maps/default.json";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kSource + "/tests/data/bad_plans")) {
    const std::string plan = entry.path().string();
    const std::string args = "simulate " + map + " " + plan + " --samples 5 --out " + out_.string();
    expect_named_refusal(run(GetParam().path, args), out_, plan, args);
    ++count;
  }
  EXPECT_GE(count, 12);
  // The untampered plan is read and simulated.
  const Outcome good =
      run(GetParam().path, "simulate " + map + " " + kSource +
                               "/tests/data/plans/default.plan.json --samples 5 --out " + out_.string());
  EXPECT_EQ(good.code, 0) << good.err;
}

TEST_P(BadInput, PipesAndDevicesAreRefusedAtOnce) {
  // A FIFO without a writer blocked every reader forever; /dev/zero ran 35 s into
  // std::bad_alloc (exit 3); /proc/self/mem was exit 3. Each now exits 2 at once (timeout 300
  // in run() would end a hang with 124).
  const fs::path dir = fs::temp_directory_path() / ("revisit_bad_input_fifo_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string fifo = (dir / "pipe.json").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string map = kSource + "/maps/default.json";
  const std::string csv = kSource + "/tests/data/bad_args/points.csv";
  const std::string out = out_.string();
  struct Case {
    std::string file, args, needle;
  };
  std::vector<Case> cases;
  for (const auto& [file, needle] :
       {std::pair<std::string, std::string>{fifo, "is a FIFO"}, {"/dev/zero", "is a character device"}}) {
    cases.push_back({file, "validate " + file, needle});
    cases.push_back({file, "plan " + file + " --out " + out, needle});
    cases.push_back({file, "simulate " + map + " " + file + " --out " + out, needle});
    cases.push_back({file, "check " + map + " --set visibility --heading-deg 90 --paving " + file, needle});
    cases.push_back(
        {file, "import-csv " + file + " --target W1 --start-m 0 0 --out " + out + "/m.json", needle});
    cases.push_back(
        {file,
         "import-csv " + csv + " --target W1 --start-m 0 0 --areas " + file + " --out " + out + "/m.json",
         needle});
    cases.push_back(
        {file, "import-chart " + file + " --target W1 --start-m 0 0 --out " + out + "/m.json", needle});
    cases.push_back({file, "export " + file + " --format moos-ivp --map " + map + " --out " + out, needle});
  }
  // Issue 33: /proc/self/mem is regular in stat() but no file on a disk; import-chart called it
  // "not an S-57 ENC cell".
  for (const std::string& args : std::vector<std::string>{
           "validate /proc/self/mem", "simulate " + map + " /proc/self/mem --out " + out,
           "import-chart /proc/self/mem --target W1 --start-m 0 0 --out " + out + "/m.json"})
    cases.push_back({"/proc/self/mem", args, "is a file of the kernel (/proc or /sys), not a regular file"});
  for (const Case& c : cases) {
    // A hang would be stopped by the test's timeout (tests/CMakeLists.txt): no timed assertion.
    const Outcome r = run(GetParam().path, c.args);
    expect_named_refusal(r, out_, c.file, c.args);
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
  }
  fs::remove_all(dir);
}

TEST_P(BadInput, OversizedFilesAreRefusedBeforeReading) {
  const fs::path dir = fs::temp_directory_path() / ("revisit_bad_input_big_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Sparse: 65 MiB of nothing, no disk used; refused from its size alone.
  const fs::path big = dir / "big.json";
  { std::ofstream(big) << "{"; }
  fs::resize_file(big, (65u << 20));
  const Outcome r = run(GetParam().path, "validate " + big.string());
  expect_named_refusal(r, out_, big.string(), "validate big.json");
  EXPECT_NE(r.err.find("more than the 64 MiB limit"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST_P(BadInput, HugeIdsAreShortInMessagesAndManyLandmarksAreRefused) {
  const fs::path dir = fs::temp_directory_path() / ("revisit_bad_input_ids_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto map_with = [&](const std::string& landmarks) {
    return R"({"name": "m", "sensor": {"range_min_m": 2, "range_max_m": 15, "half_aperture_deg": 20},
      "motion": {"heading_error_deg": 5, "speed_mps": 1, "speed_error": 0.1}, "landmarks": [)" +
           landmarks + R"(], "target": {"id": "T", "point": [0, -10]}, "start": {"point": [0, 20]}})";
  };
  const fs::path huge = dir / "huge_id.json";
  { std::ofstream(huge) << map_with(R"({"id": ")" + std::string(1 << 20, 'x') + R"(", "point": [0, 10]})"); }
  Outcome r = run(GetParam().path, "validate " + huge.string());
  expect_named_refusal(r, out_, huge.string(), "validate huge_id.json");
  EXPECT_NE(r.err.find("(1048576 bytes)"), std::string::npos) << r.err.substr(0, 2000);
  EXPECT_LT(r.err.size(), 2000u) << "the 1 MB id was copied into the message";
  std::string many;
  for (int i = 0; i < 5001; ++i)
    many += (i ? ", " : "") + std::string(R"({"id": "L)") + std::to_string(i) + R"(", "point": [)" +
            std::to_string(i) + ", 100]}";
  const fs::path crowded = dir / "crowded.json";
  { std::ofstream(crowded) << map_with(many); }
  r = run(GetParam().path, "validate " + crowded.string());
  expect_named_refusal(r, out_, crowded.string(), "validate crowded.json");
  EXPECT_NE(r.err.find("more than the 5000 allowed"), std::string::npos) << r.err;
  // 5000 landmarks are fine, and validate's spacing statistic is fast (it was O(n²)).
  many.clear();
  for (int i = 0; i < 4999; ++i)
    many += (i ? ", " : "") + std::string(R"({"id": "L)") + std::to_string(i) + R"(", "point": [)" +
            std::to_string(i % 100 * 7) + ", " + std::to_string(100 + i / 100 * 7) + "]}";
  { std::ofstream(crowded) << map_with(many); }
  const auto started = std::chrono::steady_clock::now();
  r = run(GetParam().path, "validate " + crowded.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("nearest-neighbour distance between landmarks and target (centres) min 7.0 m"),
            std::string::npos)
      << r.out;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 30);
  fs::remove_all(dir);
}

TEST_P(BadInput, ImportCsvDoesNotOverwriteItsInput) {
  const fs::path dir = fs::temp_directory_path() / ("revisit_bad_input_csv_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path csv = dir / "points.csv";
  fs::copy_file(kSource + "/tests/data/bad_args/points.csv", csv);
  const std::string before = slurp(csv);
  for (const std::string& out : {csv.string(), (dir / "." / "points.csv").string()}) {
    const Outcome r =
        run(GetParam().path, "import-csv " + csv.string() + " --target W1 --start-m 0 0 --out " + out);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("would overwrite it"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(csv), before);
  }
  fs::remove_all(dir);
}

TEST_P(BadInput, SubnormalPavingValuesAreNumbers) {
  // 1e-310 is finite (subnormal): a box edge may be there. It was refused as "not finite".
  const fs::path dir = fs::temp_directory_path() / ("revisit_bad_input_paving_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  { std::ofstream(dir / "p.txt") << "1e-310 0.5 0 0.5 boundary\n"; }
  { std::ofstream(dir / "q.txt") << "1e-400 0.5 0 0.5 boundary\n"; }
  const std::string map = kSource + "/maps/default.json";
  Outcome r = run(GetParam().path,
                  "check " + map + " --set visibility --heading-deg 90 --paving " + (dir / "p.txt").string());
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.out << r.err;
  EXPECT_EQ(r.err.find("not finite"), std::string::npos) << r.err;
  r = run(GetParam().path,
          "check " + map + " --set visibility --heading-deg 90 --paving " + (dir / "q.txt").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("underflows to 0"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST_P(BadInput, PolesAndTheAntimeridianPlanWithALocalLayer) {
  // validate accepted these maps and plan failed at the very end ("crosses the antimeridian");
  // now the WGS-84 copy is skipped with a warning and the plan is written.
  std::string text = slurp(kSource + "/maps/default.json");
  ASSERT_EQ(text.front(), '{');
  const fs::path dir = fs::temp_directory_path() / ("revisit_bad_input_geo_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const std::string origin : {R"({"lat": 90, "lon": 0})", R"({"lat": 0, "lon": 180})"}) {
    const fs::path map = dir / "geo.json";
    { std::ofstream(map) << "{\"origin\": " + origin + ", " + text.substr(1); }
    EXPECT_EQ(run(GetParam().path, "validate " + map.string()).code, 0);
    const Outcome r = run(GetParam().path, "plan " + map.string() + " --out " + out_.string());
    EXPECT_EQ(r.code, 0) << origin << "\n" << r.err;
    EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(out_ / "plan.json"));
    EXPECT_TRUE(fs::exists(out_ / "layers.local.geojson"));
    EXPECT_FALSE(fs::exists(out_ / "layers.geojson"));
    fs::remove_all(out_);
  }
  fs::remove_all(dir);
}

TEST_P(BadInput, TimeLimitStopsCleanlyWithExitFourAndNoStaleOutputs) {
  const std::string slow = kSource + "/maps/keywest-imaging.json --full-graph --threads 2";
  // Into a new folder: nothing is left.
  Outcome r = run(GetParam().path, "plan " + slow + " --time-limit-s 1 --out " + out_.string() + "/new");
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("stopped: the time limit of 1 s was reached"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no certificate either way"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out_)) << "left " << out_;
  // Into the folder of an earlier run: its plan.json is not left looking like the answer.
  r = run(GetParam().path, "plan " + kSource + "/maps/default.json --out " + out_.string());
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out_ / "plan.json"));
  r = run(GetParam().path, "plan " + slow + " --time-limit-s 1 --out " + out_.string());
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("removed the outputs of an earlier run"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out_ / "plan.json"));
  EXPECT_FALSE(fs::exists(out_ / "plan.svg"));
  EXPECT_TRUE(fs::is_directory(out_)) << "the folder existed before: it stays";
  // launch and pave stop the same way.
  r = run(GetParam().path, "launch " + kSource + "/maps/keywest-imaging.json --time-limit-s 1 --out " +
                               out_.string() + "/launch");
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_FALSE(fs::exists(out_ / "launch"));
  r = run(GetParam().path, "pave " + kSource +
                               "/maps/keywest-imaging.json --set backf --to WRECKS_02261104C63D1CCC "
                               "--heading-deg 0 --eps 0.001 --time-limit-s 1 --out " +
                               out_.string() + "/pave");
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("box tests"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out_ / "pave"));
}

/// Starts the binary with `args` (no shell: SIGINT keeps its default disposition), waits
/// `after`, sends `signal_number`, and returns the wait status.
int signalled_run(const std::string& binary, const std::vector<std::string>& args, double after,
                  int signal_number) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(binary.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(after));
  ::kill(pid, signal_number);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST_P(BadInput, InterruptedRunsLeaveNoFolders) {
  for (const int s : {SIGINT, SIGTERM}) {
    const fs::path out = out_ / "a" / "b";
    const int status = signalled_run(
        GetParam().path,
        {"plan", kSource + "/maps/keywest-imaging.json", "--full-graph", "--out", out.string()}, 1.5, s);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == s) << "status " << status;
    EXPECT_FALSE(fs::exists(out_)) << "signal " << s << " left " << out_;
  }
}

// ---- issue 33: one output rule for every command --------------------------------------------

/// A scratch folder of the test, removed at the end.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& tag)
      : dir(fs::temp_directory_path() / ("revisit_bad_input_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
};

/// Exit 2, a message containing `needle`, no sanitizer report, fast.
void expect_refused(const Outcome& r, const std::string& needle, const std::string& what) {
  EXPECT_EQ(r.code, 2) << what << "\n" << r.out << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << what << "\n" << r.err;
  for (const char* report : {"runtime error:", "AddressSanitizer", "internal error", "terminate called"})
    EXPECT_EQ(r.err.find(report), std::string::npos) << what << "\n" << r.err;
}

TEST_P(BadInput, OutputsThatAreNotRegularFilesAreRefusedUpFrontAndUntouched) {
  // import-chart --out FIFO replaced the FIFO with a map; a failed plan --out DANGLING_LINK
  // deleted the link. Now every command refuses them before any work and leaves them as found.
  const Scratch s("outputs");
  const fs::path fifo = s.dir / "pipe.json", dangling = s.dir / "dangling", folder = s.dir / "folder";
  const fs::path linked = s.dir / "linked.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink(s.dir / "missing", dangling);
  fs::create_directories(folder);
  { std::ofstream(s.dir / "real.json") << "mine"; }
  fs::create_symlink(s.dir / "real.json", linked);
  const std::string csv =
      "import-csv " + kSource + "/tests/data/bad_args/points.csv --target W1 --start-m 0 0";
  const std::string chart = "import-chart " + kSource +
                            "/tests/data/enc/US5FL4DR.000 --window -81.814640 24.542070 -81.785025 24.569151 "
                            "--target WRECKS_02261104C63D1CCC --start-m 0 0 --position-error-m 0";
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {csv + " --out " + fifo.string(), "pipe.json: is a FIFO"},
      {chart + " --out " + fifo.string(), "pipe.json: is a FIFO"},
      {csv + " --out " + dangling.string(), "dangling: is a symbolic link"},
      {csv + " --out " + linked.string(), "linked.json: is a symbolic link"},
      {chart + " --out " + folder.string(), "folder: is a folder, not a regular file"},
      {"plan " + kSource + "/maps/default.json --out " + dangling.string(),
       "symbolic link to something missing"},
  };
  for (const Case& c : cases) {
    const auto started = std::chrono::steady_clock::now();
    expect_refused(run(GetParam().path, c.args), c.needle, c.args);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 20)
        << c.args;
  }
  struct stat st {};
  EXPECT_TRUE(::lstat(fifo.c_str(), &st) == 0 && S_ISFIFO(st.st_mode)) << "the FIFO was replaced";
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dangling))) << "the dangling link was deleted";
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(linked)));
  EXPECT_EQ(slurp(s.dir / "real.json"), "mine");
  EXPECT_TRUE(fs::is_directory(folder) && fs::is_empty(folder));
  // An output of plan's folder that is a FIFO: refused before the planning, the FIFO stays.
  const fs::path plan_dir = s.dir / "plan";
  fs::create_directories(plan_dir);
  ASSERT_EQ(::mkfifo((plan_dir / "plan.svg").c_str(), 0600), 0);
  expect_refused(run(GetParam().path, "plan " + kSource + "/maps/default.json --out " + plan_dir.string()),
                 "plan.svg: is a FIFO", "plan into a folder with a FIFO");
  EXPECT_FALSE(fs::exists(plan_dir / "plan.json"));
  EXPECT_TRUE(::lstat((plan_dir / "plan.svg").c_str(), &st) == 0 && S_ISFIFO(st.st_mode));
}

TEST_P(BadInput, DevNullIsNeverReplacedByAnOutput) {
  // Run as root, import-chart --out /dev/null replaced the system's /dev/null with a map file.
  if (::geteuid() != 0) GTEST_SKIP() << "only root could replace /dev/null";
  const std::string args =
      "import-csv " + kSource + "/tests/data/bad_args/points.csv --target W1 --start-m 0 0 --out /dev/null";
  expect_refused(run(GetParam().path, args), "/dev/null: is a character device", args);
  struct stat st {};
  ASSERT_EQ(::lstat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null was replaced";
  // The issue's command, import-chart, against a copy of /dev/null (c 1 3) made in a scratch
  // folder, so that a regression replaces the copy, not the system's device.
  const Scratch s("device");
  const fs::path device = s.dir / "null.json";
  ASSERT_EQ(::mknod(device.c_str(), S_IFCHR | 0666, ::makedev(1, 3)), 0) << std::strerror(errno);
  const std::string chart = "import-chart " + kSource +
                            "/tests/data/enc/US5FL4DR.000 --window -81.814640 24.542070 -81.785025 24.569151 "
                            "--target WRECKS_02261104C63D1CCC --start-m 0 0 --position-error-m 0 --out " +
                            device.string();
  expect_refused(run(GetParam().path, chart), "null.json: is a character device", chart);
  ASSERT_EQ(::lstat(device.c_str(), &st), 0) << "the device was removed";
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device was replaced";
  EXPECT_EQ(st.st_rdev, ::makedev(1, 3));
}

TEST_P(BadInput, FileNamesUpToTheSystemLimitWorkAndLongerOnesAreNamed) {
  // A legal 250-byte name was refused ("check the free space"): the temporary's name was longer.
  const Scratch s("names");
  const std::string csv =
      "import-csv " + kSource + "/tests/data/bad_args/points.csv --target W1 --start-m 0 0";
  const fs::path legal = s.dir / (std::string(245, 'm') + ".json");
  Outcome r = run(GetParam().path, csv + " --out " + legal.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(legal));
  const fs::path too_long = s.dir / (std::string(251, 'm') + ".json");
  r = run(GetParam().path, csv + " --out " + too_long.string());
  expect_refused(r, "the file name is 256 bytes, more than the 255", "256-byte name");
  EXPECT_EQ(r.err.find("free space"), std::string::npos) << r.err;
}

TEST_P(BadInput, StoppedAndInterruptedRunsThroughLinksLeaveNoFolder) {
  // --out link/../newdir: the folder is created beside the link's target (as the system
  // resolves `..`); a stopped run left it there, empty.
  const Scratch s("links");
  fs::create_directories(s.dir / "far" / "inner");
  fs::create_symlink(s.dir / "far" / "inner", s.dir / "link");
  const std::string out = (s.dir / "link" / ".." / "newdir").string();
  const Outcome r = run(GetParam().path, "plan " + kSource +
                                             "/maps/keywest-imaging.json --full-graph --threads 2 "
                                             "--time-limit-s 1 --out " +
                                             out);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_FALSE(fs::exists(s.dir / "far" / "newdir")) << "the stopped run left its folder";
  EXPECT_FALSE(fs::exists(s.dir / "newdir"));
  for (const int signal_number : {SIGINT, SIGTERM}) {
    const int status = signalled_run(
        GetParam().path,
        {"plan", kSource + "/maps/keywest-imaging.json", "--full-graph", "--out", out + "/deeper"}, 1.5,
        signal_number);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal_number) << "status " << status;
    EXPECT_FALSE(fs::exists(s.dir / "far" / "newdir")) << "signal " << signal_number;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(s.dir / "far"), fs::directory_iterator()), 1);
}

TEST_P(BadInput, AFailedImportRemovesTheEarlierMapOfItsName) {
  // README's rule, for the importers as for plan: a failed run leaves no earlier output of
  // the names it writes, so an old map does not pass for this import's.
  const Scratch s("stale");
  const fs::path map = s.dir / "m.json";
  const std::string csv =
      "import-csv " + kSource + "/tests/data/bad_args/points.csv --start-m 0 0 --out " + map.string();
  ASSERT_EQ(run(GetParam().path, csv + " --target W1").code, 0);
  ASSERT_TRUE(fs::exists(map));
  { std::ofstream(s.dir / "notes.txt") << "mine"; }
  Outcome r = run(GetParam().path, csv + " --target NOPE");
  expect_refused(r, "--target NOPE", "failed import");
  EXPECT_NE(r.err.find("removed the outputs of an earlier run"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(map));
  EXPECT_EQ(slurp(s.dir / "notes.txt"), "mine");
  ASSERT_EQ(run(GetParam().path, csv + " --target W1").code, 0);
  r = run(GetParam().path, "import-chart " + kSource +
                               "/tests/data/enc/truncated.000 --target W1 --start-m 0 0 "
                               "--position-error-m 0 --out " +
                               map.string());
  expect_refused(r, "truncated.000", "failed import-chart");
  EXPECT_FALSE(fs::exists(map));
}

TEST_P(BadInput, AnInterruptedSimulationSaysWhatWasKept) {
  // A SIGINT during plan --simulate left the new folder with its outputs while the message
  // said it was removed: the plan is complete (committed) and kept, and the message says so.
  const Scratch s("simulate");
  const fs::path out = s.dir / "new";
  const fs::path err = s.dir / "err";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(fd, 2);
    ::execl(GetParam().path.c_str(), GetParam().path.c_str(), "plan",
            (kSource + "/maps/default.json").c_str(), "--simulate", "1000000", "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait for the plan to be committed, then interrupt the simulation.
  for (int i = 0; i < 600 && !fs::exists(out / "plan.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << status;
  const std::string message = slurp(err);
  EXPECT_NE(message.find("outputs completed before the signal were kept in " + out.string()),
            std::string::npos)
      << message;
  EXPECT_TRUE(fs::exists(out / "plan.json"));
  EXPECT_FALSE(fs::exists(out / "simulate.svg"));
}

TEST_P(BadInput, ThreadsAreCappedAndAMemoryBudgetBelowTheFloorIsSaid) {
  // plan --threads 100000 aborted ("terminate called without an active exception", exit 134),
  // launch --threads 100000 took 2.5 times as long and 7 times the memory; --memory-mb 64
  // peaked at twice that without a word.
  const Scratch s("threads");
  Outcome r = run(GetParam().path, "plan " + kSource + "/maps/default.json --threads 100000 --out " +
                                       (s.dir / "plan").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: --threads 100000 is more than 4 per core"), std::string::npos) << r.err;
  // launch shares the cap (cmd_plan.cpp's request_of): the same warning, exit 0. On a two-landmark
  // map, 2.5 s on 2 cores (maps/default.json takes 25-40 s).
  r = run(GetParam().path, "launch " + kSource +
                               "/tests/data/good/start_polygon.json --threads 100000 --quiet --out " +
                               (s.dir / "launch").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: --threads 100000 is more than 4 per core"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(s.dir / "launch" / "launch.local.geojson"));
  r = run(GetParam().path, "plan " + kSource + "/maps/keywest-imaging.json --memory-mb 64 --out " +
                               (s.dir / "budget").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("was above --memory-mb 64"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Build, BadInput, ::testing::ValuesIn(binaries()),
                         [](const ::testing::TestParamInfo<Binary>& info) { return info.param.label; });

}  // namespace
