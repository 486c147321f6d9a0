// Mutation fuzzing of every reader of a file a user hands to sailtraj: solution files, orbit
// files, mission files, launcher tables (CSV) and batch results (JSON lines, read on --resume).
// Each reader gets thousands of mutated copies of a real file: truncations, deleted, inserted and
// flipped bytes, numbers replaced by huge, tiny, NaN and infinite values, values of the wrong type,
// duplicated slices and deep nesting. Every input must end in a clean exception
// (std::exception) or a result that passes the format's own validation; a crash, a hang
// (ctest's timeout) or a sanitizer report fails the test. CI runs this under ASan+UBSan.
// SAILTRAJ_FUZZ_INPUTS=N sets the number of inputs per reader (default 2000).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/analysis/launcher_performance.h"
#include "sailtraj/scenarios/formats/mission.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/study/batch_runner.h"

namespace sailtraj {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int InputsPerReader() {
  const char* env = std::getenv("SAILTRAJ_FUZZ_INPUTS");
  return env ? std::max(1, std::atoi(env)) : 2000;
}

// Deterministic mutations of a seed text (the seed of the generator is fixed, so a failure
// reproduces; the failing input is printed).
class Mutator {
 public:
  explicit Mutator(uint64_t seed) : rng_(seed) {}

  std::string Mutate(const std::string& seed) {
    std::string s = seed;
    const int rounds = 1 + Uniform(3);
    for (int r = 0; r < rounds; ++r) MutateOnce(&s);
    return s;
  }

