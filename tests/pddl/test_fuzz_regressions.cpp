// Inputs found by the fuzz targets of fuzz/ (issue 8) that crashed, hung or ran
// out of memory. Each file of tests/data/fuzz_regressions/<target>/ is fed
// through the same code path as the target (fuzz/pddl_paths.hpp) and must end
// in a clean error of the expected type, quickly.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pddl_paths.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> inputs_of(const std::string& target) {
  std::vector<fs::path> out;
  const fs::path dir = fs::path(CTAMP_TEST_DATA_DIR) / "fuzz_regressions" / target;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `path` on every input of `target`; each must throw ParseError or
// GroundingError (with a message) within a few seconds.
template <class Path>
void expect_clean_errors(const std::string& target, Path path) {
  const auto files = inputs_of(target);
  ASSERT_FALSE(files.empty()) << "no inputs in tests/data/fuzz_regressions/" << target;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const auto start = std::chrono::steady_clock::now();
    std::string what;
    try {
      path(slurp(f));
      ADD_FAILURE() << "accepted";
    } catch (const ctamp::pddl::ParseError& e) {
      what = e.what();
    } catch (const ctamp::task::GroundingError& e) {
      what = e.what();
    }
    EXPECT_FALSE(what.empty());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 30.0) << "refused, but slowly: " << what;
  }
}

}  // namespace

TEST(FuzzRegressions, DomainInputsFailCleanly) {
  expect_clean_errors("fuzz_pddl_domain", [](const std::string& t) { ctamp::fuzz::run_domain(t); });
}

TEST(FuzzRegressions, ProblemInputsFailCleanly) {
  expect_clean_errors("fuzz_pddl_problem", [](const std::string& t) { ctamp::fuzz::run_problem(t); });
}

// The limit behind the domain and problem regressions, with its message.
TEST(FuzzRegressions, EnumerationLimitNamesItself) {
  const auto files = inputs_of("fuzz_pddl_domain");
  ASSERT_FALSE(files.empty());
  try {
    ctamp::fuzz::run_domain(slurp(files.front()));
    FAIL() << "accepted";
  } catch (const ctamp::task::GroundingError& e) {
    EXPECT_NE(std::string(e.what()).find("limit of 100000 enumerated bindings"), std::string::npos) << e.what();
  }
}