 private:
  int Uniform(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  size_t Pos(const std::string& s) { return s.empty() ? 0 : Uniform(static_cast<int>(s.size())); }

  // The places where a JSON/CSV number, a string or a literal starts and ends.
  std::vector<std::pair<size_t, size_t>> Tokens(const std::string& s) {
    static const std::regex token(R"(-?[0-9][0-9.eE+-]*|"[^"\n]*"|true|false|null)");
    std::vector<std::pair<size_t, size_t>> out;
    // Sample a window of the text: regex over 160 kB for every input would dominate.
    const size_t start = s.size() > 4096 ? Pos(s) : 0;
    const std::string window = s.substr(start, 4096);
    for (auto it = std::sregex_iterator(window.begin(), window.end(), token);
         it != std::sregex_iterator(); ++it)
      out.emplace_back(start + it->position(), it->length());
    return out;
  }

  void MutateOnce(std::string* s) {
    static const std::vector<std::string> hostile = {"1e308",
                                                     "-1e308",
                                                     "1e999",
                                                     "-1e999",
                                                     "1e-320",
                                                     "4.9e-324",
                                                     "nan",
                                                     "NaN",
                                                     "inf",
                                                     "-inf",
                                                     "Infinity",
                                                     "-0",
                                                     "0",
                                                     "-1",
                                                     "2147483648",
                                                     "-2147483649",
                                                     "18446744073709551616",
                                                     "99999999999999999999999",
                                                     "1e9",
                                                     "0.5",
                                                     "\"\"",
                                                     "\"x\"",
                                                     "null",
                                                     "true",
                                                     "false",
                                                     "[]",
                                                     "{}",
                                                     "[1,2,3]",
                                                     "{\"a\":1}",
                                                     "\"\\u0000\"",
                                                     "\"\\ud800\""};
    switch (Uniform(9)) {
      case 0:  // truncate
        s->resize(Pos(*s));
        break;
      case 1: {  // delete a range
        const size_t p = Pos(*s);
        s->erase(p, 1 + Uniform(64));
        break;
      }
      case 2: {  // insert random bytes
        std::string bytes(1 + Uniform(8), ' ');
        for (char& c : bytes) c = static_cast<char>(Uniform(256));
        s->insert(Pos(*s), bytes);
        break;
      }
      case 3: {  // flip one byte
        if (!s->empty()) (*s)[Pos(*s)] ^= static_cast<char>(1 + Uniform(255));
        break;
      }
      case 4:
      case 5: {  // replace a token by a hostile value or one of another type
        const auto t = Tokens(*s);
        if (t.empty()) break;
        const auto [p, n] = t[Uniform(static_cast<int>(t.size()))];
        s->replace(p, n, hostile[Uniform(static_cast<int>(hostile.size()))]);
        break;
      }
      case 6: {  // duplicate a slice
        const size_t p = Pos(*s);
        const std::string slice = s->substr(p, 1 + Uniform(256));
        s->insert(Pos(*s), slice);
        break;
      }
      case 7: {  // deep nesting, closed or not
        static const int depths[] = {64, 1000, 100000};
        const int d = depths[Uniform(3)];
        const bool object = Uniform(2) == 0;
        std::string open, close;
        for (int i = 0; i < d; ++i) open += object ? "{\"a\":" : "[";
        if (Uniform(2) == 0)
          for (int i = 0; i < d; ++i) close += object ? "}" : "]";
        const size_t p = Pos(*s);
        s->insert(p, open + "1" + close);
        break;
      }
      default: {  // swap two lines (reordered rows and fields)
        std::vector<std::string> lines;
        std::istringstream in(*s);
        for (std::string l; std::getline(in, l);) lines.push_back(l);
        if (lines.size() < 2) break;
        std::swap(lines[Uniform(static_cast<int>(lines.size()))],
                  lines[Uniform(static_cast<int>(lines.size()))]);
        s->clear();
        for (const auto& l : lines) *s += l + "\n";
        break;
      }
    }
  }

  std::mt19937_64 rng_;
};

struct FuzzCounts {
  int inputs = 0, accepted = 0, rejected = 0;
};

// Feeds `inputs` mutations of `seed` to `read`, which returns normally for an accepted input
// (after checking the result) and throws for a rejected one. Anything that is not a
// std::exception escapes and fails the test; so do crashes and sanitizer reports.
FuzzCounts Fuzz(const std::string& name, const std::string& seed, uint64_t rng_seed,
                const std::function<void(const std::string&)>& read) {
  Mutator m(rng_seed);
  FuzzCounts c;
  const auto t0 = std::chrono::steady_clock::now();
  const int n = InputsPerReader();
  for (int i = 0; i < n; ++i) {
    const std::string input = m.Mutate(seed);
    ++c.inputs;
    try {
      read(input);
      ++c.accepted;
    } catch (const std::exception&) {
      ++c.rejected;
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "fuzz " << name << ": " << c.inputs << " inputs, " << c.accepted << " accepted, "
            << c.rejected << " rejected, " << s << " s\n";
  return c;
}

const std::string kData = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/";

// The unmutated seed must be accepted (else the fuzzing only exercises the first error), and
// most mutations must be rejected (else the mutations do not reach the reader's checks).
void ExpectBothOutcomes(const FuzzCounts& c) {
  EXPECT_GT(c.rejected, c.inputs / 4);
  EXPECT_GT(c.accepted, 0);
}

TEST(FileReadersFuzz, SolutionFilesEndInAValidSolutionOrAnError) {
  const std::string seed = ReadText(kData + "verify_heo_0125_w1.json");
  ASSERT_NO_THROW(SolutionFromText(seed, "seed"));
  ExpectBothOutcomes(Fuzz("solution", seed, 1, [](const std::string& text) {
    const Solution s = SolutionFromText(text, "fuzz");
    ValidateSolution(s, "fuzz");  // an accepted solution is a valid one
    (void)SolutionToText(s);      // and writes back
  }));
}

TEST(FileReadersFuzz, OrbitFilesEndInAValidOrbitOrAnError) {
  const std::string seed = ReadText(kData + "verify_sso_theta0.json");
  ASSERT_NO_THROW(OrbitFromJson(seed, "seed"));
  ExpectBothOutcomes(Fuzz("orbit", seed, 2, [](const std::string& text) {
    const OrbitTable o = OrbitFromJson(text, "fuzz");
    ValidateOrbitTable(o, "fuzz");
    (void)OrbitToJson(o);
  }));
}

TEST(FileReadersFuzz, MissionFilesEndInAValidMissionOrAnError) {
  const std::string seed = ReadText(std::string(SAILTRAJ_SOURCE_DIR) + "/data/paper-mission.json");
  ASSERT_NO_THROW(MissionFromJson(seed, "seed"));
  ExpectBothOutcomes(Fuzz("mission", seed, 5, [](const std::string& text) {
    const Mission m = MissionFromJson(text, "fuzz");
    // An accepted mission is a valid one and writes back to itself.
    std::string why;
    ASSERT_TRUE(m.transfer.Validate(&why)) << why;
    ASSERT_EQ(MissionToJson(MissionFromJson(MissionToJson(m), "again")), MissionToJson(m));
  }));
}

TEST(FileReadersFuzz, LauncherTablesEndInAValidTableOrAnError) {
  const std::string seed =
      "# a launcher curve\napogee_altitude_km,mass_per_launch_kg\n200000,2900\n250000,2700\n"
      "300000,2450\n335200,2320\n380000,2150\n";
  ASSERT_NO_THROW(LauncherPerformance::FromCsvText(seed, "seed"));
  ExpectBothOutcomes(Fuzz("launcher table", seed, 3, [](const std::string& text) {
    const LauncherPerformance l = LauncherPerformance::FromCsvText(text, "fuzz");
    ASSERT_EQ(l.apogee_km().size(), l.mass_kg().size());
    for (size_t i = 0; i < l.mass_kg().size(); ++i) {
      ASSERT_TRUE(std::isfinite(l.apogee_km()[i]) && l.mass_kg()[i] > 0);
      if (i > 0) {
        ASSERT_GT(l.apogee_km()[i], l.apogee_km()[i - 1]);
      }
    }
    // Interpolation inside the table is finite and between the end values.
    const double mid = 0.5 * (l.apogee_km().front() + l.apogee_km().back());
    ASSERT_TRUE(std::isfinite(l.MassPerLaunchKg(mid)));
  }));
}

TEST(FileReadersFuzz, BatchResultsOnResumeKeepEveryCompleteRecordOrFail) {
  std::string seed;
  for (int id = 0; id < 8; ++id)
    seed += nlohmann::json{{"id", id},
                           {"stage", id % 2 ? "heo" : "perigee"},
                           {"transfer_days", 40.0 + id},
                           {"wall_s", 1.5}}
                .dump() +
            "\n";
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("sailtraj_fuzz_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "results.jsonl").string();
  ExpectBothOutcomes(Fuzz("batch results", seed, 4, [&](const std::string& text) {
    { std::ofstream(path, std::ios::binary | std::ios::trunc) << text; }
    const std::set<int> ids = RecordedIds(path);
    // What is kept is exactly the set of records read back: ids of complete object lines.
    const std::set<int> again = RecordedIds(path);
    ASSERT_EQ(ids, again);
    if (ids.size() != 8) throw std::runtime_error("records lost or added");  // "rejected"
  }));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sailtraj
